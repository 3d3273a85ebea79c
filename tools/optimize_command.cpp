// rfekit optimize [MODEL] [options]: the study — optimise the drive on the reduced model, then
// replay the optimum on the full RFE model (DESIGN.md 7). With no MODEL it runs the built-in
// onshore study: the README's main job.
#include <cmath>
#include <cstdio>
#include <thread>

#include "tools/cli.h"
#include "tools/input_error.h"
#include "tools/command_line.h"
#include "tools/model_file.h"
#include "tools/onshore_study.h"
#include "tools/output.h"
#include "tools/progress.h"
#include "tools/study_outputs.h"

namespace rfekit::tools {

int DefaultThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

int RunOptimizeCommand(const std::vector<std::string>& args) {
  po::options_description options;
  options.add_options()
      ("variant", po::value<std::string>()->default_value("torque"),
       "drive variant: torque (drum torque) or acceleration (drum acceleration)")
      ("boom", po::value<std::string>()->default_value("modal"),
       "reduced model to optimise on: rigid or modal")
      ("modes", po::value<int>()->default_value(3), "modal coordinates m (0 = rigid boom)")
      ("method", po::value<std::string>()->default_value("cobyla"),
       "optimiser: hooke-jeeves, cobyla, auglag-bobyqa, auglag-sbplx, sbplx, nelder-mead, bobyqa")
      ("starts", po::value<int>()->default_value(1), "multi-start runs K (start 1 = the model's drive)")
      ("seed", po::value<std::uint64_t>()->default_value(1), "seed of the multi-start points")
      ("threads", po::value<int>()->default_value(DefaultThreads()),
       "worker threads (results do not depend on it)")
      ("max-evaluations", po::value<int>()->default_value(600), "evaluation budget per start")
      ("initial-step", po::value<double>()->default_value(0.1),
       "initial step of the search as a fraction of each variable's range")
      ("penalty-weight", po::value<double>()->default_value(100.0),
       "weight w of the exterior quadratic penalty (MODELS.md 7.2)")
      ("elements", po::value<int>(), "sdes of the full RFE model used for the verification")
      ("no-rigid", po::bool_switch(), "skip the extra optimisation on the rigid boom (curve II)")
      ("out", po::value<std::string>()->default_value("out/optimize"), "output folder")
      ("quiet", po::bool_switch(), "no progress output on stderr");
  const auto parsed = ParseCommandLine("optimize", "[MODEL] [options]", options, args);
  if (parsed.help_printed) return kExitSuccess;
  const auto& vm = parsed.options;

  StudyOptions study;
  study.variant = ParseVariant(vm["variant"].as<std::string>());
  const std::string boom = vm["boom"].as<std::string>();
  const int modes = vm["modes"].as<int>();
  if (boom == "rigid") {
    study.boom = crane::BoomForm::kRigid;
    if (!vm["modes"].defaulted() && modes != 0) {
      throw UsageError("--boom rigid contradicts --modes " + std::to_string(modes));
    }
  } else if (boom == "modal") {
    RequireRange("modes", modes, 0, 1000);
    study.boom = modes == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    study.modes = modes;
  } else {
    throw UsageError("--boom must be rigid or modal (the full model is used for the verification), got '" +
                     boom + "'");
  }
  study.method = vm["method"].as<std::string>();
  study.starts = vm["starts"].as<int>();
  RequireRange("starts", study.starts, 1, 10000);
  study.seed = vm["seed"].as<std::uint64_t>();
  study.threads = vm["threads"].as<int>();
  RequireRange("threads", study.threads, 1, 1024);
  study.max_evaluations = vm["max-evaluations"].as<int>();
  RequireRange("max-evaluations", study.max_evaluations, 1, 1e8);
  study.initial_step = vm["initial-step"].as<double>();
  study.problem.penalty_weight = vm["penalty-weight"].as<double>();
  RequireRange("penalty-weight", study.problem.penalty_weight, 1e-6, 1e12);
  if (vm.count("elements")) {
    study.full_elements = vm["elements"].as<int>();
    RequireRange("elements", study.full_elements, 1, 100000);
  }
  study.optimise_rigid_too = !vm["no-rigid"].as<bool>();
  std::string error;
  if (!study.IsValid(&error)) throw UsageError(error);

  StudyProvenance provenance;
  crane::OnshoreCraneParams params;
  if (parsed.model) {
    params = LoadOnshoreModel(*parsed.model);
    provenance.model = *parsed.model;
    provenance.model_text = ReadInputFile(*parsed.model);
  } else {
    params = LoadBuiltinOnshoreModel();
    provenance.model = std::string(kBuiltinSourceName);
    provenance.model_text = kBuiltinModelToml;
  }
  provenance.options = {{"variant", vm["variant"].as<std::string>()},
                        {"boom", crane::ToString(study.boom)},
                        {"modes", study.boom == crane::BoomForm::kModal ? study.modes : 0},
                        {"method", study.method},
                        {"starts", study.starts},
                        {"seed", study.seed},
                        {"threads", study.threads},
                        {"max_evaluations", study.max_evaluations},
                        {"initial_step", study.initial_step},
                        {"penalty_weight", study.problem.penalty_weight},
                        {"elements", study.full_elements},
                        {"optimise_rigid_too", study.optimise_rigid_too},
                        {"out", vm["out"].as<std::string>()}};

  const bool quiet = vm["quiet"].as<bool>();
  ProgressLine progress(quiet);
  study.progress = [&](const std::string& stage, int evaluations, double best) {
    char line[160];
    std::snprintf(line, sizeof(line), "%s: %d evaluations, best merit %.5f", stage.c_str(),
                  evaluations, best);
    progress.Update(line);
  };
  progress.Message("rfekit optimize: model " + provenance.model + ", variant " +
                   vm["variant"].as<std::string>() + ", " + study.method + ", " +
                   std::to_string(study.threads) + " thread(s)");
  const StudyResult result = RunOnshoreStudy(params, study);
  progress.Finish();

  const std::filesystem::path out = vm["out"].as<std::string>();
  for (const auto& w : WriteStudyOutputs(result, params, provenance, out)) {
    progress.Message("warning: " + w);
  }
  if (!quiet) {
    std::printf("Omega initial %.4f -> optimal %.4f on %s (%s, %d evaluations)\n",
                result.initial.result.objective, result.optimal.result.objective,
                result.optimal.model.c_str(), result.optimal.result.feasible ? "feasible" : "INFEASIBLE",
                result.optimisation.total_evaluations);
    std::printf("replay on %s: Omega %.4f, relative difference %.3f %%, constraints %s\n",
                result.verification.model.c_str(), result.verification.result.objective,
                100.0 * result.relative_difference,
                result.verification.result.feasible ? "satisfied" : "VIOLATED");
    std::printf("wall time %.2f s; outputs in %s (report.html, summary.json)\n", result.wall_seconds,
                out.string().c_str());
  }
  if (!result.verification.result.ok) {
    throw RunError("the replay on the full model failed: " +
                   result.verification.result.integration.message);
  }
  return kExitSuccess;
}

}  // namespace rfekit::tools
