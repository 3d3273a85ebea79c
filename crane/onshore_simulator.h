#pragma once
// One simulation of the onshore crane with a given drive, evaluating the paper's functional (17)
// and constraints (18)-(20) WHILE integrating (no stored trajectory): DESIGN.md 3, 5.1, 6, 7.
//
// Usage (one simulator per thread; the crane is shared, read-only):
//   crane::OnshoreCrane crane(params, {.form = crane::BoomForm::kModal, .modes = 3});
//   crane::OnshoreSimulator sim(crane);
//   crane::PiecewiseLinearDrive drive = crane::InitialTorqueDrive(params);
//   crane::SimulationResult r = sim.Run(drive);           // r.objective = Omega, r.constraints
// The simulator owns the right-hand side (workspace) and the integrators, reused by every Run();
// with Run(drive, options, sink, &result) reusing `result`, a run allocates nothing per step.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/drive.h"
#include "crane/onshore_crane.h"
#include "crane/onshore_system.h"
#include "rfe/integrator.h"

namespace rfekit::crane {

enum class IntegratorKind {
  kDefault,        // RK4 at params.integration.dt for kRigid/kModal, CVODE BDF for kFull
  kRk4,            // fixed-step classical RK4 (the paper's)
  kDormandPrince,  // adaptive explicit 5(4)
  kCvode,          // SUNDIALS CVODE BDF (stiff full models)
};
const char* ToString(IntegratorKind kind);  // "default", "rk4", "dormand_prince", "cvode"

struct SimulationOptions {
  IntegratorKind integrator = IntegratorKind::kDefault;
  double dt = 0.0;         // s, RK4 step; 0 = params.integration.dt
  double rtol = 1e-6;      // adaptive integrators: relative tolerance
  double atol = 1e-9;      // adaptive integrators: absolute tolerance (state units)
  // s, adaptive integrators: largest step, so that the running max of (17) and the contact and
  // rope events are sampled finely enough; 0 = unbounded.
  double max_step = 2e-3;
  double t_end = std::numeric_limits<double>::quiet_NaN();  // s; NaN = params.lift.t_B
  double output_dt = 0.0;  // s, trajectory row interval (with a sink); 0 = params output_dt

  bool IsValid(std::string* error) const;
};

// One constraint of the problem, evaluated on the trajectory: satisfied when
// value <= limit (upper) or value >= limit (lower).
struct ConstraintValue {
  const char* name = "";  // "final_height" (18), "final_rope_speed" (19), "max_torque",
                          // "min_torque" (20), "no_recontact" (optional)
  double value = 0.0;     // unit of the quantity: m, m/s, N m, N
  double limit = 0.0;
  bool upper = true;      // true: value <= limit; false: value >= limit
  bool satisfied = false;
};

struct SimulationResult {
  // The integration itself. When !ok the functional and constraints below are not meaningful
  // (NaN) and `integration` says why (divergence: time, step, component, value).
  bool ok = false;
  rfe::IntegrationSummary integration;
  std::string integrator;  // "rk4", "cvode_bdf", ...

  double objective = std::numeric_limits<double>::quiet_NaN();  // -, Omega (17)
  double objective_time = std::numeric_limits<double>::quiet_NaN();  // s, where the max occurs
  std::vector<ConstraintValue> constraints;  // (18), (19), (20) max and min, [no re-contact]
  bool feasible = false;                     // ok and every constraint satisfied

  double lift_off_time = std::numeric_limits<double>::quiet_NaN();  // s, first contact opening
  bool recontact = false;        // contact closed again after lift-off
  double max_rope_force = 0.0;   // N, over the run
  double min_rope_force = 0.0;   // N, >= 0 always (validity check: a rope never pushes)
  double min_contact_force = 0.0;  // N, >= 0 always (validity check: the deck never pulls)
  bool rope_never_pushed = true;
  bool deck_never_pulled = true;
  double max_torque = 0.0, min_torque = 0.0;  // N m, drive or needed drum torque over the run
  double final_height = 0.0;       // m, y_N(t_B)
  double final_rope_speed = 0.0;   // m/s, r_b alpha'(t_B)

  int dof = 0;                         // mechanical degrees of freedom of the model
  std::int64_t steps = 0;              // accepted integration steps
  std::int64_t rhs_evaluations = 0;    // right-hand-side evaluations (observer outputs excluded)
  double wall_seconds = 0.0;
  std::vector<std::string> warnings;   // e.g. RK4 step above the stability limit of the model

  // "Omega = 1.2926, feasible; lift-off 1.23 s; max rope force ...": one line for logs.
  std::string BriefReport() const;
};

// Receives one trajectory row per output step (and the first and last states).
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void OnRow(const CraneOutputs& row) = 0;
};

// The DESIGN.md 7 trajectory.csv columns, in order: t, phi, alpha, alpha_dot, x_N, y_N, y_d,
// rope_force, elongation_ratio, contact_force, torque, tip_deflection.
const std::vector<std::string>& TrajectoryColumns();
// The values of those columns for one row (SI units, angles in rad).
std::vector<double> TrajectoryValues(const CraneOutputs& row);

class OnshoreSimulator {
 public:
  // `crane` must outlive the simulator.
  explicit OnshoreSimulator(const OnshoreCrane& crane);
  ~OnshoreSimulator();

  // Simulates from the crane's initial state at t_A to options.t_end (default t_B) with `drive`
  // (torque in N m or drum acceleration in rad/s^2, by the crane's variant). Throws
  // std::invalid_argument for invalid options. Never throws for a diverging run: see result.ok.
  SimulationResult Run(const Drive& drive, const SimulationOptions& options = SimulationOptions(),
                       TrajectorySink* sink = nullptr);
  // The same, reusing `result` (its vectors keep their capacity): no allocation per run beyond
  // the integrator's summary message.
  void Run(const Drive& drive, const SimulationOptions& options, TrajectorySink* sink,
           SimulationResult* result);

  const OnshoreCrane& Crane() const { return *crane_; }
  OnshoreSystem& System() { return *system_; }

 private:
  class Observer;
  const OnshoreCrane* crane_;
  ConstantDrive null_drive_{0.0};
  std::unique_ptr<OnshoreSystem> system_;
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<rfe::Integrator> rk4_, dormand_prince_, cvode_;
  Eigen::VectorXd x_;
};

}  // namespace rfekit::crane
