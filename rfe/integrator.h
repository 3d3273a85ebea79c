#pragma once
// Types shared by every integrator of rfekit: the termination status and
// IntegrationSummary (Ceres' Summary pattern), the observer called after each accepted step, the
// dense output an observer may query inside the last step, and the abstract Integrator.
//
// Protocol of one integration, identical for all integrators:
//   1. The options were checked when the integrator was constructed (IsValid; throws
//      std::invalid_argument naming the field). Integrate() checks its own arguments and throws
//      std::invalid_argument for a wrong state size, non-finite x0 or t_end < t0.
//   2. The observer is called once at t0 with step index 0 and dense == nullptr.
//   3. After each accepted step k = 1, 2, ... it is called with the step's end time and state and
//      a DenseOutput valid on [dense->StepBegin(), dense->StepEnd()] for the duration of the call.
//      Returning false stops the integration (kStoppedByObserver); x then holds the state at the
//      observer's t.
//   4. Every accepted state is checked for finiteness; a non-finite one stops the integration
//      with kNonFiniteState, naming the first offending component (index, StateName, value).
//   5. On return, x holds the last accepted state and the summary says why it stopped.
//
// Functionals (running max, integrals) are computed in observers; nothing is recorded unless an
// observer records it (TrajectoryRecorder in rfe/trajectory_recorder.h).

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "rfe/dynamic_system.h"

namespace rfekit::rfe {

enum class IntegrationTermination {
  kNotRun,             // Integrate() was not called (the initial value of a summary)
  kSuccess,            // reached t_end
  kStoppedByObserver,  // an observer returned false
  kNonFiniteState,     // an accepted state has a NaN or infinite component
  kStepSizeTooSmall,  // the step controller needed a step below the minimum (divergence, stiffness)
  kRhsFailure,        // the right-hand side reported a failure it could not recover from
  kMaxStepsExceeded,  // more than max_steps steps would be needed to reach t_end
  kSolverFailure,     // an internal solver failed (CVODE: Newton or linear-solver failure, ...)
};

// "kSuccess", "kNonFiniteState", ...
const char* TerminationName(IntegrationTermination termination);

struct IntegrationSummary {
  IntegrationTermination termination = IntegrationTermination::kNotRun;
  std::string message = "not called";  // short: fits std::string's small buffer, no allocation
  std::string integrator;              // "rk4", "dormand_prince", "cvode_bdf"

  double t_start = 0.0;              // s, t0
  double t_end = 0.0;                // s, the requested final time
  double t_final = 0.0;              // s, time of the last accepted state (returned in x)
  std::int64_t steps = 0;            // accepted steps
  std::int64_t rejected_steps = 0;   // steps rejected by error control or RHS failure
  std::int64_t rhs_evaluations = 0;  // calls of OdeSystem::Derivative (CVODE: incl. DQ Jacobian)
  std::int64_t jacobian_evaluations = 0;  // CVODE only: Jacobian evaluations (DQ or analytic),
                                          // or preconditioner setups (Krylov linear solver)
  std::int64_t linear_iterations = 0;     // CVODE Krylov linear solver only: its iterations
  double last_step_size = 0.0;            // s, size of the last accepted step

  // Divergence diagnostics (kNonFiniteState, kStepSizeTooSmall, kRhsFailure, kSolverFailure where
  // known): the time and step at which it was detected and the offending state component.
  double failure_time = std::numeric_limits<double>::quiet_NaN();  // s
  std::int64_t failure_step = -1;     // index of the step being attempted or just accepted
  int failed_component = -1;          // index into x, -1 when unknown
  std::string failed_component_name;  // OdeSystem::StateName(failed_component)
  double failed_value = std::numeric_limits<double>::quiet_NaN();  // x[failed_component] then

  // kSuccess or kStoppedByObserver: x is a valid state of the trajectory.
  bool IsUsable() const {
    return termination == IntegrationTermination::kSuccess ||
           termination == IntegrationTermination::kStoppedByObserver;
  }
  // One line: integrator, termination, message, t_final, steps, rejected, rhs evaluations.
  std::string BriefReport() const;
};

// The interpolant of the last accepted step, valid on [StepBegin(), StepEnd()].
class DenseOutput {
 public:
  virtual ~DenseOutput() = default;
  virtual double StepBegin() const = 0;  // s
  virtual double StepEnd() const = 0;    // s
  // Order of the interpolant (global): RK4 3, Dormand-Prince 4, CVODE the current BDF order.
  virtual int Order() const = 0;
  // Writes x(t) for t in [StepBegin(), StepEnd()] (t is clamped to that interval). No allocation.
  virtual void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> x) const = 0;
};

class IntegrationObserver {
 public:
  virtual ~IntegrationObserver() = default;
  // Called at t0 (step 0, dense == nullptr) and after each accepted step (step = 1, 2, ...).
  // `t` in s. Return false to stop the integration.
  virtual bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
                      const DenseOutput* dense) = 0;
};

// Calls several observers in order (e.g. a functional and a recorder); stops when any asks to,
// after the remaining ones have seen the step too. Holds non-owning pointers.
class ObserverChain final : public IntegrationObserver {
 public:
  ObserverChain() = default;
  ObserverChain(std::initializer_list<IntegrationObserver*> observers) : observers_(observers) {}
  void Add(IntegrationObserver* observer) { observers_.push_back(observer); }
  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
              const DenseOutput* dense) override {
    bool go_on = true;
    for (IntegrationObserver* observer : observers_) {
      if (observer != nullptr) go_on = observer->OnStep(t, x, step, dense) && go_on;
    }
    return go_on;
  }

 private:
  std::vector<IntegrationObserver*> observers_;
};

// The common interface of Rk4Integrator, DormandPrinceIntegrator and CvodeIntegrator. An
// integrator object owns its workspace and reuses it across calls of Integrate() (sized at the
// first call, resized only when the state size changes): build one per thread.
class Integrator {
 public:
  virtual ~Integrator() = default;
  // Integrates `system` from (t0, x) to t_end >= t0 (s). On entry x = x0 (size
  // system.StateSize()); on return the last accepted state. `observer` may be null.
  virtual IntegrationSummary Integrate(OdeSystem& system, double t0, double t_end,
                                       Eigen::Ref<Eigen::VectorXd> x,
                                       IntegrationObserver* observer = nullptr) = 0;
};

namespace internal {
// Shared by the integrators (not part of the public API).
// Throws std::invalid_argument when x has the wrong size, is not finite, or t_end < t0 / not
// finite.
void CheckIntegrateArguments(const char* integrator, const OdeSystem& system, double t0,
                             double t_end, Eigen::Ref<const Eigen::VectorXd> x);
// Index of the first non-finite component of x, or -1.
int FirstNonFinite(Eigen::Ref<const Eigen::VectorXd> x);
// Fills the divergence fields of `summary` for component `i` of x (value x[i]).
void SetFailedComponent(const OdeSystem& system, Eigen::Ref<const Eigen::VectorXd> x, int i,
                        double t, std::int64_t step, IntegrationSummary* summary);
// Sets termination kNonFiniteState with a message naming time, step and component.
void ReportNonFinite(const OdeSystem& system, Eigen::Ref<const Eigen::VectorXd> x, double t,
                     std::int64_t step, IntegrationSummary* summary);
}  // namespace internal

}  // namespace rfekit::rfe
