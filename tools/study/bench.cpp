#include "tools/study/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <time.h>

#include "tools/study/linearisation.h"

namespace rfekit::study {
namespace {

using Clock = std::chrono::steady_clock;

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

crane::ModelOptions FormOptions(crane::BoomForm form, int elements, const std::string& variant) {
  crane::ModelOptions options;
  options.form = form;
  options.modes = 3;
  options.variant = variant;
  options.elements = elements;
  return options;
}

BenchEntry TimeModel(const std::string& name, const crane::CraneModel& model,
                     const crane::Criteria& criteria, std::span<const optim::DriveFunction> drives,
                     const crane::SimulationOptions& simulation, int repeat, double rhs_ns,
                     double rhs_wall_ns) {
  BenchEntry e;
  e.name = name;
  e.form = crane::ToString(model.Form());
  e.dof = model.Dof();
  e.elements = model.Elements();
  e.modes = model.Modes();
  e.rhs_ns = rhs_ns;
  e.rhs_wall_ns = rhs_wall_ns;
  crane::SimulationResult r;
  e.run_seconds =
      MedianRunSeconds(model, criteria, drives, simulation, repeat, &r, &e.run_wall_seconds);
  e.ok = r.ok;
  e.steps = r.steps;
  e.rhs_evaluations = r.rhs_evaluations;
  e.integrator = r.integrator;
  e.dt = r.integrator == "rk4" ? (simulation.dt > 0.0 ? simulation.dt : model.DefaultStep()) : 0.0;
  e.t_end = std::isnan(simulation.t_end) ? criteria.t_end : simulation.t_end;
  e.objective = r.objective;
  e.seconds_per_simulated_second = e.run_seconds / (e.t_end - model.StartTime());
  return e;
}

}  // namespace

double MedianRhsNanoseconds(const crane::CraneModel& model,
                            std::span<const optim::DriveFunction> drives, int loops,
                            double loop_seconds, double* wall_ns) {
  if (loops < 1) throw std::invalid_argument("MedianRhsNanoseconds: loops must be >= 1");
  auto system = model.MakeSystem();
  system->SetDrives(drives);
  const Eigen::VectorXd x = model.RepresentativeState();
  Eigen::VectorXd xdot(x.size());
  double t = 1.0;
  // Calibrate the calls per loop so that one loop lasts about loop_seconds.
  std::int64_t calls = 1;
  for (;;) {
    const auto start = Clock::now();
    for (std::int64_t k = 0; k < calls; ++k) system->Derivative(t, x, xdot);
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    if (s >= loop_seconds || calls >= (std::int64_t{1} << 30)) break;
    calls *= 2;
  }
  std::vector<double> ns, wall;
  volatile double sink = 0.0;
  for (int l = 0; l < loops; ++l) {
    const auto start = Clock::now();
    const double cpu = ThreadCpuSeconds();
    for (std::int64_t k = 0; k < calls; ++k) {
      system->Derivative(t, x, xdot);
      t += 1e-9;  // a new time each call, as in an integration
    }
    ns.push_back(1e9 * (ThreadCpuSeconds() - cpu) / static_cast<double>(calls));
    wall.push_back(1e9 * std::chrono::duration<double>(Clock::now() - start).count() /
                   static_cast<double>(calls));
    sink = sink + xdot[0];
  }
  if (wall_ns != nullptr) *wall_ns = Median(wall);
  return Median(ns);
}

double MedianRunSeconds(const crane::CraneModel& model, const crane::Criteria& criteria,
                        std::span<const optim::DriveFunction> drives,
                        const crane::SimulationOptions& options, int repeats,
                        crane::SimulationResult* result, double* wall_seconds) {
  if (repeats < 1) throw std::invalid_argument("MedianRunSeconds: repeats must be >= 1");
  crane::Simulator simulator(model, criteria);
  std::vector<double> seconds, wall;
  crane::SimulationResult local;
  crane::SimulationResult* r = result != nullptr ? result : &local;
  for (int k = 0; k < repeats; ++k) {
    const auto start = Clock::now();
    const double cpu = ThreadCpuSeconds();
    simulator.Run(drives, options, nullptr, r);
    seconds.push_back(ThreadCpuSeconds() - cpu);
    wall.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  if (wall_seconds != nullptr) *wall_seconds = Median(wall);
  return Median(seconds);
}

double StabilityLimitedRk4Step(const crane::CraneModel& model,
                               std::span<const optim::DriveFunction> drives, double safety) {
  auto system = model.MakeSystem();
  system->SetDrives(drives);
  const double t0 = model.StartTime();
  const double rho = std::max(JacobianSpectralRadius(*system, t0, model.InitialState()),
                              JacobianSpectralRadius(*system, t0, model.RepresentativeState()));
  return safety * crane::kRk4StabilityLimit / rho;
}

BenchResult RunBench(const crane::CraneDefinition& crane, const BenchOptions& options) {
  const auto start = Clock::now();
  BenchResult result;
  result.variant = crane.ResolveVariant(options.variant);
  // The model's division: its planar boom's, or (a kind without one, the telescopic crane) the
  // full form's own.
  int n = crane.Boom() != nullptr ? crane.Boom()->elements : 0;
  if (n == 0 && crane.HasForm(crane::BoomForm::kFull)) {
    n = crane.Build(FormOptions(crane::BoomForm::kFull, 0, result.variant))->Elements();
  }
  struct Case {
    const char* name;
    crane::BoomForm form;
    int elements;
  };
  const Case cases[] = {{"rigid", crane::BoomForm::kRigid, n},
                        {"modal-3", crane::BoomForm::kModal, n},
                        {"full", crane::BoomForm::kFull, n},
                        {"full-5x", crane::BoomForm::kFull, 5 * n}};
  auto say = [&](const std::string& text) {
    if (options.progress) options.progress(text);
  };
  crane::SimulationOptions cvode;
  cvode.integrator = crane::IntegratorKind::kCvode;
  cvode.cvode_solver = options.cvode_solver;
  crane::SimulationOptions headline;
  headline.cvode_solver = options.cvode_solver;
  for (const Case& c : cases) {
    if (options.reduced_only && c.form == crane::BoomForm::kFull) continue;
    if (!crane.HasForm(c.form)) continue;  // a form the kind does not have yet
    say(std::string("bench: building ") + c.name);
    const auto model = crane.Build(FormOptions(c.form, c.elements, result.variant));
    if (c.form == crane::BoomForm::kFull && c.elements != n && !model->MakeSystem()->HasPreconditioner()) {
      // Without the O(n) Newton block (the telescopic crane's spatial chain, so far) CVODE
      // factorises a dense Jacobian: five times the elements cost a hundred times more.
      say(std::string("bench: ") + c.name + " left out: the full model has no O(n) Newton block");
      continue;
    }
    const crane::DriveProblem problem = crane.Problem(*model);
    const std::vector<optim::DriveFunction> drives =
        problem.parameterisation.Build(problem.initial_decision);
    say(std::string("bench: timing ") + c.name);
    double rhs_wall_ns = 0.0;
    const double rhs_ns = MedianRhsNanoseconds(*model, drives, options.rhs_loops, 2e-3, &rhs_wall_ns);
    // Headline: the integrator each model needs (kDefault: RK4 for reduced, CVODE for full).
    result.models.push_back(TimeModel(c.name, *model, problem.criteria, drives,
                                      headline, options.repeat, rhs_ns,
                                      rhs_wall_ns));
    if (!options.same_integrator) continue;
    if (c.form == crane::BoomForm::kFull) {
      result.same_integrator.push_back(result.models.back());  // already CVODE
    } else {
      result.same_integrator.push_back(TimeModel(c.name, *model, problem.criteria, drives, cvode,
                                                 options.repeat, rhs_ns, rhs_wall_ns));
    }
    if (c.form == crane::BoomForm::kFull && c.elements == n) {
      crane::SimulationOptions rk4;
      rk4.integrator = crane::IntegratorKind::kRk4;
      rk4.dt = StabilityLimitedRk4Step(*model, drives);
      rk4.t_end = model->StartTime() +
                  std::min(options.full_rk4_horizon, problem.criteria.t_end - model->StartTime());
      char step[32];
      std::snprintf(step, sizeof step, "%.3g", rk4.dt);
      say(std::string("bench: timing ") + c.name + " with RK4 at " + step + " s");
      result.same_integrator.push_back(
          TimeModel(c.name, *model, problem.criteria, drives, rk4, 1, rhs_ns, rhs_wall_ns));
    }
  }
  result.floor = ReducedFloor(result.models);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::vector<FloorEntry> ReducedFloor(const std::vector<BenchEntry>& models) {
  std::vector<FloorEntry> floor;
  for (const BenchEntry& e : models) {
    if (e.integrator != "rk4" || !e.ok || e.steps <= 0) continue;
    FloorEntry f;
    f.name = e.name;
    f.rhs_ns = e.rhs_ns;
    f.run_seconds = e.run_seconds;
    f.steps = e.steps;
    f.rhs_evaluations = e.rhs_evaluations;
    f.floor_seconds = 1e-9 * e.rhs_ns * static_cast<double>(e.rhs_evaluations);
    f.floor_ratio = f.floor_seconds > 0.0 ? e.run_seconds / f.floor_seconds : 0.0;
    f.overhead_ns_per_step = 1e9 * (e.run_seconds - f.floor_seconds) / static_cast<double>(e.steps);
    floor.push_back(f);
  }
  return floor;
}

double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double d = static_cast<double>(n) * sxx - sx * sx;
  return d > 0.0 ? (static_cast<double>(n) * sxy - sx * sy) / d
                 : std::numeric_limits<double>::quiet_NaN();
}

std::vector<SweepPoint> RunElementSweep(const crane::CraneDefinition& crane,
                                        const std::vector<int>& elements,
                                        const BenchOptions& options) {
  std::vector<SweepPoint> points;
  const std::string variant = crane.ResolveVariant(options.variant);
  if (!elements.empty() && !crane.HasForm(crane::BoomForm::kFull)) {
    throw std::invalid_argument("--sweep times the full model, which the " +
                                std::string(crane.Kind()) + " crane does not have yet");
  }
  for (const int n : elements) {
    if (options.progress) options.progress("bench: sweep, full model with " + std::to_string(n) + " elements");
    const auto model = crane.Build(FormOptions(crane::BoomForm::kFull, n, variant));
    const crane::DriveProblem problem = crane.Problem(*model);
    const std::vector<optim::DriveFunction> drives =
        problem.parameterisation.Build(problem.initial_decision);
    SweepPoint p;
    p.elements = n;
    p.dof = model->Dof();
    p.rhs_ns = MedianRhsNanoseconds(*model, drives, options.rhs_loops);
    crane::SimulationResult r;
    crane::SimulationOptions simulation;
    simulation.cvode_solver = options.cvode_solver;
    p.run_seconds = MedianRunSeconds(*model, problem.criteria, drives, simulation, 1, &r);
    p.steps = r.steps;
    p.rhs_evaluations = r.rhs_evaluations;
    p.ok = r.ok;
    points.push_back(p);
  }
  return points;
}

std::vector<BenchRatio> BenchRatios(const std::vector<BenchEntry>& models) {
  auto find = [&](const std::string& name, const std::string& integrator) -> const BenchEntry* {
    for (const auto& e : models) {
      if (e.name == name && (integrator.empty() || e.integrator == integrator)) return &e;
    }
    return nullptr;
  };
  std::vector<BenchRatio> ratios;
  const std::pair<const char*, const char*> pairs[] = {
      {"full", "modal-3"}, {"modal-3", "rigid"}, {"full-5x", "full"}, {"full-5x", "modal-3"}};
  for (const auto& [a, b] : pairs) {
    // In the same-integrator list the full model appears twice (CVODE and RK4): the ratios
    // compare entries on one integrator, the one of the first entry found for `b`.
    const BenchEntry* eb = find(b, "");
    const BenchEntry* ea = eb != nullptr ? find(a, eb->integrator) : nullptr;
    if (ea == nullptr) ea = find(a, "");
    if (ea == nullptr || eb == nullptr) continue;
    ratios.push_back({std::string(a) + "/" + b, ea->rhs_ns / eb->rhs_ns,
                      ea->run_seconds / eb->run_seconds, ea->integrator + "/" + eb->integrator});
  }
  return ratios;
}

}  // namespace rfekit::study
