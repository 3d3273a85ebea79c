#include "optim/hooke_jeeves.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "optim/thread_pool.h"

namespace rfekit::optim {

bool HookeJeevesOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(initial_step_fraction > 0.0 && initial_step_fraction <= 1.0)) {
    msg << "HookeJeevesOptions: initial_step_fraction = " << initial_step_fraction << ", must be in (0, 1]";
  } else if (!(step_reduction > 0.0 && step_reduction < 1.0)) {
    msg << "HookeJeevesOptions: step_reduction = " << step_reduction << ", must be in (0, 1)";
  } else if (!(step_tolerance > 0.0 && step_tolerance < 1.0)) {
    msg << "HookeJeevesOptions: step_tolerance = " << step_tolerance << ", must be in (0, 1)";
  } else if (max_evaluations < 1) {
    msg << "HookeJeevesOptions: max_evaluations = " << max_evaluations << ", must be >= 1";
  } else if (threads < 1) {
    msg << "HookeJeevesOptions: threads = " << threads << ", must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

HookeJeeves::HookeJeeves(const HookeJeevesOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Point {
  Eigen::VectorXd x;
  double merit = kInf;  // penalised value; +inf for failed or not yet evaluated
  bool ok = false;      // successful evaluation
  Evaluation eval;
};

// One poll candidate of a window.
struct Candidate {
  int coordinate = -1;  // -1: the exploration's start point itself (pattern point of unknown value)
  bool evaluated = false;
  Point point;
};

class Search {
 public:
  Search(const Problem& problem, const HookeJeevesOptions& options, const RunControl& control, Summary* summary)
      : problem_(problem),
        options_(options),
        control_(control),
        summary_(summary),
        n_(problem.NumVariables()),
        threads_(control.allow_threads ? options.threads : 1),
        window_(threads_ > 1 ? threads_ : 1),
        evaluators_(RunEvaluators(problem, control, threads_, "HookeJeeves", &own_evaluators_, &first_worker_)) {
    if (threads_ > 1) pool_ = std::make_unique<ThreadPool>(threads_);
    candidates_.resize(static_cast<std::size_t>(2 * window_ + 1));
    for (Candidate& c : candidates_) c.point.eval = problem.MakeEvaluation();
  }

  void Run(const Eigen::VectorXd& x0) {
    Point base;
    base.x = problem_.Project(x0);
    base.eval = problem_.MakeEvaluation();
    step0_ = options_.initial_step_fraction * problem_.StepRanges();
    step_ = step0_;
    Evaluate(&base);
    ++summary_->evaluations;
    if (!base.ok) ++summary_->failed_evaluations;
    Point trial = base;
    Point pattern = base;
    int iteration = 0;
    TerminationType termination = TerminationType::kConverged;
    std::ostringstream message;
    for (;;) {
      const double ratio = (step_.array() / step0_.array()).maxCoeff();
      if (ratio < options_.step_tolerance) {
        message << "max step / initial step = " << ratio << " < step_tolerance = " << options_.step_tolerance;
        break;
      }
      // Exploratory move around the base (docs/optimisation.md, step 2).
      trial = base;
      bool budget_left = Explore(&trial, /*value_known=*/true);
      Record(++iteration, base.merit < trial.merit ? base : trial);
      if (!budget_left) {
        if (trial.merit < base.merit) std::swap(base, trial);
        termination = TerminationType::kMaxEvaluations;
        break;
      }
      if (!(trial.merit < base.merit)) {
        step_ *= options_.step_reduction;  // step 4: shrink all steps
        continue;
      }
      // Pattern moves (step 3), acceleration factor 1: x_p = x_n + (x_n - x_b), x_b = x_n.
      for (;;) {
        pattern.x = problem_.Project(trial.x + (trial.x - base.x));
        std::swap(base, trial);  // base = x_n (trial now holds the old base, reused as storage)
        const bool known = pattern.x == base.x;
        if (known) {
          pattern.merit = base.merit;
          pattern.ok = base.ok;
          pattern.eval = base.eval;
        } else {
          pattern.merit = kInf;
          pattern.ok = false;
        }
        budget_left = Explore(&pattern, known);
        Record(++iteration, base.merit < pattern.merit ? base : pattern);
        if (!(pattern.merit < base.merit)) break;  // return to the base
        std::swap(trial, pattern);                   // x_n = the explored pattern point
        if (!budget_left) {
          std::swap(base, trial);
          break;
        }
      }
      if (!budget_left) {
        termination = TerminationType::kMaxEvaluations;
        break;
      }
    }
    if (termination == TerminationType::kMaxEvaluations) {
      message << "used max_evaluations = " << options_.max_evaluations;
    }
    Finish(base, termination, message.str());
  }

 private:
  bool BudgetLeft() const { return summary_->evaluations < options_.max_evaluations; }

  // Evaluates p on the run's worker `worker` (0 for sequential evaluations; the thread-pool worker in
  // the parallel poll, so two concurrent evaluations never share an evaluator).
  void Evaluate(Point* p, int worker = 0) {
    p->ok = EvaluateObjective(problem_, evaluators_[first_worker_ + worker], p->x, &p->eval);
    p->merit = p->ok ? PenalisedValue(problem_, p->eval) : kInf;
    if (std::isnan(p->merit)) p->merit = kInf;
  }

  // Exploratory move around p (in: start point, value known or not; out: explored point).
  // Returns false when the budget ran out (p then holds the best point accepted so far).
  bool Explore(Point* p, bool value_known) {
    bool need_start = !value_known;
    int i = 0;
    while (i < n_ || need_start) {
      // Window of poll candidates in the sequential order.
      int count = 0;
      if (need_start) {
        Candidate& c = candidates_[count++];
        c.coordinate = -1;
        c.point.x = p->x;
      }
      const int end = std::min(n_, i + window_);
      for (int k = i; k < end; ++k) {
        for (const double sign : {1.0, -1.0}) {
          const double y = std::clamp(p->x[k] + sign * step_[k], problem_.variables[k].lower,
                                      problem_.variables[k].upper);
          if (y == p->x[k]) continue;  // projection gave the same point: nothing to try
          Candidate& c = candidates_[count++];
          c.coordinate = k;
          c.point.x = p->x;
          c.point.x[k] = y;
        }
      }
      for (int k = 0; k < count; ++k) candidates_[k].evaluated = false;
      const int remaining = options_.max_evaluations - summary_->evaluations;
      const int speculate = std::min(count, remaining);
      if (pool_ && speculate > 1) {
        pool_->ParallelFor(speculate, [this](int index, int worker) {
          Evaluate(&candidates_[index].point, worker);
          candidates_[index].evaluated = true;
        });
      }
      // Replay the sequential acceptance logic.
      int next = end;
      int replayed = 0;
      for (; replayed < count; ++replayed) {
        Candidate& c = candidates_[replayed];
        if (!BudgetLeft()) {
          summary_->speculative_evaluations += CountEvaluated(replayed, count);
          return false;
        }
        if (!c.evaluated) {
          Evaluate(&c.point);
          c.evaluated = true;
        }
        ++summary_->evaluations;
        if (!c.point.ok) ++summary_->failed_evaluations;
        if (c.coordinate < 0) {
          std::swap(p->merit, c.point.merit);
          std::swap(p->ok, c.point.ok);
          std::swap(p->eval, c.point.eval);
          need_start = false;
          continue;
        }
        if (c.point.merit < p->merit) {  // first improvement accepted
          std::swap(p->x, c.point.x);
          std::swap(p->merit, c.point.merit);
          std::swap(p->ok, c.point.ok);
          std::swap(p->eval, c.point.eval);
          next = c.coordinate + 1;
          ++replayed;
          break;
        }
      }
      summary_->speculative_evaluations += CountEvaluated(replayed, count);
      i = next;
    }
    return true;
  }

  int CountEvaluated(int from, int to) const {
    int n = 0;
    for (int k = from; k < to; ++k) n += candidates_[k].evaluated ? 1 : 0;
    return n;
  }

  void Record(int iteration, const Point& best) {
    IterationRecord r;
    r.iteration = iteration;
    r.evaluations = summary_->evaluations;
    r.best_merit = best.merit;
    r.best_value = best.ok ? best.eval.value : kInf;
    r.step = (step_.array() / step0_.array()).maxCoeff();
    if (options_.record_history) summary_->history.push_back(r);
    if (control_.progress) control_.progress(Progress{control_.start_index, r.evaluations, r.best_merit});
  }

  void Finish(const Point& base, TerminationType termination, const std::string& message) {
    Summary& s = *summary_;
    s.best_x = base.x;
    s.has_solution = base.ok;
    if (base.ok) {
      s.termination = termination;
      s.message = message;
      s.best_merit = base.merit;
      s.best_value = base.eval.value;
      s.best_inequality = base.eval.inequality;
      s.best_equality = base.eval.equality;
      s.max_violation = MaxScaledViolation(problem_, base.eval);
      s.feasible = IsFeasible(problem_, base.eval);
    } else {
      s.termination = TerminationType::kFailure;
      s.message = "no successful evaluation in " + std::to_string(s.evaluations) + " evaluations (" + message + ")";
    }
  }

  const Problem& problem_;
  const HookeJeevesOptions& options_;
  const RunControl& control_;
  Summary* summary_;
  int n_;
  int threads_;
  int window_;  // coordinates per speculative window
  std::unique_ptr<EvaluatorPool> own_evaluators_;  // when control.evaluators is null
  int first_worker_ = 0;                           // pool index of the run's worker 0
  EvaluatorPool& evaluators_;                      // threads_ entries from first_worker_
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Candidate> candidates_;
  Eigen::VectorXd step0_;
  Eigen::VectorXd step_;
};

}  // namespace

void HookeJeeves::Minimize(const Problem& problem, const Eigen::VectorXd& x0, const RunControl& control,
                           Summary* summary) const {
  CheckMinimizeInput(problem, x0, "HookeJeeves");
  const auto start = std::chrono::steady_clock::now();
  *summary = Summary{};
  summary->method = Method();
  Search search(problem, options_, control, summary);
  search.Run(x0);
  summary->wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace rfekit::optim
