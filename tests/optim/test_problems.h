#pragma once
// Problems with known optima for the optimiser tests (closed forms stated at each).

#include <atomic>
#include <cmath>

#include "optim/problem.h"

namespace rfekit::optim::testing {

inline Variable Var(const char* name, double lower, double upper) { return Variable{name, lower, upper, 0.0}; }

// Rosenbrock f = 100 (y - x^2)^2 + (1 - x)^2 on [-2, 2]^2; minimum f = 0 at (1, 1).
inline Problem Rosenbrock() {
  Problem p;
  p.variables = {Var("x", -2.0, 2.0), Var("y", -2.0, 2.0)};
  p.objective = [](const Eigen::VectorXd& x, int, Evaluation* out) {
    out->value = 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
    return EvaluationStatus::kSuccess;
  };
  return p;
}

// f = (x - 3)^2 + (y + 1)^2 on [0, 2]^2: minimum on the bounds at (2, 0), f = 2.
inline Problem BoundOptimum() {
  Problem p;
  p.variables = {Var("x", 0.0, 2.0), Var("y", 0.0, 2.0)};
  p.objective = [](const Eigen::VectorXd& x, int, Evaluation* out) {
    out->value = std::pow(x[0] - 3.0, 2) + std::pow(x[1] + 1.0, 2);
    return EvaluationStatus::kSuccess;
  };
  return p;
}

// f = (x - 2)^2 + (y - 1)^2, g = x + y - 1 <= 0 on [-3, 3]^2.
// KKT: x* = (1, 0), multiplier 2, f* = 2. With the exterior penalty w max(0, g)^2 (s = 1):
// stationarity 2(x - 2) + 2 w g = 0 = 2(y - 1) + 2 w g gives x = y + 1, g = 2y, y = 1/(1 + 2w).
inline Problem ConstrainedQuadratic(double weight = 100.0) {
  Problem p;
  p.variables = {Var("x", -3.0, 3.0), Var("y", -3.0, 3.0)};
  p.inequalities = {Constraint{"x + y <= 1", 1.0, 0.0, weight}};
  p.objective = [](const Eigen::VectorXd& x, int, Evaluation* out) {
    out->value = std::pow(x[0] - 2.0, 2) + std::pow(x[1] - 1.0, 2);
    out->inequality[0] = x[0] + x[1] - 1.0;
    return EvaluationStatus::kSuccess;
  };
  return p;
}
inline Eigen::Vector2d PenalisedQuadraticOptimum(double weight = 100.0) {
  const double y = 1.0 / (1.0 + 2.0 * weight);
  return {y + 1.0, y};
}

// f = x^2 + y^2, h = x + 2 y - 2 = 0 on [-3, 3]^2: x* = (2/5, 4/5), f* = 4/5.
inline Problem EqualityQuadratic(double tolerance = 1e-6) {
  Problem p;
  p.variables = {Var("x", -3.0, 3.0), Var("y", -3.0, 3.0)};
  p.equalities = {Constraint{"x + 2y = 2", 1.0, tolerance, 100.0}};
  p.objective = [](const Eigen::VectorXd& x, int, Evaluation* out) {
    out->value = x[0] * x[0] + x[1] * x[1];
    out->equality[0] = x[0] + 2.0 * x[1] - 2.0;
    return EvaluationStatus::kSuccess;
  };
  return p;
}

// Separable quadratic in n dimensions with optimum c_i = 0.1 (i + 1) - 0.35 (inside [-1, 1]).
inline Problem SeparableQuadratic(int n) {
  Problem p;
  for (int i = 0; i < n; ++i) p.variables.push_back(Var("x", -1.0, 1.0));
  p.objective = [](const Eigen::VectorXd& x, int, Evaluation* out) {
    double f = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) f += (i + 1.0) * std::pow(x[i] - (0.1 * (i + 1) - 0.35), 2);
    // A coupling term so that the exploration order matters.
    f += 0.3 * x[0] * x[x.size() - 1];
    out->value = f;
    return EvaluationStatus::kSuccess;
  };
  return p;
}

// Wraps p->objective so that every call increments *calls (single-threaded use).
inline void CountCalls(Problem* p, int* calls) {
  const Objective inner = p->objective;
  p->objective = [inner, calls](const Eigen::VectorXd& x, int worker, Evaluation* out) {
    ++*calls;
    return inner(x, worker, out);
  };
}

}  // namespace rfekit::optim::testing
