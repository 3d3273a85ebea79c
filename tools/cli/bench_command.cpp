// rfekit bench [MODEL] [--json FILE] [--repeat R]: timing of the rigid, m = 3 and full models
// (at the model's element count and at 5x it) on the same work — one run of the model's initial
// drive (tools/study/bench.h). A table on stdout; JSON to FILE (or stdout with --json -).
#include <iostream>
#include <sstream>

#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/cli/progress.h"
#include "tools/io/bench_outputs.h"
#include "tools/io/output.h"
#include "tools/study/bench.h"

namespace rfekit::cli {

CommandSpec BenchSpec() {
  CommandSpec spec{"bench", "[MODEL] [options]", "rfekit bench --json bench.json --sweep 20,50,100", {}};
  OptionSet& options = spec.options;
  options.Text("json", "write the JSON to FILE ('-' for stdout)")
      .Text("variant", "drive variant (default: the kind's first)", "")
      .Integer("repeat", "runs per model (median)", 3)
      .Integer("rhs-loops", "timing loops of the rhs evaluation (median)", 7)
      .Flag("no-same-integrator",
            "skip the same-integrator comparison (CVODE for all, the full model with RK4)")
      .Text("sweep", "also time the full model (CVODE) at these element counts, e.g. 10,20,50,100,200,500")
      .Text("plot", "with --sweep: log-log PNG of cost against the element count")
      .Text("cvode-solver",
            "CVODE's linear solver for the full model: krylov (the O(n) Newton block, default) "
            "or dense (the O(n^3) reference)",
            "krylov")
      .Flag("reduced-only", "time the rigid and modal-3 models only (no full model)")
      .Text("reference", "write the m = 3 onshore model's constants to FILE (for "
                         "benchmarks/python_reference_lift.py)")
      .Flag("quiet", "no progress on stderr");
  return spec;
}

int RunBenchCommand(const std::vector<std::string>& args) {
  const CommandSpec command_line = BenchSpec();
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;
  study::BenchOptions bench;
  bench.repeat = parsed.Integer("repeat", 1, 1000);
  bench.rhs_loops = parsed.Integer("rhs-loops", 1, 1000);
  bench.same_integrator = !parsed.Flag("no-same-integrator");
  bench.reduced_only = parsed.Flag("reduced-only");
  const bool quiet = parsed.Flag("quiet");
  const std::string solver = parsed.Text("cvode-solver");
  if (solver != "krylov" && solver != "dense") {
    throw UsageError("--cvode-solver must be krylov or dense, got '" + solver + "'");
  }
  bench.cvode_solver =
      solver == "dense" ? crane::CvodeSolverKind::kDense : crane::CvodeSolverKind::kDefault;
  std::vector<int> sweep;
  if (parsed.Has("sweep")) {
    std::stringstream list(parsed.Text("sweep"));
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
  if (parsed.Has("plot") && sweep.empty()) throw UsageError("--plot needs --sweep");
  const bool json_to_stdout = parsed.Has("json") && parsed.Text("json") == "-";

  const io::LoadedModel file = LoadCommandModel(parsed);
  bench.variant = ParseVariant(*file.crane, parsed.Text("variant"));
  for (const char* option : {"json", "plot", "reference"}) {
    if (parsed.Has(option) && parsed.Text(option) != "-") {
      const std::filesystem::path folder = std::filesystem::path(parsed.Text(option)).parent_path();
      CheckOutputFolder(option, folder.empty() ? "." : folder);
    }
  }
  if (parsed.Has("reference")) {
    nlohmann::json reference;
    try {
      reference = io::OnshoreReferenceJson(*file.crane, bench.variant);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    io::WriteJsonAtomically(parsed.Text("reference"), reference);
  }
  ProgressLine progress(quiet);
  bench.progress = [&](const std::string& text) { progress.Update(text, true); };
  study::BenchResult result = study::RunBench(*file.crane, bench);
  result.sweep = study::RunElementSweep(*file.crane, sweep, bench);
  progress.Finish();

  nlohmann::json j = io::BenchJson(result);
  j["rfekit_version"] = io::Provenance()["rfekit_version"];
  j["command"] = "bench";
  j["model"] = file.source;
  j["kind"] = std::string(file.crane->Kind());
  j["work"] = "one run of the model's initial drive over its horizon";
  j["options"] = {{"repeat", bench.repeat},
                  {"rhs_loops", bench.rhs_loops},
                  {"same_integrator", bench.same_integrator},
                  {"reduced_only", bench.reduced_only},
                  {"variant", bench.variant},
                  {"cvode_solver", solver},
                  {"elements", file.crane->Boom() != nullptr ? file.crane->Boom()->elements : 0}};
  j["machine"] = io::Provenance()["machine"];
  j["provenance"] = io::Provenance();
  if (parsed.Has("plot")) {
    std::string error;
    if (!io::RenderSweepPlot(result, parsed.Text("plot"), &error)) {
      std::cerr << "warning: " << parsed.Text("plot") << ": " << error << "\n";
    }
  }
  const std::string table = io::BenchTable(result);
  if (json_to_stdout) {
    std::cout << j.dump(2) << "\n";
    if (!quiet) std::cerr << table;
  } else {
    std::cout << table;
    std::cout << "machine: " << j["machine"].dump() << "\n";
    if (parsed.Has("json")) {
      io::WriteJsonAtomically(parsed.Text("json"), j);
      std::cout << "wrote " << parsed.Text("json") << "\n";
    }
  }
  for (const auto& e : result.models) {
    if (!e.ok) throw RunError("the run of model '" + e.name + "' failed");
  }
  return kExitSuccess;
}

}  // namespace rfekit::cli
