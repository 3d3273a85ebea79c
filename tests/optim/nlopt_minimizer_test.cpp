// NLopt methods behind the Minimizer interface, each on problems with known optima.
#include "optim/nlopt_minimizer.h"

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "optim/minimizer_registry.h"
#include "tests/optim/test_problems.h"

namespace rfekit::optim {
namespace {

using testing::BoundOptimum;
using testing::ConstrainedQuadratic;
using testing::EqualityQuadratic;
using testing::PenalisedQuadraticOptimum;
using testing::Rosenbrock;

NloptOptions Options(NloptAlgorithm algorithm, int max_evaluations = 20000) {
  NloptOptions o;
  o.algorithm = algorithm;
  o.x_tolerance = 1e-7;  // in units of the initial step (0.1 of the range)
  o.max_evaluations = max_evaluations;
  return o;
}

Summary Solve(NloptAlgorithm algorithm, const Problem& p, const Eigen::VectorXd& x0, int budget = 20000) {
  Summary s;
  NloptMinimizer(Options(algorithm, budget)).Minimize(p, x0, &s);
  return s;
}

// Derivative-free local methods stopped at x_tolerance 1e-7 * 0.1 * range: the point is known to
// ~1e-6 on well-conditioned problems, ~1e-4 along Rosenbrock's valley.
constexpr double kWellConditioned = 1e-5;
constexpr double kValley = 2e-3;

TEST(NloptCobyla, SolvesBoundedRosenbrock) {
  const Summary s = Solve(NloptAlgorithm::kCobyla, Rosenbrock(), Eigen::Vector2d(-1.2, 1.0));
  EXPECT_NEAR(s.best_x[0], 1.0, kValley) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 1.0, 2 * kValley);
}

TEST(NloptCobyla, FindsAnOptimumOnTheBounds) {
  const Summary s = Solve(NloptAlgorithm::kCobyla, BoundOptimum(), Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(s.best_x[0], 2.0, kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.0, kWellConditioned);
}

TEST(NloptCobyla, MeetsTheKktPointOfAnActiveInequality) {
  Problem p = ConstrainedQuadratic();
  p.inequalities[0].tolerance = 1e-8;  // feasibility verdict allows COBYLA's round-off
  const Summary s = Solve(NloptAlgorithm::kCobyla, p, Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(s.best_x[0], 1.0, kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.0, kWellConditioned);
  EXPECT_TRUE(s.feasible);
  EXPECT_NEAR(s.best_value, 2.0, 4 * kWellConditioned);
}

TEST(NloptCobyla, MeetsTheOptimumOfAnEquality) {
  const Summary s = Solve(NloptAlgorithm::kCobyla, EqualityQuadratic(), Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(s.best_x[0], 0.4, kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.8, kWellConditioned);
  EXPECT_TRUE(s.feasible);
}

TEST(NloptAuglagBobyqa, MeetsTheKktPointOfAnActiveInequality) {
  Problem p = ConstrainedQuadratic();
  p.inequalities[0].tolerance = 1e-6;
  const Summary s = Solve(NloptAlgorithm::kAuglagBobyqa, p, Eigen::Vector2d(0.0, 0.0));
  constexpr double kAuglag = 1e-4;  // outer iterations stop once the violation is within 1e-6
  EXPECT_NEAR(s.best_x[0], 1.0, kAuglag) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.0, kAuglag);
  EXPECT_TRUE(s.feasible);
}

TEST(NloptAuglagBobyqa, MeetsTheOptimumOfAnEquality) {
  const Summary s = Solve(NloptAlgorithm::kAuglagBobyqa, EqualityQuadratic(1e-6), Eigen::Vector2d(0.0, 0.0));
  constexpr double kAuglag = 1e-4;
  EXPECT_NEAR(s.best_x[0], 0.4, kAuglag) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.8, kAuglag);
  EXPECT_TRUE(s.feasible);
}

TEST(NloptAuglagSbplx, MeetsTheOptimumOfAnEquality) {
  const Summary s = Solve(NloptAlgorithm::kAuglagSbplx, EqualityQuadratic(1e-6), Eigen::Vector2d(0.0, 0.0));
  constexpr double kAuglag = 1e-4;
  EXPECT_NEAR(s.best_x[0], 0.4, kAuglag) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.8, kAuglag);
  EXPECT_TRUE(s.feasible);
}

TEST(NloptSbplx, SolvesBoundedRosenbrock) {
  const Summary s = Solve(NloptAlgorithm::kSbplx, Rosenbrock(), Eigen::Vector2d(-1.2, 1.0));
  EXPECT_NEAR(s.best_x[0], 1.0, kValley) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 1.0, 2 * kValley);
}

TEST(NloptSbplx, ConvergesToThePenalisedOptimumOfAConstrainedQuadratic) {
  const Summary s = Solve(NloptAlgorithm::kSbplx, ConstrainedQuadratic(), Eigen::Vector2d(0.0, 0.0));
  const Eigen::Vector2d expected = PenalisedQuadraticOptimum();
  EXPECT_NEAR(s.best_x[0], expected[0], kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], expected[1], kWellConditioned);
}

TEST(NloptSbplx, FindsAnOptimumOnTheBounds) {
  const Summary s = Solve(NloptAlgorithm::kSbplx, BoundOptimum(), Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(s.best_x[0], 2.0, kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.0, kWellConditioned);
}

TEST(NloptNelderMead, ConvergesToThePenalisedOptimumOfAConstrainedQuadratic) {
  const Summary s = Solve(NloptAlgorithm::kNelderMead, ConstrainedQuadratic(), Eigen::Vector2d(0.0, 0.0));
  const Eigen::Vector2d expected = PenalisedQuadraticOptimum();
  EXPECT_NEAR(s.best_x[0], expected[0], kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], expected[1], kWellConditioned);
}

TEST(NloptNelderMead, SolvesBoundedRosenbrock) {
  const Summary s = Solve(NloptAlgorithm::kNelderMead, Rosenbrock(), Eigen::Vector2d(-1.2, 1.0));
  EXPECT_NEAR(s.best_x[0], 1.0, kValley) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 1.0, 2 * kValley);
}

TEST(NloptBobyqa, SolvesBoundedRosenbrock) {
  const Summary s = Solve(NloptAlgorithm::kBobyqa, Rosenbrock(), Eigen::Vector2d(-1.2, 1.0));
  EXPECT_NEAR(s.best_x[0], 1.0, kValley) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 1.0, 2 * kValley);
}

TEST(NloptBobyqa, FindsAnOptimumOnTheBounds) {
  const Summary s = Solve(NloptAlgorithm::kBobyqa, BoundOptimum(), Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(s.best_x[0], 2.0, kWellConditioned) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 0.0, kWellConditioned);
}

TEST(NloptMinimizer, RespectsTheEvaluationBudgetExactly) {
  Problem p = Rosenbrock();
  int calls = 0;
  testing::CountCalls(&p, &calls);
  const Summary s = Solve(NloptAlgorithm::kSbplx, p, Eigen::Vector2d(-1.2, 1.0), 57);
  EXPECT_EQ(s.evaluations, 57);
  EXPECT_EQ(calls, 57);
  EXPECT_EQ(s.termination, TerminationType::kMaxEvaluations);
}

TEST(NloptMinimizer, FailedEvaluationsNeverWin) {
  // As for Hooke-Jeeves: x < 0.5 "diverges" with a tempting value.
  Problem p;
  p.variables = {testing::Var("x", -1.0, 1.0), testing::Var("y", -1.0, 1.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = x[0] < 0.5 ? -1e9 : x.squaredNorm();
    return x[0] < 0.5 ? EvaluationStatus::kFailure : EvaluationStatus::kSuccess;
  });
  for (const auto algorithm : {NloptAlgorithm::kSbplx, NloptAlgorithm::kNelderMead, NloptAlgorithm::kCobyla}) {
    const Summary s = Solve(algorithm, p, Eigen::Vector2d(1.0, 0.8), 2000);
    EXPECT_TRUE(s.has_solution) << NloptAlgorithmName(algorithm);
    EXPECT_GE(s.best_x[0], 0.5) << NloptAlgorithmName(algorithm);
    EXPECT_GE(s.best_value, 0.25) << NloptAlgorithmName(algorithm);
  }
}

TEST(NloptMinimizer, ObjectiveExceptionsPropagate) {
  Problem p = Rosenbrock();
  p.SetObjective([](const Eigen::VectorXd&, Evaluation*) -> EvaluationStatus {
    throw std::runtime_error("model exploded");
  });
  Summary s;
  EXPECT_THAT([&] { NloptMinimizer().Minimize(p, Eigen::Vector2d(0.0, 0.0), &s); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("model exploded")));
}

TEST(MinimizerRegistry, KnowsEveryMethodAndListsThemOnError) {
  EXPECT_THAT(MinimizerNames(), ::testing::ElementsAre("hooke-jeeves", "cobyla", "auglag-bobyqa", "auglag-sbplx",
                                                       "sbplx", "nelder-mead", "bobyqa", "slsqp"));
  for (const std::string& name : MinimizerNames()) {
    const auto m = MakeMinimizer(name);
    EXPECT_EQ(m->Method(), name);
    // Every method solves the bound-optimum problem from the registry defaults.
    Summary s;
    m->Minimize(BoundOptimum(), Eigen::Vector2d(1.0, 1.0), &s);
    EXPECT_NEAR(s.best_x[0], 2.0, 1e-2) << name;
    EXPECT_NEAR(s.best_x[1], 0.0, 1e-2) << name;
  }
  EXPECT_THAT([] { MakeMinimizer("newton"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("unknown optimisation method 'newton'; valid methods are: hooke-jeeves cobyla")));
  MinimizerOptions bad;
  bad.max_evaluations = 0;
  EXPECT_THAT([&] { MakeMinimizer("cobyla", bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("MinimizerOptions: max_evaluations = 0")));
}

}  // namespace
}  // namespace rfekit::optim
