// Problem definition: validation messages and the exterior penalty of MODELS.md 7.2.
#include "optim/problem.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rfekit::optim {
namespace {

Problem TwoConstraints() {
  Problem p;
  p.variables = {Variable{"m0", -1.0, 1.0, 0.0}};
  p.inequalities = {Constraint{"height", 0.1, 0.0, 100.0}};
  p.equalities = {Constraint{"drum stop", 0.05, 0.01, 50.0}};
  p.objective = [](const Eigen::VectorXd&, int, Evaluation* out) {
    out->value = 1.0;
    return EvaluationStatus::kSuccess;
  };
  return p;
}

TEST(Problem, PenaltyIsTheDocumentedExteriorQuadratic) {
  const Problem p = TwoConstraints();
  Evaluation e = p.MakeEvaluation();
  e.value = 1.5;
  e.inequality[0] = 0.02;  // violated by 0.2 scales
  e.equality[0] = -0.035;  // |h| - tol = 0.025 = 0.5 scales
  EXPECT_NEAR(PenalisedValue(p, e), 1.5 + 100.0 * 0.04 + 50.0 * 0.25, 1e-12);
  EXPECT_NEAR(MaxScaledViolation(p, e), 0.5, 1e-12);
  EXPECT_FALSE(IsFeasible(p, e));
  e.inequality[0] = -3.0;
  e.equality[0] = 0.009;  // inside the tolerance band
  EXPECT_EQ(PenalisedValue(p, e), 1.5);
  EXPECT_TRUE(IsFeasible(p, e));
}

TEST(Problem, ValidationNamesTheOffendingEntry) {
  Problem p = TwoConstraints();
  std::string error;
  EXPECT_TRUE(p.IsValid(&error));
  p.variables[0].upper = -2.0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("variable 0 'm0': bounds [-1, -2]"));
  p = TwoConstraints();
  p.equalities[0].scale = 0.0;
  EXPECT_THAT([&] { p.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                         ::testing::HasSubstr("equality constraint 0 'drum stop': scale = 0")));
  p = TwoConstraints();
  p.objective = nullptr;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("no objective"));
}

TEST(Problem, NonFiniteSuccessCountsAsFailure) {
  Problem p = TwoConstraints();
  p.objective = [](const Eigen::VectorXd&, int, Evaluation* out) {
    out->value = 1.0;
    out->inequality[0] = std::numeric_limits<double>::quiet_NaN();
    return EvaluationStatus::kSuccess;
  };
  Evaluation e;
  EXPECT_FALSE(EvaluateObjective(p, Eigen::VectorXd::Zero(1), 0, &e));
  EXPECT_TRUE(std::isinf(e.value));
}

}  // namespace
}  // namespace rfekit::optim
