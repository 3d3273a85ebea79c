// rfekit bench [MODEL] [--json FILE] [--repeat R]: timing of the rigid, m = 3 and full models
// (at the model's element count and at 5x it) on the same work — the default lift with the
// model's initial torque drive (tools/bench_study.h). A table on stdout; JSON to FILE (or
// stdout with --json -).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "tools/bench_study.h"
#include "tools/cli.h"
#include "tools/command_line.h"
#include "tools/drive_input.h"
#include "tools/model_file.h"
#include "tools/onshore_problem.h"
#include "tools/output.h"
#include "tools/plot.h"
#include "tools/progress.h"

namespace rfekit::tools {

int RunBenchCommand(const std::vector<std::string>& args) {
  po::options_description options;
  options.add_options()
      ("json", po::value<std::string>(), "write the JSON to FILE ('-' for stdout)")
      ("repeat", po::value<int>()->default_value(3), "lifts per model (median)")
      ("rhs-loops", po::value<int>()->default_value(7), "timing loops of the rhs evaluation (median)")
      ("no-same-integrator", po::bool_switch(),
       "skip the same-integrator comparison (CVODE for all, the full model with RK4)")
      ("sweep", po::value<std::string>(),
       "also time the full model (CVODE) at these element counts, e.g. 10,20,50,100,200,500")
      ("plot", po::value<std::string>(), "with --sweep: log-log PNG of cost against the element count")
      ("quiet", po::bool_switch(), "no progress on stderr");
  const auto parsed = ParseCommandLine("bench", "[MODEL] [options]", options, args);
  if (parsed.help_printed) return kExitSuccess;
  const auto& vm = parsed.options;
  BenchOptions bench;
  bench.repeat = vm["repeat"].as<int>();
  RequireRange("repeat", bench.repeat, 1, 1000);
  bench.rhs_loops = vm["rhs-loops"].as<int>();
  RequireRange("rhs-loops", bench.rhs_loops, 1, 1000);
  bench.same_integrator = !vm["no-same-integrator"].as<bool>();
  const bool quiet = vm["quiet"].as<bool>();
  std::vector<int> sweep;
  if (vm.count("sweep")) {
    std::stringstream list(vm["sweep"].as<std::string>());
    std::string item;
    while (std::getline(list, item, ',')) {
      size_t used = 0;
      int n = 0;
      try {
        n = std::stoi(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != item.size() || used == 0) {
        throw UsageError("--sweep must be a comma-separated list of element counts, got '" + item + "'");
      }
      RequireRange("sweep", n, 1, 5000);
      sweep.push_back(n);
    }
  }
  if (vm.count("plot") && sweep.empty()) throw UsageError("--plot needs --sweep");
  const bool json_to_stdout = vm.count("json") && vm["json"].as<std::string>() == "-";

  const std::string model_name = parsed.model ? *parsed.model : std::string(kBuiltinSourceName);
  const crane::OnshoreCraneParams params =
      parsed.model ? LoadOnshoreModel(*parsed.model) : LoadBuiltinOnshoreModel();
  constexpr crane::DriveVariant kVariant = crane::DriveVariant::kTorque;
  const optim::DriveFunction function = InitialDriveFunction(params, kVariant);
  const FunctionDrive drive(&function, DriveUnitScale(params, kVariant));

  ProgressLine progress(quiet);
  bench.progress = [&](const std::string& text) { progress.Update(text, true); };
  const BenchResult result = RunBench(params, drive, bench);
  const std::vector<SweepPoint> points = RunElementSweep(params, drive, sweep, bench);
  progress.Finish();

  nlohmann::json j;
  j["rfekit_version"] = Provenance()["rfekit_version"];
  j["command"] = "bench";
  j["model"] = model_name;
  j["work"] = "the default lift (t_A to t_B) with the model's initial torque drive";
  j["options"] = {{"repeat", bench.repeat},
                  {"rhs_loops", bench.rhs_loops},
                  {"same_integrator", bench.same_integrator},
                  {"elements", params.boom.elements}};
  j["models"] = nlohmann::json::array();
  for (const auto& e : result.models) j["models"].push_back(BenchEntryJson(e));
  j["ratios"] = BenchRatios(result.models);
  j["same_integrator"] = nlohmann::json::array();
  for (const auto& e : result.same_integrator) j["same_integrator"].push_back(BenchEntryJson(e));
  // Ratios on CVODE for all (the RK4 run of the full model is listed after its CVODE run).
  j["same_integrator_ratios"] = BenchRatios(result.same_integrator);
  j["notes"] = {
      "models: each with the integrator it needs (RK4 at the model's step for rigid and modal-3, "
      "CVODE BDF for full and full-5x)",
      "same_integrator: every model with CVODE BDF; the full model also with RK4 at its "
      "stability-limited step 0.8 * 2 sqrt(2) / omega_max",
      "rhs_ns: median over timing loops of one right-hand-side evaluation at the initial state "
      "with the hoist rope taut; lift_seconds: median wall time of `repeat` lifts"};
  if (!points.empty()) {
    std::vector<double> n, rhs, lift;
    j["sweep"] = nlohmann::json::array();
    for (const auto& p : points) {
      j["sweep"].push_back({{"elements", p.elements}, {"dof", p.dof}, {"rhs_ns", p.rhs_ns},
                            {"lift_seconds", p.lift_seconds}, {"steps", p.steps},
                            {"rhs_evaluations", p.rhs_evaluations}, {"integrator", "cvode_bdf"},
                            {"ok", p.ok}});
      n.push_back(p.elements);
      rhs.push_back(p.rhs_ns);
      lift.push_back(p.lift_seconds);
    }
    j["sweep_slopes"] = {{"rhs_ns", LogLogSlope(n, rhs)}, {"lift_seconds", LogLogSlope(n, lift)}};
    if (vm.count("plot")) {
      PlotSpec spec;
      spec.title = "Full RFE crane model: cost against the number of elements (CVODE BDF)";
      spec.x_label = "elements n";
      spec.y_label = "CPU time";
      spec.log_x = spec.log_y = true;
      PlotSeries a{"rhs evaluation [us]", {}, {}, "linespoints lw 2 pt 7"};
      PlotSeries b{"9 s lift [s]", {}, {}, "linespoints lw 2 pt 5"};
      for (const auto& p : points) {
        a.x.push_back(p.elements);
        a.y.push_back(1e-3 * p.rhs_ns);
        b.x.push_back(p.elements);
        b.y.push_back(p.lift_seconds);
      }
      spec.series = {a, b};
      std::string error;
      if (!RenderPlot(spec, vm["plot"].as<std::string>(), &error)) {
        std::cerr << "warning: " << vm["plot"].as<std::string>() << ": " << error << "\n";
      }
    }
  }
  j["clock"] = "rhs_ns and lift_seconds: CPU time of the thread (CLOCK_THREAD_CPUTIME_ID); "
               "rhs_wall_ns and lift_wall_seconds: wall clock";
  j["wall_seconds"] = result.wall_seconds;
  j["machine"] = Provenance()["machine"];
  j["provenance"] = Provenance();

  std::string table = BenchTable(result);
  if (!points.empty()) {
    table += "\nFull model (CVODE BDF) against the element count (CPU time):\n";
    char line[160];
    std::snprintf(line, sizeof line, "%6s %5s %12s %10s %8s %10s\n", "n", "dof", "rhs [ns]", "lift [s]", "steps", "rhs evals");
    table += line;
    for (const auto& p : points) {
      std::snprintf(line, sizeof line, "%6d %5d %12.1f %10.4f %8lld %10lld%s\n", p.elements, p.dof, p.rhs_ns,
                    p.lift_seconds, static_cast<long long>(p.steps), static_cast<long long>(p.rhs_evaluations),
                    p.ok ? "" : "  FAILED");
      table += line;
    }
    std::snprintf(line, sizeof line, "log-log slopes: rhs %.2f, lift %.2f\n",
                  j["sweep_slopes"]["rhs_ns"].get<double>(), j["sweep_slopes"]["lift_seconds"].get<double>());
    table += line;
  }
  if (json_to_stdout) {
    std::cout << j.dump(2) << "\n";
    if (!quiet) std::cerr << table;
  } else {
    std::cout << table;
    const auto& machine = j["machine"];
    std::cout << "machine: " << machine.dump() << "\n";
    if (vm.count("json")) {
      WriteJsonAtomically(vm["json"].as<std::string>(), j);
      std::cout << "wrote " << vm["json"].as<std::string>() << "\n";
    }
  }
  for (const auto& e : result.models) {
    if (!e.ok) throw RunError("the lift of model '" + e.name + "' failed");
  }
  return kExitSuccess;
}

}  // namespace rfekit::tools
