// Multi-start: deterministic start points, thread-count independent result, selection rule.
#include "optim/multi_start.h"

#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "optim/hooke_jeeves.h"
#include "optim/nlopt_minimizer.h"
#include "optim/thread_pool.h"
#include "tests/optim/test_problems.h"

namespace rfekit::optim {
namespace {

// Two basins: f = (x^2 - 1)^2 + 0.3 x + y^2 on [-2, 2]^2. Local minimum near x = +0.96, global
// near x = -1.04 (the root of 4x^3 - 4x + 0.3 = 0 below -1).
Problem DoubleWell() {
  Problem p;
  p.variables = {testing::Var("x", -2.0, 2.0), testing::Var("y", -2.0, 2.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = std::pow(x[0] * x[0] - 1.0, 2) + 0.3 * x[0] + x[1] * x[1];
    return EvaluationStatus::kSuccess;
  });
  return p;
}

double GlobalDoubleWellX() {
  double x = -1.0;  // Newton on 4x^3 - 4x + 0.3
  for (int k = 0; k < 50; ++k) x -= (4 * x * x * x - 4 * x + 0.3) / (12 * x * x - 4);
  return x;
}

HookeJeevesOptions Tight() {
  HookeJeevesOptions o;
  o.step_tolerance = 1e-7;
  o.max_evaluations = 5000;
  return o;
}

TEST(MultiStart, OneAndTwoThreadsGiveIdenticalResults) {
  const Problem p = DoubleWell();
  for (const StartSampling sampling : {StartSampling::kUniform, StartSampling::kLatinHypercube}) {
    MultiStartOptions o;
    o.starts = 7;
    o.seed = 42;
    o.sampling = sampling;
    MultiStartSummary one, two;
    o.threads = 1;
    MultiStart(p, HookeJeeves(Tight()), Eigen::Vector2d(1.5, 1.0), o, &one);
    o.threads = 2;
    MultiStart(p, HookeJeeves(Tight()), Eigen::Vector2d(1.5, 1.0), o, &two);
    EXPECT_EQ(one.best_start, two.best_start);
    EXPECT_EQ(one.best.best_x, two.best.best_x);
    ASSERT_EQ(one.runs.size(), two.runs.size());
    for (std::size_t k = 0; k < one.runs.size(); ++k) {
      EXPECT_EQ(one.start_points[k], two.start_points[k]);
      EXPECT_EQ(one.runs[k].best_x, two.runs[k].best_x);
      EXPECT_EQ(one.runs[k].evaluations, two.runs[k].evaluations);
    }
    EXPECT_EQ(one.total_evaluations, two.total_evaluations);
  }
}

TEST(MultiStart, FindsTheGlobalBasinFromALocalStart) {
  MultiStartOptions o;
  o.starts = 8;
  o.seed = 7;
  o.threads = 2;
  MultiStartSummary s;
  MultiStart(DoubleWell(), HookeJeeves(Tight()), Eigen::Vector2d(1.5, 0.5), o, &s);
  EXPECT_GT(s.runs[0].best_x[0], 0.0);  // the given start alone ends in the local basin
  EXPECT_NEAR(s.best.best_x[0], GlobalDoubleWellX(), 1e-5) << s.best.BriefReport();  // step 1e-7 * range
  EXPECT_NE(s.best_start, 0);
}

TEST(MultiStart, StartPointsAreDeterministicAndTheFirstIsTheGivenStart) {
  const Problem p = DoubleWell();
  MultiStartOptions o;
  o.starts = 5;
  o.seed = 3;
  const auto a = MultiStartPoints(p, Eigen::Vector2d(3.0, 0.25), o);
  const auto b = MultiStartPoints(p, Eigen::Vector2d(3.0, 0.25), o);
  EXPECT_EQ(a[0], Eigen::Vector2d(2.0, 0.25));  // projected into the box
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]);
  o.seed = 4;
  const auto c = MultiStartPoints(p, Eigen::Vector2d(3.0, 0.25), o);
  EXPECT_NE(a[1], c[1]);
  for (const auto& x : a) EXPECT_TRUE((x.array() >= -2.0).all() && (x.array() <= 2.0).all());
}

TEST(MultiStart, LatinHypercubePutsOnePointInEveryStratum) {
  const Problem p = DoubleWell();
  MultiStartOptions o;
  o.starts = 11;
  o.sampling = StartSampling::kLatinHypercube;
  const auto points = MultiStartPoints(p, Eigen::Vector2d::Zero(), o);
  for (int i = 0; i < 2; ++i) {
    std::set<int> strata;
    for (int k = 1; k < 11; ++k) strata.insert(static_cast<int>(std::floor((points[k][i] + 2.0) / 4.0 * 10.0)));
    EXPECT_EQ(strata.size(), 10u);
  }
}

TEST(MultiStart, InfeasibleAndFailedRunsNeverWin) {
  Summary failed, infeasible, feasible_worse;
  failed.has_solution = false;
  infeasible.has_solution = true;
  infeasible.best_value = -10.0;
  infeasible.best_merit = -5.0;
  feasible_worse.has_solution = true;
  feasible_worse.feasible = true;
  feasible_worse.best_value = 3.0;
  feasible_worse.best_merit = 3.0;
  EXPECT_TRUE(IsBetterRun(infeasible, failed));
  EXPECT_TRUE(IsBetterRun(feasible_worse, infeasible));
  EXPECT_FALSE(IsBetterRun(infeasible, feasible_worse));
  EXPECT_FALSE(IsBetterRun(feasible_worse, feasible_worse));  // ties keep the lower index

  // End to end: the start point lies in a region where every evaluation fails (x > 1.5).
  Problem p = DoubleWell();
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = std::pow(x[0] * x[0] - 1.0, 2) + 0.3 * x[0] + x[1] * x[1];  // DoubleWell
    if (x[0] > 1.5) {
      out->value = -100.0;
      return EvaluationStatus::kFailure;
    }
    return EvaluationStatus::kSuccess;
  });
  MultiStartOptions o;
  o.starts = 4;
  MultiStartSummary s;
  HookeJeevesOptions hj = Tight();
  hj.max_evaluations = 1;  // start 0 only evaluates its failing start
  MultiStart(p, HookeJeeves(hj), Eigen::Vector2d(1.9, 0.0), o, &s);
  EXPECT_FALSE(s.runs[0].has_solution);
  EXPECT_NE(s.best_start, 0);
  EXPECT_TRUE(s.best.has_solution);
  EXPECT_LE(s.best.best_x[0], 1.5);
}

TEST(MultiStart, ReportsProgressSerialisedWithStartIndices) {
  MultiStartOptions o;
  o.starts = 4;
  o.threads = 2;
  std::set<int> seen;
  int calls = 0;
  MultiStartSummary s;
  MultiStart(DoubleWell(), NloptMinimizer(), Eigen::Vector2d(1.0, 1.0), o, &s, [&](const Progress& p) {
    seen.insert(p.start_index);  // unsynchronised on purpose: MultiStart serialises the calls
    ++calls;
  });
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2, 3}));
  EXPECT_GT(calls, 4);
}

TEST(MultiStart, RunsShareOnePoolWithOneEvaluatorPerThread) {
  // 5 starts on 2 threads: two runs at a time, each on its thread's evaluator, one pool of 2 for all
  // runs (even with a minimizer that would use 3 threads on its own).
  testing::EvaluatorAudit audit;
  const Problem p = testing::AuditedProblem(3, &audit);
  MultiStartOptions o;
  o.starts = 5;
  o.threads = 2;
  HookeJeevesOptions hj = Tight();
  hj.max_evaluations = 60;
  hj.threads = 3;  // ignored: multi-start runs evaluate sequentially
  MultiStartSummary s;
  MultiStart(p, HookeJeeves(hj), Eigen::VectorXd::Zero(3), o, &s);
  EXPECT_FALSE(audit.shared_use) << "two threads used one evaluator at the same time";
  EXPECT_EQ(audit.made.load(), 2);
  EXPECT_EQ(audit.max_concurrent.load(), 2);  // two runs really ran at once
  EXPECT_EQ(audit.evaluations.load(), s.total_evaluations);
  EXPECT_EQ(s.total_evaluations, 5 * 60);

  testing::EvaluatorAudit nlopt_audit;
  MultiStart(testing::AuditedProblem(3, &nlopt_audit), NloptMinimizer(), Eigen::VectorXd::Zero(3), o, &s);
  EXPECT_FALSE(nlopt_audit.shared_use);
  EXPECT_EQ(nlopt_audit.made.load(), 2);
}

TEST(MultiStart, EvaluatorScratchGivesTheSameResultForOneAndTwoThreads) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(4, 0.9);
  MultiStartOptions o;
  o.starts = 4;
  o.seed = 11;
  HookeJeevesOptions hj = Tight();
  hj.max_evaluations = 300;
  MultiStartSummary reference;
  MultiStart(testing::SeparableQuadratic(4), HookeJeeves(hj), x0, o, &reference);  // stateless, 1 thread
  for (const int threads : {1, 2}) {
    o.threads = threads;
    MultiStartSummary s;
    MultiStart(testing::ScratchProblem(4), HookeJeeves(hj), x0, o, &s);
    EXPECT_EQ(s.best_start, reference.best_start) << "threads " << threads;
    ASSERT_EQ(s.runs.size(), 4u);
    for (std::size_t k = 0; k < s.runs.size(); ++k) {
      EXPECT_EQ(s.runs[k].best_x, reference.runs[k].best_x) << "threads " << threads << ", start " << k;
      EXPECT_EQ(s.runs[k].best_value, reference.runs[k].best_value) << "threads " << threads << ", start " << k;
      EXPECT_EQ(s.runs[k].evaluations, reference.runs[k].evaluations) << "threads " << threads << ", start " << k;
    }
  }
}

TEST(MultiStart, RejectsInvalidOptions) {
  MultiStartOptions o;
  o.threads = 0;
  MultiStartSummary s;
  EXPECT_THAT([&] { MultiStart(DoubleWell(), HookeJeeves(), Eigen::Vector2d::Zero(), o, &s); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("threads = 0")));
}

TEST(ThreadPool, RunsEveryIndexOnceOnValidWorkersAndRethrowsTheLowestFailure) {
  ThreadPool pool(3);
  std::vector<int> hits(100, 0);
  std::mutex mutex;
  std::set<int> workers;
  pool.ParallelFor(100, [&](int i, int w) {
    ++hits[i];
    std::lock_guard<std::mutex> lock(mutex);
    workers.insert(w);
  });
  for (int h : hits) EXPECT_EQ(h, 1);
  for (int w : workers) EXPECT_TRUE(w >= 0 && w < 3);
  EXPECT_THAT([&] {
    pool.ParallelFor(50, [](int i, int) {
      if (i % 10 == 7) throw std::runtime_error("task " + std::to_string(i));
    });
  }, ::testing::ThrowsMessage<std::runtime_error>(::testing::StrEq("task 7")));
  pool.ParallelFor(5, [&](int i, int) { hits[i] = 0; });  // still usable after a failure
  EXPECT_EQ(hits[4], 0);
}

}  // namespace
}  // namespace rfekit::optim
