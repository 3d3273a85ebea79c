#include "tools/io/bench_outputs.h"

#include <cmath>
#include <cstdio>

#include "tools/io/plot.h"

namespace rfekit::io {

nlohmann::json BenchEntryJson(const study::BenchEntry& e) {
  nlohmann::json j;
  j["name"] = e.name;
  j["form"] = e.form;
  j["dof"] = e.dof;
  j["elements"] = e.elements;
  j["modes"] = e.modes;
  j["rhs_ns"] = e.rhs_ns;
  j["lift_seconds"] = e.run_seconds;
  j["rhs_wall_ns"] = e.rhs_wall_ns;
  j["lift_wall_seconds"] = e.run_wall_seconds;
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

nlohmann::json BenchRatiosJson(const std::vector<study::BenchEntry>& models) {
  nlohmann::json ratios = nlohmann::json::object();
  for (const study::BenchRatio& r : study::BenchRatios(models)) {
    ratios[r.name] = {{"rhs_ns", r.rhs_ns}, {"lift_seconds", r.run_seconds}, {"integrators", r.integrators}};
  }
  return ratios;
}

nlohmann::json BenchJson(const study::BenchResult& result) {
  nlohmann::json j;
  j["variant"] = result.variant;
  j["models"] = nlohmann::json::array();
  for (const auto& e : result.models) j["models"].push_back(BenchEntryJson(e));
  j["ratios"] = BenchRatiosJson(result.models);
  j["same_integrator"] = nlohmann::json::array();
  for (const auto& e : result.same_integrator) j["same_integrator"].push_back(BenchEntryJson(e));
  // Ratios on CVODE for all (the RK4 run of the full model is listed after its CVODE run).
  j["same_integrator_ratios"] = BenchRatiosJson(result.same_integrator);
  j["notes"] = {
      "models: each with the integrator it needs (RK4 at the model's step for rigid and modal-3, "
      "CVODE BDF for full and full-5x); the work is one run of the kind's initial drive",
      "same_integrator: every model with CVODE BDF; the full model also with RK4 at its "
      "stability-limited step 0.9 * 2.78 / rho (rho the Jacobian's spectral radius)",
      "rhs_ns: median over timing loops of one right-hand-side evaluation at the model's "
      "representative state (every force active); lift_seconds: median CPU time of `repeat` runs"};
  if (!result.sweep.empty()) {
    std::vector<double> n, rhs, run;
    j["sweep"] = nlohmann::json::array();
    for (const auto& p : result.sweep) {
      j["sweep"].push_back({{"elements", p.elements}, {"dof", p.dof}, {"rhs_ns", p.rhs_ns},
                            {"lift_seconds", p.run_seconds}, {"steps", p.steps},
                            {"rhs_evaluations", p.rhs_evaluations}, {"integrator", "cvode_bdf"},
                            {"ok", p.ok}});
      n.push_back(p.elements);
      rhs.push_back(p.rhs_ns);
      run.push_back(p.run_seconds);
    }
    j["sweep_slopes"] = {{"rhs_ns", study::LogLogSlope(n, rhs)},
                         {"lift_seconds", study::LogLogSlope(n, run)}};
  }
  j["clock"] = "rhs_ns and lift_seconds: CPU time of the thread (CLOCK_THREAD_CPUTIME_ID); "
               "rhs_wall_ns and lift_wall_seconds: wall clock";
  j["wall_seconds"] = result.wall_seconds;
  return j;
}

std::string BenchTable(const study::BenchResult& result) {
  std::string out;
  char line[256];
  auto table = [&](const char* title, const std::vector<study::BenchEntry>& entries) {
    out += title;
    out += "\n";
    std::snprintf(line, sizeof line, "%-9s %5s %5s %11s %10s %10s %9s %9s %10s %10s\n", "model",
                  "dof", "n", "rhs [ns]", "integrator", "dt [s]", "t_end [s]", "steps",
                  "run [s]", "s/sim-s");
    out += line;
    for (const auto& e : entries) {
      std::snprintf(line, sizeof line, "%-9s %5d %5d %11.1f %10s %10.3g %9.3g %9lld %10.4f %10.4g%s\n",
                    e.name.c_str(), e.dof, e.elements, e.rhs_ns, e.integrator.c_str(), e.dt,
                    e.t_end, static_cast<long long>(e.steps), e.run_seconds,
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
  if (!result.sweep.empty()) {
    out += "\nFull model (CVODE BDF) against the element count (CPU time):\n";
    std::snprintf(line, sizeof line, "%6s %5s %12s %10s %8s %10s\n", "n", "dof", "rhs [ns]",
                  "run [s]", "steps", "rhs evals");
    out += line;
    std::vector<double> n, rhs, run;
    for (const auto& p : result.sweep) {
      std::snprintf(line, sizeof line, "%6d %5d %12.1f %10.4f %8lld %10lld%s\n", p.elements, p.dof,
                    p.rhs_ns, p.run_seconds, static_cast<long long>(p.steps),
                    static_cast<long long>(p.rhs_evaluations), p.ok ? "" : "  FAILED");
      out += line;
      n.push_back(p.elements);
      rhs.push_back(p.rhs_ns);
      run.push_back(p.run_seconds);
    }
    std::snprintf(line, sizeof line, "log-log slopes: rhs %.2f, run %.2f\n",
                  study::LogLogSlope(n, rhs), study::LogLogSlope(n, run));
    out += line;
  }
  return out;
}

bool RenderSweepPlot(const study::BenchResult& result, const std::filesystem::path& png,
                     std::string* error) {
  PlotSpec spec;
  spec.title = "Full RFE crane model: cost against the number of elements (CVODE BDF)";
  spec.x_label = "elements n";
  spec.y_label = "CPU time";
  spec.log_x = spec.log_y = true;
  PlotSeries a{"rhs evaluation [us]", {}, {}, "linespoints lw 2 pt 7"};
  PlotSeries b{"run of the initial drive [s]", {}, {}, "linespoints lw 2 pt 5"};
  for (const auto& p : result.sweep) {
    a.x.push_back(p.elements);
    a.y.push_back(1e-3 * p.rhs_ns);
    b.x.push_back(p.elements);
    b.y.push_back(p.run_seconds);
  }
  spec.series = {a, b};
  return RenderPlot(spec, png, error);
}

}  // namespace rfekit::io
