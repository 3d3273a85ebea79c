#include "optim/uniform_layout.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::optim {

bool UniformLayout::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(std::isfinite(t_start) && std::isfinite(t_end))) {
    msg << "UniformLayout: times must be finite (t_start = " << t_start << ", t_end = " << t_end
        << ")";
  } else if (!(t_start < t_end)) {
    msg << "UniformLayout: need t_start < t_end, got t_start = " << t_start
        << " s, t_end = " << t_end << " s";
  } else if (intervals < 1) {
    msg << "UniformLayout: intervals = " << intervals << ", must be >= 1";
  } else if (!(t_start + (t_end - t_start) / intervals > t_start)) {
    msg << "UniformLayout: intervals = " << intervals << " over [" << t_start << ", " << t_end
        << "] s gives sub-intervals below the resolution of the times; use fewer intervals";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

void UniformLayout::NodeTimes(Eigen::Ref<Eigen::VectorXd> times) const {
  if (times.size() != NodeCount())
    throw std::logic_error("UniformLayout::NodeTimes: wrong output size");
  for (int i = 0; i < intervals; ++i) times[i] = t_start + i * (t_end - t_start) / intervals;
  times[intervals] = t_end;  // exact, whatever the rounding of the formula
}

Eigen::VectorXd UniformLayout::NodeTimes() const {
  Eigen::VectorXd times(NodeCount());
  NodeTimes(times);
  return times;
}

Eigen::VectorXd UniformLayout::DecisionToNodes(
    const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  if (decision.size() != DecisionSize()) {
    throw std::invalid_argument(
        "UniformLayout::DecisionToNodes: decision has " + std::to_string(decision.size()) +
        " entries, expected intervals + 1 = " + std::to_string(DecisionSize()));
  }
  return decision;
}

Eigen::VectorXd UniformLayout::NodesToDecision(
    const Eigen::Ref<const Eigen::VectorXd>& nodes) const {
  if (nodes.size() != NodeCount()) {
    throw std::logic_error(
        "UniformLayout::NodesToDecision: " + std::to_string(nodes.size()) +
        " nodal values, expected intervals + 1 = " + std::to_string(NodeCount()));
  }
  return nodes;
}

int UniformLayout::NodeOfDecision(int i) const {
  if (i < 0 || i >= DecisionSize()) {
    throw std::invalid_argument("UniformLayout::NodeOfDecision: decision index " +
                                std::to_string(i) + " outside 0.." +
                                std::to_string(DecisionSize() - 1));
  }
  return i;
}

std::unique_ptr<LayoutWorkspace> UniformLayout::MakeWorkspace() const {
  return std::make_unique<UniformWorkspace>();
}

void UniformLayout::Build(const Eigen::Ref<const Eigen::VectorXd>& decision,
                          LayoutWorkspace* workspace, DriveFunction* drive) const {
  Validate();
  auto* w = dynamic_cast<UniformWorkspace*>(workspace);
  if (w == nullptr) {
    throw std::invalid_argument(
        "UniformLayout::Build: the workspace is not a UniformWorkspace (make it with "
        "MakeWorkspace())");
  }
  if (decision.size() != DecisionSize()) {
    throw std::invalid_argument(
        "UniformLayout::Build: decision has " + std::to_string(decision.size()) +
        " entries, expected intervals + 1 = " + std::to_string(DecisionSize()));
  }
  if (w->node_times.size() != NodeCount()) w->node_times.resize(NodeCount());
  NodeTimes(w->node_times);
  if (interpolation == DriveInterpolation::kPiecewiseLinear) {
    drive->SetPiecewiseLinear(w->node_times, decision);
  } else {
    drive->SetCubicSpline(w->node_times, decision, start_condition, end_condition);
  }
}

}  // namespace rfekit::optim
