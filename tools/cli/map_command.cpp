// rfekit map build [MODEL] --axis KEY=V1,V2,... [...]: the map of base functions (docs/map.md) —
// one optimisation per node of a tensor grid of model-file values, on threads and (when built
// with MPI) under mpirun, resumable, stored in one HDF5 file.
// rfekit map query MAP.h5 --at KEY=V ...: the drive interpolated between the nodes, simulated.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#ifdef RFEKIT_HAVE_MPI
#include <mpi.h>
#endif

#include "optim/minimizer_registry.h"
#include "rfekit/version.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/cli/progress.h"
#include "tools/io/input_error.h"
#include "tools/io/map_file.h"
#include "tools/io/map_outputs.h"
#include "tools/io/map_query.h"
#include "tools/io/model_edit.h"
#include "tools/io/model_file.h"
#include "tools/io/output.h"
#include "tools/io/plausibility.h"
#include "tools/io/study_outputs.h"
#include "tools/study/checks.h"
#include "tools/study/map.h"
#include "tools/study/solve.h"

namespace rfekit::cli {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A number of an --axis / --at value, fully consumed.
double ParseNumber(const std::string& option, const std::string& key, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  while (end != nullptr && *end == ' ') ++end;
  if (text.empty() || end == begin || *end != '\0' || !std::isfinite(v)) {
    throw UsageError("--" + option + " " + key + ": '" + text + "' is not a finite number");
  }
  return v;
}

// "KEY=V1,V2,..." -> key and values.
std::pair<std::string, std::vector<double>> ParseAssignment(const std::string& option,
                                                            const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--" + option + " expects KEY=" +
                     (option == "axis" ? std::string("V1,V2,...") : std::string("V")) + ", got '" +
                     text + "'");
  }
  const std::string key = text.substr(0, eq);
  std::vector<double> values;
  std::stringstream list(text.substr(eq + 1));
  for (std::string item; std::getline(list, item, ',');) values.push_back(ParseNumber(option, key, item));
  if (values.empty()) throw UsageError("--" + option + " " + key + ": no value given");
  return {key, values};
}

// MPI when the process was started by mpirun (its environment says so); otherwise one process.
class MpiSession {
 public:
  MpiSession() {
    const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (size == nullptr) size = std::getenv("PMI_SIZE");
    const int launched = size == nullptr ? 1 : std::atoi(size);
#ifdef RFEKIT_HAVE_MPI
    if (launched > 1) {
      int initialised = 0;
      MPI_Initialized(&initialised);
      if (!initialised) MPI_Init(nullptr, nullptr);
      active_ = true;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
    }
#else
    if (launched > 1) {
      throw UsageError("this rfekit was built without MPI (no MPI library was found when it was "
                       "configured: install libopenmpi-dev and rebuild), so it cannot run as one "
                       "of " + std::to_string(launched) + " mpirun ranks; run it without mpirun "
                       "(--threads uses the cores of one machine)");
    }
#endif
  }
  ~MpiSession() {
#ifdef RFEKIT_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }

  void Barrier() const {
#ifdef RFEKIT_HAVE_MPI
    if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  // Every rank's `text` on rank 0 (in rank order); empty elsewhere.
  std::vector<std::string> GatherToRoot(const std::string& text) const {
    if (!active_) return {text};
    std::vector<std::string> all;
#ifdef RFEKIT_HAVE_MPI
    const long long length = static_cast<long long>(text.size());
    std::vector<long long> lengths(ranks_);
    MPI_Gather(&length, 1, MPI_LONG_LONG, lengths.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    // Point to point: a rank's part may exceed Gatherv's int counts in a very large map.
    if (rank_ == 0) {
      all.push_back(text);
      for (int r = 1; r < ranks_; ++r) {
        std::string part(static_cast<size_t>(lengths[r]), '\0');
        for (long long off = 0; off < lengths[r];) {
          const int n = static_cast<int>(std::min<long long>(lengths[r] - off, 1 << 30));
          MPI_Recv(part.data() + off, n, MPI_CHAR, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          off += n;
        }
        all.push_back(std::move(part));
      }
    } else {
      for (long long off = 0; off < length;) {
        const int n = static_cast<int>(std::min<long long>(length - off, 1 << 30));
        MPI_Send(text.data() + off, n, MPI_CHAR, 0, 0, MPI_COMM_WORLD);
        off += n;
      }
    }
#endif
    return all;
  }
  long long SumOverRanks(long long value) const {
#ifdef RFEKIT_HAVE_MPI
    if (active_) {
      long long sum = 0;
      MPI_Allreduce(&value, &sum, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      return sum;
    }
#endif
    return value;
  }
  // After an error on one rank the others would wait for it forever: stop them all.
  [[noreturn]] void Abort(const std::string& message, int code) const {
    std::cerr << message << "\n";
#ifdef RFEKIT_HAVE_MPI
    MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
  }
  bool parallel() const { return active_ && ranks_ > 1; }

 private:
  bool active_ = false;
  int rank_ = 0, ranks_ = 1;
};

int RunMapBuild(const std::vector<std::string>& args, const MpiSession& mpi) {
  const CommandSpec command_line = MapBuildSpec();
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;
  const auto start = std::chrono::steady_clock::now();

  const io::LoadedModel file = LoadCommandModel(parsed);
  const crane::CraneDefinition& crane = *file.crane;
  study::MapGrid grid;
  for (const std::string& text : parsed.TextList("axis")) {
    auto [key, values] = ParseAssignment("axis", text);
    grid.axes.push_back(study::MakeMapAxis(key, values));
  }
  if (grid.axes.empty()) throw UsageError("at least one --axis KEY=V1,V2,... is needed");
  std::string error;
  if (!grid.IsValid(&error)) throw UsageError("--axis " + error);
  // Every axis value, applied alone, must make a valid model: the model file's own messages; its
  // plausibility warnings beyond the model's own are shown (errors with --strict).
  const std::vector<std::string> base_warnings = io::PlausibilityWarnings(file);
  for (const auto& a : grid.axes) {
    for (const double v : a.values) {
      const std::string text = io::WithModelValue(file.text, file.source, a.key, v);
      const io::LoadedModel edited = io::LoadModelFromString(
          text, file.source + " [--axis " + a.key + " = " + io::FormatDouble(v) + "]");
      if (parsed.Flag("strict")) io::RequirePlausible(edited);
      for (const std::string& w : io::PlausibilityWarnings(edited)) {
        const bool known = std::find(base_warnings.begin(), base_warnings.end(), w) != base_warnings.end();
        if (!known && mpi.rank() == 0) std::fprintf(stderr, "%s\n", w.c_str());
      }
    }
  }

  const crane::ModelOptions form = ParseForm(parsed, crane, /*allow_full=*/false);
  study::StudyOptions study;
  study.variant = ParseVariant(crane, parsed.Text("variant"));
  study.boom = form.form;
  study.modes = form.modes;
  study.full_elements = form.elements;
  if (parsed.Has("method")) study.method = parsed.Choice("method", optim::MinimizerNames());
  study.starts = parsed.Integer("starts", 1, 10000);
  study.seed = parsed.Unsigned("seed");
  if (parsed.Has("max-evaluations")) study.max_evaluations = parsed.Integer("max-evaluations", 1, 100000000);
  study.verify = parsed.Flag("verify");
  study.threads = 1;
  if (!study.IsValid(&error)) throw UsageError(error);
  study = study::ResolveStudyOptions(study::Study{file.crane.get(), std::nullopt}, study);
  // Before any work: no axis value may move the drive's nodes (a map interpolates nodal values).
  {
    const auto layout_of = [&](const crane::CraneDefinition& c) {
      const auto model = c.Build({study.boom, study.boom == crane::BoomForm::kModal ? study.modes : 0,
                                  study.full_elements, study.variant});
      const crane::DriveProblem p = c.Problem(*model);
      return study::DecisionLayoutOf(c.Kind(), study.variant, p.parameterisation, p.criteria);
    };
    const study::MapDecisionLayout base = layout_of(crane);
    for (const auto& a : grid.axes) {
      for (const double v : a.values) {
        const io::LoadedModel edited = io::LoadModelFromString(
            io::WithModelValue(file.text, file.source, a.key, v), file.source);
        std::string difference;
        if (!base.SameNodes(layout_of(*edited.crane), &difference)) {
          throw UsageError("--axis " + a.key + " = " + io::FormatDouble(v) +
                           " moves the drive's nodes (" + difference +
                           "): a map interpolates nodal values, so its axes must keep them (e.g. "
                           "not the lift's times)");
        }
      }
    }
  }
  study::MapBuildOptions build;
  build.threads = parsed.Integer("threads", 1, 1024);
  if (parsed.Has("max-nodes")) build.max_nodes = parsed.Integer("max-nodes", 0, 2000000000);
  const bool resume = parsed.Flag("resume");
  const bool quiet = parsed.Flag("quiet") || mpi.rank() != 0;

  nlohmann::json axes_json = nlohmann::json::array();
  for (const auto& a : grid.axes) axes_json.push_back({{"key", a.key}, {"values", a.values}});
  const nlohmann::json options_json = io::MapOptionsJson(study);
  const std::string model_hash = study::HashText(file.text);
  const std::string settings_hash =
      study::HashText(file.text + "\n" + axes_json.dump() + "\n" + options_json.dump() + "\n" + kVersion);
  const std::filesystem::path out = parsed.Text("out");
  if (out.extension() == ".json" || out.extension() == ".html" || out.filename().empty()) {
    // The summary and the report take the map's name with these extensions.
    throw UsageError("--out names the map file (e.g. map.h5), got '" + out.string() + "'");
  }
  CheckOutputFolder("out", out.has_parent_path() ? out.parent_path() : std::filesystem::path("."));
  const std::filesystem::path store = io::NodeStoreFolder(out);
  const std::int64_t node_count = grid.NodeCount();

  if (mpi.rank() == 0) {
    io::PrepareNodeStore(store, settings_hash,
                         {{"model", file.source}, {"model_hash", model_hash}, {"axes", axes_json},
                          {"options", options_json}, {"rfekit_version", kVersion}},
                         resume);
  }
  mpi.Barrier();

  // The nodes of this rank, those already in the store kept.
  std::map<std::int64_t, study::MapDecisionLayout> layouts;
  std::map<std::int64_t, study::MapNodeResult> stored = io::ReadNodeStore(store, settings_hash, node_count, &layouts);
  std::map<std::int64_t, study::MapNodeResult> mine;
  std::vector<std::int64_t> todo;
  for (const std::int64_t n : study::NodesOfRank(node_count, mpi.rank(), mpi.ranks())) {
    const auto it = stored.find(n);
    if (it == stored.end()) {
      todo.push_back(n);
    } else {
      mine[n] = it->second;
    }
  }
  const auto reused = static_cast<long long>(mine.size());
  std::optional<study::MapDecisionLayout> layout;
  const auto check_layout = [&](const study::MapDecisionLayout& l, std::int64_t node) {
    std::string difference;
    if (!layout) {
      layout = l;
    } else if (!layout->SameNodes(l, &difference)) {
      throw UsageError("the drive's nodes differ between grid points (" + difference + " at " +
                       io::MapPointLabel(grid, grid.Point(node)) +
                       "): a map interpolates nodal values, so its axes must not move the drive's "
                       "nodes (e.g. the lift's times)");
    }
  };
  for (const auto& [n, l] : layouts) {
    if (mine.count(n)) check_layout(l, n);
  }

  ProgressLine progress(quiet);
  progress.Message("rfekit map build: model " + file.source + " (" + std::string(crane.Kind()) +
                   " crane), " + std::to_string(node_count) + " nodes, variant " + study.variant +
                   ", " + study.method + ", " + std::to_string(study.max_evaluations) +
                   " evaluations per start, " + std::to_string(mpi.ranks()) + " rank(s) x " +
                   std::to_string(build.threads) + " thread(s)" +
                   (reused > 0 ? ", " + std::to_string(reused) + " nodes reused" : std::string()));
  std::int64_t finished = 0;
  const auto factory = [&](const std::vector<double>& point) {
    return io::LoadMapModelAt(file.text, file.source, grid, point).crane;
  };
  const std::int64_t computed = study::ComputeMapNodes(
      grid, factory, study, build, todo,
      [&](const study::MapNodeResult& r, const study::MapDecisionLayout& l) {
        check_layout(l, r.node);
        io::WriteNodeFile(store, settings_hash, r, l);
        mine[r.node] = r;
        ++finished;
        char line[200];
        std::snprintf(line, sizeof(line), "node %lld/%zu done (%s %.5g%s) in %.2f s",
                      static_cast<long long>(finished), todo.size(), l.objective_name.c_str(),
                      r.objective_optimal, r.feasible ? "" : ", infeasible", r.wall_seconds);
        progress.Update(line);
      });
  progress.Finish();

  const long long missing = mpi.SumOverRanks(static_cast<long long>(todo.size()) - computed);
  const long long computed_all = mpi.SumOverRanks(computed);
  const long long reused_all = mpi.SumOverRanks(reused);
  if (missing > 0) {
    if (mpi.rank() == 0) {
      std::printf("map: stopped after %lld computed node(s) (--max-nodes); %lld of %lld nodes are "
                  "in %s; run again with --resume to finish\n",
                  computed_all, static_cast<long long>(node_count) - missing,
                  static_cast<long long>(node_count), store.string().c_str());
    }
    return kExitSuccess;
  }

  // Gather every node on rank 0, which writes the map.
  nlohmann::json part = nlohmann::json::array();
  for (const auto& [n, r] : mine) part.push_back(io::NodeJson(r, *layout));
  const std::vector<std::string> parts = mpi.GatherToRoot(part.dump());
  if (mpi.rank() != 0) return kExitSuccess;
  io::MapContents contents;
  contents.grid = grid;
  contents.nodes.resize(static_cast<size_t>(node_count));
  std::vector<char> present(static_cast<size_t>(node_count), 0);
  for (const std::string& text : parts) {
    for (const auto& j : nlohmann::json::parse(text)) {
      study::MapDecisionLayout l;
      study::MapNodeResult r = io::NodeFromJson(j, &l);
      check_layout(l, r.node);
      present[static_cast<size_t>(r.node)] = 1;
      contents.nodes[static_cast<size_t>(r.node)] = std::move(r);
    }
  }
  for (std::int64_t n = 0; n < node_count; ++n) {
    if (!present[static_cast<size_t>(n)]) throw std::logic_error("map build: node " + std::to_string(n) + " was not gathered");
  }
  contents.layout = *layout;
  contents.verified = study.verify;
  const nlohmann::json provenance = io::Provenance();
  contents.rfekit_version = kVersion;
  contents.created = provenance["started_utc"].get<std::string>();
  contents.model_source = file.source;
  contents.model_text = file.text;
  contents.model_hash = model_hash;
  contents.options = options_json;
  contents.settings_hash = settings_hash;
  io::WriteMapFile(out, contents);
  std::error_code ignored;
  std::filesystem::remove_all(store, ignored);
  for (const auto& w : io::WriteMapReport(contents, out)) progress.Message("warning: " + w);

  int ok = 0, feasible = 0, verified_feasible = 0;
  double best = INFINITY, worst = -INFINITY;
  for (const auto& n : contents.nodes) {
    ok += n.ok;
    feasible += n.feasible;
    verified_feasible += n.verification_feasible;
    if (n.ok) {
      best = std::min(best, n.objective_optimal);
      worst = std::max(worst, n.objective_optimal);
    }
  }
  const double wall = SecondsSince(start);
  nlohmann::json summary;
  summary["rfekit_version"] = kVersion;
  summary["provenance"] = provenance;
  summary["model"] = file.source;
  summary["model_hash"] = model_hash;
  summary["map"] = out.string();
  summary["axes"] = axes_json;
  summary["options"] = options_json;
  summary["nodes"] = node_count;
  summary["computed"] = computed_all;
  summary["reused"] = reused_all;
  summary["ranks"] = mpi.ranks();
  summary["threads"] = build.threads;
  summary["ok"] = ok;
  summary["feasible"] = feasible;
  if (study.verify) summary["verification_feasible"] = verified_feasible;
  summary["report"] = io::MapReportPath(out).string();
  summary["wall_seconds"] = wall;
  std::filesystem::path summary_path = out;
  summary_path.replace_extension(".json");
  io::WriteJsonAtomically(summary_path, summary);

  const std::string& name = contents.layout.objective_name;
  std::printf("map: %lld nodes (%lld computed, %lld reused) on %d rank(s) x %d thread(s) in %.2f s\n",
              static_cast<long long>(node_count), computed_all, reused_all, mpi.ranks(),
              build.threads, wall);
  std::printf("%s* from %.5g to %.5g; %d of %lld feasible", name.c_str(), best, worst, feasible,
              static_cast<long long>(node_count));
  if (study.verify) std::printf(", %d satisfy the constraints on the full model", verified_feasible);
  std::printf("\nwritten %s (summary %s, report %s)\n", out.string().c_str(),
              summary_path.string().c_str(), io::MapReportPath(out).string().c_str());
  if (ok < node_count) {
    for (const auto& n : contents.nodes) {
      if (!n.ok) {
        std::fprintf(stderr, "node %lld (%s): %s\n", static_cast<long long>(n.node),
                     io::MapPointLabel(grid, grid.Point(n.node)).c_str(), n.message.c_str());
      }
    }
    throw RunError(std::to_string(node_count - ok) + " node(s) failed (listed above); the map was written with them marked (nodes/ok = 0)");
  }
  return kExitSuccess;
}

int RunMapQuery(const std::vector<std::string>& args) {
  const CommandSpec command_line = MapQuerySpec();
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;
  if (!parsed.model) throw UsageError("the map file (MAP.h5) is missing");
  const auto start = std::chrono::steady_clock::now();
  const io::MapContents map = io::ReadMapFile(*parsed.model);
  CheckOutputFolder("out", parsed.Text("out"));
  const study::MapGrid& grid = map.grid;

  std::map<std::string, double> at;
  for (const std::string& text : parsed.TextList("at")) {
    const auto [key, values] = ParseAssignment("at", text);
    if (values.size() != 1) throw UsageError("--at " + key + " takes one value, got " + std::to_string(values.size()));
    if (at.count(key)) throw UsageError("--at " + key + " is given twice");
    at[key] = values.front();
  }
  std::vector<double> point;
  try {
    point = io::MapPointOf(grid, at);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--at ") + e.what());
  }

  ProgressLine progress(parsed.Flag("quiet"));
  io::MapQueryOptions query_options;
  query_options.refine = parsed.Flag("refine");
  query_options.threads = parsed.Integer("threads", 1, 1024);
  query_options.progress = [&](const std::string& stage, int evaluations, double best) {
    char line[160];
    std::snprintf(line, sizeof(line), "refine, %s: %d evaluations, best merit %.5f", stage.c_str(),
                  evaluations, best);
    progress.Update(line);
  };
  io::MapQueryResult q;
  try {
    q = io::QueryMap(map, *parsed.model, point, query_options);
  } catch (const std::out_of_range& e) {
    throw UsageError(std::string("--at ") + e.what());
  } catch (const io::InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw RunError(e.what());
  }
  progress.Finish();
  const crane::CraneDefinition& crane = *q.model.crane;
  const std::filesystem::path out = parsed.Text("out");
  io::EnsureDirectory(out);
  io::WriteFileAtomically(out / "drive.csv", io::DriveCsvOf(q.parameterisation, q.decision,
                                                           crane.Kind(), q.options.variant));
  io::WriteFileAtomically(out / "trajectory.csv", io::TrajectoryCsv(q.interpolated.trajectory));
  if (q.refined) {
    io::WriteFileAtomically(out / "refined_drive.csv",
                            io::DriveCsvOf(q.refined->parameterisation, q.refined->optimal.decision,
                                           crane.Kind(), q.options.variant));
  }
  nlohmann::json summary = io::MapQuerySummaryJson(map, *parsed.model, q);
  summary["wall_seconds"] = SecondsSince(start);
  io::WriteJsonAtomically(out / "summary.json", summary);

  if (!parsed.Flag("quiet")) {
    const std::string& name = map.layout.objective_name;
    const crane::SimulationResult& r = q.interpolated.result;
    std::printf("%s of the interpolated drive at %s on %s: %.6g (%s)\n", name.c_str(),
                io::MapPointLabel(grid, point).c_str(), q.interpolated.model.c_str(), r.objective,
                r.feasible ? "feasible" : "INFEASIBLE");
    for (const auto& c : r.constraints) {
      std::printf("  %s = %.6g %s (limit %s %.6g: %s)\n", c.name.c_str(), c.value, c.unit.c_str(),
                  c.upper ? "<=" : ">=", c.limit, c.satisfied ? "satisfied" : "VIOLATED");
    }
    std::printf("surrounding node optima:\n");
    for (size_t k = 0; k < q.stencil.nodes.size(); ++k) {
      const study::MapNodeResult& n = map.nodes[static_cast<size_t>(q.stencil.nodes[k])];
      std::printf("  node %lld (%s), weight %.4g: %s* = %.6g%s\n", static_cast<long long>(n.node),
                  io::MapPointLabel(grid, grid.Point(n.node)).c_str(), q.stencil.weights[k],
                  name.c_str(), n.objective_optimal, n.feasible ? "" : " (infeasible)");
    }
    if (q.refined) {
      const crane::SimulationResult& rr = q.refined->optimal.result;
      const double difference = r.objective - rr.objective;
      std::printf("refined from the interpolated drive: %s %.6g (%s, %d evaluations); the "
                  "interpolated drive is %.4g (%.3g %%) above it\n",
                  name.c_str(), rr.objective, rr.feasible ? "feasible" : "INFEASIBLE",
                  q.refined->optimisation.total_evaluations, difference,
                  100.0 * difference / rr.objective);
    }
    std::printf("outputs in %s (drive.csv, summary.json)\n", out.string().c_str());
  }
  return ReportFailedChecks("map query", q.failed);
}

}  // namespace

CommandSpec MapBuildSpec() {
  std::string methods;
  for (const auto& m : optim::MinimizerNames()) methods += (methods.empty() ? "" : ", ") + m;
  CommandSpec spec{"map build", "[MODEL] --axis KEY=V1,V2,... [--axis ...] [options]", "rfekit map build examples/onshore.toml --axis load.mass=8000,10000,12000 "
                    "--axis deck.heave_amplitude=0.5,1 --boom rigid --out map.h5", {}};
  OptionSet& options = spec.options;
  options.TextList("axis", "a grid axis KEY=V1,V2,... (a numeric model-file key and its values, "
                           "increasing; repeat for more axes: the grid is their tensor product)")
      .Text("variant", "drive variant of the crane kind (default: the kind's first)", "")
      .Text("boom", "reduced model to optimise on: rigid or modal", "modal")
      .Integer("modes", "modal coordinates m (0 = rigid boom)", 3)
      .Text("method", "optimiser: " + methods + " (default: the crane kind's suggestion)")
      .Integer("starts", "multi-start runs K per node (start 1 = the model's drive)", 1)
      .Unsigned("seed", "seed of the multi-start points", 1)
      .Integer("max-evaluations", "evaluation budget per start (default: the crane kind's suggestion)")
      .Flag("verify", "replay every node's optimum on the full RFE model")
      .Integer("threads", "nodes computed at once (each optimisation single-threaded)", DefaultThreads())
      .Text("out", "the map file (HDF5); finished nodes are kept in OUT.nodes/ until it is written",
            "map.h5")
      .Flag("resume", "continue an interrupted build: keep the finished nodes in OUT.nodes/ "
                      "(refused when they were made with another model, axes or options)")
      .Integer("max-nodes", "compute at most this many nodes in this run (per process), then stop; "
                            "continue later with --resume")
      .Flag("quiet", "no progress output on stderr");
  return spec;
}

CommandSpec MapQuerySpec() {
  CommandSpec spec{"map query", "MAP.h5 --at KEY=V ... [options]", "rfekit map query map.h5 --at load.mass=9000 --at deck.heave_amplitude=0.75", {}};
  OptionSet& options = spec.options;
  options.TextList("at", "the query point KEY=V, once for every axis of the map")
      .Text("out", "output folder", "out/map-query")
      .Flag("refine", "also optimise afresh from the interpolated drive and report the difference")
      .Integer("threads", "worker threads of --refine", DefaultThreads())
      .Flag("quiet", "no progress output on stderr");
  return spec;
}

int RunMapCommand(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: rfekit map build [MODEL] --axis KEY=V1,V2,... [options]\n"
      "       rfekit map query MAP.h5 --at KEY=V ... [options]\n"
      "('rfekit map build --help', 'rfekit map query --help'; docs/map.md)";
  if (args.empty()) throw UsageError("a subcommand is needed: build or query\n" + usage);
  const std::string& sub = args.front();
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (sub == "--help" || sub == "-h") {
    std::cout << usage << "\n";
    return kExitSuccess;
  }
  if (sub == "query") return RunMapQuery(rest);
  if (sub != "build") throw UsageError("unknown subcommand '" + sub + "' (build or query)\n" + usage);
  const MpiSession mpi;
  if (!mpi.parallel()) return RunMapBuild(rest, mpi);
  // Under mpirun an error on one rank would leave the others waiting: report it and stop them.
  try {
    return RunMapBuild(rest, mpi);
  } catch (const io::InputError& e) {
    mpi.Abort(e.what(), kExitBadInput);
  } catch (const UsageError& e) {
    mpi.Abort("rfekit map build: error: " + std::string(e.what()), kExitBadInput);
  } catch (const std::exception& e) {
    mpi.Abort("rfekit map build: run failed: " + std::string(e.what()), kExitRunFailed);
  }
}

}  // namespace rfekit::cli
