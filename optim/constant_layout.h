#pragma once
// A drive channel that is one number over [t_start, t_end]: a constant function, the decision its
// value. For parameters a study optimises alongside its drive functions (e.g. an initial drive
// rate), through the same parameterisation. Two nodes (t_start, t_end) tied to the one value.

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "optim/drive_function.h"
#include "optim/nodal_layout.h"

namespace rfekit::optim {

// ConstantLayout needs no scratch.
struct ConstantWorkspace : public LayoutWorkspace {};

struct ConstantLayout : public NodalLayout {
  double t_start = 0.0;  // s, finite
  double t_end = 1.0;    // s, finite, > t_start

  bool IsValid(std::string* error) const override;
  int DecisionSize() const override { return 1; }
  int NodeCount() const override { return 2; }
  double StartTime() const override { return t_start; }
  double EndTime() const override { return t_end; }
  Eigen::VectorXd NodeTimes() const override { return Eigen::Vector2d(t_start, t_end); }
  // [v] -> [v, v]; nodes that differ are not this layout's.
  Eigen::VectorXd DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision) const override;
  Eigen::VectorXd NodesToDecision(const Eigen::Ref<const Eigen::VectorXd>& nodes) const override;
  int NodeOfDecision(int) const override { return 0; }
  std::unique_ptr<LayoutWorkspace> MakeWorkspace() const override;
  using NodalLayout::Build;
  void Build(const Eigen::Ref<const Eigen::VectorXd>& decision, LayoutWorkspace* workspace,
             DriveFunction* drive) const override;
  DriveInterpolation Interpolation() const override { return DriveInterpolation::kPiecewiseLinear; }
  std::unique_ptr<NodalLayout> Clone() const override {
    return std::make_unique<ConstantLayout>(*this);
  }
};

}  // namespace rfekit::optim
