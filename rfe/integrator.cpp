#include "rfe/integrator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::rfe {

const char* TerminationName(IntegrationTermination termination) {
  switch (termination) {
    case IntegrationTermination::kNotRun:
      return "kNotRun";
    case IntegrationTermination::kSuccess:
      return "kSuccess";
    case IntegrationTermination::kStoppedByObserver:
      return "kStoppedByObserver";
    case IntegrationTermination::kNonFiniteState:
      return "kNonFiniteState";
    case IntegrationTermination::kStepSizeTooSmall:
      return "kStepSizeTooSmall";
    case IntegrationTermination::kRhsFailure:
      return "kRhsFailure";
    case IntegrationTermination::kMaxStepsExceeded:
      return "kMaxStepsExceeded";
    case IntegrationTermination::kSolverFailure:
      return "kSolverFailure";
  }
  return "unknown";
}

std::string IntegrationSummary::BriefReport() const {
  std::ostringstream out;
  out << (integrator.empty() ? "integrator" : integrator) << ": " << TerminationName(termination)
      << " (" << message << "), t_final = " << t_final << " s, steps = " << steps
      << ", rejected = " << rejected_steps << ", rhs evaluations = " << rhs_evaluations;
  return out.str();
}

namespace internal {

void CheckIntegrateArguments(const char* integrator, const OdeSystem& system, double t0,
                             double t_end, Eigen::Ref<const Eigen::VectorXd> x) {
  // Built only on error: the success path must not allocate.
  auto who = [integrator] { return std::string(integrator) + "::Integrate: "; };
  // Sizes are invariants of the caller (std::logic_error); the interval and the initial values
  // come from a model's data (std::invalid_argument).
  if (system.StateSize() <= 0) {
    throw std::logic_error(
        who() + "system.StateSize() = " + std::to_string(system.StateSize()) + "; expected > 0");
  }
  if (x.size() != system.StateSize()) {
    throw std::logic_error(who() + "x has size " + std::to_string(x.size()) +
                                " but system.StateSize() = " + std::to_string(system.StateSize()));
  }
  if (!std::isfinite(t0) || !std::isfinite(t_end) || t_end < t0) {
    std::ostringstream out;
    out << who() << "the interval [t0, t_end] = [" << t0 << ", " << t_end
        << "] s must be finite with t_end >= t0 (only forward integration is supported)";
    throw std::invalid_argument(out.str());
  }
  const int bad = FirstNonFinite(x);
  if (bad >= 0) {
    std::ostringstream out;
    out << who() << "the initial state is not finite: " << system.StateName(bad) << " (x[" << bad
        << "]) = " << x[bad];
    throw std::invalid_argument(out.str());
  }
}

int FirstNonFinite(Eigen::Ref<const Eigen::VectorXd> x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return static_cast<int>(i);
  }
  return -1;
}

void SetFailedComponent(const OdeSystem& system, Eigen::Ref<const Eigen::VectorXd> x, int i,
                        double t, std::int64_t step, IntegrationSummary* summary) {
  summary->failure_time = t;
  summary->failure_step = step;
  summary->failed_component = i;
  if (i >= 0 && i < x.size()) {
    summary->failed_component_name = system.StateName(i);
    summary->failed_value = x[i];
  }
}

void ReportNonFinite(const OdeSystem& system, Eigen::Ref<const Eigen::VectorXd> x, double t,
                     std::int64_t step, IntegrationSummary* summary) {
  const int bad = FirstNonFinite(x);
  SetFailedComponent(system, x, bad, t, step, summary);
  summary->termination = IntegrationTermination::kNonFiniteState;
  std::ostringstream out;
  out << "non-finite state at t = " << t << " s, step " << step << ": "
      << summary->failed_component_name << " (x[" << bad << "]) = " << summary->failed_value
      << "; the solution diverges or the step is beyond the stability limit of the integrator";
  summary->message = out.str();
}

}  // namespace internal
}  // namespace rfekit::rfe
