#include "optim/nodal_layout.h"

#include <stdexcept>

namespace rfekit::optim {

void NodalLayout::Validate() const {
  std::string error;
  if (!IsValid(&error)) throw std::invalid_argument(error);
}

DriveFunction NodalLayout::Build(const Eigen::Ref<const Eigen::VectorXd>& decision) const {
  const std::unique_ptr<LayoutWorkspace> workspace = MakeWorkspace();
  DriveFunction drive;
  Build(decision, workspace.get(), &drive);
  return drive;
}

Eigen::VectorXd NodalLayout::UnitDecisionValues(
    const std::function<double(const DriveFunction&)>& functional) const {
  // Both interpolations are linear maps of the decision, so a linear functional's coefficient c_k
  // is its value on the function built from the k-th unit vector (exact up to round-off).
  const std::unique_ptr<LayoutWorkspace> workspace = MakeWorkspace();
  DriveFunction drive;
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(DecisionSize());
  Eigen::VectorXd c(DecisionSize());
  for (int k = 0; k < DecisionSize(); ++k) {
    unit[k] = 1.0;
    Build(unit, workspace.get(), &drive);
    c[k] = functional(drive);
    unit[k] = 0.0;
  }
  return c;
}

Eigen::VectorXd NodalLayout::IntegralCoefficients(double t_end) const {
  return UnitDecisionValues([t_end](const DriveFunction& f) { return f.Integral(t_end); });
}

Eigen::VectorXd NodalLayout::DoubleIntegralCoefficients(double t_end) const {
  return UnitDecisionValues([t_end](const DriveFunction& f) { return f.DoubleIntegral(t_end); });
}

}  // namespace rfekit::optim
