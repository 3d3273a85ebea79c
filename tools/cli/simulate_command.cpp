// rfekit simulate [MODEL] [options] and rfekit verify MODEL --drive CSV: one simulation of a crane
// of any kind with a given drive (default: the model's initial drive), writing trajectory.csv and
// summary.json (docs/architecture.md).
#include <chrono>
#include <cmath>
#include <cstdio>

#include "crane/simulator.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/io/drive_input.h"
#include "tools/io/output.h"
#include "tools/io/study_outputs.h"
#include "tools/study/solve.h"

namespace rfekit::cli {
namespace {

crane::IntegratorKind ParseIntegrator(const ParsedCommandLine& parsed) {
  const std::string text = parsed.Choice("integrator", {"default", "rk4", "dopri5", "cvode"});
  if (text == "rk4") return crane::IntegratorKind::kRk4;
  if (text == "dopri5") return crane::IntegratorKind::kDormandPrince;
  if (text == "cvode") return crane::IntegratorKind::kCvode;
  return crane::IntegratorKind::kDefault;
}

int RunSimulation(const std::string& command, const std::vector<std::string>& args, bool verify) {
  const CommandSpec command_line = SimulateSpec(verify);
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;
  if (verify && !parsed.model) throw UsageError("MODEL is required");
  if (verify && !parsed.Has("drive")) throw UsageError("--drive CSV is required");
  crane::SimulationOptions simulation;
  simulation.integrator = ParseIntegrator(parsed);
  if (parsed.Has("dt")) simulation.dt = parsed.Real("dt", 1e-7, 0.1);
  std::string error;
  if (!simulation.IsValid(&error)) throw UsageError(error);

  const io::LoadedModel file = LoadCommandModel(parsed);
  const crane::CraneDefinition& crane = *file.crane;
  crane::ModelOptions form;
  if (verify) {
    form.form = crane::BoomForm::kFull;
    if (parsed.Has("elements")) form.elements = parsed.Integer("elements", 1, 100000);
  } else {
    form = ParseForm(parsed, crane, /*allow_full=*/true);
  }
  const std::filesystem::path drive_file = parsed.Has("drive") ? parsed.Text("drive") : "";
  form.variant = ParseVariant(crane, io::SimulationVariant(crane, parsed.Text("variant"), drive_file));

  CheckOutputFolder("out", parsed.Text("out"));
  const auto start = std::chrono::steady_clock::now();
  const auto model = crane.Build(form);
  const crane::DriveProblem problem = crane.Problem(*model);
  std::vector<std::string> drive_warnings;
  std::vector<optim::DriveFunction> drives =
      io::SimulationDrives(crane, problem, form.variant, drive_file, &drive_warnings);
  for (const auto& w : drive_warnings) std::fprintf(stderr, "%s\n", w.c_str());
  const std::string drive_source =
      parsed.Has("drive") ? parsed.Text("drive") : "initial drive of the model";
  // An RK4 step above the stability limit of the model's highest frequency is reported before
  // integrating (the simulator makes the same test).
  const bool explicit_rk4 = simulation.integrator == crane::IntegratorKind::kRk4 ||
                            (simulation.integrator == crane::IntegratorKind::kDefault &&
                             form.form != crane::BoomForm::kFull);
  const bool quiet = parsed.Flag("quiet");
  const double dt = simulation.dt > 0.0 ? simulation.dt : model->DefaultStep();
  if (explicit_rk4 && !quiet && model->HighestFrequency() * dt > crane::kRk4StabilityLimit) {
    std::fprintf(stderr,
                 "warning: RK4 step %g s is above the stability limit %.5g s of the model's "
                 "highest frequency %.6g rad/s; expect divergence (use --integrator cvode or a "
                 "smaller --dt)\n",
                 dt, crane::kRk4StabilityLimit / model->HighestFrequency(), model->HighestFrequency());
  }
  const study::StudyRun run =
      study::SimulateDrives(*model, problem.criteria, std::move(drives), simulation, command, true);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  io::RunProvenance provenance{file.source, file.text,
                               {{"boom", crane::ToString(form.form)},
                                {"modes", model->Modes()},
                                {"variant", form.variant},
                                {"elements", model->Elements()},
                                {"integrator", parsed.Text("integrator")},
                                {"dt", dt}}};
  nlohmann::json summary =
      io::SimulationSummaryJson(run, *model, command, drive_source, provenance, wall);
  // verify: the replay must satisfy the constraints (exit code 3 otherwise).
  std::vector<study::FailedCheck> failed;
  if (verify && run.result.ok) {
    failed = study::CheckReplay(run.result.constraints, model->Name());
    summary["result_checks"] = io::FailedChecksJson(failed, std::nan(""));
  }

  // A failed run writes nothing: earlier results in --out stay intact.
  if (!run.result.ok) {
    throw RunError("simulation failed: " + run.result.integration.message +
                   (drive_warnings.empty()
                        ? std::string()
                        : "\n  likely cause: the drive leaves its channel's bounds (the warning "
                          "above): is it in the channel's unit?"));
  }
  const std::filesystem::path out = parsed.Text("out");
  for (const auto& w :
       io::WriteSimulationOutputs(run, crane, problem, summary, provenance, failed, out)) {
    if (!quiet) std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  if (!quiet) {
    for (const auto& w : run.result.warnings) {
      if (w.find("stability limit") == std::string::npos) std::fprintf(stderr, "warning: %s\n", w.c_str());
    }
    std::printf("%s (%s, %d dof): %s\nwrote %s\n", model->Name().c_str(),
                run.result.integrator.c_str(), run.result.dof, run.result.BriefReport().c_str(),
                (out / "summary.json").string().c_str());
  }
  return ReportFailedChecks(command, failed);
}

}  // namespace

CommandSpec SimulateSpec(bool verify) {
  CommandSpec spec{verify ? "verify" : "simulate",
                   verify ? "MODEL --drive CSV [options]" : "[MODEL] [options]",
                   verify ? "rfekit verify examples/onshore.toml --drive out/optimize/drive.csv"
                          : "rfekit simulate examples/onshore.toml --boom full --variant acceleration",
                   {}};
  OptionSet& options = spec.options;
  if (!verify) {
    options.Text("boom", "boom model: rigid, modal or full", "modal")
        .Integer("modes", "modal coordinates m (--boom modal; 0 = rigid)", 3);
  }
  options.Text("variant", "drive variant of the crane kind (e.g. torque or acceleration; "
                          "default: the --drive file's, else the kind's first)", "")
      .Text("drive", verify ? "drive CSV (required): t and one column per drive channel, in the "
                              "channels' units (written by rfekit optimize as drive.csv)"
                            : "drive CSV (t and one column per drive channel); default: the "
                              "model's initial drive")
      .Integer("elements", "sdes of the RFE boom (overrides the model's)")
      .Real("dt", "s", "RK4 step (default: the model's integration.dt)")
      .Text("integrator", "default (RK4 for reduced, CVODE for full), rk4, dopri5 or cvode", "default")
      .Text("out", "output folder", "out/" + spec.command)
      .Flag("quiet", "no summary line on stdout");
  return spec;
}

int RunSimulateCommand(const std::vector<std::string>& args) {
  return RunSimulation("simulate", args, false);
}

int RunVerifyCommand(const std::vector<std::string>& args) {
  return RunSimulation("verify", args, true);
}

}  // namespace rfekit::cli
