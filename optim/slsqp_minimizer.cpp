#include "optim/slsqp_minimizer.h"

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

#include "optim/thread_pool.h"

namespace rfekit::optim {

bool SlsqpOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(difference_step > 0.0 && difference_step <= 0.1)) {
    msg << "SlsqpOptions: difference_step = " << difference_step << ", must be in (0, 0.1]";
  } else if (!(x_tolerance > 0.0 && x_tolerance < 1.0)) {
    msg << "SlsqpOptions: x_tolerance = " << x_tolerance << ", must be in (0, 1)";
  } else if (!(f_tolerance_relative >= 0.0 && std::isfinite(f_tolerance_relative))) {
    msg << "SlsqpOptions: f_tolerance_relative = " << f_tolerance_relative
        << ", must be finite and >= 0";
  } else if (!(feasibility_margin >= 0.0 && feasibility_margin <= 1e-3)) {
    msg << "SlsqpOptions: feasibility_margin = " << feasibility_margin << ", must be in [0, 1e-3]";
  } else if (!(restart_gain >= 0.0 && restart_gain < 1.0)) {
    msg << "SlsqpOptions: restart_gain = " << restart_gain << ", must be in [0, 1)";
  } else if (stall_gradients < 1) {
    msg << "SlsqpOptions: stall_gradients = " << stall_gradients << ", must be >= 1";
  } else if (max_restarts < 0) {
    msg << "SlsqpOptions: max_restarts = " << max_restarts << ", must be >= 0";
  } else if (max_evaluations < 1) {
    msg << "SlsqpOptions: max_evaluations = " << max_evaluations << ", must be >= 1";
  } else if (threads < 1) {
    msg << "SlsqpOptions: threads = " << threads << ", must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

SlsqpMinimizer::SlsqpMinimizer(const SlsqpOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Thrown through NLopt (as nlopt::forced_stop) when the budget cannot pay for the next step, and
// when the best point has not improved for SlsqpOptions::stall_gradients gradients.
struct BudgetExhausted {};
struct Stalled {};

// One run: the evaluations at the current point and its finite-difference Jacobians (in u), the
// best point, and the NLopt callbacks.
class SlsqpRun {
 public:
  SlsqpRun(const Problem& problem, const SlsqpOptions& options, const RunControl& control,
           Summary* summary)
      : problem_(problem),
        options_(options),
        control_(control),
        summary_(summary),
        n_(problem.NumVariables()),
        terms_(problem.objective_terms),
        n_g_(RowCount(problem)),
        n_h_(static_cast<int>(problem.equalities.size())),
        threads_(control.allow_threads ? options.threads : 1),
        evaluators_(RunEvaluators(problem, control, threads_, "SlsqpMinimizer", &own_evaluators_,
                                  &first_worker_)) {
    if (threads_ > 1) pool_ = std::make_unique<ThreadPool>(threads_);
    lower_ = problem.Lower();
    range_ = problem.Upper() - lower_;
    base_.x.resize(n_);
    base_.eval = problem.MakeEvaluation();
    differences_.resize(static_cast<std::size_t>(n_));
    for (Point& p : differences_) {
      p.x.resize(n_);
      p.eval = problem.MakeEvaluation();
    }
    step_.resize(n_);
    grad_value_.resize(n_);
    jac_terms_.resize(terms_, n_);
    jac_g_.resize(n_g_, n_);
    rows_.resize(n_g_);
    difference_rows_.resize(n_g_);
    jac_h_.resize(n_h_, n_);
  }

  bool Epigraph() const { return terms_ > 0; }
  int Dimension() const { return n_ + (Epigraph() ? 1 : 0); }

  // Evaluates the start (u0), sets the objective's scale; returns t0 for the epigraph.
  double Start(const std::vector<double>& u0) {
    EnsureAt(u0.data(), false);
    if (base_.ok && std::isfinite(base_.eval.value) && base_.eval.value != 0.0) {
      f_scale_ = std::abs(base_.eval.value);
    }
    if (!Epigraph()) return 0.0;
    return base_.ok ? base_.eval.terms.maxCoeff() / f_scale_ : 0.0;
  }

  double Objective(const double* y, double* grad) {
    if (Epigraph()) {
      if (grad != nullptr) {
        std::fill(grad, grad + n_, 0.0);
        grad[n_] = 1.0;
      }
      return y[n_];
    }
    Guarded([&] { EnsureAt(y, grad != nullptr); });
    if (!base_.ok) {
      if (grad != nullptr) std::fill(grad, grad + n_, 0.0);
      return HUGE_VAL;
    }
    if (grad != nullptr) {
      for (int i = 0; i < n_; ++i) grad[i] = grad_value_[i] / f_scale_;
    }
    return base_.eval.value / f_scale_;
  }

  // The epigraph's term constraints, then the inequality rows (Rows): one NLopt vector constraint.
  void Inequalities(unsigned m, double* result, const double* y, double* grad) {
    Guarded([&] { EnsureAt(y, grad != nullptr); });
    const int dim = Dimension();
    if (grad != nullptr) std::fill(grad, grad + static_cast<std::size_t>(m) * dim, 0.0);
    if (!base_.ok) {
      std::fill(result, result + m, HUGE_VAL);
      return;
    }
    int row = 0;
    for (int k = 0; k < terms_; ++k, ++row) {
      result[row] = base_.eval.terms[k] / f_scale_ - y[n_];
      if (grad != nullptr) {
        for (int i = 0; i < n_; ++i) grad[row * dim + i] = jac_terms_(k, i) / f_scale_;
        grad[row * dim + n_] = -1.0;
      }
    }
    for (int j = 0; j < n_g_; ++j, ++row) {
      result[row] = rows_[j];
      if (grad != nullptr) {
        for (int i = 0; i < n_; ++i) grad[row * dim + i] = jac_g_(j, i);
      }
    }
  }

  void Equalities(unsigned m, double* result, const double* y, double* grad) {
    Guarded([&] { EnsureAt(y, grad != nullptr); });
    const int dim = Dimension();
    if (grad != nullptr) std::fill(grad, grad + static_cast<std::size_t>(m) * dim, 0.0);
    if (!base_.ok) {
      std::fill(result, result + m, HUGE_VAL);
      return;
    }
    for (int j = 0; j < n_h_; ++j) {
      const double s = problem_.equalities[static_cast<std::size_t>(j)].scale;
      result[j] = base_.eval.equality[j] / s;
      if (grad != nullptr) {
        for (int i = 0; i < n_; ++i) grad[j * dim + i] = jac_h_(j, i) / s;
      }
    }
  }

  // NLopt's tolerances of the inequality rows: 0 (each row carries its tolerance and margin).
  std::vector<double> InequalityTolerances() const {
    return std::vector<double>(static_cast<std::size_t>(terms_ + n_g_), 0.0);
  }

  // The rows of the problem's inequalities: (g_i - tol_i)/s_i + margin, or the same of each
  // term g_ik of one with terms.
  static int RowCount(const Problem& problem) {
    int rows = 0;
    for (const Constraint& c : problem.inequalities) rows += std::max(1, c.terms);
    return rows;
  }
  void Rows(const Evaluation& e, Eigen::VectorXd* rows) const {
    Eigen::Index row = 0, term = 0;
    for (std::size_t i = 0; i < problem_.inequalities.size(); ++i) {
      const Constraint& c = problem_.inequalities[i];
      const double shift = options_.feasibility_margin - c.tolerance / c.scale;
      if (c.terms == 0) {
        (*rows)[row++] = e.inequality[static_cast<Eigen::Index>(i)] / c.scale + shift;
        continue;
      }
      rows->segment(row, c.terms) =
          (e.inequality_terms.segment(term, c.terms) / c.scale).array() + shift;
      row += c.terms;
      term += c.terms;
    }
  }
  std::vector<double> EqualityTolerances() const {
    std::vector<double> tol;
    for (const Constraint& c : problem_.equalities) tol.push_back(c.tolerance / c.scale);
    return tol;
  }

  std::exception_ptr error;  // an exception of an evaluator, rethrown after optimize()
  bool budget_hit = false;
  bool stalled = false;

  // The best point (see the header for the rule).
  bool best_set = false;
  bool best_feasible = false;
  double best_key = kInf;
  double best_merit = kInf;
  Eigen::VectorXd best_x;
  Evaluation best_eval;

 private:
  struct Point {
    Eigen::VectorXd x;
    Evaluation eval;
    bool ok = false;
  };

  template <class F>
  void Guarded(F&& f) {
    try {
      f();
    } catch (const BudgetExhausted&) {
      budget_hit = true;
      throw nlopt::forced_stop();
    } catch (const Stalled&) {
      stalled = true;
      throw nlopt::forced_stop();
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  void ToX(const double* u, Eigen::VectorXd* x) const {
    for (int i = 0; i < n_; ++i) (*x)[i] = lower_[i] + range_[i] * u[i];
    *x = problem_.Project(*x);  // guard against round-off just outside the box
  }

  void EvaluatePoint(Point* p, int worker) {
    p->ok = EvaluateObjective(problem_, evaluators_[first_worker_ + worker], p->x, &p->eval);
  }

  // Records an evaluated point: counts it and updates the best point.
  void Account(const Point& p) {
    ++summary_->evaluations;
    if (!p.ok) {
      ++summary_->failed_evaluations;
      return;
    }
    const double merit = PenalisedValue(problem_, p.eval);
    const bool feasible = IsFeasible(problem_, p.eval);
    const double key = feasible ? p.eval.value : merit;
    if (best_set && !(feasible && !best_feasible) && !(feasible == best_feasible && key < best_key)) {
      return;
    }
    best_set = true;
    best_feasible = feasible;
    best_key = key;
    best_merit = merit;
    best_x = p.x;
    best_eval = p.eval;
    ++improvements_;
    gradients_without_gain_ = 0;
    if (options_.record_history) {
      summary_->history.push_back({improvements_, summary_->evaluations, merit, p.eval.value,
                                   std::numeric_limits<double>::quiet_NaN()});
    }
  }

  void Report() {
    if (control_.progress && best_set) {
      control_.progress(Progress{control_.start_index, summary_->evaluations, best_merit});
    }
  }

  // The base point at y (its first n entries), and with want_gradient its Jacobians.
  void EnsureAt(const double* y, bool want_gradient) {
    const bool same = have_base_ && std::equal(u_.begin(), u_.end(), y);
    if (!same) {
      if (summary_->evaluations >= options_.max_evaluations) throw BudgetExhausted{};
      u_.assign(y, y + n_);
      ToX(y, &base_.x);
      EvaluatePoint(&base_, 0);
      Account(base_);
      if (base_.ok) Rows(base_.eval, &rows_);
      Report();
      have_base_ = true;
      have_gradient_ = false;
    }
    if (want_gradient && !have_gradient_ && base_.ok) {
      Differences();
      have_gradient_ = true;
    }
  }

  // Forward differences in u, all n in parallel; a failed one is retried backwards.
  void Differences() {
    if (summary_->evaluations + n_ > options_.max_evaluations) throw BudgetExhausted{};
    if (++gradients_without_gain_ > options_.stall_gradients) {
      gradients_without_gain_ = 0;
      throw Stalled{};
    }
    const double h = options_.difference_step;
    std::vector<double> u(u_);
    for (int i = 0; i < n_; ++i) {
      step_[i] = u_[static_cast<std::size_t>(i)] + h <= 1.0 ? h : -h;
      u[static_cast<std::size_t>(i)] = u_[static_cast<std::size_t>(i)] + step_[i];
      ToX(u.data(), &differences_[static_cast<std::size_t>(i)].x);
      u[static_cast<std::size_t>(i)] = u_[static_cast<std::size_t>(i)];
    }
    const auto task = [this](int index, int worker) {
      EvaluatePoint(&differences_[static_cast<std::size_t>(index)], worker);
    };
    if (pool_) {
      pool_->ParallelFor(n_, task);
    } else {
      for (int i = 0; i < n_; ++i) task(i, 0);
    }
    for (int i = 0; i < n_; ++i) {
      Point& p = differences_[static_cast<std::size_t>(i)];
      Account(p);
      if (!p.ok && summary_->evaluations < options_.max_evaluations) {
        step_[i] = -step_[i];
        u[static_cast<std::size_t>(i)] = u_[static_cast<std::size_t>(i)] + step_[i];
        if (u[static_cast<std::size_t>(i)] >= 0.0 && u[static_cast<std::size_t>(i)] <= 1.0) {
          ToX(u.data(), &p.x);
          EvaluatePoint(&p, 0);
          Account(p);
        }
        u[static_cast<std::size_t>(i)] = u_[static_cast<std::size_t>(i)];
      }
      if (!p.ok) {  // no derivative in this direction
        grad_value_[i] = 0.0;
        jac_terms_.col(i).setZero();
        jac_g_.col(i).setZero();
        jac_h_.col(i).setZero();
        continue;
      }
      const double inv = 1.0 / step_[i];
      grad_value_[i] = (p.eval.value - base_.eval.value) * inv;
      jac_terms_.col(i) = (p.eval.terms - base_.eval.terms) * inv;
      Rows(p.eval, &difference_rows_);
      jac_g_.col(i) = (difference_rows_ - rows_) * inv;
      jac_h_.col(i) = (p.eval.equality - base_.eval.equality) * inv;
    }
    Report();
  }

  const Problem& problem_;
  const SlsqpOptions& options_;
  const RunControl& control_;
  Summary* summary_;
  const int n_, terms_, n_g_, n_h_;
  const int threads_;
  std::unique_ptr<EvaluatorPool> own_evaluators_;
  int first_worker_ = 0;
  EvaluatorPool& evaluators_;
  std::unique_ptr<ThreadPool> pool_;
  Eigen::VectorXd lower_, range_;
  double f_scale_ = 1.0;

  std::vector<double> u_;  // the base point in u
  bool have_base_ = false, have_gradient_ = false;
  Point base_;
  std::vector<Point> differences_;
  Eigen::VectorXd step_, grad_value_;
  Eigen::MatrixXd jac_terms_, jac_g_, jac_h_;  // jac_g_: of the inequality rows
  Eigen::VectorXd rows_, difference_rows_;       // the inequality rows at the base and a difference
  int improvements_ = 0;
  int gradients_without_gain_ = 0;
};

double ObjectiveCallback(unsigned /*n*/, const double* y, double* grad, void* data) {
  return static_cast<SlsqpRun*>(data)->Objective(y, grad);
}
void InequalityCallback(unsigned m, double* result, unsigned /*n*/, const double* y, double* grad,
                        void* data) {
  static_cast<SlsqpRun*>(data)->Inequalities(m, result, y, grad);
}
void EqualityCallback(unsigned m, double* result, unsigned /*n*/, const double* y, double* grad,
                      void* data) {
  static_cast<SlsqpRun*>(data)->Equalities(m, result, y, grad);
}

}  // namespace

void SlsqpMinimizer::Minimize(const Problem& problem, const Eigen::VectorXd& x0,
                              const RunControl& control, Summary* summary) const {
  CheckMinimizeInput(problem, x0, "SlsqpMinimizer");
  const auto start = std::chrono::steady_clock::now();
  *summary = Summary{};
  summary->method = Method();
  const int n = problem.NumVariables();
  SlsqpRun run(problem, options_, control, summary);
  const Eigen::VectorXd x_start = problem.Project(x0);
  const Eigen::VectorXd lower = problem.Lower();
  const Eigen::VectorXd range = problem.Upper() - lower;
  const int dim = run.Dimension();
  std::vector<double> y(static_cast<std::size_t>(dim), 0.0);
  for (int i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] = (x_start[i] - lower[i]) / range[i];

  TerminationType termination = TerminationType::kConverged;
  std::string message;
  std::vector<double> lb(static_cast<std::size_t>(dim), 0.0), ub(static_cast<std::size_t>(dim), 1.0);
  if (run.Epigraph()) {
    lb[static_cast<std::size_t>(n)] = -HUGE_VAL;
    ub[static_cast<std::size_t>(n)] = HUGE_VAL;
  }
  // SLSQP's quasi-Newton Hessian can stall it before the optimum (on a minimax with many nearly
  // active terms it stops on its x tolerance while the best point still improves): it restarts
  // from the best point with a fresh Hessian until a restart gains less than restart_gain.
  int restarts = 0;
  try {
    for (;; ++restarts) {
      const double before = run.best_set ? run.best_key : HUGE_VAL;
      const bool before_feasible = run.best_set && run.best_feasible;
      if (restarts > 0) {
        for (int i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] = (run.best_x[i] - lower[i]) / range[i];
      }
      const double t0 = run.Start(y);
      if (run.Epigraph()) y[static_cast<std::size_t>(n)] = t0;
      nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(dim));
      opt.set_lower_bounds(lb);
      opt.set_upper_bounds(ub);
      opt.set_xtol_abs(options_.x_tolerance);
      if (options_.f_tolerance_relative > 0.0) opt.set_ftol_rel(options_.f_tolerance_relative);
      opt.set_min_objective(ObjectiveCallback, &run);
      const std::vector<double> tol_g = run.InequalityTolerances();
      if (!tol_g.empty()) opt.add_inequality_mconstraint(InequalityCallback, &run, tol_g);
      const std::vector<double> tol_h = run.EqualityTolerances();
      if (!tol_h.empty()) opt.add_equality_mconstraint(EqualityCallback, &run, tol_h);
      double f = 0.0;
      nlopt::result result = nlopt::FAILURE;
      bool stalled = false;
      try {
        result = opt.optimize(y, f);
      } catch (const nlopt::roundoff_limited&) {
        if (run.error) std::rethrow_exception(run.error);
        result = nlopt::ROUNDOFF_LIMITED;
      } catch (const nlopt::forced_stop&) {
        if (run.error) std::rethrow_exception(run.error);
        if (!run.stalled) throw;
        run.stalled = false;
        stalled = true;
      }
      switch (result) {
        case nlopt::XTOL_REACHED: message = "SLSQP: x tolerance reached"; break;
        case nlopt::FTOL_REACHED: message = "SLSQP: relative f tolerance reached"; break;
        case nlopt::SUCCESS: message = "SLSQP: converged"; break;
        case nlopt::ROUNDOFF_LIMITED: message = "SLSQP: stopped, limited by round-off"; break;
        default: message = "SLSQP result code " + std::to_string(static_cast<int>(result)); break;
      }
      if (stalled) {
        message = "SLSQP: no better point in " + std::to_string(options_.stall_gradients) +
                  " gradients";
      }
      const bool gained = run.best_set && ((run.best_feasible && !before_feasible) ||
                                           run.best_key < before - options_.restart_gain * std::abs(before));
      if (!gained || restarts >= options_.max_restarts) break;
    }
  } catch (const BudgetExhausted&) {
    run.budget_hit = true;
  } catch (const nlopt::forced_stop&) {
    if (run.error) std::rethrow_exception(run.error);
  } catch (const std::runtime_error& e) {
    if (run.error) std::rethrow_exception(run.error);
    termination = TerminationType::kFailure;
    message = std::string("SLSQP failure: ") + e.what();
  }
  if (restarts > 0) message += " (after " + std::to_string(restarts) + " restart(s))";
  if (run.error) std::rethrow_exception(run.error);
  if (run.budget_hit) {
    termination = TerminationType::kMaxEvaluations;
    message = "used max_evaluations = " + std::to_string(options_.max_evaluations) +
              " (a gradient costs " + std::to_string(n) + " evaluations; " +
              std::to_string(restarts) + " restart(s))";
  }

  summary->has_solution = run.best_set;
  if (run.best_set) {
    summary->termination = termination;
    summary->message = message;
    summary->best_x = run.best_x;
    summary->best_merit = run.best_merit;
    summary->best_value = run.best_eval.value;
    summary->best_inequality = run.best_eval.inequality;
    summary->best_equality = run.best_eval.equality;
    summary->max_violation = MaxScaledViolation(problem, run.best_eval);
    summary->feasible = IsFeasible(problem, run.best_eval);
  } else {
    summary->termination = TerminationType::kFailure;
    summary->best_x = x_start;
    summary->message = "no successful evaluation in " + std::to_string(summary->evaluations) +
                       " evaluations (" + message + ")";
  }
  summary->wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace rfekit::optim
