#include "tools/bench_study.h"

#include "tools/reduction_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <time.h>

namespace rfekit::tools {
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

crane::OnshoreCraneOptions FormOptions(crane::BoomForm form, int modes, int elements) {
  crane::OnshoreCraneOptions options;
  options.form = form;
  options.modes = form == crane::BoomForm::kModal ? modes : 3;
  options.variant = crane::DriveVariant::kTorque;
  options.elements = elements;
  return options;
}

BenchEntry TimeModel(const std::string& name, const crane::OnshoreCrane& crane,
                     const crane::Drive& drive, const crane::SimulationOptions& simulation,
                     int repeat, double rhs_ns, double rhs_wall_ns) {
  BenchEntry e;
  e.name = name;
  e.form = crane::ToString(crane.Options().form);
  e.dof = crane.Dof();
  e.elements = crane.Elements();
  e.modes = crane.Modes();
  e.rhs_ns = rhs_ns;
  e.rhs_wall_ns = rhs_wall_ns;
  crane::SimulationResult r;
  e.lift_seconds = MedianLiftSeconds(crane, drive, simulation, repeat, &r, &e.lift_wall_seconds);
  e.ok = r.ok;
  e.steps = r.steps;
  e.rhs_evaluations = r.rhs_evaluations;
  e.integrator = r.integrator;
  e.dt = r.integrator == "rk4"
             ? (simulation.dt > 0.0 ? simulation.dt : crane.Params().integration.dt)
             : 0.0;
  e.t_end = std::isnan(simulation.t_end) ? crane.Params().lift.t_B : simulation.t_end;
  e.objective = r.objective;
  e.seconds_per_simulated_second = e.lift_seconds / (e.t_end - crane.Params().lift.t_A);
  return e;
}

}  // namespace

double MedianRhsNanoseconds(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                            int loops, double loop_seconds, double* wall_ns) {
  if (loops < 1) throw std::invalid_argument("MedianRhsNanoseconds: loops must be >= 1");
  auto system = crane.MakeSystem(drive);
  Eigen::VectorXd x = crane.InitialState();
  x[1] = 0.3;  // rad of rope wound in: the hoist rope is taut, every force is active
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

double MedianLiftSeconds(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                         const crane::SimulationOptions& options, int repeats,
                         crane::SimulationResult* result, double* wall_seconds) {
  if (repeats < 1) throw std::invalid_argument("MedianLiftSeconds: repeats must be >= 1");
  crane::OnshoreSimulator simulator(crane);
  std::vector<double> seconds, wall;
  crane::SimulationResult local;
  crane::SimulationResult* r = result != nullptr ? result : &local;
  for (int k = 0; k < repeats; ++k) {
    const auto start = Clock::now();
    const double cpu = ThreadCpuSeconds();
    simulator.Run(drive, options, nullptr, r);
    seconds.push_back(ThreadCpuSeconds() - cpu);
    wall.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  if (wall_seconds != nullptr) *wall_seconds = Median(wall);
  return Median(seconds);
}

double StabilityLimitedRk4Step(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                               double safety) {
  auto system = crane.MakeSystem(drive);
  const double t_A = crane.Params().lift.t_A;
  Eigen::VectorXd x = crane.InitialState();
  double rho = JacobianSpectralRadius(*system, t_A, x);
  x[1] = 0.3;  // rope taut (as MedianRhsNanoseconds)
  rho = std::max(rho, JacobianSpectralRadius(*system, t_A, x));
  return safety * 2.78 / rho;
}

BenchResult RunBench(const crane::OnshoreCraneParams& params, const crane::Drive& drive,
                     const BenchOptions& options) {
  const auto start = Clock::now();
  const int n = params.boom.elements;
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
  BenchResult result;
  crane::SimulationOptions cvode;
  cvode.integrator = crane::IntegratorKind::kCvode;
  for (const Case& c : cases) {
    say(std::string("bench: building ") + c.name);
    const crane::OnshoreCrane crane(params, FormOptions(c.form, 3, c.elements));
    say(std::string("bench: timing ") + c.name);
    double rhs_wall_ns = 0.0;
    const double rhs_ns = MedianRhsNanoseconds(crane, drive, options.rhs_loops, 2e-3, &rhs_wall_ns);
    // Headline: the integrator each model needs (kDefault: RK4 for reduced, CVODE for full).
    result.models.push_back(
        TimeModel(c.name, crane, drive, crane::SimulationOptions(), options.repeat, rhs_ns, rhs_wall_ns));
    if (!options.same_integrator) continue;
    if (c.form == crane::BoomForm::kFull) {
      result.same_integrator.push_back(result.models.back());  // already CVODE
    } else {
      result.same_integrator.push_back(
          TimeModel(c.name, crane, drive, cvode, options.repeat, rhs_ns, rhs_wall_ns));
    }
    if (c.form == crane::BoomForm::kFull && c.elements == n) {
      crane::SimulationOptions rk4;
      rk4.integrator = crane::IntegratorKind::kRk4;
      rk4.dt = StabilityLimitedRk4Step(crane, drive);
      rk4.t_end = params.lift.t_A + std::min(options.full_rk4_horizon,
                                             params.lift.t_B - params.lift.t_A);
      say(std::string("bench: timing ") + c.name + " with RK4 at " + std::to_string(rk4.dt) + " s");
      result.same_integrator.push_back(TimeModel(c.name, crane, drive, rk4, 1, rhs_ns, rhs_wall_ns));
    }
  }
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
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

std::vector<SweepPoint> RunElementSweep(const crane::OnshoreCraneParams& params,
                                        const crane::Drive& drive, const std::vector<int>& elements,
                                        const BenchOptions& options) {
  std::vector<SweepPoint> points;
  for (const int n : elements) {
    if (options.progress) options.progress("bench: sweep, full model with " + std::to_string(n) + " elements");
    const crane::OnshoreCrane crane(params, FormOptions(crane::BoomForm::kFull, 3, n));
    SweepPoint p;
    p.elements = n;
    p.dof = crane.Dof();
    p.rhs_ns = MedianRhsNanoseconds(crane, drive, options.rhs_loops);
    crane::SimulationResult r;
    p.lift_seconds = MedianLiftSeconds(crane, drive, crane::SimulationOptions(), 1, &r);
    p.steps = r.steps;
    p.rhs_evaluations = r.rhs_evaluations;
    p.ok = r.ok;
    points.push_back(p);
  }
  return points;
}

nlohmann::json BenchEntryJson(const BenchEntry& e) {
  nlohmann::json j;
  j["name"] = e.name;
  j["form"] = e.form;
  j["dof"] = e.dof;
  j["elements"] = e.elements;
  j["modes"] = e.modes;
  j["rhs_ns"] = e.rhs_ns;
  j["lift_seconds"] = e.lift_seconds;
  j["rhs_wall_ns"] = e.rhs_wall_ns;
  j["lift_wall_seconds"] = e.lift_wall_seconds;
  j["steps"] = e.steps;
  j["rhs_evaluations"] = e.rhs_evaluations;
  j["integrator"] = e.integrator;
  j["dt"] = e.dt;
  j["t_end"] = e.t_end;
  j["seconds_per_simulated_second"] = e.seconds_per_simulated_second;
  j["objective"] = std::isfinite(e.objective) ? nlohmann::json(e.objective) : nlohmann::json(nullptr);
  j["ok"] = e.ok;
  return j;
}

nlohmann::json BenchRatios(const std::vector<BenchEntry>& models) {
  auto find = [&](const std::string& name, const std::string& integrator) -> const BenchEntry* {
    for (const auto& e : models) {
      if (e.name == name && (integrator.empty() || e.integrator == integrator)) return &e;
    }
    return nullptr;
  };
  nlohmann::json ratios = nlohmann::json::object();
  const std::pair<const char*, const char*> pairs[] = {
      {"full", "modal-3"}, {"modal-3", "rigid"}, {"full-5x", "full"}, {"full-5x", "modal-3"}};
  for (const auto& [a, b] : pairs) {
    // In the same-integrator list the full model appears twice (CVODE and RK4): the ratios
    // compare entries on one integrator, the one of the first entry found for `b`.
    const BenchEntry* eb = find(b, "");
    const BenchEntry* ea = eb != nullptr ? find(a, eb->integrator) : nullptr;
    if (ea == nullptr) ea = find(a, "");
    if (ea == nullptr || eb == nullptr) continue;
    ratios[std::string(a) + "/" + b] = {
        {"rhs_ns", ea->rhs_ns / eb->rhs_ns},
        {"lift_seconds", ea->lift_seconds / eb->lift_seconds},
        {"integrators", std::string(ea->integrator) + "/" + eb->integrator}};
  }
  return ratios;
}

std::string BenchTable(const BenchResult& result) {
  std::string out;
  char line[256];
  auto table = [&](const char* title, const std::vector<BenchEntry>& entries) {
    out += title;
    out += "\n";
    std::snprintf(line, sizeof line, "%-9s %5s %5s %11s %10s %10s %9s %9s %10s %10s\n", "model",
                  "dof", "n", "rhs [ns]", "integrator", "dt [s]", "t_end [s]", "steps",
                  "lift [s]", "s/sim-s");
    out += line;
    for (const auto& e : entries) {
      std::snprintf(line, sizeof line, "%-9s %5d %5d %11.1f %10s %10.3g %9.3g %9lld %10.4f %10.4g%s\n",
                    e.name.c_str(), e.dof, e.elements, e.rhs_ns, e.integrator.c_str(), e.dt,
                    e.t_end, static_cast<long long>(e.steps), e.lift_seconds,
                    e.seconds_per_simulated_second, e.ok ? "" : "  FAILED");
      out += line;
    }
  };
  table("Each model with the integrator it needs (RK4 for reduced, CVODE BDF for full); CPU time:",
        result.models);
  if (!result.same_integrator.empty()) {
    out += "\n";
    table("Same integrator (CVODE BDF for all; the full model also with RK4 at its "
          "stability-limited step):",
          result.same_integrator);
  }
  return out;
}

}  // namespace rfekit::tools
