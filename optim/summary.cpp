#include "optim/summary.h"

#include <sstream>

namespace rfekit::optim {

const char* TerminationTypeName(TerminationType type) {
  switch (type) {
    case TerminationType::kNotRun:
      return "not run";
    case TerminationType::kConverged:
      return "converged";
    case TerminationType::kMaxEvaluations:
      return "evaluation budget used up";
    case TerminationType::kFailure:
      return "failure";
  }
  return "unknown";
}

std::string Summary::BriefReport() const {
  std::ostringstream out;
  out.precision(10);
  out << "method: " << method << "\n"
      << "termination: " << TerminationTypeName(termination) << " (" << message << ")\n"
      << "evaluations: " << evaluations << " (failed " << failed_evaluations << ", speculative "
      << speculative_evaluations << ")\n";
  if (has_solution) {
    out << "best value: " << best_value << ", penalised " << best_merit << ", max scaled violation "
        << max_violation << (feasible ? " (feasible)" : " (infeasible)") << "\n";
  } else {
    out << "no successful evaluation\n";
  }
  out << "wall time: " << wall_time << " s\n";
  return out.str();
}

}  // namespace rfekit::optim
