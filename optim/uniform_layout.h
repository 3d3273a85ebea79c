#pragma once
// A drive channel on p equal intervals over [t_start, t_end]: nodes t_i = t_start + i (t_end -
// t_start)/p, i = 0..p (the last exactly t_end), every nodal value a decision (p + 1 entries).
// Between the nodes: linear (paper eq. 21) or one cubic spline through all nodes (eqs. 8-10) with
// start_condition at t_start and end_condition at t_end.

#include <Eigen/Dense>
#include <memory>
#include <string>

#include "optim/cubic_spline.h"
#include "optim/drive_function.h"
#include "optim/nodal_layout.h"

namespace rfekit::optim {

// Caller-owned scratch for UniformLayout::Build (sized on first use, then reused).
struct UniformWorkspace : public LayoutWorkspace {
  Eigen::VectorXd node_times;  // p + 1 node times [s]
};

struct UniformLayout : public NodalLayout {
  double t_start = 0.0;  // first node [s], finite
  double t_end = 1.0;    // last node [s], finite, > t_start
  int intervals = 1;     // p >= 1 equal sub-intervals
  DriveInterpolation interpolation = DriveInterpolation::kPiecewiseLinear;
  EndCondition start_condition = EndCondition::kNatural;  // at t_start (cubic spline only)
  EndCondition end_condition = EndCondition::kNatural;    // at t_end (cubic spline only)

  // False (and a message naming the field, its value and the rule) when the layout is unusable.
  bool IsValid(std::string* error) const override;

  int DecisionSize() const override { return intervals + 1; }
  int NodeCount() const override { return intervals + 1; }
  double StartTime() const override { return t_start; }
  double EndTime() const override { return t_end; }
  // NodeCount() node times [s] (see the file comment).
  void NodeTimes(Eigen::Ref<Eigen::VectorXd> times) const;
  Eigen::VectorXd NodeTimes() const override;
  // The decision is the nodal values: both are copies (NodesToDecision checks the size).
  Eigen::VectorXd DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision) const override;
  Eigen::VectorXd NodesToDecision(const Eigen::Ref<const Eigen::VectorXd>& nodes) const override;
  int NodeOfDecision(int i) const override;  // i

  std::unique_ptr<LayoutWorkspace> MakeWorkspace() const override;  // a UniformWorkspace
  using NodalLayout::Build;
  // *workspace must be a UniformWorkspace.
  void Build(const Eigen::Ref<const Eigen::VectorXd>& decision, LayoutWorkspace* workspace,
             DriveFunction* drive) const override;


  DriveInterpolation Interpolation() const override { return interpolation; }
  std::unique_ptr<NodalLayout> Clone() const override {
    return std::make_unique<UniformLayout>(*this);
  }
};

}  // namespace rfekit::optim
