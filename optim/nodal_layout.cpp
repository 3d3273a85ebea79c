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

Eigen::VectorXd NodalLayout::DoubleIntegralCoefficients(double t_end) const {
  // Both interpolations are linear maps of the decision, so c_k is the repeated integral of the
  // function built from the k-th unit vector (exact up to round-off).
  const std::unique_ptr<LayoutWorkspace> workspace = MakeWorkspace();
  DriveFunction drive;
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(DecisionSize());
  Eigen::VectorXd c(DecisionSize());
  for (int k = 0; k < DecisionSize(); ++k) {
    unit[k] = 1.0;
    Build(unit, workspace.get(), &drive);
    c[k] = drive.DoubleIntegral(t_end);
    unit[k] = 0.0;
  }
  return c;
}

}  // namespace rfekit::optim
