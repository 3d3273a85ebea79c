// rfekit optimize --robust-phase K: a drive robust to the wave's phase at the start of the lift
// (docs/map.md, "Robust drives").
#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>

#include "rfekit/version.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/cli/progress.h"
#include "tools/io/model_edit.h"
#include "tools/io/output.h"
#include "tools/io/plot.h"
#include "tools/io/study_outputs.h"
#include "tools/study/checks.h"
#include "tools/study/robust_phase.h"

namespace rfekit::cli {
namespace {

nlohmann::json RunsJson(const std::vector<study::PhaseRun>& runs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : runs) {
    a.push_back({{"phase_degrees", r.phase}, {"objective", r.ok ? nlohmann::json(r.objective) : nlohmann::json()},
                 {"feasible", r.feasible}});
  }
  return a;
}

struct Spread {
  double worst = -INFINITY, mean = 0.0, best = INFINITY;
  int feasible = 0, failed = 0;
};

Spread SpreadOf(const std::vector<study::PhaseRun>& runs) {
  Spread s;
  int n = 0;
  for (const auto& r : runs) {
    if (!r.ok) {
      ++s.failed;
      continue;
    }
    s.worst = std::max(s.worst, r.objective);
    s.best = std::min(s.best, r.objective);
    s.mean += r.objective;
    s.feasible += r.feasible;
    ++n;
  }
  s.mean = n > 0 ? s.mean / n : NAN;
  return s;
}

}  // namespace

int RunRobustPhase(const ParsedCommandLine& parsed, const io::LoadedModel& file,
                   const study::StudyOptions& options) {
  study::RobustPhaseOptions robust;
  robust.phases = parsed.Integer("robust-phase", 2, 360);
  robust.distribution_phases = parsed.Integer("phase-grid", 2, 3600);
  const std::string key = parsed.Text("phase-key");
  CheckOutputFolder("out", parsed.Text("out"));
  std::string error;
  if (!robust.IsValid(&error)) throw UsageError(error);
  // Every phase the runs will use makes a valid model (the model file's messages otherwise).
  const auto factory = [&](double phase) {
    const std::string text = io::WithModelValue(file.text, file.source, key, phase);
    return io::LoadModelFromString(text, file.source + " [" + key + " = " + io::FormatDouble(phase) + "]").crane;
  };
  factory(0.0);
  const bool quiet = parsed.Flag("quiet");
  ProgressLine progress(quiet);
  study::StudyOptions study = options;
  study.progress = [&](const std::string& stage, int evaluations, double best) {
    if (evaluations < 0) {  // a stage without evaluations: the replay on the full model
      progress.Update(stage + " ...", true);
      return;
    }
    char line[160];
    std::snprintf(line, sizeof(line), "%s: %d evaluations, best merit %.5f", stage.c_str(), evaluations, best);
    progress.Update(line);
  };
  progress.Message("rfekit optimize --robust-phase " + std::to_string(robust.phases) + ": model " +
                   file.source + ", " + key + " over " + std::to_string(robust.phases) +
                   " phases, variant " + study.variant + ", " + study.method);
  const study::RobustPhaseResult r = study::SolveRobustPhase(*file.crane, factory, study, robust);
  progress.Finish();
  if (!r.ok) throw RunError(r.message);

  const std::filesystem::path out = parsed.Text("out");
  io::EnsureDirectory(out);
  const std::string kind(file.crane->Kind());
  io::WriteFileAtomically(out / "drive.csv", io::DriveCsvOf(r.parameterisation, r.robust_decision, kind, r.variant));
  io::WriteFileAtomically(out / "nominal_drive.csv",
                          io::DriveCsvOf(r.parameterisation, r.nominal.optimal.decision, kind, r.variant));
  std::ostringstream csv;
  csv << "phase_degrees,robust_objective,robust_feasible,nominal_objective,nominal_feasible\n";
  for (size_t k = 0; k < r.robust_grid.size(); ++k) {
    csv << io::FormatDouble(r.robust_grid[k].phase) << "," << io::FormatDouble(r.robust_grid[k].objective)
        << "," << r.robust_grid[k].feasible << "," << io::FormatDouble(r.nominal_grid[k].objective) << ","
        << r.nominal_grid[k].feasible << "\n";
  }
  io::WriteFileAtomically(out / "phases.csv", csv.str());
  const std::string& name = r.criteria.objective_name;
  io::PlotSpec plot;
  plot.title = name + " over the start phase (" + key + ")";
  plot.x_label = key + " [deg]";
  plot.y_label = name;
  io::PlotSeries a{"robust drive (worst case over " + std::to_string(robust.phases) + " phases)", {}, {}, "linespoints lw 2 pt 7"};
  io::PlotSeries b{"nominal optimum (the model's phase)", {}, {}, "linespoints lw 2 pt 5"};
  for (size_t k = 0; k < r.robust_grid.size(); ++k) {
    a.x.push_back(r.robust_grid[k].phase);
    a.y.push_back(r.robust_grid[k].objective);
    b.x.push_back(r.nominal_grid[k].phase);
    b.y.push_back(r.nominal_grid[k].objective);
  }
  plot.series = {a, b};
  std::string plot_error;
  if (!io::RenderPlot(plot, out / "phases.png", &plot_error)) progress.Message("warning: " + plot_error);

  const Spread rs = SpreadOf(r.robust_grid), ns = SpreadOf(r.nominal_grid);
  nlohmann::json summary;
  summary["rfekit_version"] = kVersion;
  summary["provenance"] = io::Provenance();
  summary["model"] = file.source;
  summary["kind"] = kind;
  summary["variant"] = r.variant;
  summary["phase_key"] = key;
  summary["options"] = {{"boom", crane::ToString(study.boom)}, {"modes", study.boom == crane::BoomForm::kModal ? study.modes : 0},
                        {"method", study.method}, {"max_evaluations", study.max_evaluations},
                        {"starts", study.starts}, {"seed", study.seed}, {"robust_phase", robust.phases},
                        {"phase_grid", robust.distribution_phases}};
  summary["objective_name"] = name;
  summary["nominal"] = {{"objective", r.nominal.optimal.result.objective},
                        {"feasible", r.nominal.optimal.result.feasible},
                        {"evaluations", r.nominal.optimisation.total_evaluations}};
  summary["robust"] = {{"worst_objective", r.robust_worst},
                       {"feasible_at_every_design_phase", r.robust_feasible},
                       {"evaluations", r.optimisation.total_evaluations},
                       {"design_phases", RunsJson(r.robust_design)}};
  const auto spread = [](const Spread& s, int n) {
    return nlohmann::json{{"worst", s.worst}, {"mean", s.mean}, {"best", s.best}, {"feasible", s.feasible},
                          {"failed", s.failed}, {"phases", n}};
  };
  summary["distribution"] = {{"robust", spread(rs, static_cast<int>(r.robust_grid.size()))},
                             {"nominal", spread(ns, static_cast<int>(r.nominal_grid.size()))},
                             {"robust_runs", RunsJson(r.robust_grid)},
                             {"nominal_runs", RunsJson(r.nominal_grid)}};
  // The check a user relies on (exit code 3, as `rfekit optimize`): the robust drive satisfies
  // every constraint at every design phase.
  std::vector<study::FailedCheck> failed;
  if (!r.robust_feasible) {
    std::string phases;
    for (const auto& d : r.robust_design) {
      if (!d.feasible) phases += (phases.empty() ? "" : ", ") + io::FormatDouble(d.phase) + " deg";
    }
    std::string cause;
    for (const auto& bound : study::ActiveDriveBounds(r.parameterisation, r.robust_decision)) {
      cause += (cause.empty() ? "" : "; ") + bound;
    }
    cause += std::string(cause.empty() ? "" : "; ") +
             "a worst case over several phases may need another method (--method slsqp) or a "
             "larger --max-evaluations";
    failed.push_back({"robust_feasible",
                      "the robust drive violates a constraint at the design phase(s) " + phases, cause});
  }
  // As `rfekit optimize`: {passed, failed: [{check, message, cause}]}.
  summary["result_checks"] = io::FailedChecksJson(failed, std::numeric_limits<double>::quiet_NaN());
  summary["wall_seconds"] = r.wall_seconds;
  io::WriteJsonAtomically(out / "summary.json", summary);
  if (!quiet) {
    std::printf("nominal optimum: %s %.4f at the model's phase (%s, %d evaluations)\n", name.c_str(),
                r.nominal.optimal.result.objective,
                r.nominal.optimal.result.feasible ? "feasible" : "INFEASIBLE",
                r.nominal.optimisation.total_evaluations);
    std::printf("robust drive: worst %s over %d design phases %.4f (%s, %d evaluations)\n", name.c_str(),
                robust.phases, r.robust_worst,
                r.robust_feasible ? "feasible at every one" : "INFEASIBLE at some",
                r.optimisation.total_evaluations);
    std::printf("over %zu phases: robust worst %.4f mean %.4f best %.4f (%d feasible); nominal worst "
                "%.4f mean %.4f best %.4f (%d feasible)\n",
                r.robust_grid.size(), rs.worst, rs.mean, rs.best, rs.feasible, ns.worst, ns.mean,
                ns.best, ns.feasible);
    std::printf("outputs in %s (drive.csv, nominal_drive.csv, phases.csv, phases.png, summary.json)\n",
                out.string().c_str());
  }
  return ReportFailedChecks("optimize", failed);
}

}  // namespace rfekit::cli
