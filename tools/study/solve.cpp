#include "tools/study/solve.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "optim/minimizer_registry.h"
#include "optim/thread_pool.h"

namespace rfekit::study {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

optim::MultiStartSummary Optimise(const optim::Problem& problem, const Eigen::VectorXd& x0,
                                  const StudyOptions& options, const std::string& stage) {
  optim::MinimizerOptions minimizer_options;
  minimizer_options.max_evaluations = options.max_evaluations;
  minimizer_options.step_tolerance = options.step_tolerance;
  minimizer_options.initial_step_fraction = options.initial_step;
  minimizer_options.threads = options.starts == 1 ? options.threads : 1;
  const auto minimizer = optim::MakeMinimizer(options.method, minimizer_options);
  optim::ProgressCallback progress;
  if (options.progress) {
    progress = [&](const optim::Progress& p) {
      options.progress(stage + (options.starts > 1 ? " start " + std::to_string(p.start_index + 1) +
                                                         "/" + std::to_string(options.starts)
                                                   : std::string()),
                       p.evaluations, p.best_merit);
    };
  }
  optim::MultiStartSummary summary;
  if (options.starts == 1) {
    // One run; Hooke-Jeeves may poll in parallel (its result does not depend on the threads).
    optim::RunControl control;
    control.allow_threads = true;
    control.progress = progress;
    optim::Summary run;
    const auto start = std::chrono::steady_clock::now();
    minimizer->Minimize(problem, x0, control, &run);
    summary.start_points = {problem.Project(x0)};
    summary.runs = {run};
    summary.best_start = 0;
    summary.best = run;
    summary.total_evaluations = run.evaluations;
    summary.wall_time = SecondsSince(start);
  } else {
    optim::MultiStartOptions multi;
    multi.starts = options.starts;
    multi.seed = options.seed;
    multi.threads = options.threads;
    optim::MultiStart(problem, *minimizer, x0, multi, &summary, progress);
  }
  return summary;
}

namespace {

StudyRun SimulateDecision(const CraneProblem& problem, const crane::CraneModel& model,
                          const Eigen::VectorXd& decision, const crane::SimulationOptions& options,
                          const std::string& name, bool record) {
  StudyRun run = SimulateDrives(model, problem.Criteria(), problem.DrivesOf(decision), options,
                                name, record);
  run.decision = decision;
  return run;
}

}  // namespace

bool StudyOptions::IsValid(std::string* error) const {
  std::string e;
  if (boom == crane::BoomForm::kFull) {
    e = "boom must be rigid or modal for the optimisation (the full model verifies)";
  } else if (boom == crane::BoomForm::kModal && modes < 1) {
    e = "modes must be >= 1 for a modal boom (0 is the rigid boom), got " + std::to_string(modes);
  } else if (starts < 1) {
    e = "starts must be >= 1, got " + std::to_string(starts);
  } else if (threads < 1) {
    e = "threads must be >= 1, got " + std::to_string(threads);
  } else if (max_evaluations < 0) {
    e = "max_evaluations must be >= 1 (0: the crane's suggestion), got " +
        std::to_string(max_evaluations);
  } else if (!(step_tolerance > 0.0 && step_tolerance < 1.0)) {
    e = "step_tolerance must be in (0, 1), got " + std::to_string(step_tolerance);
  } else if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    e = "initial_step must be in (0, 1], got " + std::to_string(initial_step);
  } else if (full_elements < 0) {
    e = "full_elements must be >= 0 (0 = the model file's), got " + std::to_string(full_elements);
  } else if (!(verify_tolerance > 0.0 && std::isfinite(verify_tolerance))) {
    e = "verify_tolerance must be > 0, got " + std::to_string(verify_tolerance);
  } else if (!(problem.penalty_weight > 0.0)) {
    e = "penalty_weight must be > 0, got " + std::to_string(problem.penalty_weight);
  } else {
    const auto names = optim::MinimizerNames();
    bool known = method.empty();  // the crane's suggestion
    for (const auto& n : names) known = known || n == method;
    if (!known) {
      e = "method '" + method + "' is not known; valid methods:";
      for (const auto& n : names) e += " " + n;
    }
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

crane::SimulationOptions FullModelSimulation(const crane::SimulationOptions& reduced) {
  crane::SimulationOptions full = reduced;
  full.integrator = crane::IntegratorKind::kDefault;  // CVODE BDF for the stiff full model
  return full;
}

StudyRun SimulateDrives(const crane::CraneModel& model, const crane::Criteria& criteria,
                        std::vector<optim::DriveFunction> drives,
                        const crane::SimulationOptions& options, std::string name, bool record) {
  StudyRun run;
  run.name = std::move(name);
  run.model = model.Name();
  run.drives = std::move(drives);
  run.trajectory = crane::Trajectory(model.Outputs());
  crane::TrajectoryRecorder recorder(&run.trajectory);
  crane::Simulator simulator(model, criteria);
  simulator.Run(run.drives, options, record ? &recorder : nullptr, &run.result);
  return run;
}

namespace {

crane::ModelOptions ReducedModelOptions(const StudyOptions& options, const std::string& variant) {
  crane::ModelOptions o;
  o.form = options.boom;
  o.modes = options.boom == crane::BoomForm::kModal ? options.modes : 0;
  o.variant = variant;
  o.elements = options.full_elements;
  return o;
}

}  // namespace

StudyOptions ResolveStudyOptions(const Study& study, const StudyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (study.crane == nullptr) throw std::invalid_argument("Study: no crane definition");
  StudyOptions r = options;
  if (!study.crane->HasForm(crane::BoomForm::kFull)) r.verify = false;
  if (r.method.empty() || r.max_evaluations == 0) {
    const crane::CraneDefinition& definition = *study.crane;
    const std::unique_ptr<crane::CraneModel> model =
        definition.Build(ReducedModelOptions(options, definition.ResolveVariant(options.variant)));
    const crane::DriveProblem problem = definition.Problem(*model);
    if (r.method.empty()) r.method = problem.method.empty() ? "cobyla" : problem.method;
    if (r.max_evaluations == 0) {
      r.max_evaluations = problem.max_evaluations > 0 ? problem.max_evaluations : 600;
    }
    if (!r.IsValid(&error)) throw std::invalid_argument("the crane's suggestion: " + error);
  }
  return r;
}

CaseResult RunCase(const Study& study, const StudyOptions& requested, bool record) {
  const StudyOptions options = ResolveStudyOptions(study, requested);
  const crane::CraneDefinition& definition = *study.crane;
  const auto case_start = std::chrono::steady_clock::now();
  CaseResult r;
  r.variant = definition.ResolveVariant(options.variant);

  const crane::ModelOptions reduced_options = ReducedModelOptions(options, r.variant);
  const std::unique_ptr<crane::CraneModel> reduced = definition.Build(reduced_options);
  crane::DriveProblem drive_problem = definition.Problem(*reduced);
  if (study.start) {
    if (study.start->size() != drive_problem.initial_decision.size()) {
      throw std::invalid_argument("the start drive has " + std::to_string(study.start->size()) +
                                  " nodal values, the drive parameterisation " +
                                  std::to_string(drive_problem.initial_decision.size()));
    }
    drive_problem.initial_decision = *study.start;
  }
  ProblemOptions problem_options = options.problem;
  problem_options.simulation.stop = options.stop;
  const CraneProblem problem(*reduced, std::move(drive_problem), problem_options);
  r.parameterisation = problem.Parameterisation();
  r.criteria = problem.Criteria();
  for (const auto& v : problem.Problem().variables) r.variable_names.push_back(v.name);
  r.reduced_dof = reduced->Dof();
  const Eigen::VectorXd omega = reduced->RetainedModeFrequencies();
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    r.reduced_frequencies_hz.push_back(omega[i] / (2.0 * std::numbers::pi));
  }
  const std::string reduced_name = reduced->Name();
  const crane::SimulationOptions& sim = problem_options.simulation;
  const auto stopped = [&](const StudyRun& run) {
    if (!run.result.stopped) return false;
    r.stopped = true;
    r.message = "stopped";
    r.wall_seconds = SecondsSince(case_start);
    return true;
  };

  const Eigen::VectorXd x0 = problem.InitialPoint();
  r.initial = SimulateDecision(problem, *reduced, problem.FullDecision(x0), sim, "initial", record);
  if (stopped(r.initial)) return r;
  if (!r.initial.result.ok) {
    r.message = "the initial drive diverged on the " + reduced_name + " model: " +
                r.initial.result.integration.message;
    return r;
  }

  const auto optimise_start = std::chrono::steady_clock::now();
  try {
    r.optimisation = Optimise(problem.Problem(), x0, options, "optimising on " + reduced_name);
  } catch (const StoppedError&) {
    r.stopped = true;
    r.message = "stopped";
    r.wall_seconds = SecondsSince(case_start);
    return r;
  }
  if (!r.optimisation.best.has_solution) {
    r.message = "the optimisation found no simulable drive: " + r.optimisation.best.message;
    return r;
  }
  const Eigen::VectorXd optimum = problem.FullDecision(r.optimisation.best.best_x);
  r.optimal = SimulateDecision(problem, *reduced, optimum, sim, "optimal", record);
  if (stopped(r.optimal)) return r;
  r.optimise_seconds = SecondsSince(optimise_start);

  r.relative_difference = std::numeric_limits<double>::quiet_NaN();
  r.agreement = r.agreement_scale = std::numeric_limits<double>::quiet_NaN();
  if (!options.verify) {
    r.verification_skipped =
        definition.HasForm(crane::BoomForm::kFull)
            ? "not asked for"
            : "the " + std::string(definition.Kind()) + " crane has no full RFE model yet";
  }
  if (options.verify) {
    // The two-model approach: replay the optimum on the full RFE model.
    const auto verify_start = std::chrono::steady_clock::now();
    crane::ModelOptions full_options = reduced_options;
    full_options.form = crane::BoomForm::kFull;
    const std::unique_ptr<crane::CraneModel> full = definition.Build(full_options);
    r.full_dof = full->Dof();
    r.full_elements = full->Elements();
    if (options.progress) {
      options.progress("replaying the optimum on " + full->Name() + " (" +
                           std::to_string(full->Dof()) + " dof)",
                       -1, std::numeric_limits<double>::quiet_NaN());
    }
    r.verification = SimulateDecision(problem, *full, optimum, FullModelSimulation(sim),
                                      "verification", record);
    r.verify_seconds = SecondsSince(verify_start);
    if (stopped(r.verification)) return r;
    if (r.verification.result.ok && r.optimal.result.ok) {
      const double difference =
          std::abs(r.verification.result.objective - r.optimal.result.objective);
      r.relative_difference = difference / r.optimal.result.objective;
      r.agreement_scale =
          std::max(std::abs(r.optimal.result.objective),
                   std::abs(r.initial.result.objective - r.optimal.result.objective));
      r.agreement = difference / r.agreement_scale;
    }
    if (!r.verification.result.ok) {
      r.message = "the replay on the full model failed: " +
                  r.verification.result.integration.message;
      r.wall_seconds = SecondsSince(case_start);
      return r;
    }
  }
  r.ok = true;
  r.message = "ok";
  r.wall_seconds = SecondsSince(case_start);
  return r;
}

void Solve(const StudyOptions& requested, const Study& study, StudySummary* summary) {
  const StudyOptions options = ResolveStudyOptions(study, requested);
  const auto start = std::chrono::steady_clock::now();
  StudySummary& s = *summary;
  s = StudySummary();
  s.options = options;
  s.kind = std::string(study.crane->Kind());
  s.variant = study.crane->ResolveVariant(options.variant);
  s.drive_channels = study.crane->Drives(s.variant);

  // The stages: the main case (the optimisation on the reduced model and its replay on the full
  // one) and, for a modal reduced model, the optimisation on the rigid boom (the paper's curve II).
  // They are independent — RunCase is a pure function of its inputs — so with threads >= 2 they
  // run at once, each on its share of the threads, and give what the serial order gives.
  const bool rigid_stage = options.boom != crane::BoomForm::kRigid && options.optimise_rigid_too;
  StudyOptions main_options = options, rigid = options;
  rigid.boom = crane::BoomForm::kRigid;
  rigid.verify = false;
  const bool concurrent = rigid_stage && options.threads >= 2;
  std::mutex progress_mutex;
  if (concurrent) {
    main_options.threads = (options.threads + 1) / 2;
    rigid.threads = options.threads / 2;
    if (options.progress) {
      // StudyOptions::progress is called serialised: the two stages share one callback.
      const auto serialised = [&progress_mutex, callback = options.progress](
                                  const std::string& stage, int evaluations, double best) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        callback(stage, evaluations, best);
      };
      main_options.progress = serialised;
      rigid.progress = serialised;
    }
  }
  CaseResult rigid_case;
  bool rigid_ran = false;
  if (concurrent) {
    optim::ThreadPool pool(2);
    pool.ParallelFor(2, [&](int index, int /*worker*/) {
      if (index == 0) {
        s.main = RunCase(study, main_options, /*record_trajectories=*/true);
      } else {
        rigid_case = RunCase(study, rigid, /*record_trajectories=*/true);
      }
    });
    rigid_ran = true;
  } else {
    s.main = RunCase(study, main_options, /*record_trajectories=*/true);
  }
  s.ok = s.main.ok;
  s.stopped = s.main.stopped;
  s.message = s.main.message;
  if (s.main.optimal.name.empty() || s.stopped) {
    // Nothing to compare with on the rigid boom (a rigid case run at the same time is dropped,
    // as the serial order would not have run it).
  } else if (options.boom == crane::BoomForm::kRigid) {
    s.rigid_optimisation = s.main.optimisation;
    s.rigid_optimal = s.main.optimal;
    s.rigid_optimal.name = "rigid_optimal";
  } else if (rigid_stage) {
    if (!rigid_ran) rigid_case = RunCase(study, rigid, /*record_trajectories=*/true);
    CaseResult& c = rigid_case;
    if (c.stopped) {
      s.ok = false;
      s.stopped = true;
      s.message = c.message;
    }
    if (c.optimisation.best.has_solution && !c.optimal.name.empty()) {
      s.rigid_optimisation = c.optimisation;
      s.rigid_optimal = std::move(c.optimal);
      s.rigid_optimal.name = "rigid_optimal";
    }
  }
  if (s.ok) s.failed_checks = CheckCase(s.main, options.verify_tolerance);
  s.wall_seconds = SecondsSince(start);
}

}  // namespace rfekit::study
