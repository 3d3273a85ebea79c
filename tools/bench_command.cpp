// rfekit bench [MODEL] [--json FILE] [--repeat R]: timing of the rigid, m = 3 and full models
// (at the model's element count and at 5x it) on the same work — the default lift with the
// model's initial torque drive (tools/bench_study.h). A table on stdout; JSON to FILE (or
// stdout with --json -).
#include <cstdio>
#include <iostream>

#include "tools/bench_study.h"
#include "tools/cli.h"
#include "tools/command_line.h"
#include "tools/drive_input.h"
#include "tools/model_file.h"
#include "tools/onshore_problem.h"
#include "tools/output.h"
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
  j["wall_seconds"] = result.wall_seconds;
  j["machine"] = Provenance()["machine"];
  j["provenance"] = Provenance();

  const std::string table = BenchTable(result);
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
