#include "optim/constant_layout.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::optim {

bool ConstantLayout::IsValid(std::string* error) const {
  if (std::isfinite(t_start) && std::isfinite(t_end) && t_start < t_end) return true;
  if (error != nullptr) {
    std::ostringstream msg;
    msg << "ConstantLayout: need finite t_start < t_end, got t_start = " << t_start
        << " s, t_end = " << t_end << " s";
    *error = msg.str();
  }
  return false;
}

Eigen::VectorXd ConstantLayout::DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  if (decision.size() != 1) {
    throw std::invalid_argument("ConstantLayout::DecisionToNodes: decision has " +
                                std::to_string(decision.size()) + " entries, expected 1");
  }
  return Eigen::Vector2d(decision[0], decision[0]);
}

Eigen::VectorXd ConstantLayout::NodesToDecision(const Eigen::Ref<const Eigen::VectorXd>& nodes) const {
  constexpr double kTiedTolerance = 1e-12;  // relative: the two nodes must be one number
  if (nodes.size() != 2 ||
      std::abs(nodes[0] - nodes[1]) > kTiedTolerance * std::max(1.0, std::abs(nodes[0]))) {
    throw std::invalid_argument("ConstantLayout::NodesToDecision: expected two equal nodal values");
  }
  return Eigen::VectorXd::Constant(1, nodes[0]);
}

std::unique_ptr<LayoutWorkspace> ConstantLayout::MakeWorkspace() const {
  return std::make_unique<ConstantWorkspace>();
}

void ConstantLayout::Build(const Eigen::Ref<const Eigen::VectorXd>& decision, LayoutWorkspace*,
                           DriveFunction* drive) const {
  Validate();
  if (decision.size() != 1) {
    throw std::invalid_argument("ConstantLayout::Build: decision has " +
                                std::to_string(decision.size()) + " entries, expected 1");
  }
  drive->SetPiecewiseLinear(Eigen::Vector2d(t_start, t_end),
                            Eigen::Vector2d(decision[0], decision[0]));
}

}  // namespace rfekit::optim
