#pragma once
// Timing of a crane kind's models on the same work (`rfekit bench`, docs/benchmarks.md): one
// right-hand-side evaluation (median over repeated timing loops) and one whole run of the
// kind's initial drive (median over repeated runs), for the rigid boom, m = 3 modes and the full
// RFE model at the model file's element count and at 5x it. Each model is timed with the
// integrator it needs (RK4 at the model's step for the reduced ones, CVODE BDF for the full ones:
// the headline), and again on the same integrator (CVODE for all; RK4 at its stability-limited
// step for the full model at the model's element count) so that the cost of the model and of the
// integrator can be told apart.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "crane/crane_definition.h"
#include "crane/crane_model.h"
#include "crane/simulator.h"
#include "optim/drive_function.h"

namespace rfekit::study {

// Times are CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID) — the cost of the work,
// robust on a shared machine where other processes take the cores — with the wall-clock time
// alongside (`*wall` arguments, may be null). Every run here is single-threaded.
//
// Median CPU time of one System::Derivative call (ns) at the model's RepresentativeState() (every
// force active). Each of `loops` timing loops runs enough calls to last about `loop_seconds`; the
// median over the loops is returned. `loops` >= 1.
double MedianRhsNanoseconds(const crane::CraneModel& model,
                            std::span<const optim::DriveFunction> drives, int loops = 7,
                            double loop_seconds = 2e-3, double* wall_ns = nullptr);

// Median CPU time of `repeats` runs (s) with `drives` and `options`; `result` receives the last
// run (steps, rhs evaluations, objective...). `repeats` >= 1.
double MedianRunSeconds(const crane::CraneModel& model, const crane::Criteria& criteria,
                        std::span<const optim::DriveFunction> drives,
                        const crane::SimulationOptions& options, int repeats,
                        crane::SimulationResult* result, double* wall_seconds = nullptr);

// An RK4 step that is stable for the linearised model: h = safety * 2.78 / rho, rho the largest
// spectral radius of the finite-difference Jacobian of the right-hand side at the initial state
// and at the representative state. 2.78 is the extent of RK4's stability region on the negative
// real axis (2.785; 2.83 on the imaginary axis, Hairer & Wanner, Solving ODE II, IV.2), so the
// half-disk |h lambda| <= 2.78 of the left half-plane is inside it. The spectral radius, not the
// highest boom frequency, sets the limit: the stiffness-proportional sde damping gives the
// highest modes real eigenvalues -beta omega^2.
double StabilityLimitedRk4Step(const crane::CraneModel& model,
                               std::span<const optim::DriveFunction> drives, double safety = 0.9);

struct BenchOptions {
  std::string variant;       // drive variant ("" = the kind's default)
  int repeat = 3;            // runs per model for run_seconds (median), >= 1
  int rhs_loops = 7;         // timing loops for rhs_ns (median), >= 1
  bool same_integrator = true;  // also time every model with CVODE, and `full` with RK4
  bool reduced_only = false;    // time the rigid and modal-3 models only (no full model)
  // s, largest simulated time of the RK4 run of the full model at its stability-limited step;
  // when the run is longer it stops here and run_seconds is for this horizon (field `t_end` says
  // so; `seconds_per_simulated_second` compares the runs). Keeps `rfekit bench` short: the step
  // is ~1e-5 s.
  double full_rk4_horizon = 1.0;
  // CVODE's linear solver for the full model (kDefault: Krylov with the boom's O(n)
  // preconditioner; kDense: the dense reference, O(n^3), for before/after comparisons).
  crane::CvodeSolverKind cvode_solver = crane::CvodeSolverKind::kDefault;
  std::function<void(const std::string&)> progress;  // status lines (may be empty)
};

struct BenchEntry {
  std::string name;        // "rigid", "modal-3", "full", "full-5x"
  std::string form;        // "rigid", "modal", "full"
  int dof = 0;
  int elements = 0;        // n sdes of the RFE boom
  int modes = 0;           // m (n for the full model)
  double rhs_ns = 0.0;     // ns per right-hand-side evaluation, median (CPU time)
  double run_seconds = 0.0;       // s, median CPU time of one run
  double rhs_wall_ns = 0.0;       // ns, the same in wall-clock time
  double run_wall_seconds = 0.0;  // s, the same in wall-clock time
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  std::string integrator;  // as reported by the simulator ("rk4", "cvode_bdf")
  double dt = 0.0;         // s, RK4 step (0 for adaptive integrators)
  double t_end = 0.0;      // s, simulated horizon
  double seconds_per_simulated_second = 0.0;  // -, run_seconds / (t_end - t_0)
  double objective = 0.0;  // the criteria's objective of the run
  bool ok = false;
};

// One point of the sweep over the element count of the full model (CVODE BDF).
struct SweepPoint {
  int elements = 0;
  int dof = 0;
  double rhs_ns = 0.0;        // CPU time
  double run_seconds = 0.0;   // CPU time, one run (a single run)
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  bool ok = false;
};

// A reduced model's RK4 run against its physical floor (issue 13): the run's right-hand-side
// evaluations (4 per RK4 step) at the cost of one evaluation each, rhs_evaluations * rhs_ns.
// What the run costs beyond it (the observer, the functionals, the integrator's vector
// operations) is floor_ratio - 1.
struct FloorEntry {
  std::string name;            // "rigid", "modal-3"
  double rhs_ns = 0.0;         // ns, CPU time of one evaluation (BenchEntry::rhs_ns)
  double run_seconds = 0.0;    // s, CPU time of the run (BenchEntry::run_seconds)
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  double floor_seconds = 0.0;  // s, rhs_evaluations * rhs_ns
  double floor_ratio = 0.0;    // -, run_seconds / floor_seconds
  double overhead_ns_per_step = 0.0;  // ns, (run_seconds - floor_seconds) / steps
};
// The floor entries of the RK4 runs among `models`.
std::vector<FloorEntry> ReducedFloor(const std::vector<BenchEntry>& models);

// Least-squares slope of log(y) against log(x): the exponent p of y ~ x^p.
double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y);

struct BenchResult {
  std::string variant;
  std::vector<BenchEntry> models;           // headline: each with the integrator it needs
  std::vector<BenchEntry> same_integrator;  // CVODE for all, and the full model with RK4
  std::vector<SweepPoint> sweep;            // RunElementSweep
  std::vector<FloorEntry> floor;            // the RK4 runs of `models` against their floor
  double wall_seconds = 0.0;
};

// Times the four models on the kind's initial drive. Throws std::runtime_error when a model
// cannot be built; a failed run is reported by ok = false.
BenchResult RunBench(const crane::CraneDefinition& crane, const BenchOptions& options);
// Times the full model (CVODE BDF, one run each, rhs_ns median over `rhs_loops`) at each element
// count of `elements`.
std::vector<SweepPoint> RunElementSweep(const crane::CraneDefinition& crane,
                                        const std::vector<int>& elements,
                                        const BenchOptions& options);

// Ratios of rhs_ns and run_seconds between models ("full/modal-3", "modal-3/rigid",
// "full-5x/full", "full-5x/modal-3"), each on one integrator.
struct BenchRatio {
  std::string name;  // "full/modal-3"
  double rhs_ns = 0.0, run_seconds = 0.0;
  std::string integrators;  // "cvode_bdf/rk4"
};
std::vector<BenchRatio> BenchRatios(const std::vector<BenchEntry>& models);

}  // namespace rfekit::study
