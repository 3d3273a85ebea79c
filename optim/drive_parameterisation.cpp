#include "optim/drive_parameterisation.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rfekit::optim {
namespace {

// One condition: |c_e| must exceed this fraction of max|c| (as LinearElimination): below it c_e is
// round-off and the solved entry would be noise.
constexpr double kPivotTolerance = 1e-14;
// Several conditions: the row-equilibrated system of the eliminated entries is singular when a
// pivot of its full-pivoting LU falls below this fraction of the largest; near it, the solved
// entries would amplify the round-off of the free ones by ~1e12.
constexpr double kSingularTolerance = 1e-12;

}  // namespace

void DriveParameterisation::AddChannel(Channel channel) {
  if (!conditions_.empty()) {
    throw std::logic_error(
        "DriveParameterisation::AddChannel: channel '" + channel.name +
        "' added after a condition; add every channel before the first condition");
  }
  std::ostringstream msg;
  msg << "DriveParameterisation: channel " << channels_.size() << " '" << channel.name << "': ";
  std::string error;
  if (channel.name.empty()) {
    msg << "empty name; give every channel a name (e.g. \"torque\")";
  } else if (!channel.layout) {
    msg << "no layout";
  } else if (!channel.layout->IsValid(&error)) {
    msg << error;
  } else if (!(std::isfinite(channel.lower) && std::isfinite(channel.upper) &&
               channel.lower < channel.upper)) {
    msg << "bounds [" << channel.lower << ", " << channel.upper
        << "] must be finite with lower < upper";
  } else {
    for (const Channel& c : channels_) {
      if (c.name == channel.name) {
        msg << "name already used by channel " << ChannelIndex(c.name)
            << "; channel names must be unique";
        throw std::invalid_argument(msg.str());
      }
    }
    channel.layout = channel.layout->Clone();  // a private copy: nobody can change it later
    const int size = channel.layout->DecisionSize();
    offsets_.push_back(full_size_);
    full_size_ += size;
    is_eliminated_.resize(static_cast<std::size_t>(full_size_), 0);
    channel_of_.resize(static_cast<std::size_t>(full_size_), ChannelCount());
    channels_.push_back(std::move(channel));
    return;
  }
  throw std::invalid_argument(msg.str());
}

void DriveParameterisation::AddCondition(LinearCondition condition) {
  std::ostringstream msg;
  msg << "DriveParameterisation: condition " << conditions_.size() << " '" << condition.name
      << "': ";
  const Eigen::VectorXd& c = condition.coefficients;
  const int e = condition.eliminated;
  if (c.size() != full_size_) {
    msg << "coefficients have " << c.size() << " entries, the full decision has " << full_size_
        << " (build the row with ChannelRow)";
  } else if (!c.allFinite() || !std::isfinite(condition.rhs)) {
    msg << "coefficients and rhs must be finite";
  } else if (e < 0 || e >= full_size_) {
    msg << "eliminated index " << e << " outside 0.." << full_size_ - 1;
  } else if (is_eliminated_[static_cast<std::size_t>(e)] != 0) {
    int other = 0;
    while (conditions_[static_cast<std::size_t>(other)].eliminated != e) ++other;
    msg << "eliminated index " << e << " is already solved from condition " << other << " '"
        << conditions_[static_cast<std::size_t>(other)].name << "'; eliminate another entry";
  } else if (ConditionCount() >= kMaxConditions) {
    msg << "more than kMaxConditions = " << kMaxConditions << " conditions";
  } else if (!(std::abs(c[e]) > kPivotTolerance * c.cwiseAbs().maxCoeff())) {
    msg << "coefficient c[" << e << "] = " << c[e]
        << " of the eliminated entry is (close to) zero, the entry cannot be solved for; eliminate "
           "another entry";
  } else {
    // The system of all eliminated entries, rows equilibrated (each by its max |c| over the full
    // decision) so that the rank test and the solve do not depend on the units of the conditions.
    const int k = ConditionCount() + 1;
    SmallVector row_scale(k);
    SmallMatrix system(k, k);
    for (int j = 0; j < k; ++j) {
      const Eigen::VectorXd& cj =
          j < k - 1 ? conditions_[static_cast<std::size_t>(j)].coefficients : c;
      row_scale[j] = 1.0 / cj.cwiseAbs().maxCoeff();  // > 0: c_e != 0 was checked
      for (int l = 0; l < k; ++l) {
        const int el = l < k - 1 ? conditions_[static_cast<std::size_t>(l)].eliminated : e;
        system(j, l) = row_scale[j] * cj[el];
      }
    }
    Eigen::FullPivLU<SmallMatrix> lu(system);
    lu.setThreshold(kSingularTolerance);
    if (lu.rank() < k) {
      msg << "the system of the " << k << " eliminated entries is singular (rank " << lu.rank()
          << " < " << k
          << "): the conditions do not fix them independently; eliminate other entries";
    } else {
      lu_ = std::move(lu);
      row_scale_ = row_scale;
      is_eliminated_[static_cast<std::size_t>(e)] = 1;
      conditions_.push_back(std::move(condition));
      return;
    }
  }
  throw std::invalid_argument(msg.str());
}

const DriveParameterisation::Channel& DriveParameterisation::channel(int k) const {
  CheckChannel(k, "channel");
  return channels_[static_cast<std::size_t>(k)];
}

int DriveParameterisation::Offset(int k) const {
  CheckChannel(k, "Offset");
  return offsets_[static_cast<std::size_t>(k)];
}

int DriveParameterisation::ChannelIndex(const std::string& name) const {
  for (int k = 0; k < ChannelCount(); ++k) {
    if (channels_[static_cast<std::size_t>(k)].name == name) return k;
  }
  std::string names;
  for (const Channel& c : channels_) names += " " + c.name;
  throw std::invalid_argument("DriveParameterisation: no channel '" + name +
                              "'; the channels are:" + names);
}

const DriveParameterisation::LinearCondition& DriveParameterisation::condition(int j) const {
  if (j < 0 || j >= ConditionCount()) {
    throw std::invalid_argument("DriveParameterisation::condition: index " + std::to_string(j) +
                                " outside 0.." + std::to_string(ConditionCount() - 1));
  }
  return conditions_[static_cast<std::size_t>(j)];
}

void DriveParameterisation::CheckChannel(int k, const char* method) const {
  if (k < 0 || k >= ChannelCount()) {
    throw std::invalid_argument(std::string("DriveParameterisation::") + method + ": channel " +
                                std::to_string(k) + " outside 0.." +
                                std::to_string(ChannelCount() - 1));
  }
}

void DriveParameterisation::CheckFull(const Eigen::Ref<const Eigen::VectorXd>& full,
                                      const char* method) const {
  if (full.size() != full_size_) {
    throw std::invalid_argument(std::string("DriveParameterisation::") + method +
                                ": full decision has " + std::to_string(full.size()) +
                                " entries, expected FullSize() = " + std::to_string(full_size_));
  }
}

Eigen::VectorXd DriveParameterisation::ChannelRow(
    int k, const Eigen::Ref<const Eigen::VectorXd>& layout_coefficients) const {
  CheckChannel(k, "ChannelRow");
  const int size = channels_[static_cast<std::size_t>(k)].layout->DecisionSize();
  if (layout_coefficients.size() != size) {
    throw std::invalid_argument(
        "DriveParameterisation::ChannelRow: " + std::to_string(layout_coefficients.size()) +
        " coefficients for channel '" + channels_[static_cast<std::size_t>(k)].name +
        "', whose layout takes " + std::to_string(size));
  }
  Eigen::VectorXd row = Eigen::VectorXd::Zero(full_size_);
  row.segment(offsets_[static_cast<std::size_t>(k)], size) = layout_coefficients;
  return row;
}

void DriveParameterisation::Expand(const Eigen::Ref<const Eigen::VectorXd>& free,
                                   Eigen::Ref<Eigen::VectorXd> full) const {
  if (free.size() != FreeSize() || full.size() != full_size_) {
    throw std::logic_error("DriveParameterisation::Expand: sizes " +
                                std::to_string(free.size()) + " -> " + std::to_string(full.size()) +
                                ", expected FreeSize() = " + std::to_string(FreeSize()) +
                                " -> FullSize() = " + std::to_string(full_size_));
  }
  const int k = ConditionCount();
  if (k == 0) {
    full = free;
    return;
  }
  if (k == 1) {
    // Exactly LinearElimination::Expand's arithmetic (same order of the sum).
    const LinearCondition& cond = conditions_.front();
    const Eigen::VectorXd& c = cond.coefficients;
    double sum = 0.0;
    for (int i = 0, r = 0; i < full_size_; ++i) {
      if (i == cond.eliminated) continue;
      full[i] = free[r++];
      sum += c[i] * full[i];
    }
    full[cond.eliminated] = (cond.rhs - sum) / c[cond.eliminated];
    return;
  }
  for (int i = 0, r = 0; i < full_size_; ++i) {
    if (is_eliminated_[static_cast<std::size_t>(i)] == 0) full[i] = free[r++];
  }
  // Row j: sum_l c_j[e_l] x_{e_l} = rhs_j - sum_{free i} c_j[i] x_i, equilibrated as in
  // AddCondition.
  SmallVector residual(k);
  for (int j = 0; j < k; ++j) {
    const LinearCondition& cond = conditions_[static_cast<std::size_t>(j)];
    const Eigen::VectorXd& c = cond.coefficients;
    double sum = 0.0;
    for (int i = 0; i < full_size_; ++i) {
      if (is_eliminated_[static_cast<std::size_t>(i)] == 0) sum += c[i] * full[i];
    }
    residual[j] = row_scale_[j] * (cond.rhs - sum);
  }
  const SmallVector solved = lu_.solve(residual);
  for (int l = 0; l < k; ++l) full[conditions_[static_cast<std::size_t>(l)].eliminated] = solved[l];
}

Eigen::VectorXd DriveParameterisation::Expand(const Eigen::Ref<const Eigen::VectorXd>& free) const {
  Eigen::VectorXd full(full_size_);
  Expand(free, full);
  return full;
}

Eigen::VectorXd DriveParameterisation::Reduce(const Eigen::Ref<const Eigen::VectorXd>& full) const {
  CheckFull(full, "Reduce");
  Eigen::VectorXd free(FreeSize());
  for (int i = 0, r = 0; i < full_size_; ++i) {
    if (is_eliminated_[static_cast<std::size_t>(i)] == 0) free[r++] = full[i];
  }
  return free;
}

std::vector<Variable> DriveParameterisation::FreeVariables() const {
  std::vector<Variable> variables;
  variables.reserve(static_cast<std::size_t>(FreeSize()));
  for (int k = 0; k < ChannelCount(); ++k) {
    const Channel& ch = channels_[static_cast<std::size_t>(k)];
    const Eigen::VectorXd times = ch.layout->NodeTimes();
    for (int i = 0; i < ch.layout->DecisionSize(); ++i) {
      if (is_eliminated_[static_cast<std::size_t>(offsets_[static_cast<std::size_t>(k)] + i)] != 0)
        continue;
      const int node = ch.layout->NodeOfDecision(i);
      char time[64];
      std::snprintf(time, sizeof time, "%.3f", times[node]);
      variables.push_back(Variable{ch.name + "_" + std::to_string(node) + "(t=" + time + ")",
                                   ch.lower, ch.upper, 0.0});
    }
  }
  return variables;
}

std::vector<Constraint> DriveParameterisation::EliminatedBoundConstraints(double scale_fraction,
                                                                          double weight) const {
  if (!(std::isfinite(scale_fraction) && scale_fraction > 0.0)) {
    std::ostringstream msg;
    msg << "DriveParameterisation::EliminatedBoundConstraints: scale_fraction = " << scale_fraction
        << ", must be finite and > 0";
    throw std::invalid_argument(msg.str());
  }
  if (!(std::isfinite(weight) && weight >= 0.0)) {
    std::ostringstream msg;
    msg << "DriveParameterisation::EliminatedBoundConstraints: weight = " << weight
        << ", must be finite and >= 0";
    throw std::invalid_argument(msg.str());
  }
  std::vector<Constraint> constraints;
  for (const LinearCondition& cond : conditions_) {
    const Channel& ch =
        channels_[static_cast<std::size_t>(channel_of_[static_cast<std::size_t>(cond.eliminated)])];
    const double scale = scale_fraction * (ch.upper - ch.lower);
    constraints.push_back(Constraint{cond.name + ": upper", scale, 0.0, weight});
    constraints.push_back(Constraint{cond.name + ": lower", scale, 0.0, weight});
  }
  return constraints;
}

void DriveParameterisation::EliminatedBoundValues(const Eigen::Ref<const Eigen::VectorXd>& full,
                                                  Eigen::Ref<Eigen::VectorXd> g) const {
  CheckFull(full, "EliminatedBoundValues");
  if (g.size() != 2 * ConditionCount()) {
    throw std::invalid_argument(
        "DriveParameterisation::EliminatedBoundValues: output has " + std::to_string(g.size()) +
        " entries, expected 2 * ConditionCount() = " + std::to_string(2 * ConditionCount()));
  }
  for (int j = 0; j < ConditionCount(); ++j) {
    const int e = conditions_[static_cast<std::size_t>(j)].eliminated;
    const Channel& ch =
        channels_[static_cast<std::size_t>(channel_of_[static_cast<std::size_t>(e)])];
    g[2 * j] = full[e] - ch.upper;
    g[2 * j + 1] = ch.lower - full[e];
  }
}

DriveParameterisation::Workspace DriveParameterisation::MakeWorkspace() const {
  Workspace workspace;
  workspace.layouts.reserve(channels_.size());
  for (const Channel& ch : channels_) workspace.layouts.push_back(ch.layout->MakeWorkspace());
  return workspace;
}

void DriveParameterisation::Build(const Eigen::Ref<const Eigen::VectorXd>& full,
                                  Workspace* workspace, std::span<DriveFunction> drives) const {
  CheckFull(full, "Build");
  if (static_cast<int>(drives.size()) != ChannelCount() ||
      static_cast<int>(workspace->layouts.size()) != ChannelCount()) {
    throw std::logic_error("DriveParameterisation::Build: " + std::to_string(drives.size()) +
                                " drives and " + std::to_string(workspace->layouts.size()) +
                                " layout workspaces for " + std::to_string(ChannelCount()) +
                                " channels (make the workspace with MakeWorkspace)");
  }
  for (int k = 0; k < ChannelCount(); ++k) {
    const auto index = static_cast<std::size_t>(k);
    const NodalLayout& layout = *channels_[index].layout;
    layout.Build(full.segment(offsets_[index], layout.DecisionSize()),
                 workspace->layouts[index].get(), &drives[index]);
  }
}

std::vector<DriveFunction> DriveParameterisation::Build(
    const Eigen::Ref<const Eigen::VectorXd>& full) const {
  Workspace workspace = MakeWorkspace();
  std::vector<DriveFunction> drives(channels_.size());
  Build(full, &workspace, drives);
  return drives;
}

Eigen::VectorXd DriveParameterisation::ChannelDecision(
    int k, const Eigen::Ref<const Eigen::VectorXd>& full) const {
  CheckChannel(k, "ChannelDecision");
  CheckFull(full, "ChannelDecision");
  const auto index = static_cast<std::size_t>(k);
  return full.segment(offsets_[index], channels_[index].layout->DecisionSize());
}

}  // namespace rfekit::optim
