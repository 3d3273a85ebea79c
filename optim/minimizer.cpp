#include "optim/minimizer.h"

#include <stdexcept>

namespace rfekit::optim {

void CheckMinimizeInput(const Problem& problem, const Eigen::VectorXd& x0, const char* method) {
  problem.Validate();
  if (x0.size() != problem.NumVariables()) {
    throw std::invalid_argument(std::string(method) + ": start point has " + std::to_string(x0.size()) +
                                " entries, the problem has " + std::to_string(problem.NumVariables()) +
                                " variables");
  }
  if (!x0.allFinite()) throw std::invalid_argument(std::string(method) + ": start point is not finite");
}

}  // namespace rfekit::optim
