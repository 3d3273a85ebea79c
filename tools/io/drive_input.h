#pragma once
// The drive a command runs, from a drive CSV (`--drive`): its functions for a crane model's
// drive parameterisation, after checking that the file was made for this crane kind and variant.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "optim/drive_function.h"
#include "optim/drive_parameterisation.h"
#include "tools/io/drive_csv.h"

namespace rfekit::io {

// Throws InputError unless every channel's nodes cover its layout's span (the time the
// parameterisation defines the drive over; CheckCovers of drive_csv.h, channel by channel).
void CheckCoversLayouts(const DriveCsv& csv, const optim::DriveParameterisation& p);

// The drive functions of a CSV read with the parameterisation's channel names (in its channel
// order): a channel whose nodes are its layout's nodes is built by the layout exactly (the same
// function the optimiser evaluates); otherwise it is interpolated piecewise linearly through the
// given nodes, or by a natural cubic spline when the layout interpolates by splines.
std::vector<optim::DriveFunction> DrivesFromCsv(const DriveCsv& csv,
                                                const optim::DriveParameterisation& p);

// The full nodal decision of a CSV whose every channel has exactly its layout's nodes; nothing
// otherwise (e.g. a drive given on other nodes).
std::optional<Eigen::VectorXd> DecisionFromCsv(const DriveCsv& csv,
                                               const optim::DriveParameterisation& p);

// The parameterisation's channel names, to read a CSV with.
std::vector<std::string> ChannelNames(const optim::DriveParameterisation& p);

// The drive variant a simulation runs in (`rfekit simulate`, the Python API's simulate): the
// requested one when given; else the one the drive file at `drive` records when it was made for
// this crane kind; else "" (the kind's first). `drive` empty: no drive file. Throws InputError
// when the file cannot be read.
std::string SimulationVariant(const crane::CraneDefinition& crane, const std::string& requested,
                              const std::filesystem::path& drive);

// The drive functions a simulation of `problem` (crane.Problem(model) of a model built in
// `variant`) runs: those of the drive CSV at `drive`, checked for the crane's kind, the variant
// and the layouts' spans; the problem's initial drive when `drive` is empty. Throws InputError
// for a bad file. `warnings` (optional) receives DriveBoundWarnings of the file.
std::vector<optim::DriveFunction> SimulationDrives(const crane::CraneDefinition& crane,
                                                   const crane::DriveProblem& problem,
                                                   const std::string& variant,
                                                   const std::filesystem::path& drive,
                                                   std::vector<std::string>* warnings = nullptr);

// One warning per channel whose values in `csv` leave the channel's bounds in `p` (by more than
// 1e-6 of its range), at the row of the farthest value: "drive.csv:5: warning: drive 'torque'
// reaches 180 m_N g r_b at t = 3 s, outside its bounds [0, 1.8] m_N g r_b in the model (is the
// drive in another unit?)". A drive may leave the optimiser's bounds on purpose; usually it is
// in the wrong unit, and the run then diverges or hits a solver failure.
std::vector<std::string> DriveBoundWarnings(const DriveCsv& csv,
                                            const optim::DriveParameterisation& p);

}  // namespace rfekit::io
