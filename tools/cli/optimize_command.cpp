// rfekit optimize [MODEL] [options]: the study — optimise the drive on the reduced model, then
// replay the optimum on the full RFE model (docs/optimisation.md). With no MODEL it runs the study
// of the built-in default model: the README's main job.
#include <chrono>
#include <cmath>
#include <map>
#include <cstdio>

#include "optim/minimizer_registry.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/cli/progress.h"
#include "tools/io/drive_input.h"
#include "tools/io/input_error.h"
#include "tools/io/output.h"
#include "tools/io/study_outputs.h"
#include "tools/study/solve.h"

namespace rfekit::cli {

CommandSpec OptimizeSpec() {
  std::string methods;
  for (const auto& m : optim::MinimizerNames()) methods += (methods.empty() ? "" : ", ") + m;
  CommandSpec spec{"optimize", "[MODEL] [options]", "rfekit optimize examples/onshore.toml --variant acceleration", {}};
  OptionSet& options = spec.options;
  options.Text("variant", "drive variant of the crane kind (e.g. torque or acceleration; default: "
                          "the kind's first)", "")
      .Text("boom", "reduced model to optimise on: rigid or modal", "modal")
      .Integer("modes", "modal coordinates m (0 = rigid boom)", 3)
      .Text("method", "optimiser: " + methods +
                          " (default: the crane kind's suggestion: cobyla for the onshore crane, "
                          "slsqp for the A-frame)")
      .Integer("starts", "multi-start runs K (start 1 = the model's drive)", 1)
      .Unsigned("seed", "seed of the multi-start points", 1)
      .Integer("threads", "worker threads (results do not depend on it)", DefaultThreads())
      .Integer("max-evaluations",
               "evaluation budget per start (default: the crane kind's suggestion: 600 for the "
               "onshore crane, 1500 for the A-frame)")
      .Real("initial-step", "-", "initial step of the search as a fraction of each variable's range", 0.1)
      .Real("penalty-weight", "-", "weight w of the exterior quadratic penalty (docs/optimisation.md)", 100.0)
      .Integer("elements", "sdes of the RFE boom of every model (the full one verifies)")
      .Text("drive", "drive CSV to start from instead of the model's initial drive (on the "
                     "parameterisation's nodes, e.g. an earlier drive.csv)")
      .Flag("no-rigid", "skip the extra optimisation on the rigid boom (curve II)")
      .Real("verify-tolerance", "%",
            "largest relative difference of the objective between the reduced and the full "
            "model that passes the verification check (exit code 3 above it)", 5.0)
      .Integer("robust-phase", "optimise the worst case of the objective over K evenly spaced "
                               "start phases (0, 360/K, ... degrees) instead (docs/map.md)")
      .Text("phase-key", "the model-file key of the phase --robust-phase varies", "deck.heave_phase")
      .Integer("phase-grid", "phases the robust and the nominal drive are compared on", 36)
      .Text("out", "output folder", "out/optimize")
      .Flag("quiet", "no progress output on stderr");
  return spec;
}

int RunOptimizeCommand(const std::vector<std::string>& args) {
  const CommandSpec command_line = OptimizeSpec();
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;

  const io::LoadedModel file = LoadCommandModel(parsed);
  const crane::CraneDefinition& crane = *file.crane;
  const crane::ModelOptions form = ParseForm(parsed, crane, /*allow_full=*/false);
  study::StudyOptions study;
  study.variant = ParseVariant(crane, parsed.Text("variant"));
  study.boom = form.form;
  study.modes = form.modes;
  study.full_elements = form.elements;
  if (parsed.Has("method")) study.method = parsed.Choice("method", optim::MinimizerNames());
  study.starts = parsed.Integer("starts", 1, 10000);
  study.seed = parsed.Unsigned("seed");
  study.threads = parsed.Integer("threads", 1, 1024);
  if (parsed.Has("max-evaluations")) {
    study.max_evaluations = parsed.Integer("max-evaluations", 1, 100000000);
  }
  study.initial_step = parsed.Real("initial-step", 1e-9, 1.0);
  study.problem.penalty_weight = parsed.Real("penalty-weight", 1e-6, 1e12);
  study.optimise_rigid_too = !parsed.Flag("no-rigid");
  study.verify_tolerance = parsed.Real("verify-tolerance", 1e-9, 1e6) / 100.0;
  std::string error;
  if (!study.IsValid(&error)) throw UsageError(error);
  study::Study problem{file.crane.get(), std::nullopt};
  study = study::ResolveStudyOptions(problem, study);
  if (parsed.Has("robust-phase")) {
    if (parsed.Has("drive")) throw UsageError("--robust-phase starts from the model's drive: drop --drive");
    return RunRobustPhase(parsed, file, study);
  }
  std::string start_drive = "initial drive of the model";
  if (parsed.Has("drive")) {
    start_drive = parsed.Text("drive");
    const auto reduced = crane.Build({form.form, form.modes, form.elements, study.variant});
    const crane::DriveProblem p = crane.Problem(*reduced);
    const io::DriveCsv csv = io::ReadDriveCsv(start_drive, io::ChannelNames(p.parameterisation), crane.Kind(), study.variant);
    problem.start = io::DecisionFromCsv(csv, p.parameterisation);
    if (!problem.start) {
      throw io::InputError(csv.source, csv.header_line, 1, {},
                           "a drive on the nodes of the model's drive parameterisation (as "
                           "drive.csv of rfekit optimize)",
                           "other nodes");
    }
  }

  io::RunProvenance provenance{file.source, file.text, io::StudyOptionsJson(study, start_drive)};
  provenance.options["verify_tolerance"] = study.verify_tolerance;
  provenance.options["out"] = parsed.Text("out");
  CheckOutputFolder("out", parsed.Text("out"));
  const bool quiet = parsed.Flag("quiet");
  ProgressLine progress(quiet);
  // "optimising on modal-3: 120 of 600 evaluations, best merit 1.09121, about 4 s left": the
  // merit is the penalised objective the optimiser minimises (the objective itself once every
  // constraint holds; docs/optimisation.md).
  const int budget = study.max_evaluations * study.starts;
  // Each stage's start (with --threads >= 2 the study runs its stages at once and their
  // progress calls interleave; each line names its stage and estimates its own time left).
  std::map<std::string, std::chrono::steady_clock::time_point> stage_starts;
  study.progress = [&](const std::string& stage, int evaluations, double best) {
    const auto now = std::chrono::steady_clock::now();
    if (evaluations < 0) {  // a stage without evaluations: the replay on the full model
      progress.Update(stage + " ...", true);
      return;
    }
    const auto stage_start = stage_starts.try_emplace(stage, now).first->second;
    const double elapsed = std::chrono::duration<double>(now - stage_start).count();
    char eta[48] = "";
    if (evaluations > 0 && evaluations < budget && elapsed > 0.5) {
      std::snprintf(eta, sizeof(eta), ", at most %.0f s left",
                    elapsed / evaluations * (budget - evaluations));
    }
    char line[200];
    std::snprintf(line, sizeof(line), "%s: %d of at most %d evaluations, best merit %.6g%s",
                  stage.c_str(), evaluations, budget, best, eta);
    progress.Update(line);
  };
  progress.Message("rfekit optimize: model " + file.source + " (" + std::string(crane.Kind()) +
                   " crane), variant " + study.variant + ", " + study.method + ", " +
                   std::to_string(study.threads) + " thread(s)");
  study::StudySummary result;
  study::Solve(study, problem, &result);
  progress.Finish();
  const study::CaseResult& m = result.main;
  if (m.optimal.name.empty()) throw RunError(result.message);  // nothing to write

  const std::filesystem::path out = parsed.Text("out");
  for (const auto& w : io::WriteStudyOutputs(result, crane, provenance, out)) {
    progress.Message("warning: " + w);
  }
  if (!quiet) {
    const std::string& name = m.criteria.objective_name;
    // Four decimals, or three significant digits for what they would show as 0.0000 (a
    // residual sway of micrometres).
    const auto value = [](double v) {
      char text[32];
      std::snprintf(text, sizeof(text), std::abs(v) >= 1e-3 || v == 0.0 ? "%.4f" : "%.3g", v);
      return std::string(text);
    };
    std::printf("%s initial %s -> optimal %s on %s (%s, %d evaluations", name.c_str(),
                value(m.initial.result.objective).c_str(),
                value(m.optimal.result.objective).c_str(), m.optimal.model.c_str(),
                m.optimal.result.feasible ? "feasible" : "INFEASIBLE",
                m.optimisation.total_evaluations);
    if (!result.rigid_optimal.name.empty() && study.boom != crane::BoomForm::kRigid) {
      std::printf("; %d more on the rigid boom for curve II",
                  result.rigid_optimisation.total_evaluations);
    }
    std::printf(")\n");
    if (m.verification_skipped.empty()) {
      std::printf("replay on %s: %s %s, relative difference %.3f %%", m.verification.model.c_str(),
                  name.c_str(), value(m.verification.result.objective).c_str(),
                  100.0 * m.relative_difference);
      if (m.agreement_scale > std::abs(m.optimal.result.objective)) {
        // An optimum near zero: the check judges the difference against the reduction made.
        std::printf(" (%.3f %% of the reduction from the initial drive)", 100.0 * m.agreement);
      }
      std::printf(", constraints %s\n", m.verification.result.feasible ? "satisfied" : "VIOLATED");
    } else {
      std::printf("no replay on the full model: %s\n", m.verification_skipped.c_str());
    }
    std::printf("wall time %.2f s; outputs in %s (report.html, summary.json)\n", result.wall_seconds,
                out.string().c_str());
  }
  if (!result.ok) throw RunError(result.message);
  return ReportFailedChecks("optimize", result.failed_checks);
}

}  // namespace rfekit::cli
