#pragma once
// Exact elimination of one decision entry through a linear equality c . x = rhs.
// Use: the drum stop alpha'(t_B) = alpha'(t_A) + integral alpha'' dt = 0 (eq. 19) with alpha''
// piecewise linear is c . x = -alpha'(t_A) (c from ThreePhaseLayout::IntegralCoefficients); the
// optimiser then works on the reduced vector (all entries but `index`); an addition of this
// project to the paper's method (docs/rfe-model.md sec. 8).
// The solved entry is not bounded by the optimiser: check its bounds in the objective.
// Several conditions on stacked drive channels: DriveParameterisation (same arithmetic for one).

#include <Eigen/Dense>

namespace rfekit::optim {

// The entry x_k solving c . x = rhs for the others fixed: x_k = (rhs - sum_{i != k} c_i x_i) / c_k.
// Throws std::invalid_argument if k is out of range or |c_k| <= 1e-14 max|c| (not solvable).
double SolveEliminatedEntry(const Eigen::Ref<const Eigen::VectorXd>& c, double rhs,
                            const Eigen::Ref<const Eigen::VectorXd>& x, int k);

class LinearElimination {
 public:
  // c: coefficients (n entries), rhs: right-hand side, index: the entry to eliminate.
  // Throws std::invalid_argument as SolveEliminatedEntry does.
  LinearElimination(Eigen::VectorXd c, double rhs, int index);

  int FullSize() const { return static_cast<int>(c_.size()); }
  int ReducedSize() const { return FullSize() - 1; }
  int index() const { return index_; }
  const Eigen::VectorXd& coefficients() const { return c_; }
  double rhs() const { return rhs_; }

  // Reduced (n-1) -> full (n) with the eliminated entry solved; no allocation.
  void Expand(const Eigen::Ref<const Eigen::VectorXd>& reduced, Eigen::Ref<Eigen::VectorXd> full) const;
  Eigen::VectorXd Expand(const Eigen::Ref<const Eigen::VectorXd>& reduced) const;
  // Full -> reduced (drops entry `index`; does not check that full satisfies the equality).
  Eigen::VectorXd Reduce(const Eigen::Ref<const Eigen::VectorXd>& full) const;

 private:
  Eigen::VectorXd c_;
  double rhs_;
  int index_;
};

}  // namespace rfekit::optim
