#pragma once
// The layout of one drive channel: which nodal values of a DriveFunction are free decisions, where
// the nodes lie in time and how the function runs between them. Implemented by ThreePhaseLayout
// (the paper's lift, section 4) and UniformLayout (equal intervals). A layout is a constant model;
// the scratch of Build lives in a LayoutWorkspace the caller owns (one per thread).

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>

#include "optim/drive_function.h"

namespace rfekit::optim {

// How a drive function runs between its nodes (the details of each layout are in its header).
enum class DriveInterpolation {
  // Paper eq. (21): linear between consecutive nodes.
  kPiecewiseLinear,
  // Cubic spline (eqs. 8-10) with the end conditions chosen in the layout.
  kCubicSpline,
};

// Caller-owned scratch of one layout's Build, made by NodalLayout::MakeWorkspace (sized on first
// use, then reused). Used by one thread at a time.
class LayoutWorkspace {
 public:
  virtual ~LayoutWorkspace() = default;

 protected:
  LayoutWorkspace() = default;
  LayoutWorkspace(const LayoutWorkspace&) = default;
  LayoutWorkspace& operator=(const LayoutWorkspace&) = default;
};

class NodalLayout {
 public:
  virtual ~NodalLayout() = default;

  // False (and a message naming the field, its value and the rule) when the layout is unusable;
  // the other methods assume a valid layout (Build checks it).
  virtual bool IsValid(std::string* error) const = 0;
  // Throws std::invalid_argument with the IsValid message.
  void Validate() const;

  virtual int DecisionSize() const = 0;  // free nodal values this layout takes
  virtual int NodeCount() const = 0;     // nodes of the function (>= DecisionSize: tied nodes)
  // Node times [s], NodeCount() entries, strictly increasing.
  virtual Eigen::VectorXd NodeTimes() const = 0;
  virtual double StartTime() const = 0;  // first node [s]
  virtual double EndTime() const = 0;    // last node [s]
  // Decision (DecisionSize()) -> nodal values (NodeCount()) [unit of the channel].
  virtual Eigen::VectorXd DecisionToNodes(
      const Eigen::Ref<const Eigen::VectorXd>& decision) const = 0;
  // Nodal values -> decision; throws std::invalid_argument when the nodes are not of this layout
  // (wrong count, or tied nodes that differ).
  virtual Eigen::VectorXd NodesToDecision(const Eigen::Ref<const Eigen::VectorXd>& nodes) const = 0;
  // The node index set by decision entry i, 0 <= i < DecisionSize().
  virtual int NodeOfDecision(int i) const = 0;

  // Scratch for Build (of the layout's own workspace type).
  virtual std::unique_ptr<LayoutWorkspace> MakeWorkspace() const = 0;
  // The function of a decision, into *drive, reusing its storage and *workspace (which must come
  // from this layout type's MakeWorkspace): no allocation once both are sized. Throws
  // std::invalid_argument for an invalid layout, a decision of the wrong size or a foreign
  // workspace.
  virtual void Build(const Eigen::Ref<const Eigen::VectorXd>& decision, LayoutWorkspace* workspace,
                     DriveFunction* drive) const = 0;
  // The function of a decision (allocates a workspace; for setup and tests). Derived classes
  // re-expose it with `using NodalLayout::Build;`.
  DriveFunction Build(const Eigen::Ref<const Eigen::VectorXd>& decision) const;

  // c with  integral_{StartTime}^{t_end} f dt = c . decision  (the map is linear in the decision);
  // t_end [s] may lie outside the nodes (the function is held constant there). Default: by
  // linearity, c_k is the integral of the function of the k-th unit decision.
  virtual Eigen::VectorXd IntegralCoefficients(double t_end) const;
  // c with  integral_{StartTime}^{t_end} integral_{StartTime}^{s} f dtau ds = c . decision  (e.g.
  // an angle from a prescribed acceleration). Default: by linearity, c_k is the repeated integral
  // of the function of the k-th unit decision, computed exactly piece by piece
  // (DriveFunction::DoubleIntegral).
  virtual Eigen::VectorXd DoubleIntegralCoefficients(double t_end) const;

  // How the function runs between nodes (what a drive given on other nodes should use too).
  virtual DriveInterpolation Interpolation() const = 0;

  virtual std::unique_ptr<NodalLayout> Clone() const = 0;

 protected:
  // The values of a linear functional of the drive on the functions of the unit decisions: the
  // coefficients c with functional(f(decision)) = c . decision.
  Eigen::VectorXd UnitDecisionValues(const std::function<double(const DriveFunction&)>& functional) const;

  NodalLayout() = default;
  NodalLayout(const NodalLayout&) = default;
  NodalLayout& operator=(const NodalLayout&) = default;
};

}  // namespace rfekit::optim
