#pragma once
// A bound-constrained nonlinear programme with state constraints, as the optimisers see it:
// minimise Omega(x) s.t. g_i(x) <= 0, h_j(x) = 0 (within tolerances), lower <= x <= upper
// (paper eqs. 5, 6, 13). Knows nothing about cranes.

#include <functional>
#include <limits>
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

// One inequality g(x) <= 0 or equality h(x) = 0 (MODELS.md 7.2).
struct Constraint {
  std::string name;        // used in messages and reports
  double scale = 1.0;      // s [unit of g or h], > 0: violations are measured in units of s
  double tolerance = 0.0;  // [unit of g or h], >= 0: feasible if g <= tolerance, resp. |h| <= tolerance;
                           // the equality penalty uses max(0, |h| - tolerance)
  double weight = 100.0;   // w >= 0: exterior-penalty weight (MODELS.md 7.2 proposes 100)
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
};

// The objective callback. Called concurrently from several threads, each call with a distinct
// worker index in [0, threads) (the threads of the optimiser or of the multi-start), so per-worker
// scratch indexed by `worker` needs no lock. Must be deterministic in x (results of every
// optimiser are then deterministic and independent of the thread count). A returned kSuccess with
// a non-finite value or constraint is treated as kFailure. Exceptions propagate out of Minimize.
using Objective = std::function<EvaluationStatus(const Eigen::VectorXd& x, int worker, Evaluation* out)>;

struct Problem {
  std::vector<Variable> variables;
  std::vector<Constraint> inequalities;  // g_i(x) <= 0
  std::vector<Constraint> equalities;    // h_j(x) = 0
  Objective objective;

  int NumVariables() const { return static_cast<int>(variables.size()); }
  // False (and a message naming the variable/constraint, its value and the rule) when unusable.
  bool IsValid(std::string* error) const;
  void Validate() const;  // throws std::invalid_argument with the IsValid message

  Eigen::VectorXd Lower() const;
  Eigen::VectorXd Upper() const;
  Eigen::VectorXd StepRanges() const;  // Variable::StepRange() of every variable
  Evaluation MakeEvaluation() const;   // vectors sized for this problem
  // x clipped into the bounds (projection, MODELS.md 7.2).
  Eigen::VectorXd Project(const Eigen::VectorXd& x) const;
};

// Exterior quadratic penalty merit of MODELS.md 7.2:
//   Omega + sum_i w_i (max(0, g_i)/s_i)^2 + sum_j w_j (max(0, |h_j| - tol_j)/s_j)^2.
double PenalisedValue(const Problem& problem, const Evaluation& evaluation);
// Largest violation in units of the constraint scales: max over max(0, g_i - tol_i)/s_i and
// max(0, |h_j| - tol_j)/s_j; 0 when feasible.
double MaxScaledViolation(const Problem& problem, const Evaluation& evaluation);
// g_i <= tol_i and |h_j| <= tol_j for all constraints.
bool IsFeasible(const Problem& problem, const Evaluation& evaluation);

// Calls the objective and normalises the outcome: returns true on a successful, finite evaluation.
// Sizes *out if needed (allocation only the first time).
bool EvaluateObjective(const Problem& problem, const Eigen::VectorXd& x, int worker, Evaluation* out);

}  // namespace rfekit::optim
