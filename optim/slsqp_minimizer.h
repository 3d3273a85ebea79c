#pragma once
// Sequential quadratic programming: NLopt's LD_SLSQP (Kraft's SLSQP: a quasi-Newton QP on the
// linearised constraints, then a line search on an exact-penalty merit), with every gradient by
// forward finite differences, the n differences of one gradient evaluated in parallel. Registry
// name "slsqp". Works in scaled variables u = (x - lower)/(upper - lower) in [0, 1], with the
// problem's real constraints g_i/s_i <= tol_i/s_i and h_j/s_j = 0 (tolerance tol_j/s_j); an
// inequality with terms (Constraint::terms, g_i = max_k g_ik) is constrained term by term,
// g_ik/s_i <= tol_i/s_i.
//
// A minimax objective (Problem::objective_terms = K > 0, Omega = max_k c_k) is solved in epigraph
// form: minimise t subject to c_k(x)/|Omega_0| - t <= 0 for every k — smooth where the max is not,
// so the method converges where a derivative-free search on max_k c_k stalls at its kinks
// (docs/optimisation.md). t starts at max_k c_k(x0)/|Omega_0|.
//
// The best point is tracked by the wrapper (every evaluation, differences included, in index
// order): feasible beats infeasible, feasible points compare by Omega, infeasible ones by the
// penalised merit. Results do not depend on the thread count. Failed evaluations: at the base
// point Omega and the constraints are +HUGE_VAL; a failed difference is retried backwards, and a
// component whose both differences fail gets a zero derivative.

#include <string>

#include "optim/minimizer.h"

namespace rfekit::optim {

struct SlsqpOptions {
  // Forward-difference step in u (a fraction of each variable's range); in (0, 0.1]. On the
  // A-frame's minimax 1e-6 beat 1e-5 and 1e-7 (docs/optimisation.md): a longer step blurs the
  // tiny optima of pure heave, a shorter one stalls on the kinks of the parts' maxima.
  double difference_step = 1e-6;
  // Stop when a line search changes every u_i (and t) by less than this; in (0, 1). Tiny: a
  // minimax objective far smaller than its sensitivities still improves by steps of 1e-7.
  double x_tolerance = 1e-12;
  // Stop when a line search changes the objective by less than this, relative; >= 0.
  double f_tolerance_relative = 1e-6;
  // SLSQP ends on its active constraints up to round-off, either side: it is given each
  // inequality tightened by this, in units of the constraint's scale (g/s <= tol/s - margin), so
  // that its optimum satisfies the real one; in [0, 1e-3].
  double feasibility_margin = 1e-7;
  // A run that ends before the budget restarts from its best point with a fresh quasi-Newton
  // Hessian while a run improves the best objective by more than restart_gain (relative);
  // restart_gain in [0, 1), max_restarts >= 0.
  double restart_gain = 1e-3;
  int max_restarts = 20;
  // A run also ends (and may restart) when its iterates have not improved the best point in
  // this many gradients (SLSQP then wanders near a kink of the minimax); >= 1.
  int stall_gradients = 25;
  int max_evaluations = 1000;  // the budget, differences included; >= 1
  int threads = 1;             // workers of the differences; >= 1
  bool record_history = true;  // one IterationRecord per improvement of the best point

  bool IsValid(std::string* error) const;
};

class SlsqpMinimizer final : public Minimizer {
 public:
  // Throws std::invalid_argument if !options.IsValid().
  explicit SlsqpMinimizer(const SlsqpOptions& options = {});
  std::string Method() const override { return "slsqp"; }
  int MaxThreads() const override { return options_.threads; }
  using Minimizer::Minimize;
  void Minimize(const Problem& problem, const Eigen::VectorXd& x0, const RunControl& control,
                Summary* summary) const override;
  const SlsqpOptions& options() const { return options_; }

 private:
  SlsqpOptions options_;
};

}  // namespace rfekit::optim
