#include "optim/minimizer.h"

#include <stdexcept>

namespace rfekit::optim {

void CheckMinimizeInput(const Problem& problem, const Eigen::VectorXd& x0, const char* method) {
  problem.Validate();
  if (x0.size() != problem.NumVariables()) {
    throw std::logic_error(std::string(method) + ": start point has " + std::to_string(x0.size()) +
                                " entries, the problem has " + std::to_string(problem.NumVariables()) +
                                " variables");
  }
  if (!x0.allFinite()) throw std::invalid_argument(std::string(method) + ": start point is not finite");
}

EvaluatorPool& RunEvaluators(const Problem& problem, const RunControl& control, int workers, const char* method,
                             std::unique_ptr<EvaluatorPool>* own, int* first) {
  if (control.evaluators == nullptr) {
    *own = std::make_unique<EvaluatorPool>(problem, workers);
    *first = 0;
    return **own;
  }
  EvaluatorPool& pool = *control.evaluators;
  if (control.worker < 0 || control.worker + workers > pool.size()) {
    throw std::invalid_argument(std::string(method) + ": RunControl::worker = " + std::to_string(control.worker) +
                                " with " + std::to_string(workers) + " worker(s) needs evaluators " +
                                std::to_string(control.worker) + ".." + std::to_string(control.worker + workers - 1) +
                                ", but RunControl::evaluators has " + std::to_string(pool.size()) +
                                "; make the pool larger or set allow_threads = false");
  }
  *first = control.worker;
  return pool;
}

}  // namespace rfekit::optim
