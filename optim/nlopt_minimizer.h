#pragma once
// NLopt methods (nlopt.hpp, Debian libnlopt-cxx-dev) behind the Minimizer interface. All work in
// scaled variables u = (x - lower)/(upper - lower) in [0, 1].
//   "cobyla"        LN_COBYLA with the real inequality and equality constraints (scaled g/s, h/s)
//   "auglag-bobyqa" AUGLAG (augmented Lagrangian) with LN_BOBYQA as the local optimiser
//   "auglag-sbplx"  AUGLAG with LN_SBPLX as the local optimiser
//   "sbplx"         LN_SBPLX on the penalised merit (docs/rfe-model.md sec. 9, as Hooke-Jeeves)
//   "nelder-mead"   LN_NELDERMEAD on the penalised merit
//   "bobyqa"        LN_BOBYQA on the penalised merit
// Failed evaluations are passed to NLopt as +HUGE_VAL (and constraints +HUGE_VAL). The best point
// is tracked by the wrapper, not taken from NLopt; failed points never win. Penalty methods rank
// points by the penalised merit (as Hooke-Jeeves does). Constrained methods (cobyla, auglag-*):
// a feasible point (violations within Constraint::tolerance) beats an infeasible one, feasible
// points compare by Omega, infeasible ones by the merit. These methods end with violations of
// round-off size, so give every constraint the tolerance you accept (e.g. 1e-8 of its scale);
// with tolerance 0 an earlier, strictly feasible but worse point may be reported. The evaluation budget is enforced by the wrapper (forced stop), so it is exact.

#include <string>

#include "optim/minimizer.h"

namespace rfekit::optim {

enum class NloptAlgorithm { kCobyla, kAuglagBobyqa, kAuglagSbplx, kSbplx, kNelderMead, kBobyqa };

// Registry name of an algorithm, e.g. "auglag-bobyqa".
const char* NloptAlgorithmName(NloptAlgorithm algorithm);

struct NloptOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::kCobyla;  // see the table above
  // Initial step of variable i = initial_step_fraction * Variable::StepRange() (mapped into u);
  // in (0, 1].
  double initial_step_fraction = 0.1;
  // Stop when a step changes every u_i by less than x_tolerance * (initial step in u_i); in (0, 1).
  // Same meaning as HookeJeevesOptions::step_tolerance.
  double x_tolerance = 1e-3;
  // Relative objective tolerance (NLopt ftol_rel); 0 disables it; >= 0.
  double f_tolerance_relative = 0.0;
  // Evaluation budget; >= 1.
  int max_evaluations = 1000;
  bool record_history = true;  // one IterationRecord per improvement of the best point

  bool IsValid(std::string* error) const;
};

class NloptMinimizer final : public Minimizer {
 public:
  // Throws std::invalid_argument if !options.IsValid().
  explicit NloptMinimizer(const NloptOptions& options = {});
  std::string Method() const override { return NloptAlgorithmName(options_.algorithm); }
  using Minimizer::Minimize;
  void Minimize(const Problem& problem, const Eigen::VectorXd& x0, const RunControl& control,
                Summary* summary) const override;
  const NloptOptions& options() const { return options_; }

 private:
  NloptOptions options_;
};

}  // namespace rfekit::optim
