#include "tools/onshore_study.h"

#include <chrono>
#include <limits>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "optim/minimizer_registry.h"

namespace rfekit::tools {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

class RowRecorder final : public crane::TrajectorySink {
 public:
  explicit RowRecorder(std::vector<crane::CraneOutputs>* rows) : rows_(rows) {}
  void OnRow(const crane::CraneOutputs& row) override { rows_->push_back(row); }

 private:
  std::vector<crane::CraneOutputs>* rows_;
};

// Optimises `problem` from its initial point with the study's method, starts and threads.
optim::MultiStartSummary Optimise(const OnshoreDriveProblem& problem, const StudyOptions& options,
                                  const std::string& stage) {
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
  const Eigen::VectorXd x0 = problem.InitialPoint();
  optim::MultiStartSummary summary;
  if (options.starts == 1) {
    // One run; Hooke-Jeeves may poll in parallel (its result does not depend on the threads).
    optim::RunControl control;
    control.allow_threads = true;
    control.progress = progress;
    optim::Summary run;
    const auto start = std::chrono::steady_clock::now();
    minimizer->Minimize(problem.Problem(), x0, control, &run);
    summary.start_points = {problem.Problem().Project(x0)};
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
    optim::MultiStart(problem.Problem(), *minimizer, x0, multi, &summary, progress);
  }
  return summary;
}

crane::SimulationOptions FullModelSimulation(const crane::SimulationOptions& reduced) {
  crane::SimulationOptions full = reduced;
  full.integrator = crane::IntegratorKind::kDefault;  // CVODE BDF for the stiff full model
  return full;
}

}  // namespace

bool StudyOptions::IsValid(std::string* error) const {
  std::string e;
  if (boom == crane::BoomForm::kFull) {
    e = "--boom must be rigid or modal for the optimisation (the full model verifies)";
  } else if (boom == crane::BoomForm::kModal && modes < 1) {
    e = "--modes must be >= 1 for a modal boom (use --modes 0 or --boom rigid for a rigid one), got " +
        std::to_string(modes);
  } else if (starts < 1) {
    e = "--starts must be >= 1, got " + std::to_string(starts);
  } else if (threads < 1) {
    e = "--threads must be >= 1, got " + std::to_string(threads);
  } else if (max_evaluations < 1) {
    e = "--max-evaluations must be >= 1, got " + std::to_string(max_evaluations);
  } else if (!(step_tolerance > 0.0 && step_tolerance < 1.0)) {
    e = "step tolerance must be in (0, 1), got " + std::to_string(step_tolerance);
  } else if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    e = "--initial-step must be in (0, 1], got " + std::to_string(initial_step);
  } else if (full_elements < 0) {
    e = "--elements must be >= 1, got " + std::to_string(full_elements);
  } else {
    const auto names = optim::MinimizerNames();
    bool known = false;
    for (const auto& n : names) known = known || n == method;
    if (!known) {
      e = "--method '" + method + "' is not known; valid methods:";
      for (const auto& n : names) e += " " + n;
    }
  }
  if (error) *error = e;
  return e.empty();
}

std::string ModelName(const crane::OnshoreCrane& crane) {
  switch (crane.Options().form) {
    case crane::BoomForm::kRigid: return "rigid";
    case crane::BoomForm::kModal: return "modal-" + std::to_string(crane.Modes());
    case crane::BoomForm::kFull: return "full-" + std::to_string(crane.Elements());
  }
  return "unknown";
}

StudyRun SimulateDecision(const OnshoreDriveProblem& problem, const crane::OnshoreCrane& crane,
                          const Eigen::VectorXd& decision, const crane::SimulationOptions& options,
                          const std::string& name, const std::string& model_name) {
  StudyRun run;
  run.name = name;
  run.model = model_name;
  run.decision = decision;
  const optim::DriveFunction function = problem.DriveOf(decision);
  const FunctionDrive drive(&function, problem.DriveScale());
  crane::OnshoreSimulator simulator(crane);
  RowRecorder recorder(&run.rows);
  run.result = simulator.Run(drive, options, &recorder);
  return run;
}

StudyResult RunOnshoreStudy(const crane::OnshoreCraneParams& params, const StudyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const auto study_start = std::chrono::steady_clock::now();
  StudyResult result;
  result.options = options;

  crane::OnshoreCraneOptions reduced_options;
  reduced_options.form = options.boom;
  reduced_options.modes = options.boom == crane::BoomForm::kModal ? options.modes : 0;
  reduced_options.variant = options.variant;
  reduced_options.elements = options.full_elements;
  const crane::OnshoreCrane reduced(params, reduced_options);

  OnshoreProblemOptions problem_options = options.problem;
  problem_options.workers = options.threads;
  const OnshoreDriveProblem problem(reduced, problem_options);
  result.decision_unit = problem.DecisionUnit();
  result.drive_scale = problem.DriveScale();
  result.node_times = problem.Layout().NodeTimes();
  for (const auto& v : problem.Problem().variables) result.variable_names.push_back(v.name);
  result.reduced_dof = reduced.Dof();
  const std::string reduced_name = ModelName(reduced);

  const crane::SimulationOptions& sim = problem_options.simulation;
  const Eigen::VectorXd initial = problem.FullDecision(problem.InitialPoint());
  result.initial = SimulateDecision(problem, reduced, initial, sim, "initial", reduced_name);
  if (!result.initial.result.ok) {
    throw std::runtime_error("the initial drive diverged on the " + reduced_name + " model: " +
                             result.initial.result.integration.message);
  }

  const auto optimise_start = std::chrono::steady_clock::now();
  result.optimisation = Optimise(problem, options, "optimising on " + reduced_name);
  if (!result.optimisation.best.has_solution) {
    throw std::runtime_error("the optimisation found no simulable drive: " +
                             result.optimisation.best.message);
  }
  const Eigen::VectorXd optimum = problem.FullDecision(result.optimisation.best.best_x);
  result.optimal = SimulateDecision(problem, reduced, optimum, sim, "optimal", reduced_name);

  if (options.optimise_rigid_too && options.boom != crane::BoomForm::kRigid) {
    crane::OnshoreCraneOptions rigid_options = reduced_options;
    rigid_options.form = crane::BoomForm::kRigid;
    rigid_options.modes = 0;
    const crane::OnshoreCrane rigid(params, rigid_options);
    const OnshoreDriveProblem rigid_problem(rigid, problem_options);
    result.rigid_optimisation = Optimise(rigid_problem, options, "optimising on rigid");
    if (result.rigid_optimisation.best.has_solution) {
      const Eigen::VectorXd rigid_optimum =
          rigid_problem.FullDecision(result.rigid_optimisation.best.best_x);
      result.rigid_optimal =
          SimulateDecision(rigid_problem, rigid, rigid_optimum, sim, "rigid_optimal", "rigid");
    }
  } else if (options.boom == crane::BoomForm::kRigid) {
    result.rigid_optimisation = result.optimisation;
    result.rigid_optimal = result.optimal;
    result.rigid_optimal.name = "rigid_optimal";
  }
  result.optimise_seconds = SecondsSince(optimise_start);

  // The two-model approach: replay the optimum on the full RFE model.
  const auto verify_start = std::chrono::steady_clock::now();
  crane::OnshoreCraneOptions full_options = reduced_options;
  full_options.form = crane::BoomForm::kFull;
  const crane::OnshoreCrane full(params, full_options);
  result.full_dof = full.Dof();
  result.full_elements = full.Elements();
  result.verification = SimulateDecision(problem, full, optimum, FullModelSimulation(sim),
                                         "verification", ModelName(full));
  result.verify_seconds = SecondsSince(verify_start);
  if (result.verification.result.ok && result.optimal.result.ok) {
    result.relative_difference =
        std::abs(result.verification.result.objective - result.optimal.result.objective) /
        result.optimal.result.objective;
  } else {
    result.relative_difference = std::numeric_limits<double>::quiet_NaN();
  }
  const auto& omega = reduced.Basis().omega;
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    result.reduced_frequencies_hz.push_back(omega[i] / (2.0 * std::numbers::pi));
  }
  result.wall_seconds = SecondsSince(study_start);
  return result;
}

}  // namespace rfekit::tools
