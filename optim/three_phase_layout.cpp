#include "optim/three_phase_layout.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::optim {

bool ThreePhaseLayout::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(std::isfinite(t_a) && std::isfinite(t_r) && std::isfinite(t_h) && std::isfinite(t_b))) {
    msg << "ThreePhaseLayout: times must be finite (t_a = " << t_a << ", t_r = " << t_r << ", t_h = " << t_h
        << ", t_b = " << t_b << ")";
  } else if (!(t_a < t_r && t_r < t_h && t_h < t_b)) {
    msg << "ThreePhaseLayout: need t_a < t_r < t_h < t_b, got t_a = " << t_a << " s, t_r = " << t_r
        << " s, t_h = " << t_h << " s, t_b = " << t_b << " s";
  } else if (n1 < 1) {
    msg << "ThreePhaseLayout: n1 = " << n1 << " start-up sub-intervals, must be >= 1";
  } else if (n2 < 1) {
    msg << "ThreePhaseLayout: n2 = " << n2 << " braking sub-intervals, must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

int ThreePhaseLayout::NodeOfDecision(int i) const {
  if (i < 0 || i >= DecisionSize()) {
    throw std::invalid_argument("ThreePhaseLayout::NodeOfDecision: decision index " + std::to_string(i) +
                                " outside 0.." + std::to_string(DecisionSize() - 1));
  }
  return i <= n1 ? i : i + 1;
}

std::unique_ptr<LayoutWorkspace> ThreePhaseLayout::MakeWorkspace() const {
  return std::make_unique<ThreePhaseWorkspace>();
}

void ThreePhaseLayout::NodeTimes(Eigen::Ref<Eigen::VectorXd> times) const {
  if (times.size() != NodeCount()) throw std::logic_error("ThreePhaseLayout::NodeTimes: wrong output size");
  for (int i = 0; i <= n1; ++i) times[i] = t_a + i * (t_r - t_a) / n1;
  times[n1] = t_r;  // exact, whatever the rounding of the formula
  times[n1 + 1] = t_h;
  for (int j = 1; j <= n2; ++j) times[n1 + 1 + j] = t_h + j * (t_b - t_h) / n2;
  times[n1 + 1 + n2] = t_b;
}

Eigen::VectorXd ThreePhaseLayout::NodeTimes() const {
  Eigen::VectorXd times(NodeCount());
  NodeTimes(times);
  return times;
}

void ThreePhaseLayout::DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision,
                                       Eigen::Ref<Eigen::VectorXd> nodes) const {
  if (decision.size() != DecisionSize() || nodes.size() != NodeCount()) {
    throw std::invalid_argument("ThreePhaseLayout::DecisionToNodes: decision has " +
                                std::to_string(decision.size()) + " entries, expected n1 + n2 + 1 = " +
                                std::to_string(DecisionSize()));
  }
  nodes.head(n1 + 1) = decision.head(n1 + 1);
  nodes[n1 + 1] = decision[n1];  // steady phase: M(t_H) = M_{n1}
  nodes.tail(n2) = decision.tail(n2);
}

Eigen::VectorXd ThreePhaseLayout::DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  Eigen::VectorXd nodes(NodeCount());
  DecisionToNodes(decision, nodes);
  return nodes;
}

Eigen::VectorXd ThreePhaseLayout::NodesToDecision(const Eigen::Ref<const Eigen::VectorXd>& nodes) const {
  if (nodes.size() != NodeCount()) {
    throw std::logic_error("ThreePhaseLayout::NodesToDecision: " + std::to_string(nodes.size()) +
                                " nodal values, expected n1 + n2 + 2 = " + std::to_string(NodeCount()));
  }
  constexpr double kSteadyTolerance = 1e-12;  // relative; the two values must be one number
  const double a = nodes[n1];
  const double b = nodes[n1 + 1];
  if (std::abs(a - b) > kSteadyTolerance * std::max({1.0, std::abs(a), std::abs(b)})) {
    std::ostringstream msg;
    msg << "ThreePhaseLayout::NodesToDecision: the steady phase must be constant, but M_" << n1 << " = " << a
        << " and M_" << n1 + 1 << " = " << b;
    throw std::invalid_argument(msg.str());
  }
  Eigen::VectorXd decision(DecisionSize());
  decision.head(n1 + 1) = nodes.head(n1 + 1);
  decision.tail(n2) = nodes.tail(n2);
  return decision;
}

void ThreePhaseLayout::Build(const Eigen::Ref<const Eigen::VectorXd>& decision, ThreePhaseWorkspace* workspace,
                             DriveFunction* drive) const {
  Validate();
  ThreePhaseWorkspace& w = *workspace;
  if (w.node_values.size() != NodeCount()) {
    w.node_values.resize(NodeCount());
    w.node_times.resize(NodeCount());
  }
  NodeTimes(w.node_times);
  DecisionToNodes(decision, w.node_values);
  if (interpolation == DriveInterpolation::kPiecewiseLinear) {
    drive->SetPiecewiseLinear(w.node_times, w.node_values);
    return;
  }
  drive->SetCubicSpline(w.node_times.head(n1 + 1), w.node_values.head(n1 + 1), start_condition,
                        EndCondition::kClamped);
  w.steady.SetPiecewiseLinear(w.node_times.segment(n1, 2), w.node_values.segment(n1, 2));
  w.braking.SetCubicSpline(w.node_times.tail(n2 + 1), w.node_values.tail(n2 + 1), EndCondition::kClamped,
                           end_condition);
  drive->Append(w.steady);
  drive->Append(w.braking);
}

void ThreePhaseLayout::Build(const Eigen::Ref<const Eigen::VectorXd>& decision, LayoutWorkspace* workspace,
                             DriveFunction* drive) const {
  auto* own = dynamic_cast<ThreePhaseWorkspace*>(workspace);
  if (own == nullptr) {
    throw std::invalid_argument(
        "ThreePhaseLayout::Build: the workspace is not a ThreePhaseWorkspace (make it with MakeWorkspace())");
  }
  Build(decision, own, drive);
}

DriveFunction ThreePhaseLayout::Build(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  ThreePhaseWorkspace workspace;
  DriveFunction drive;
  Build(decision, &workspace, &drive);
  return drive;
}

Eigen::VectorXd ThreePhaseLayout::IntegralCoefficients() const { return IntegralCoefficients(t_b); }

}  // namespace rfekit::optim
