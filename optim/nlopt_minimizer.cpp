#include "optim/nlopt_minimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

namespace rfekit::optim {

const char* NloptAlgorithmName(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kCobyla:
      return "cobyla";
    case NloptAlgorithm::kAuglagBobyqa:
      return "auglag-bobyqa";
    case NloptAlgorithm::kAuglagSbplx:
      return "auglag-sbplx";
    case NloptAlgorithm::kSbplx:
      return "sbplx";
    case NloptAlgorithm::kNelderMead:
      return "nelder-mead";
    case NloptAlgorithm::kBobyqa:
      return "bobyqa";
  }
  return "unknown";
}

bool NloptOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(initial_step_fraction > 0.0 && initial_step_fraction <= 1.0)) {
    msg << "NloptOptions: initial_step_fraction = " << initial_step_fraction << ", must be in (0, 1]";
  } else if (!(x_tolerance > 0.0 && x_tolerance < 1.0)) {
    msg << "NloptOptions: x_tolerance = " << x_tolerance << ", must be in (0, 1)";
  } else if (!(f_tolerance_relative >= 0.0 && std::isfinite(f_tolerance_relative))) {
    msg << "NloptOptions: f_tolerance_relative = " << f_tolerance_relative << ", must be finite and >= 0";
  } else if (max_evaluations < 1) {
    msg << "NloptOptions: max_evaluations = " << max_evaluations << ", must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

NloptMinimizer::NloptMinimizer(const NloptOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool UsesRealConstraints(NloptAlgorithm a) {
  return a == NloptAlgorithm::kCobyla || a == NloptAlgorithm::kAuglagBobyqa || a == NloptAlgorithm::kAuglagSbplx;
}

// Shared state of the NLopt callbacks of one run.
struct Context {
  const Problem* problem = nullptr;
  const NloptOptions* options = nullptr;
  const RunControl* control = nullptr;
  Evaluator* evaluator = nullptr;  // the run's one worker
  Summary* summary = nullptr;
  bool penalised = false;          // minimise the merit instead of Omega
  Eigen::VectorXd lower, range;    // x = lower + range .* u
  // One-entry cache: NLopt asks for objective and constraints separately at the same u.
  std::vector<double> cached_u;
  Eigen::VectorXd x;
  Evaluation eval;
  bool ok = false;
  double merit = kInf;
  // Best point (see the header for the rule).
  bool best_set = false;
  bool best_feasible = false;
  double best_key = kInf;
  Evaluation best_eval;
  Eigen::VectorXd best_x;
  double best_merit = kInf;
  int improvements = 0;
  bool budget_hit = false;
  std::exception_ptr error;  // exception thrown by the objective, rethrown after optimize()

  void EvaluateAt(const double* u) {
    const int n = problem->NumVariables();
    if (!cached_u.empty() && std::equal(cached_u.begin(), cached_u.end(), u)) return;
    if (summary->evaluations >= options->max_evaluations) {
      budget_hit = true;
      throw nlopt::forced_stop();
    }
    for (int i = 0; i < n; ++i) x[i] = lower[i] + range[i] * u[i];
    x = problem->Project(x);  // guard against round-off just outside the box
    try {
      ok = EvaluateObjective(*problem, *evaluator, x, &eval);
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
    cached_u.assign(u, u + n);
    ++summary->evaluations;
    merit = ok ? PenalisedValue(*problem, eval) : kInf;
    if (!ok) {
      ++summary->failed_evaluations;
      return;
    }
    // Penalty methods: the merit is what is minimised, so it alone ranks points (as in
    // Hooke-Jeeves). Constrained methods: feasible first by Omega, then infeasible by merit.
    const bool feasible = penalised ? true : IsFeasible(*problem, eval);
    const double key = penalised ? merit : (feasible ? eval.value : merit);
    const bool better = !best_set || (feasible && !best_feasible) || (feasible == best_feasible && key < best_key);
    if (!better) return;
    best_set = true;
    best_feasible = feasible;
    best_key = key;
    best_eval = eval;
    best_x = x;
    best_merit = merit;
    ++improvements;
    IterationRecord r{improvements, summary->evaluations, merit, eval.value,
                      std::numeric_limits<double>::quiet_NaN()};
    if (options->record_history) summary->history.push_back(r);
    if (control->progress) control->progress(Progress{control->start_index, summary->evaluations, merit});
  }
};

double ObjectiveCallback(unsigned /*n*/, const double* u, double* grad, void* data) {
  if (grad != nullptr) throw std::logic_error("NloptMinimizer: gradient requested from a derivative-free method");
  auto* ctx = static_cast<Context*>(data);
  ctx->EvaluateAt(u);
  if (!ctx->ok) return HUGE_VAL;
  return ctx->penalised ? ctx->merit : ctx->eval.value;
}

void InequalityCallback(unsigned m, double* result, unsigned /*n*/, const double* u, double* /*grad*/,
                        void* data) {
  auto* ctx = static_cast<Context*>(data);
  ctx->EvaluateAt(u);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = ctx->ok ? ctx->eval.inequality[i] / ctx->problem->inequalities[i].scale : HUGE_VAL;
  }
}

void EqualityCallback(unsigned m, double* result, unsigned /*n*/, const double* u, double* /*grad*/, void* data) {
  auto* ctx = static_cast<Context*>(data);
  ctx->EvaluateAt(u);
  for (unsigned j = 0; j < m; ++j) {
    result[j] = ctx->ok ? ctx->eval.equality[j] / ctx->problem->equalities[j].scale : HUGE_VAL;
  }
}

nlopt::algorithm MainAlgorithm(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
    case NloptAlgorithm::kAuglagBobyqa:
    case NloptAlgorithm::kAuglagSbplx:
      return nlopt::AUGLAG;
    case NloptAlgorithm::kSbplx:
      return nlopt::LN_SBPLX;
    case NloptAlgorithm::kNelderMead:
      return nlopt::LN_NELDERMEAD;
    case NloptAlgorithm::kBobyqa:
      return nlopt::LN_BOBYQA;
  }
  return nlopt::LN_COBYLA;
}

}  // namespace

void NloptMinimizer::Minimize(const Problem& problem, const Eigen::VectorXd& x0, const RunControl& control,
                              Summary* summary) const {
  CheckMinimizeInput(problem, x0, "NloptMinimizer");
  const auto start = std::chrono::steady_clock::now();
  *summary = Summary{};
  summary->method = Method();
  const int n = problem.NumVariables();
  Context ctx;
  ctx.problem = &problem;
  ctx.options = &options_;
  ctx.control = &control;
  std::unique_ptr<EvaluatorPool> own_evaluators;
  int worker = 0;
  ctx.evaluator = &RunEvaluators(problem, control, 1, "NloptMinimizer", &own_evaluators, &worker)[worker];
  ctx.summary = summary;
  ctx.penalised = !UsesRealConstraints(options_.algorithm);
  ctx.lower = problem.Lower();
  ctx.range = problem.Upper() - ctx.lower;
  ctx.x.resize(n);
  ctx.eval = problem.MakeEvaluation();

  // Steps and tolerances in u.
  std::vector<double> step(n), xtol(n), u(n);
  const Eigen::VectorXd step_range = problem.StepRanges();
  const Eigen::VectorXd x_start = problem.Project(x0);
  for (int i = 0; i < n; ++i) {
    step[i] = std::min(1.0, options_.initial_step_fraction * step_range[i] / ctx.range[i]);
    xtol[i] = options_.x_tolerance * step[i];
    u[i] = (x_start[i] - ctx.lower[i]) / ctx.range[i];
  }
  const auto configure = [&](nlopt::opt& opt) {
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_xtol_abs(xtol);
    if (options_.f_tolerance_relative > 0.0) opt.set_ftol_rel(options_.f_tolerance_relative);
    opt.set_initial_step(step);
  };
  nlopt::opt opt(MainAlgorithm(options_.algorithm), static_cast<unsigned>(n));
  configure(opt);
  // Our own budget check stops first; NLopt's maxeval is a backstop one evaluation later.
  opt.set_maxeval(options_.max_evaluations + 1);
  if (options_.algorithm == NloptAlgorithm::kAuglagBobyqa || options_.algorithm == NloptAlgorithm::kAuglagSbplx) {
    nlopt::opt local(options_.algorithm == NloptAlgorithm::kAuglagBobyqa ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX,
                     static_cast<unsigned>(n));
    configure(local);
    opt.set_local_optimizer(local);
  }
  opt.set_min_objective(ObjectiveCallback, &ctx);
  if (UsesRealConstraints(options_.algorithm)) {
    if (!problem.inequalities.empty()) {
      std::vector<double> tol;
      for (const Constraint& c : problem.inequalities) tol.push_back(c.tolerance / c.scale);
      opt.add_inequality_mconstraint(InequalityCallback, &ctx, tol);
    }
    if (!problem.equalities.empty()) {
      std::vector<double> tol;
      for (const Constraint& c : problem.equalities) tol.push_back(c.tolerance / c.scale);
      opt.add_equality_mconstraint(EqualityCallback, &ctx, tol);
    }
  }

  TerminationType termination = TerminationType::kConverged;
  std::string message;
  try {
    double f = 0.0;
    const nlopt::result result = opt.optimize(u, f);
    switch (result) {
      case nlopt::MAXEVAL_REACHED:
        termination = TerminationType::kMaxEvaluations;
        message = "NLopt: maxeval reached";
        break;
      case nlopt::XTOL_REACHED:
        message = "NLopt: x tolerance reached";
        break;
      case nlopt::FTOL_REACHED:
        message = "NLopt: relative f tolerance reached";
        break;
      default:
        message = "NLopt result code " + std::to_string(static_cast<int>(result));
        break;
    }
  } catch (const nlopt::forced_stop&) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    termination = TerminationType::kMaxEvaluations;
    message = "used max_evaluations = " + std::to_string(options_.max_evaluations);
  } catch (const nlopt::roundoff_limited&) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    message = "NLopt: stopped, limited by round-off";
  } catch (const std::runtime_error& e) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    termination = TerminationType::kFailure;
    message = std::string("NLopt failure: ") + e.what();
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  if (ctx.budget_hit) {
    termination = TerminationType::kMaxEvaluations;
    message = "used max_evaluations = " + std::to_string(options_.max_evaluations);
  }

  summary->has_solution = ctx.best_set;
  if (ctx.best_set) {
    summary->termination = termination;
    summary->message = message;
    summary->best_x = ctx.best_x;
    summary->best_merit = ctx.best_merit;
    summary->best_value = ctx.best_eval.value;
    summary->best_inequality = ctx.best_eval.inequality;
    summary->best_equality = ctx.best_eval.equality;
    summary->max_violation = MaxScaledViolation(problem, ctx.best_eval);
    summary->feasible = IsFeasible(problem, ctx.best_eval);
  } else {
    summary->termination = TerminationType::kFailure;
    summary->best_x = x_start;
    summary->message = "no successful evaluation in " + std::to_string(summary->evaluations) + " evaluations (" +
                       message + ")";
  }
  summary->wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace rfekit::optim
