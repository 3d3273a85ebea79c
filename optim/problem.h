#pragma once
// A bound-constrained nonlinear programme with state constraints, as the optimisers see it:
// minimise Omega(x) s.t. g_i(x) <= 0, h_j(x) = 0 (within tolerances), lower <= x <= upper
// (paper eqs. 5, 6, 13). Knows nothing about cranes.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace rfekit::optim {

// One decision variable with finite box bounds (paper eq. 13.2 / 20).
struct Variable {
  std::string name;     // used in messages and reports
  double lower = 0.0;   // lower bound [unit of the variable], finite
  double upper = 1.0;   // upper bound [unit of the variable], finite, > lower
  double scale = 0.0;   // step range [unit]: initial steps are fractions of it; 0 means upper - lower
  double StepRange() const { return scale > 0.0 ? scale : upper - lower; }
};

// One inequality g(x) <= 0 or equality h(x) = 0 (docs/rfe-model.md sec. 9).
struct Constraint {
  std::string name;        // used in messages and reports
  double scale = 1.0;      // s [unit of g or h], > 0: violations are measured in units of s
  double tolerance = 0.0;  // [unit of g or h], >= 0: feasible if g <= tolerance, resp. |h| <= tolerance;
                           // the equality penalty uses max(0, |h| - tolerance)
  double weight = 100.0;   // w >= 0: exterior-penalty weight (docs/optimisation.md)
  // Inequalities only: K >= 0. K > 0: g is the largest of K terms g_k that the evaluator reports
  // in Evaluation::inequality_terms (e.g. a bound on a value over each of K time bins); "slsqp"
  // constrains each g_k <= tolerance, smooth where their max is not.
  int terms = 0;
};

// What an objective evaluation reports.
enum class EvaluationStatus {
  kSuccess,  // value, inequality and equality are filled and finite
  kFailure,  // infeasible or diverged candidate (e.g. a simulation blew up): treated as +inf
};

// Output of one evaluation. The optimiser sizes the vectors before the call; the callback fills
// them and must not resize them.
struct Evaluation {
  double value = std::numeric_limits<double>::infinity();  // Omega(x)
  Eigen::VectorXd inequality;                             // g_i(x), i = 0..n_g-1
  Eigen::VectorXd equality;                               // h_j(x), j = 0..n_h-1
  // c_k(x), k = 0..K-1, when the problem declares K = Problem::objective_terms > 0: a minimax
  // objective, value = max_k c_k (e.g. a distance's largest value in each of K time bins).
  Eigen::VectorXd terms;
  // The terms g_k of the inequalities with Constraint::terms > 0, stacked in constraint order
  // (Problem::InequalityTermCount() values).
  Eigen::VectorXd inequality_terms;
};

// One worker's evaluation state (Pinocchio's Data to the Problem's Model): it may keep mutable
// scratch (simulation workspaces, cached vectors) because it is used by one thread at a time. The
// optimisers never share an evaluator between concurrent evaluations (see EvaluatorPool).
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Omega, g and h at x into *out, whose vectors the optimiser sized before the call (never resize
  // them). Must be deterministic in x (the results of every optimiser are then deterministic and
  // independent of the thread count), whatever this evaluator evaluated before. A returned kSuccess
  // with a non-finite value or constraint is treated as kFailure. Exceptions propagate out of
  // Minimize.
  virtual EvaluationStatus Evaluate(const Eigen::VectorXd& x, Evaluation* out) = 0;

 protected:
  Evaluator() = default;
  Evaluator(const Evaluator&) = default;
  Evaluator& operator=(const Evaluator&) = default;
};

// Makes one new evaluator per call. Must be safe to call from any thread, and never returns null.
using EvaluatorFactory = std::function<std::unique_ptr<Evaluator>()>;

// A stateless objective: Omega, g and h at x, same contract as Evaluator::Evaluate. Used through
// Problem::SetObjective, it is called concurrently from several threads, so it must be safe to call
// concurrently (no shared mutable state).
using ObjectiveFunction = std::function<EvaluationStatus(const Eigen::VectorXd& x, Evaluation* out)>;

struct Problem {
  std::vector<Variable> variables;
  std::vector<Constraint> inequalities;  // g_i(x) <= 0
  std::vector<Constraint> equalities;    // h_j(x) = 0
  // K >= 0: Omega is the largest of K terms the evaluator reports in Evaluation::terms (a
  // minimax; "slsqp" minimises it in epigraph form). 0: a plain objective.
  int objective_terms = 0;
  // Makes the evaluators of the optimisers' workers (one per worker, see EvaluatorPool). The
  // problem itself is constant: all mutable evaluation state lives in the evaluators.
  EvaluatorFactory make_evaluator;

  // Convenience for stateless objectives: make_evaluator then makes evaluators that all call (a
  // shared copy of) `function`, which must therefore be safe to call concurrently.
  void SetObjective(ObjectiveFunction function);

  int NumVariables() const { return static_cast<int>(variables.size()); }
  int InequalityTermCount() const;  // the sum of the inequalities' Constraint::terms
  // False (and a message naming the variable/constraint, its value and the rule) when unusable.
  bool IsValid(std::string* error) const;
  void Validate() const;  // throws std::invalid_argument with the IsValid message

  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  Eigen::VectorXd StepRanges() const;  // Variable::StepRange() of every variable
  Evaluation MakeEvaluation() const;   // vectors sized for this problem
  // x clipped into the bounds (projection, docs/rfe-model.md sec. 9).
  Eigen::VectorXd Project(const Eigen::VectorXd& x) const;
};

// Exterior quadratic penalty merit (docs/rfe-model.md sec. 9):
//   Omega + sum_i w_i (max(0, g_i)/s_i)^2 + sum_j w_j (max(0, |h_j| - tol_j)/s_j)^2.
double PenalisedValue(const Problem& problem, const Evaluation& evaluation);
// Largest violation in units of the constraint scales: max over max(0, g_i - tol_i)/s_i and
// max(0, |h_j| - tol_j)/s_j; 0 when feasible.
double MaxScaledViolation(const Problem& problem, const Evaluation& evaluation);
// g_i <= tol_i and |h_j| <= tol_j for all constraints.
bool IsFeasible(const Problem& problem, const Evaluation& evaluation);

// The evaluators of one problem for the workers 0..size()-1 of a run (the threads of an optimiser or
// of a multi-start), all made in the constructor so that handing them out needs no locking. Worker w
// uses operator[](w) only; two threads never use the same worker index at once.
class EvaluatorPool {
 public:
  // workers >= 1 evaluators from problem.make_evaluator, made on the calling thread in worker order.
  // Throws std::invalid_argument if workers < 1, the factory is not set or it returns null.
  EvaluatorPool(const Problem& problem, int workers);
  EvaluatorPool(const EvaluatorPool&) = delete;
  EvaluatorPool& operator=(const EvaluatorPool&) = delete;
  EvaluatorPool(EvaluatorPool&&) = default;
  EvaluatorPool& operator=(EvaluatorPool&&) = default;

  int size() const { return static_cast<int>(evaluators_.size()); }
  // The evaluator of `worker`, 0 <= worker < size() (checked by an assertion in debug builds).
  Evaluator& operator[](int worker);

 private:
  std::vector<std::unique_ptr<Evaluator>> evaluators_;
};

// Calls evaluator.Evaluate and normalises the outcome: returns true on a successful, finite
// evaluation (otherwise out->value = +inf). Sizes *out if needed (allocation only the first time).
// Throws std::logic_error if the evaluator resized the constraint vectors.
bool EvaluateObjective(const Problem& problem, Evaluator& evaluator, const Eigen::VectorXd& x, Evaluation* out);

}  // namespace rfekit::optim
