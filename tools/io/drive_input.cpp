#include "tools/io/drive_input.h"

#include <cmath>
#include <stdexcept>

#include "tools/io/input_error.h"

namespace rfekit::io {
namespace {

// The decision of channel k when the CSV's nodes are the layout's, else nothing.
std::optional<Eigen::VectorXd> ChannelDecision(const DriveCsv& csv, int k,
                                               const optim::NodalLayout& layout) {
  std::vector<double> t, v;
  csv.Nodes(k, &t, &v);
  const Eigen::VectorXd nodes = layout.NodeTimes();
  if (static_cast<Eigen::Index>(t.size()) != nodes.size()) return std::nullopt;
  const Eigen::Map<const Eigen::VectorXd> tt(t.data(), nodes.size());
  if ((tt - nodes).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + nodes.cwiseAbs().maxCoeff())) {
    return std::nullopt;
  }
  try {
    return layout.NodesToDecision(Eigen::Map<const Eigen::VectorXd>(v.data(), nodes.size()));
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // e.g. a steady phase that is not constant: not this layout's nodes
  }
}

}  // namespace

void CheckCoversLayouts(const DriveCsv& csv, const optim::DriveParameterisation& p) {
  for (int k = 0; k < p.ChannelCount() && k < static_cast<int>(csv.columns.size()); ++k) {
    CheckCovers(csv, p.channel(k).layout->StartTime(), p.channel(k).layout->EndTime(), {}, k);
  }
}

std::vector<std::string> ChannelNames(const optim::DriveParameterisation& p) {
  std::vector<std::string> names;
  for (int k = 0; k < p.ChannelCount(); ++k) names.push_back(p.channel(k).name);
  return names;
}

std::vector<optim::DriveFunction> DrivesFromCsv(const DriveCsv& csv,
                                                const optim::DriveParameterisation& p) {
  std::vector<optim::DriveFunction> drives(static_cast<size_t>(p.ChannelCount()));
  for (int k = 0; k < p.ChannelCount(); ++k) {
    const optim::NodalLayout& layout = *p.channel(k).layout;
    if (const auto decision = ChannelDecision(csv, k, layout)) {
      drives[static_cast<size_t>(k)] = layout.Build(*decision);
      continue;
    }
    std::vector<double> t, v;
    csv.Nodes(k, &t, &v);
    const Eigen::Map<const Eigen::VectorXd> tt(t.data(), static_cast<Eigen::Index>(t.size()));
    const Eigen::Map<const Eigen::VectorXd> vv(v.data(), static_cast<Eigen::Index>(v.size()));
    if (layout.Interpolation() == optim::DriveInterpolation::kCubicSpline) {
      drives[static_cast<size_t>(k)].SetCubicSpline(tt, vv, optim::EndCondition::kNatural,
                                                    optim::EndCondition::kNatural);
    } else {
      drives[static_cast<size_t>(k)].SetPiecewiseLinear(tt, vv);
    }
  }
  return drives;
}

std::optional<Eigen::VectorXd> DecisionFromCsv(const DriveCsv& csv,
                                               const optim::DriveParameterisation& p) {
  Eigen::VectorXd full(p.FullSize());
  for (int k = 0; k < p.ChannelCount(); ++k) {
    const auto decision = ChannelDecision(csv, k, *p.channel(k).layout);
    if (!decision) return std::nullopt;
    full.segment(p.Offset(k), decision->size()) = *decision;
  }
  return full;
}

std::string SimulationVariant(const crane::CraneDefinition& crane, const std::string& requested,
                              const std::filesystem::path& drive) {
  // A drive file that records its variant is run in it unless the caller asks for another (and
  // a contradicting request is refused when the file is read).
  if (!requested.empty() || drive.empty()) return requested;
  const DriveCsv meta = ReadDriveCsvMetadata(drive);
  return meta.kind.empty() || meta.kind == crane.Kind() ? meta.variant : std::string();
}

std::vector<optim::DriveFunction> SimulationDrives(const crane::CraneDefinition& crane,
                                                   const crane::DriveProblem& problem,
                                                   const std::string& variant,
                                                   const std::filesystem::path& drive,
                                                   std::vector<std::string>* warnings) {
  if (drive.empty()) return problem.parameterisation.Build(problem.initial_decision);
  const DriveCsv csv =
      ReadDriveCsv(drive, ChannelNames(problem.parameterisation), crane.Kind(), variant);
  CheckCoversLayouts(csv, problem.parameterisation);
  if (warnings != nullptr) *warnings = DriveBoundWarnings(csv, problem.parameterisation);
  return DrivesFromCsv(csv, problem.parameterisation);
}

std::vector<std::string> DriveBoundWarnings(const DriveCsv& csv,
                                            const optim::DriveParameterisation& p) {
  std::vector<std::string> out;
  for (int k = 0; k < p.ChannelCount() && k < static_cast<int>(csv.columns.size()); ++k) {
    const auto& channel = p.channel(k);
    const double range = channel.upper - channel.lower;
    double worst = 0.0;  // distance outside the bounds
    std::size_t row = 0;
    for (std::size_t i = 0; i < csv.columns[k].value.size(); ++i) {
      const double v = csv.columns[k].value[i];
      if (std::isnan(v)) continue;
      const double outside = std::max(v - channel.upper, channel.lower - v);
      if (outside > worst) {
        worst = outside;
        row = i;
      }
    }
    if (!(worst > 1e-6 * range)) continue;
    const std::string unit = channel.unit.empty() || channel.unit == "-" ? "" : " " + channel.unit;
    out.push_back(csv.source + ":" + std::to_string(csv.line[row]) + ": warning: drive '" +
                  channel.name + "' reaches " + FormatNumber(csv.columns[k].value[row], 4) +
                  unit + " at t = " + FormatNumber(csv.t[row], 4) + " s, outside its bounds [" +
                  FormatNumber(channel.lower, 4) + ", " + FormatNumber(channel.upper, 4) + "]" +
                  unit + " in the model (is the drive in another unit?)");
  }
  return out;
}

}  // namespace rfekit::io
