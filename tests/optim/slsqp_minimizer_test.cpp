// SLSQP with finite-difference gradients (optim/slsqp_minimizer.h): smooth constrained optima,
// minimax objectives in epigraph form and inequalities given term by term, against closed forms.
#include "optim/slsqp_minimizer.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "optim/minimizer_registry.h"
#include "test_problems.h"

namespace rfekit::optim {
namespace {

using testing::Var;

SlsqpOptions Options(int budget = 2000, int threads = 1) {
  SlsqpOptions o;
  o.max_evaluations = budget;
  o.threads = threads;
  return o;
}

// KKT optimum of the constrained quadratic: (1, 0), f = 2. Gradients by forward differences of
// step 1e-6 in u (range 6) leave O(1e-6) in the point.
TEST(Slsqp, SolvesTheConstrainedQuadraticToItsKktPoint) {
  Summary s;
  SlsqpMinimizer(Options()).Minimize(testing::ConstrainedQuadratic(), Eigen::Vector2d(-2.0, 2.0), &s);
  ASSERT_TRUE(s.has_solution);
  EXPECT_TRUE(s.feasible);
  EXPECT_NEAR(s.best_x[0], 1.0, 1e-5);
  EXPECT_NEAR(s.best_x[1], 0.0, 1e-5);
  EXPECT_NEAR(s.best_value, 2.0, 1e-5);
  EXPECT_LT(s.evaluations, 200);
}

TEST(Slsqp, SolvesTheEqualityQuadratic) {
  Summary s;
  SlsqpMinimizer(Options()).Minimize(testing::EqualityQuadratic(1e-9), Eigen::Vector2d(2.0, -1.0), &s);
  ASSERT_TRUE(s.has_solution);
  EXPECT_NEAR(s.best_x[0], 0.4, 1e-5);
  EXPECT_NEAR(s.best_x[1], 0.8, 1e-5);
  EXPECT_NEAR(s.best_value, 0.8, 1e-5);
}

TEST(Slsqp, FindsTheBoundOptimumAndRosenbrock) {
  Summary s;
  SlsqpMinimizer(Options()).Minimize(testing::BoundOptimum(), Eigen::Vector2d(0.5, 1.5), &s);
  EXPECT_NEAR(s.best_x[0], 2.0, 1e-9);
  EXPECT_NEAR(s.best_x[1], 0.0, 1e-9);
  SlsqpMinimizer(Options(4000)).Minimize(testing::Rosenbrock(), Eigen::Vector2d(-1.2, 1.0), &s);
  // f ~ 1e-6 there: the forward differences (error ~ 1e-6) and ftol_rel end it near (1, 1).
  EXPECT_NEAR(s.best_x[0], 1.0, 1e-2);
  EXPECT_NEAR(s.best_x[1], 1.0, 2e-2);
}

// The best uniform approximation of t^2 on [0, 1] by a line c0 + c1 t is t - 1/8 (the error
// equioscillates at t = 0, 1/2, 1 with the value 1/8; Chebyshev). As a minimax over 101 samples
// (terms +r_k and -r_k, so that every term is smooth) it is a linear programme in (c0, c1, t).
Problem ChebyshevLineFit() {
  Problem p;
  p.variables = {Var("c0", -1.0, 1.0), Var("c1", -2.0, 2.0)};
  constexpr int kSamples = 101;
  p.objective_terms = 2 * kSamples;
  p.SetObjective([](const Eigen::VectorXd& c, Evaluation* out) {
    double worst = 0.0;
    for (int k = 0; k < kSamples; ++k) {
      const double t = k / (kSamples - 1.0);
      const double r = c[0] + c[1] * t - t * t;
      out->terms[2 * k] = r;
      out->terms[2 * k + 1] = -r;
      worst = std::max(worst, std::abs(r));
    }
    out->value = worst;
    return EvaluationStatus::kSuccess;
  });
  return p;
}

TEST(Slsqp, SolvesAMinimaxInEpigraphFormToTheChebyshevLine) {
  Summary s;
  SlsqpMinimizer(Options()).Minimize(ChebyshevLineFit(), Eigen::Vector2d(0.5, -1.0), &s);
  ASSERT_TRUE(s.has_solution);
  EXPECT_NEAR(s.best_x[0], -0.125, 1e-6);
  EXPECT_NEAR(s.best_x[1], 1.0, 1e-6);
  EXPECT_NEAR(s.best_value, 0.125, 1e-6);
  EXPECT_LT(s.evaluations, 100);
}

// max (cos b x + sin b y), b = 22.5 degrees, over the polygon of the tangents to the unit circle
// at 0, 1, ..., 90 degrees (one inequality with 91 terms): the optimum is the vertex where the
// tangents at 22 and 23 degrees meet, at angle b and radius 1/cos(0.5 degrees); the value is
// that radius.
Problem PolygonConstraint() {
  Problem p;
  p.variables = {Var("x", 0.0, 2.0), Var("y", 0.0, 2.0)};
  constexpr int kAngles = 91;
  Constraint g{"inside the polygon", 1.0, 1e-9, 100.0};
  g.terms = kAngles;
  p.inequalities = {g};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    const double b = 22.5 * std::numbers::pi / 180.0;
    out->value = -(std::cos(b) * x[0] + std::sin(b) * x[1]);
    double worst = -1e300;
    for (int k = 0; k < kAngles; ++k) {
      const double a = 0.5 * std::numbers::pi * k / (kAngles - 1.0);
      const double gk = std::cos(a) * x[0] + std::sin(a) * x[1] - 1.0;
      out->inequality_terms[k] = gk;
      worst = std::max(worst, gk);
    }
    out->inequality[0] = worst;
    return EvaluationStatus::kSuccess;
  });
  return p;
}

TEST(Slsqp, ConstrainsAnInequalityTermByTerm) {
  Summary s;
  SlsqpMinimizer(Options()).Minimize(PolygonConstraint(), Eigen::Vector2d(0.1, 0.2), &s);
  ASSERT_TRUE(s.has_solution);
  EXPECT_TRUE(s.feasible);
  const double deg = std::numbers::pi / 180.0, r = 1.0 / std::cos(0.5 * deg);
  EXPECT_NEAR(s.best_x[0], r * std::cos(22.5 * deg), 1e-6);
  EXPECT_NEAR(s.best_x[1], r * std::sin(22.5 * deg), 1e-6);
  EXPECT_NEAR(s.best_value, -r, 1e-6);
}

TEST(Slsqp, ResultsDoNotDependOnTheThreads) {
  Summary one, three;
  SlsqpMinimizer(Options(2000, 1)).Minimize(ChebyshevLineFit(), Eigen::Vector2d(0.5, -1.0), &one);
  SlsqpMinimizer(Options(2000, 3)).Minimize(ChebyshevLineFit(), Eigen::Vector2d(0.5, -1.0), &three);
  EXPECT_EQ(one.evaluations, three.evaluations);
  EXPECT_EQ(one.best_x, three.best_x);
  EXPECT_EQ(one.best_value, three.best_value);
}

TEST(Slsqp, StopsAtItsBudgetWithTheBestPointSoFar) {
  Summary s;
  SlsqpMinimizer(Options(7)).Minimize(testing::Rosenbrock(), Eigen::Vector2d(-1.2, 1.0), &s);
  EXPECT_EQ(s.termination, TerminationType::kMaxEvaluations);
  EXPECT_LE(s.evaluations, 7);
  ASSERT_TRUE(s.has_solution);
  EXPECT_LE(s.best_value, 24.2 + 1e-12);  // f(-1.2, 1) = 24.2: never worse than the start
  EXPECT_THAT(s.message, ::testing::HasSubstr("max_evaluations"));
}

// Evaluations fail for x > 1.5 (a simulation that diverges there): such points never win, and a
// failed forward difference is taken backwards. Optimum of (x - 2)^2 + y^2 on x <= 1.5: (1.5, 0).
TEST(Slsqp, FailedEvaluationsNeverWin) {
  Problem p;
  p.variables = {Var("x", 0.0, 3.0), Var("y", -1.0, 1.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    if (x[0] > 1.5) return EvaluationStatus::kFailure;
    out->value = std::pow(x[0] - 2.0, 2) + x[1] * x[1];
    return EvaluationStatus::kSuccess;
  });
  Summary s;
  SlsqpMinimizer(Options(500)).Minimize(p, Eigen::Vector2d(0.2, 0.5), &s);
  ASSERT_TRUE(s.has_solution);
  EXPECT_LE(s.best_x[0], 1.5);
  EXPECT_LT(s.best_value, std::pow(0.2 - 2.0, 2) + 0.25);
  EXPECT_GT(s.failed_evaluations, 0);
}

TEST(Slsqp, RejectsBadOptionsAndIsInTheRegistry) {
  SlsqpOptions o;
  o.difference_step = 0.0;
  EXPECT_THROW(SlsqpMinimizer{o}, std::invalid_argument);
  o = SlsqpOptions{};
  o.threads = 0;
  EXPECT_THROW(SlsqpMinimizer{o}, std::invalid_argument);
  EXPECT_EQ(MakeMinimizer("slsqp")->Method(), "slsqp");
}

}  // namespace
}  // namespace rfekit::optim
