#pragma once
// Timing of the onshore crane models on the same work (DESIGN.md 7 `rfekit bench`, 8 targets):
// one right-hand-side evaluation (median over repeated timing loops) and one whole lift (median
// over repeated runs), for the rigid boom, m = 3 modes and the full RFE model at the model's
// element count and at 5x it. Each model is timed with the integrator it needs (RK4 at the
// model's step for the reduced ones, CVODE BDF for the full ones: the headline), and again on
// the same integrator (CVODE for all; RK4 at its stability-limited step for the full model at
// the model's element count) so that the cost of the model and of the integrator can be told
// apart.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "crane/drive.h"
#include "crane/onshore_crane.h"
#include "crane/onshore_params.h"
#include "crane/onshore_simulator.h"

namespace rfekit::tools {

// Times are CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID) — the cost of the work,
// robust on a shared machine where other processes take the cores — with the wall-clock time
// alongside (`*wall` arguments, may be null). Every run here is single-threaded.
//
// Median CPU time of one OnshoreSystem::Derivative call (ns) at a representative state: the
// crane's initial state with 0.3 rad of rope wound in, so the hoist rope is taut and every force
// is active (as benchmarks/crane_benchmark.cpp). Each of `loops` timing loops runs enough calls
// to last about `loop_seconds`; the median over the loops is returned. `loops` >= 1.
double MedianRhsNanoseconds(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                            int loops = 7, double loop_seconds = 2e-3, double* wall_ns = nullptr);

// Median CPU time of `repeats` lifts (s) with `drive` and `options`; `result` receives the
// last run (steps, rhs evaluations, objective...). `repeats` >= 1.
double MedianLiftSeconds(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                         const crane::SimulationOptions& options, int repeats,
                         crane::SimulationResult* result, double* wall_seconds = nullptr);

// An RK4 step that is stable for the linearised model: h = safety * 2.78 / rho, rho the largest
// spectral radius of the finite-difference Jacobian of the right-hand side at the initial state
// (load on the deck) and at the state of MedianRhsNanoseconds (rope taut). 2.78 is the extent of
// RK4's stability region on the negative real axis (2.785; 2.83 on the imaginary axis, Hairer &
// Wanner, Solving ODE II, IV.2), so the half-disk |h lambda| <= 2.78 of the left half-plane is
// inside it. The spectral radius, not the highest boom frequency, sets the limit: the
// stiffness-proportional sde damping gives the highest modes real eigenvalues -beta omega^2.
double StabilityLimitedRk4Step(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                               double safety = 0.9);

struct BenchOptions {
  int repeat = 3;            // lifts per model for lift_seconds (median), >= 1
  int rhs_loops = 7;         // timing loops for rhs_ns (median), >= 1
  bool same_integrator = true;  // also time every model with CVODE, and `full` with RK4
  // s, largest simulated time of the RK4 run of the full model at its stability-limited step;
  // when the lift is longer the run stops here and lift_seconds is for this horizon (field
  // `t_end` says so; `seconds_per_simulated_second` compares the runs). Keeps `rfekit bench`
  // short: the step is ~1e-5 s.
  double full_rk4_horizon = 1.0;
  std::function<void(const std::string&)> progress;  // status lines (may be empty)
};

struct BenchEntry {
  std::string name;        // "rigid", "modal-3", "full", "full-5x"
  std::string form;        // "rigid", "modal", "full"
  int dof = 0;
  int elements = 0;        // n sdes of the RFE boom
  int modes = 0;           // m (n for the full model)
  double rhs_ns = 0.0;     // ns per right-hand-side evaluation, median (CPU time)
  double lift_seconds = 0.0;  // s, median CPU time of one lift
  double rhs_wall_ns = 0.0;   // ns, the same in wall-clock time
  double lift_wall_seconds = 0.0;  // s, the same in wall-clock time
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  std::string integrator;  // as reported by the simulator ("rk4", "cvode_bdf")
  double dt = 0.0;         // s, RK4 step (0 for adaptive integrators)
  double t_end = 0.0;      // s, simulated horizon
  double seconds_per_simulated_second = 0.0;  // -, lift_seconds / (t_end - t_A)
  double objective = 0.0;  // -, Omega (17) of the run
  bool ok = false;
};

// One point of the sweep over the element count of the full model (CVODE BDF).
struct SweepPoint {
  int elements = 0;
  int dof = 0;
  double rhs_ns = 0.0;        // CPU time
  double lift_seconds = 0.0;  // CPU time, one lift (a single run)
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  bool ok = false;
};

// Least-squares slope of log(y) against log(x): the exponent p of y ~ x^p.
double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y);

// Times the full model (CVODE BDF, one lift each, rhs_ns median over `rhs_loops`) at each
// element count of `elements`.
std::vector<SweepPoint> RunElementSweep(const crane::OnshoreCraneParams& params,
                                        const crane::Drive& drive, const std::vector<int>& elements,
                                        const BenchOptions& options);

struct BenchResult {
  std::vector<BenchEntry> models;           // headline: each with the integrator it needs
  std::vector<BenchEntry> same_integrator;  // CVODE for all, and the full model with RK4
  double wall_seconds = 0.0;
};

// Times the four models on `drive` (in the crane's SI unit, torque variant). Throws
// std::runtime_error when a model cannot be built; a failed run is reported by ok = false.
BenchResult RunBench(const crane::OnshoreCraneParams& params, const crane::Drive& drive,
                     const BenchOptions& options);

// {"full/modal-3": ..., "modal-3/rigid": ..., ...}: ratios of rhs_ns and lift_seconds.
nlohmann::json BenchRatios(const std::vector<BenchEntry>& models);
nlohmann::json BenchEntryJson(const BenchEntry& entry);

// The table printed on stdout.
std::string BenchTable(const BenchResult& result);

}  // namespace rfekit::tools
