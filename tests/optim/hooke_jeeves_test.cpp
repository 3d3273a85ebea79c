// Hooke-Jeeves (docs/optimisation.md, docs/rfe-model.md sec. 9) on problems with known optima, its
// exact evaluation order, determinism and thread-count independence.
#include "optim/hooke_jeeves.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/optim/test_problems.h"

namespace rfekit::optim {
namespace {

using testing::BoundOptimum;
using testing::ConstrainedQuadratic;
using testing::PenalisedQuadraticOptimum;
using testing::Rosenbrock;
using testing::SeparableQuadratic;

HookeJeevesOptions Tight(int max_evaluations = 20000) {
  HookeJeevesOptions o;
  o.step_tolerance = 1e-8;
  o.max_evaluations = max_evaluations;
  return o;
}

TEST(HookeJeeves, FollowsTheDocumentedEvaluationOrder) {
  // f = (x - 0.3)^2 on [0, 1], x0 = 0, step 0.1 (docs/optimisation.md), traced by hand:
  // base 0; explore +0.1 -> 0.1 accepted; pattern 0.2, explore +0.1 -> 0.3 accepted (better than
  // base 0.1); pattern 0.5, explore 0.6 (no), 0.4 (better than 0.5) -> 0.4 not better than base
  // 0.3: back to 0.3; explore 0.4, 0.2 fail -> step 0.05: 0.35, 0.25 fail -> step 0.025 ...
  std::vector<double> seen;
  Problem p;
  p.variables = {testing::Var("x", 0.0, 1.0)};
  p.SetObjective([&](const Eigen::VectorXd& x, Evaluation* out) {
    seen.push_back(x[0]);
    out->value = (x[0] - 0.3) * (x[0] - 0.3);
    return EvaluationStatus::kSuccess;
  });
  HookeJeevesOptions o;
  o.step_tolerance = 0.2;  // stop after two shrinks (0.25 >= 0.2 > 0.125)
  Summary s;
  HookeJeeves(o).Minimize(p, Eigen::VectorXd::Zero(1), &s);
  const std::vector<double> expected{0.0, 0.1, 0.2, 0.3, 0.5, 0.6, 0.4, 0.4, 0.2, 0.35, 0.25, 0.325, 0.275};
  ASSERT_EQ(seen.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(seen[k], expected[k], 1e-15) << "evaluation " << k;
  EXPECT_EQ(s.evaluations, 13);
  EXPECT_EQ(s.termination, TerminationType::kConverged);
  EXPECT_NEAR(s.best_x[0], 0.3, 1e-15);
}

TEST(HookeJeeves, SolvesBoundedRosenbrock) {
  Summary s;
  HookeJeeves(Tight(50000)).Minimize(Rosenbrock(), Eigen::Vector2d(-1.2, 1.0), &s);
  ASSERT_TRUE(s.has_solution) << s.BriefReport();
  // Pattern search on the curved valley: final steps ~1e-8 of the range; the valley floor
  // tolerates |dx| ~ 1e-4 at f ~ 1e-8.
  constexpr double kTol = 1e-3;
  EXPECT_NEAR(s.best_x[0], 1.0, kTol) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], 1.0, 2 * kTol) << s.BriefReport();
  EXPECT_LT(s.best_value, 1e-6);
}

TEST(HookeJeeves, FindsAnOptimumOnTheBounds) {
  Summary s;
  HookeJeeves(Tight()).Minimize(BoundOptimum(), Eigen::Vector2d(1.0, 1.0), &s);
  // Projection puts the iterate exactly on the upper bound of x.
  EXPECT_EQ(s.best_x[0], 2.0);
  EXPECT_NEAR(s.best_x[1], 0.0, 1e-15);  // 1 - 5 x 0.2 in floating point
  EXPECT_DOUBLE_EQ(s.best_value, 2.0);
  EXPECT_EQ(s.termination, TerminationType::kConverged);
}

TEST(HookeJeeves, ConvergesToThePenalisedOptimumOfAConstrainedQuadratic) {
  Summary s;
  HookeJeeves(Tight()).Minimize(ConstrainedQuadratic(), Eigen::Vector2d(0.0, 0.0), &s);
  const Eigen::Vector2d expected = PenalisedQuadraticOptimum();  // (202/201, 1/201), g = 2/201
  constexpr double kTol = 1e-5;  // final step 1e-8 * range; the penalised valley is well conditioned
  EXPECT_NEAR(s.best_x[0], expected[0], kTol) << s.BriefReport();
  EXPECT_NEAR(s.best_x[1], expected[1], kTol);
  // Exterior penalty: slightly infeasible, g ~ multiplier / (2 w) = 2 / 200.
  EXPECT_NEAR(s.best_inequality[0], 2.0 * expected[1], 2 * kTol);
  EXPECT_FALSE(s.feasible);
  EXPECT_NEAR(s.max_violation, 2.0 * expected[1], 2 * kTol);
}

TEST(HookeJeeves, IsDeterministic) {
  Summary a, b;
  const HookeJeeves hj(Tight(3000));
  hj.Minimize(Rosenbrock(), Eigen::Vector2d(-1.2, 1.0), &a);
  hj.Minimize(Rosenbrock(), Eigen::Vector2d(-1.2, 1.0), &b);
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.best_value, b.best_value);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) EXPECT_EQ(a.history[k].best_merit, b.history[k].best_merit);
}

TEST(HookeJeeves, ParallelPollIsBitIdenticalToSequential) {
  const Problem p = SeparableQuadratic(7);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(7, 0.9);
  for (const int budget : {60, 5000}) {  // stopped by the budget and by the step tolerance
    std::vector<Summary> runs;
    for (const int threads : {1, 2, 3}) {
      HookeJeevesOptions o = Tight(budget);
      o.threads = threads;
      Summary s;
      HookeJeeves(o).Minimize(p, x0, &s);
      runs.push_back(s);
    }
    for (std::size_t r = 1; r < runs.size(); ++r) {
      EXPECT_EQ(runs[r].best_x, runs[0].best_x) << "threads " << r + 1 << ", budget " << budget;
      EXPECT_EQ(runs[r].best_value, runs[0].best_value);
      EXPECT_EQ(runs[r].evaluations, runs[0].evaluations);
      EXPECT_EQ(runs[r].termination, runs[0].termination);
      EXPECT_EQ(runs[r].history.size(), runs[0].history.size());
      EXPECT_GT(runs[r].speculative_evaluations, 0);
    }
    EXPECT_EQ(runs[0].speculative_evaluations, 0);
  }
}

TEST(HookeJeeves, ParallelPollNeverSharesAnEvaluator) {
  // threads = 2: the run makes its own pool of two evaluators and evaluates the speculative window
  // on both at once, each evaluator on one thread at a time.
  testing::EvaluatorAudit audit;
  const Problem p = testing::AuditedProblem(4, &audit);
  HookeJeevesOptions o = Tight(200);
  o.threads = 2;
  Summary s;
  HookeJeeves(o).Minimize(p, Eigen::VectorXd::Zero(4), &s);
  EXPECT_FALSE(audit.shared_use) << "two threads used one evaluator at the same time";
  EXPECT_EQ(audit.made.load(), 2);                  // the pool: one evaluator per thread, no more
  EXPECT_EQ(audit.max_concurrent.load(), 2);        // the threads really ran concurrently
  EXPECT_EQ(audit.evaluations.load(), s.evaluations + s.speculative_evaluations);
  EXPECT_GT(s.speculative_evaluations, 0);
}

TEST(HookeJeeves, UsesTheGivenEvaluatorsAndChecksThePoolSize) {
  testing::EvaluatorAudit audit;
  const Problem p = testing::AuditedProblem(3, &audit);
  EvaluatorPool pool(p, 3);
  HookeJeevesOptions o = Tight(100);
  o.threads = 2;
  RunControl control;
  control.evaluators = &pool;
  control.worker = 1;  // entries 1 and 2
  Summary s;
  HookeJeeves(o).Minimize(p, Eigen::VectorXd::Zero(3), control, &s);
  EXPECT_EQ(audit.made.load(), 3);  // no evaluator made by the run itself
  EXPECT_FALSE(audit.shared_use);
  control.worker = 2;  // entries 2 and 3: the pool is one short
  EXPECT_THAT([&] { HookeJeeves(o).Minimize(p, Eigen::VectorXd::Zero(3), control, &s); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("RunControl::worker = 2 with 2 worker(s) needs evaluators 2..3")));
  control.allow_threads = false;  // sequential: entry 2 alone is enough
  HookeJeeves(o).Minimize(p, Eigen::VectorXd::Zero(3), control, &s);
  EXPECT_TRUE(s.has_solution);
}

TEST(HookeJeeves, EvaluatorScratchGivesTheSameResultForOneAndTwoThreads) {
  // Per-evaluator mutable scratch is safe because each thread has its own evaluator: the results
  // equal the stateless objective's bit for bit, whatever the thread count.
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(6, 0.9);
  Summary reference;
  HookeJeeves(Tight(400)).Minimize(SeparableQuadratic(6), x0, &reference);
  for (const int threads : {1, 2}) {
    HookeJeevesOptions o = Tight(400);
    o.threads = threads;
    Summary s;
    HookeJeeves(o).Minimize(testing::ScratchProblem(6), x0, &s);
    EXPECT_EQ(s.best_x, reference.best_x) << "threads " << threads;
    EXPECT_EQ(s.best_value, reference.best_value) << "threads " << threads;
    EXPECT_EQ(s.evaluations, reference.evaluations) << "threads " << threads;
    EXPECT_EQ(s.history.size(), reference.history.size()) << "threads " << threads;
  }
}

TEST(HookeJeeves, RespectsTheEvaluationBudgetExactly) {
  Problem p = Rosenbrock();
  int calls = 0;
  testing::CountCalls(&p, &calls);
  HookeJeevesOptions o = Tight(137);
  Summary s;
  HookeJeeves(o).Minimize(p, Eigen::Vector2d(-1.2, 1.0), &s);
  EXPECT_EQ(s.evaluations, 137);
  EXPECT_EQ(calls, 137);
  EXPECT_EQ(s.termination, TerminationType::kMaxEvaluations);
  EXPECT_EQ(s.history.back().evaluations, 137);
}

TEST(HookeJeeves, FailedEvaluationsNeverWin) {
  // Omega = x^2 + y^2 would be lowest at 0, but every candidate with x < 0.5 "diverges" and reports
  // a huge negative value with kFailure: the search must end at (0.5, 0) with Omega = 0.25.
  Problem p;
  p.variables = {testing::Var("x", -1.0, 1.0), testing::Var("y", -1.0, 1.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    if (x[0] < 0.5) {
      out->value = -1e9;
      return EvaluationStatus::kFailure;
    }
    out->value = x.squaredNorm();
    return EvaluationStatus::kSuccess;
  });
  Summary s;
  HookeJeeves(Tight()).Minimize(p, Eigen::Vector2d(1.0, 0.8), &s);
  EXPECT_TRUE(s.has_solution);
  EXPECT_GE(s.best_x[0], 0.5);
  EXPECT_NEAR(s.best_x[0], 0.5, 1e-6);  // final step 1e-8 * range
  EXPECT_NEAR(s.best_value, 0.25, 1e-5);
  EXPECT_GT(s.failed_evaluations, 0);
}

TEST(HookeJeeves, EscapesAFailedStartAndReportsTotalFailure) {
  Problem p;
  p.variables = {testing::Var("x", -1.0, 1.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = x[0] * x[0];
    return x[0] > 0.9 ? EvaluationStatus::kFailure : EvaluationStatus::kSuccess;
  });
  Summary s;
  HookeJeeves(Tight()).Minimize(p, Eigen::VectorXd::Constant(1, 1.0), &s);
  EXPECT_TRUE(s.has_solution);
  EXPECT_NEAR(s.best_x[0], 0.0, 1e-6);

  p.SetObjective([](const Eigen::VectorXd&, Evaluation* out) {
    out->value = std::numeric_limits<double>::quiet_NaN();  // non-finite counts as a failure
    return EvaluationStatus::kSuccess;
  });
  HookeJeeves(Tight(100)).Minimize(p, Eigen::VectorXd::Zero(1), &s);
  EXPECT_FALSE(s.has_solution);
  EXPECT_EQ(s.termination, TerminationType::kFailure);
  EXPECT_EQ(s.failed_evaluations, s.evaluations);
  EXPECT_THAT(s.message, ::testing::HasSubstr("no successful evaluation"));
}

TEST(HookeJeeves, OptionsAreValidated) {
  HookeJeevesOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.step_reduction = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("step_reduction = 1"));
  EXPECT_THAT([&] { HookeJeeves{o}; },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("step_reduction")));
  EXPECT_THAT([] { Summary s; HookeJeeves().Minimize(Rosenbrock(), Eigen::VectorXd::Zero(3), &s); },
              ::testing::ThrowsMessage<std::logic_error>(::testing::HasSubstr("start point has 3 entries")));
}

TEST(HookeJeeves, SummaryStartsAsNotRun) {
  const Summary s;
  EXPECT_EQ(s.termination, TerminationType::kNotRun);
  EXPECT_EQ(s.message, "not run");
  EXPECT_FALSE(s.has_solution);
}

}  // namespace
}  // namespace rfekit::optim
