#pragma once
// What every optimiser reports (Ceres-style Summary): starts as "not run", ends with a termination
// type, a message, the best point and its constraint values, and per-iteration records.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace rfekit::optim {

class EvaluatorPool;  // optim/problem.h

enum class TerminationType {
  kNotRun,          // Minimize was not called (or threw)
  kConverged,       // the step / x tolerance was reached
  kMaxEvaluations,  // the evaluation budget was used up
  kFailure,         // no successful evaluation, or the method failed (message says why)
};
const char* TerminationTypeName(TerminationType type);

// One record per iteration (HJ: one exploration around the base; NLopt: one improvement of the
// best point).
struct IterationRecord {
  int iteration = 0;    // 1, 2, ...
  int evaluations = 0;  // objective evaluations so far
  double best_merit = std::numeric_limits<double>::infinity();  // penalised value of the best point
  double best_value = std::numeric_limits<double>::infinity();  // Omega of the best point
  double step = std::numeric_limits<double>::quiet_NaN();       // HJ: max_i step_i / initial step_i; NaN if n/a
};

struct Summary {
  std::string method;                                 // registry name, e.g. "hooke-jeeves"
  TerminationType termination = TerminationType::kNotRun;
  std::string message = "not run";                    // human-readable termination reason
  int evaluations = 0;         // objective evaluations counted against the budget
  int failed_evaluations = 0;  // of those, how many reported kFailure (or non-finite output)
  int speculative_evaluations = 0;  // HJ parallel poll: extra evaluations whose result was discarded
                                    // (depends on the thread count; does not change the result)
  bool has_solution = false;   // at least one successful evaluation; best_* are meaningful only then
  double best_merit = std::numeric_limits<double>::infinity();  // penalised value (PenalisedValue)
  double best_value = std::numeric_limits<double>::infinity();  // Omega at best_x
  Eigen::VectorXd best_x;                                       // best decision vector (original units)
  Eigen::VectorXd best_inequality;                              // g_i(best_x)
  Eigen::VectorXd best_equality;                                // h_j(best_x)
  double max_violation = 0.0;  // MaxScaledViolation at best_x (units of the constraint scales)
  bool feasible = false;       // IsFeasible at best_x (false without a solution)
  std::vector<IterationRecord> history;
  double wall_time = 0.0;      // [s]

  // A few lines: method, termination, evaluations, best value, violation, time.
  std::string BriefReport() const;
};

// Progress report for a CLI progress line.
struct Progress {
  int start_index = 0;  // multi-start index (0 for a single run)
  int evaluations = 0;  // evaluations of this run so far
  double best_merit = std::numeric_limits<double>::infinity();  // best penalised value of this run
};
// Called from the optimiser's threads; multi-start serialises the calls (never concurrently).
using ProgressCallback = std::function<void(const Progress&)>;

// How a Minimizer is run.
struct RunControl {
  // Evaluators of the run's workers, or null: the minimizer then makes its own pool (of the workers
  // it uses: Hooke-Jeeves its threads when allow_threads, else 1; NLopt 1) and `worker` is ignored.
  // With a pool, the run uses pool entries worker .. worker + (workers it uses) - 1, which must
  // exist (std::invalid_argument otherwise) and must not be used by anyone else during the run.
  // The pool must have been made from the problem being minimised.
  EvaluatorPool* evaluators = nullptr;
  int worker = 0;             // first pool entry of the run (sequential evaluations use this one)
  int start_index = 0;        // reported in Progress
  bool allow_threads = true;  // false: evaluate sequentially on `worker` only (multi-start sets it)
  ProgressCallback progress;  // optional
};

}  // namespace rfekit::optim
