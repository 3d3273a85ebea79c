#pragma once
// The three-phase drive structure of the paper's lift (section 4, Fig. 3; docs/rfe-model.md
// sec. 8): start-up [t_A, t_R] in n1 sub-intervals, a constant steady phase [t_R, t_H], braking
// [t_H, t_B] in n2 sub-intervals. Decision vector (n1 + n2 + 1 entries): the nodal values
// M_0..M_{n1}, M_{n1+2}..M_{n1+n2+1}; node n1+1 (at t_H) is not a decision: it equals M_{n1}.
//
// Interpolation (DriveInterpolation):
//   kPiecewiseLinear: paper eq. (21), linear between consecutive nodes (the steady phase is then
//     constant).
//   kCubicSpline: a cubic spline (eqs. 8-10) on the start-up nodes and, separately, on the braking
//     nodes, with the steady phase constant in between. The inner ends (t_R of start-up, t_H of
//     braking) are clamped (M' = 0) so that M is C1 across the constant phase; the outer ends t_A
//     and t_B use start_condition and end_condition. [A design choice: one spline through all
//     nodes would not keep the steady phase constant, which the paper requires.]

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "optim/drive_function.h"
#include "optim/nodal_layout.h"

namespace rfekit::optim {

// Caller-owned scratch for ThreePhaseLayout::Build (sized on first use, then reused).
struct ThreePhaseWorkspace : public LayoutWorkspace {
  Eigen::VectorXd node_values;  // n1 + n2 + 2 nodal values [unit of M]
  Eigen::VectorXd node_times;   // n1 + n2 + 2 node times [s]
  DriveFunction steady;         // constant piece on [t_R, t_H]
  DriveFunction braking;        // braking spline on [t_H, t_B]
};

struct ThreePhaseLayout : public NodalLayout {
  double t_a = 0.0;  // start of the lift t_A [s]
  double t_r = 1.0;  // end of start-up t_R [s], > t_a
  double t_h = 2.0;  // start of braking t_H [s], > t_r
  double t_b = 3.0;  // end of the lift t_B [s], > t_h
  int n1 = 1;        // start-up sub-intervals, >= 1
  int n2 = 1;        // braking sub-intervals, >= 1
  DriveInterpolation interpolation = DriveInterpolation::kPiecewiseLinear;
  EndCondition start_condition = EndCondition::kNatural;  // at t_A (cubic spline only)
  EndCondition end_condition = EndCondition::kNatural;    // at t_B (cubic spline only)

  // False (and a message naming the field, its value and the rule) when the layout is unusable.
  // Validate() (from NodalLayout) throws std::invalid_argument with this message.
  bool IsValid(std::string* error) const override;

  int DecisionSize() const override { return n1 + n2 + 1; }  // n = n1 + n2 + 1
  int NodeCount() const override { return n1 + n2 + 2; }     // nodes 0..n1+n2+1
  double StartTime() const override { return t_a; }
  double EndTime() const override { return t_b; }

  // Node times (docs/rfe-model.md sec. 8): t_i = t_A + i (t_R - t_A)/n1 (i = 0..n1),
  // t_{n1+1} = t_H, t_{n1+1+j} = t_H + j (t_B - t_H)/n2 (j = 1..n2). Output of NodeCount()
  // entries [s].
  void NodeTimes(Eigen::Ref<Eigen::VectorXd> times) const;
  Eigen::VectorXd NodeTimes() const override;
  // Decision (DecisionSize()) -> nodal values (NodeCount()), node n1+1 copied from node n1.
  void DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision,
                       Eigen::Ref<Eigen::VectorXd> nodes) const;
  Eigen::VectorXd DecisionToNodes(const Eigen::Ref<const Eigen::VectorXd>& decision) const override;
  // Nodal values -> decision; throws std::invalid_argument if nodes n1 and n1+1 differ by more than
  // 1e-12 of their magnitude (the steady phase must be constant).
  Eigen::VectorXd NodesToDecision(const Eigen::Ref<const Eigen::VectorXd>& nodes) const override;
  // Decision i <= n1 sets node i, decision i > n1 sets node i + 1 (node n1 + 1 is tied to node n1).
  int NodeOfDecision(int i) const override;

  std::unique_ptr<LayoutWorkspace> MakeWorkspace() const override;  // a ThreePhaseWorkspace
  // The drive function for a decision vector (into *drive, reusing its storage and *workspace).
  void Build(const Eigen::Ref<const Eigen::VectorXd>& decision, ThreePhaseWorkspace* workspace,
             DriveFunction* drive) const;
  // Same, through the NodalLayout interface: *workspace must be a ThreePhaseWorkspace.
  void Build(const Eigen::Ref<const Eigen::VectorXd>& decision, LayoutWorkspace* workspace,
             DriveFunction* drive) const override;
  DriveFunction Build(const Eigen::Ref<const Eigen::VectorXd>& decision) const;

  // Coefficients c with  integral_{t_A}^{t_end} M(t) dt = c . decision  (the map is linear in the
  // decision for both interpolations). t_end defaults to t_B. Used to impose the drum stop
  // alpha'(t_B) = alpha'(t_A) + integral alpha'' dt = 0 (eq. 19) exactly in the acceleration variant.
  Eigen::VectorXd IntegralCoefficients() const;
  using NodalLayout::IntegralCoefficients;  // (double t_end)

  DriveInterpolation Interpolation() const override { return interpolation; }
  std::unique_ptr<NodalLayout> Clone() const override { return std::make_unique<ThreePhaseLayout>(*this); }
};

}  // namespace rfekit::optim
