#pragma once
// Hooke-Jeeves pattern search (Hooke & Jeeves 1961, JACM 8(2):212-229; docs/optimisation.md):
// exploratory moves i = 1..n, +step before -step, first improvement accepted; pattern move with
// acceleration 1; all steps shrink by rho when the exploration around the base fails; stop when
// max_i step_i / step_i0 < step_tolerance or the budget is used up. Bounds by projection, state
// constraints by the exterior quadratic penalty of docs/rfe-model.md sec. 9. Deterministic.
//
// Parallel poll (threads > 1): speculative evaluation. The poll points of a window of `threads`
// consecutive coordinates (both signs, plus the pattern point when its value is still unknown) are
// evaluated concurrently around the current point, then the sequential acceptance logic is replayed
// in the fixed order; after the first acceptance in a window the rest of the window is discarded
// (those polls were around the old point) and a new window starts at the next coordinate from the
// moved point. The accepted points, the budget count (sequential-equivalent evaluations) and so
// the whole result are therefore bit-identical to the sequential algorithm for any thread count;
// only Summary::speculative_evaluations (discarded work) depends on it.

#include <string>

#include "optim/minimizer.h"

namespace rfekit::optim {

struct HookeJeevesOptions {
  // Initial step of variable i = initial_step_fraction * Variable::StepRange(); in (0, 1].
  // Default 0.1 of the admissible range (the paper gives no value).
  double initial_step_fraction = 0.1;
  // Step shrink factor rho in (0, 1); 0.5 (halving) is the standard value.
  double step_reduction = 0.5;
  // Stop when max_i step_i / step_i0 < step_tolerance; in (0, 1); 1e-2..1e-3 are usual.
  double step_tolerance = 1e-3;
  // Evaluation budget (each is one simulation in the crane study); >= 1.
  int max_evaluations = 1000;
  // Threads for the speculative parallel poll; >= 1 (1 = plain sequential HJ).
  int threads = 1;
  // Keep one IterationRecord per exploration around the base.
  bool record_history = true;

  // False (and "field = value, rule" in *error) when an option is out of range.
  bool IsValid(std::string* error) const;
};

class HookeJeeves final : public Minimizer {
 public:
  // Throws std::invalid_argument if !options.IsValid().
  explicit HookeJeeves(const HookeJeevesOptions& options = {});
  std::string Method() const override { return "hooke-jeeves"; }
  int MaxThreads() const override { return options_.threads; }
  using Minimizer::Minimize;
  void Minimize(const Problem& problem, const Eigen::VectorXd& x0, const RunControl& control,
                Summary* summary) const override;
  const HookeJeevesOptions& options() const { return options_; }

 private:
  HookeJeevesOptions options_;
};

}  // namespace rfekit::optim
