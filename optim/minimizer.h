#pragma once
// The common interface of all optimisers (Hooke-Jeeves, NLopt methods), used by multi-start and
// the method registry.

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "optim/problem.h"
#include "optim/summary.h"

namespace rfekit::optim {

class Minimizer {
 public:
  virtual ~Minimizer() = default;
  // Registry name, e.g. "hooke-jeeves", "cobyla".
  virtual std::string Method() const = 0;
  // Most workers used at once when control.allow_threads is true (a run then uses the evaluators
  // control.worker .. control.worker + MaxThreads() - 1 of control.evaluators, when given).
  virtual int MaxThreads() const { return 1; }
  // Minimises from x0 (projected into the bounds). Validates problem and x0 (size, finiteness) and
  // throws std::invalid_argument on bad input; the outcome of the search is in *summary.
  virtual void Minimize(const Problem& problem, const Eigen::VectorXd& x0, const RunControl& control,
                        Summary* summary) const = 0;
  void Minimize(const Problem& problem, const Eigen::VectorXd& x0, Summary* summary) const {
    Minimize(problem, x0, RunControl{}, summary);
  }
};

// Shared input check: problem valid, x0 of the right size and finite. Throws std::invalid_argument.
void CheckMinimizeInput(const Problem& problem, const Eigen::VectorXd& x0, const char* method);

// The evaluators of a run that uses `workers` workers: the entries control.worker ..
// control.worker + workers - 1 of control.evaluators, or, when that is null, a pool of `workers`
// evaluators made into *own (first entry 0). Sets *first to the pool index of the run's worker 0 and
// returns the pool. Throws std::invalid_argument if the given pool is too small.
EvaluatorPool& RunEvaluators(const Problem& problem, const RunControl& control, int workers, const char* method,
                             std::unique_ptr<EvaluatorPool>* own, int* first);

}  // namespace rfekit::optim
