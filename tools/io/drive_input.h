#pragma once
// The drive a command runs, from a drive CSV (`--drive`): its functions for a crane model's
// drive parameterisation, after checking that the file was made for this crane kind and variant.

#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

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

}  // namespace rfekit::io
