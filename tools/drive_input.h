#pragma once
// The drive a command runs: a drive CSV (`--drive`) or the model's initial drive, as an
// optim::DriveFunction in decision units (torque in units of M_st = m_N g r_b, acceleration in
// rad/s^2). Shared by `rfekit simulate/verify`, `rfekit reduction` and `rfekit bench`.

#include "crane/onshore_crane.h"
#include "crane/onshore_params.h"
#include "optim/drive_function.h"
#include "optim/three_phase_layout.h"
#include "tools/drive_csv.h"

namespace rfekit::tools {

// The drive function of a drive CSV in decision units: when its nodes are the lift's three-phase
// nodes, the model's parameterisation (linear or three-phase spline) is used exactly; otherwise
// the nodes are interpolated piecewise linearly, or by a natural cubic spline when the model
// asks for splines.
optim::DriveFunction DriveFromCsv(const DriveCsv& csv, const optim::ThreePhaseLayout& layout);

// The model's initial drive (DESIGN.md 5.1, the model file's "first approximation") in decision
// units, exactly as `rfekit optimize` starts from it (no simulation).
optim::DriveFunction InitialDriveFunction(const crane::OnshoreCraneParams& params,
                                          crane::DriveVariant variant);

// Factor from decision units to the drive's SI unit: M_st = m_N g r_b (N m) for the torque
// variant, 1 for the acceleration variant.
double DriveUnitScale(const crane::OnshoreCraneParams& params, crane::DriveVariant variant);

}  // namespace rfekit::tools
