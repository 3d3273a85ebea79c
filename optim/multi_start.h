#pragma once
// Multi-start: K runs of one Minimizer from the given start and K-1 deterministic pseudo-random
// starts, on T threads. The chosen result does not depend on T: every start is an independent,
// deterministic run, and the winner is picked by a fixed rule with ties broken by start index.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "optim/minimizer.h"

namespace rfekit::optim {

enum class StartSampling {
  kUniform,         // start k >= 1: uniform in the box, std::mt19937_64 seeded with seed + k
  kLatinHypercube,  // starts 1..K-1: one Latin hypercube of K-1 points, std::mt19937_64(seed)
};

struct MultiStartOptions {
  int starts = 1;      // K >= 1 runs; start 0 is the given x0
  std::uint64_t seed = 1;  // explicit seed of the start points (same seed, same starts)
  int threads = 1;     // T >= 1 runs at once; each run evaluates sequentially on its thread's evaluator
  StartSampling sampling = StartSampling::kUniform;

  bool IsValid(std::string* error) const;
};

struct MultiStartSummary {
  std::vector<Eigen::VectorXd> start_points;  // K start points (original units)
  std::vector<Summary> runs;                  // K run summaries, by start index
  int best_start = -1;  // index of the chosen run; -1 if not run
  Summary best;         // copy of runs[best_start] ("not run" before)
  int total_evaluations = 0;
  double wall_time = 0.0;  // [s]
};

// The start points of a multi-start (start 0 = x0 projected into the bounds). Deterministic in
// (problem bounds, x0, options.starts, options.seed, options.sampling); bits drawn from
// mt19937_64 are mapped to [0, 1) as (r >> 11) * 2^-53, which is portable across libraries.
std::vector<Eigen::VectorXd> MultiStartPoints(const Problem& problem, const Eigen::VectorXd& x0,
                                              const MultiStartOptions& options);

// True if run a is better than run b by the selection rule: a run with a solution beats one
// without; a feasible best point beats an infeasible one; feasible runs compare by best_value
// (Omega), infeasible ones by best_merit. Ties are "not better" (the lower start index wins).
bool IsBetterRun(const Summary& a, const Summary& b);

// Runs `minimizer` from every start point and picks the best run by IsBetterRun. Makes one
// EvaluatorPool of min(T, K) evaluators (one per thread) and runs each start with
// RunControl::evaluators = that pool, worker = the thread index and allow_threads = false, so an
// evaluator is only ever used by the thread that owns it.
// progress (optional) is called serialised, with the start index of the reporting run.
// Throws std::invalid_argument on invalid options or input; an exception of a run is rethrown.
void MultiStart(const Problem& problem, const Minimizer& minimizer, const Eigen::VectorXd& x0,
                const MultiStartOptions& options, MultiStartSummary* summary,
                const ProgressCallback& progress = {});

}  // namespace rfekit::optim
