// rfekit::optim benchmarks: Hooke-Jeeves bookkeeping overhead per evaluation on a cheap function,
// parallel speed-up of the speculative poll and of multi-start on an artificially expensive
// function, DriveFunction evaluation cost inside a right-hand-side-like sweep, and the per-candidate
// cost of DriveParameterisation (Expand + Build of two channels with two eliminated conditions).
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "optim/drive_parameterisation.h"
#include "optim/hooke_jeeves.h"
#include "optim/multi_start.h"
#include "optim/three_phase_layout.h"
#include "optim/uniform_layout.h"

namespace {

using rfekit::optim::Evaluation;
using rfekit::optim::EvaluationStatus;
using rfekit::optim::Problem;

// n-dimensional shifted quadratic on [-1, 1]^n; `work` extra sin() calls make it expensive.
Problem Quadratic(int n, int work) {
  Problem p;
  for (int i = 0; i < n; ++i) p.variables.push_back({"x", -1.0, 1.0, 0.0});
  p.SetObjective([work](const Eigen::VectorXd& x, Evaluation* out) {
    double f = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) f += (i + 1.0) * std::pow(x[i] - 0.1 * i + 0.3, 2);
    double sink = 0.0;
    for (int k = 0; k < work; ++k) sink += std::sin(k * 1e-3 + f);
    benchmark::DoNotOptimize(sink);
    out->value = f;
    return EvaluationStatus::kSuccess;
  });
  return p;
}

// Evaluations per second of HJ on a cheap function: the optimiser's own overhead.
void BM_HookeJeevesCheap(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem p = Quadratic(n, 0);
  rfekit::optim::HookeJeevesOptions o;
  o.step_tolerance = 1e-12;
  o.max_evaluations = 5000;
  const rfekit::optim::HookeJeeves hj(o);
  rfekit::optim::Summary s;
  long evaluations = 0;
  for (auto _ : state) {
    hj.Minimize(p, Eigen::VectorXd::Zero(n), &s);
    evaluations += s.evaluations;
  }
  state.counters["evals/s"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HookeJeevesCheap)->Arg(4)->Arg(16)->Arg(64);

// Speculative parallel poll on an expensive function (~50 us per evaluation): wall time for 1 and 2
// threads; the result is identical, the discarded work is reported.
void BM_HookeJeevesExpensive(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Problem p = Quadratic(8, 2000);
  rfekit::optim::HookeJeevesOptions o;
  o.step_tolerance = 1e-12;
  o.max_evaluations = 300;
  o.threads = threads;
  const rfekit::optim::HookeJeeves hj(o);
  rfekit::optim::Summary s;
  for (auto _ : state) hj.Minimize(p, Eigen::VectorXd::Zero(8), &s);
  state.counters["speculative"] = s.speculative_evaluations;
  state.counters["best"] = s.best_value;
}
BENCHMARK(BM_HookeJeevesExpensive)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// Multi-start with 4 starts on the expensive function, 1 and 2 threads.
void BM_MultiStartExpensive(benchmark::State& state) {
  const Problem p = Quadratic(8, 2000);
  rfekit::optim::HookeJeevesOptions o;
  o.step_tolerance = 1e-12;
  o.max_evaluations = 150;
  const rfekit::optim::HookeJeeves hj(o);
  rfekit::optim::MultiStartOptions m;
  m.starts = 4;
  m.threads = static_cast<int>(state.range(0));
  rfekit::optim::MultiStartSummary s;
  for (auto _ : state) rfekit::optim::MultiStart(p, hj, Eigen::VectorXd::Zero(8), m, &s);
  state.counters["best"] = s.best.best_value;
}
BENCHMARK(BM_MultiStartExpensive)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// DriveFunction::Evaluate with a cursor at monotonically increasing t (an RK4 sweep of 10^4 steps)
// on a three-phase cubic-spline drive with n1 = n2 = 10.
void BM_DriveFunctionSweep(benchmark::State& state) {
  rfekit::optim::ThreePhaseLayout layout;
  layout.t_a = 0.0;
  layout.t_r = 2.0;
  layout.t_h = 6.0;
  layout.t_b = 8.0;
  layout.n1 = 10;
  layout.n2 = 10;
  layout.interpolation = rfekit::optim::DriveInterpolation::kCubicSpline;
  const Eigen::VectorXd d = Eigen::VectorXd::LinSpaced(layout.DecisionSize(), 1.0, 2.0);
  const rfekit::optim::DriveFunction f = layout.Build(d);
  constexpr int kSteps = 10000;
  for (auto _ : state) {
    int cursor = 0;
    double sum = 0.0;
    for (int k = 0; k < kSteps; ++k) {
      double v = 0.0, dv = 0.0;
      f.Evaluate(8.0 * k / kSteps, &v, &dv, &cursor);
      sum += v + dv;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
}
BENCHMARK(BM_DriveFunctionSweep);

// Free decision -> full decision -> two drive functions, as an evaluator does per candidate: a
// three-phase torque (n1 = n2 = state.range(0)) and a uniform slewing acceleration with the same
// node count whose end velocity and end angle are fixed by two eliminated conditions.
void BM_DriveParameterisationExpandBuild(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto torque = std::make_shared<rfekit::optim::ThreePhaseLayout>();
  torque->t_a = 0.0;
  torque->t_r = 2.0;
  torque->t_h = 6.0;
  torque->t_b = 8.0;
  torque->n1 = n;
  torque->n2 = n;
  torque->interpolation = rfekit::optim::DriveInterpolation::kCubicSpline;
  auto slew = std::make_shared<rfekit::optim::UniformLayout>();
  slew->t_start = 0.0;
  slew->t_end = 8.0;
  slew->intervals = 2 * n;
  slew->interpolation = rfekit::optim::DriveInterpolation::kCubicSpline;
  rfekit::optim::DriveParameterisation p;
  p.AddChannel({"torque", "m_N g r_b", torque, 0.0, 2.0});
  p.AddChannel({"gamma_ddot", "rad/s^2", slew, -0.5, 0.5});
  const int last = p.FullSize() - 1;
  p.AddCondition({"slew at rest", p.ChannelRow(1, slew->IntegralCoefficients(8.0)), 0.0, last});
  p.AddCondition({"slew at 1 rad", p.ChannelRow(1, slew->DoubleIntegralCoefficients(8.0)), 1.0, last - 1});
  Eigen::VectorXd free = Eigen::VectorXd::LinSpaced(p.FreeSize(), 0.1, 0.3);
  Eigen::VectorXd full(p.FullSize());
  rfekit::optim::DriveParameterisation::Workspace workspace = p.MakeWorkspace();
  std::vector<rfekit::optim::DriveFunction> drives(2);
  for (auto _ : state) {
    free[0] += 1e-9;
    p.Expand(free, full);
    p.Build(full, &workspace, drives);
    benchmark::DoNotOptimize(drives[1].Value(4.0));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DriveParameterisationExpandBuild)->Arg(5)->Arg(20);

}  // namespace
BENCHMARK_MAIN();
