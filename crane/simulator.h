#pragma once
// One simulation of any crane model with given drive functions, evaluating its Criteria (the
// objective, constraints, metrics and plausibility checks of crane/functional.h) WHILE
// integrating (docs/architecture.md).
//
// Usage (one simulator per thread; the model is shared, read-only):
//   crane::Simulator sim(model, problem.criteria);
//   crane::SimulationResult r = sim.Run(drives);   // r.objective, r.constraints, r.metrics
// The simulator owns the right-hand side (workspace) and the integrators, reused by every Run();
// with Run(drives, options, sink, &result) reusing `result`, a run allocates nothing per step.

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_model.h"
#include "crane/functional.h"
#include "crane/trajectory.h"
#include "optim/drive_function.h"
#include "rfe/integrator.h"

namespace rfekit::crane {

enum class IntegratorKind {
  kDefault,        // RK4 at the model's step for the reduced forms, CVODE BDF for the full form
  kRk4,            // fixed-step classical RK4 (the paper's)
  kDormandPrince,  // adaptive explicit 5(4)
  kCvode,          // SUNDIALS CVODE BDF (stiff full models)
};
const char* ToString(IntegratorKind kind);  // "default", "rk4", "dormand_prince", "cvode"

// CVODE's linear solver for the Newton iterations (rfe/cvode_integrator.h).
enum class CvodeSolverKind {
  kDefault,  // kKrylov when the system has a preconditioner (the full boom), else kDense
  kDense,    // dense difference-quotient Jacobian and LU: the reference, O(n^3) per setup
  kKrylov,   // GMRES with the system's O(n) preconditioner (docs/rfe-model.md sec. 11)
};
const char* ToString(CvodeSolverKind kind);  // "default", "dense", "krylov"

struct SimulationOptions {
  IntegratorKind integrator = IntegratorKind::kDefault;
  double dt = 0.0;         // s, RK4 step; 0 = the model's DefaultStep()
  double rtol = 1e-6;      // adaptive integrators: relative tolerance
  double atol = 1e-9;      // adaptive integrators: absolute tolerance (state units)
  // s, adaptive integrators: largest step, so that running maxima and the rope and contact
  // events are sampled finely enough; 0 = unbounded.
  double max_step = 2e-3;
  CvodeSolverKind cvode_solver = CvodeSolverKind::kDefault;  // integrator kCvode only
  double t_end = std::numeric_limits<double>::quiet_NaN();  // s; NaN = the criteria's t_end
  double output_dt = 0.0;  // s, trajectory row interval (with a sink); 0 = the model's
  // Cancellation (e.g. Ctrl-C in the Python API): read after every accepted step; once it reads
  // true the run ends there with ok = false, `stopped` set and the message "stopped". Null =
  // never stopped. The flag must outlive the run; another thread may set it at any time.
  const std::atomic<bool>* stop = nullptr;

  bool IsValid(std::string* error) const;
};

struct SimulationResult {
  // The integration itself. When !ok the objective is NaN, the constraint, metric and check
  // lists are empty, and `integration` says why (divergence: time, step, component, value).
  bool ok = false;
  bool stopped = false;  // ended by SimulationOptions::stop (then !ok)
  rfe::IntegrationSummary integration;
  std::string integrator;  // "rk4", "cvode_bdf", ...

  std::string objective_name = "objective";  // the criteria's (e.g. "Omega")
  double objective = std::numeric_limits<double>::quiet_NaN();       // the criteria's objective
  double objective_time = std::numeric_limits<double>::quiet_NaN();  // s, where a max is reached
  std::vector<ConstraintValue> constraints;  // in the criteria's order
  bool feasible = false;                     // ok and every constraint satisfied
  std::vector<MetricValue> metrics;          // in the criteria's order
  // With Simulator::SetParts: the objective's and each constraint's values over the parts of
  // their windows (empty: that functional has no parts; CriteriaEvaluator::SetParts).
  Eigen::VectorXd objective_parts;
  std::vector<Eigen::VectorXd> constraint_parts;  // in the criteria's order
  std::vector<ConstraintValue> checks;       // plausibility checks (a rope never pushes, ...)
  bool valid = false;                        // ok and every check satisfied

  int dof = 0;                       // mechanical degrees of freedom of the model
  std::int64_t steps = 0;            // accepted integration steps
  std::int64_t rhs_evaluations = 0;  // right-hand-side evaluations (observer outputs excluded)
  double wall_seconds = 0.0;
  std::vector<std::string> warnings;  // e.g. RK4 step above the stability limit of the model

  // The metric of that name, or null.
  const MetricValue* Metric(std::string_view name) const;
  // The metric's value, NaN when absent.
  double MetricOr(std::string_view name, double fallback = std::numeric_limits<double>::quiet_NaN()) const;
  // "Omega = 1.2926, feasible; final_height = 0.02 >= 0; ...": one line for logs.
  std::string BriefReport() const;
};

// RK4's stability limit h omega for the model's highest frequency: 2.78, the extent of its
// stability region on the negative real axis (2.785; 2.83 on the imaginary axis).
inline constexpr double kRk4StabilityLimit = 2.78;

class Simulator {
 public:
  // `model` must outlive the simulator. Throws std::invalid_argument when the criteria refer to
  // channels the model lacks.
  Simulator(const CraneModel& model, const Criteria& criteria);
  ~Simulator();

  // Simulates from the model's initial state at StartTime() to options.t_end with one drive
  // function per drive channel. Throws std::invalid_argument for invalid options and
  // std::logic_error for a wrong number of drives. Never throws for a diverging run: see
  // result.ok.
  SimulationResult Run(std::span<const optim::DriveFunction> drives,
                       const SimulationOptions& options = SimulationOptions(),
                       TrajectorySink* sink = nullptr);
  // The same, reusing `result` (its vectors keep their capacity).
  void Run(std::span<const optim::DriveFunction> drives, const SimulationOptions& options,
           TrajectorySink* sink, SimulationResult* result);

  // From the next run on, also report the values of the max/min functionals of the objective
  // and the constraints over `bins` equal parts of their windows (CriteriaEvaluator::SetParts,
  // the run from the model's StartTime() to the criteria's t_end).
  void SetParts(int bins);
  const CriteriaEvaluator& criteria_evaluator() const { return criteria_; }

  const CraneModel& Model() const { return *model_; }
  const Criteria& criteria() const { return criteria_.criteria(); }
  System& system() { return *system_; }

 private:
  class Observer;
  const CraneModel* model_;
  std::unique_ptr<System> system_;
  CriteriaEvaluator criteria_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<rfe::Integrator> rk4_, dormand_prince_, cvode_;
  Eigen::VectorXd x_;
};

}  // namespace rfekit::crane
