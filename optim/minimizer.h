#pragma once
// The common interface of all optimisers (Hooke-Jeeves, NLopt methods), used by multi-start and
// the method registry.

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
  // Most worker indices used at once when control.allow_threads is true (the objective then sees
  // workers control.worker .. control.worker + MaxThreads() - 1).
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

}  // namespace rfekit::optim
