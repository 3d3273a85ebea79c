// Problem definition: validation messages and the exterior penalty of docs/rfe-model.md sec. 9.
#include "optim/problem.h"

#include <memory>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rfekit::optim {
namespace {

Problem TwoConstraints() {
  Problem p;
  p.variables = {Variable{"m0", -1.0, 1.0, 0.0}};
  p.inequalities = {Constraint{"height", 0.1, 0.0, 100.0}};
  p.equalities = {Constraint{"drum stop", 0.05, 0.01, 50.0}};
  p.SetObjective([](const Eigen::VectorXd&, Evaluation* out) {
    out->value = 1.0;
    return EvaluationStatus::kSuccess;
  });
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
  p.make_evaluator = nullptr;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("no evaluator factory set"));
  p.SetObjective(nullptr);  // an empty function sets no factory
  EXPECT_FALSE(p.IsValid(&error));
}

TEST(Problem, NonFiniteSuccessCountsAsFailure) {
  Problem p = TwoConstraints();
  p.SetObjective([](const Eigen::VectorXd&, Evaluation* out) {
    out->value = 1.0;
    out->inequality[0] = std::numeric_limits<double>::quiet_NaN();
    return EvaluationStatus::kSuccess;
  });
  EvaluatorPool pool(p, 1);
  Evaluation e;
  EXPECT_FALSE(EvaluateObjective(p, pool[0], Eigen::VectorXd::Zero(1), &e));
  EXPECT_TRUE(std::isinf(e.value));
  EXPECT_EQ(e.inequality.size(), 1);  // sized by EvaluateObjective
  EXPECT_EQ(e.equality.size(), 1);
}

TEST(Problem, EvaluatorsThatResizeTheirOutputAreRejected) {
  Problem p = TwoConstraints();
  p.SetObjective([](const Eigen::VectorXd&, Evaluation* out) {
    out->value = 1.0;
    out->inequality.resize(3);
    return EvaluationStatus::kSuccess;
  });
  EvaluatorPool pool(p, 1);
  Evaluation e = p.MakeEvaluation();
  EXPECT_THAT([&] { EvaluateObjective(p, pool[0], Eigen::VectorXd::Zero(1), &e); },
              ::testing::ThrowsMessage<std::logic_error>(::testing::HasSubstr("resized the constraint or term vectors")));
}

// Counts the evaluators it made and gives each its serial number as the value.
class SerialEvaluator final : public Evaluator {
 public:
  explicit SerialEvaluator(int serial) : serial_(serial) {}
  EvaluationStatus Evaluate(const Eigen::VectorXd&, Evaluation* out) override {
    out->value = serial_;
    return EvaluationStatus::kSuccess;
  }

 private:
  int serial_;
};

TEST(EvaluatorPool, MakesOneDistinctEvaluatorPerWorkerInOrder) {
  Problem p = TwoConstraints();
  int made = 0;
  p.make_evaluator = [&made]() -> std::unique_ptr<Evaluator> { return std::make_unique<SerialEvaluator>(made++); };
  EvaluatorPool pool(p, 3);
  EXPECT_EQ(pool.size(), 3);
  EXPECT_EQ(made, 3);  // all made in the constructor, none later
  Evaluation e;
  for (int w = 0; w < 3; ++w) {
    ASSERT_TRUE(EvaluateObjective(p, pool[w], Eigen::VectorXd::Zero(1), &e));
    EXPECT_EQ(e.value, w);
  }
  EXPECT_EQ(made, 3);
}

TEST(EvaluatorPool, SetObjectiveEvaluatorsShareTheFunction) {
  Problem p = TwoConstraints();
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = 2.0 * x[0];
    out->inequality[0] = -x[0];
    out->equality[0] = 0.0;
    return EvaluationStatus::kSuccess;
  });
  const Problem copy = p;  // copies share the function; the copy stays usable
  p.SetObjective(nullptr);
  EvaluatorPool pool(copy, 2);
  Evaluation e;
  ASSERT_TRUE(EvaluateObjective(copy, pool[1], Eigen::VectorXd::Constant(1, 0.25), &e));
  EXPECT_EQ(e.value, 0.5);
  EXPECT_EQ(e.inequality[0], -0.25);
}

TEST(EvaluatorPool, RejectsBadSizesAndFactories) {
  Problem p = TwoConstraints();
  EXPECT_THAT([&] { EvaluatorPool(p, 0); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("workers = 0, must be >= 1")));
  p.make_evaluator = []() -> std::unique_ptr<Evaluator> { return nullptr; };
  EXPECT_THAT([&] { EvaluatorPool(p, 2); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("make_evaluator returned null")));
  p.make_evaluator = nullptr;
  EXPECT_THAT([&] { EvaluatorPool(p, 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("no evaluator factory")));
}

}  // namespace
}  // namespace rfekit::optim
