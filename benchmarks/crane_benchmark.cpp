// Timing of the onshore crane (DESIGN.md 8): one right-hand-side evaluation and one default 9 s
// lift with the reference optimum torque drive, for the rigid boom (m = 0), m = 3 modes (RK4 at
// 1 ms) and the full RFE model at 20, 100, 500 elements (CVODE BDF, the integrator it needs).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "crane/onshore_crane.h"
#include "crane/onshore_simulator.h"

namespace {

using rfekit::crane::BoomForm;
using rfekit::crane::OnshoreCrane;
using rfekit::crane::OnshoreCraneOptions;
using rfekit::crane::OnshoreCraneParams;

OnshoreCraneOptions FormFor(int code) {
  // code: 0 rigid, 3 modal m = 3, otherwise full with `code` elements
  if (code == 0) return {.form = BoomForm::kRigid};
  if (code == 3) return {.form = BoomForm::kModal, .modes = 3};
  return {.form = BoomForm::kFull, .elements = code};
}

rfekit::crane::PiecewiseLinearDrive Optimum(const OnshoreCraneParams& p) {
  return rfekit::crane::LiftDrive(p.lift, {0.2797, 0.1, 0.7, 0.9, 1.3, 0.6, 0.3, 0.2},
                                  p.load.mass * p.gravity * p.winch.radius);
}

void BM_OnshoreRhs(benchmark::State& state) {
  const OnshoreCraneParams p;
  const OnshoreCrane crane(p, FormFor(static_cast<int>(state.range(0))));
  const auto drive = Optimum(p);
  auto system = crane.MakeSystem(drive);
  Eigen::VectorXd x = crane.InitialState();
  x[1] = 0.3;  // rope taut: every force active
  Eigen::VectorXd xdot(x.size());
  double t = 1.0;
  for (auto _ : state) {
    system->Derivative(t, x, xdot);
    benchmark::DoNotOptimize(xdot.data());
    t += 1e-9;
  }
  state.counters["dof"] = crane.Dof();
}
BENCHMARK(BM_OnshoreRhs)->Arg(0)->Arg(3)->Arg(20)->Arg(100)->Arg(500)->Unit(benchmark::kNanosecond);

void BM_OnshoreLift(benchmark::State& state) {
  const OnshoreCraneParams p;
  const OnshoreCrane crane(p, FormFor(static_cast<int>(state.range(0))));
  rfekit::crane::OnshoreSimulator sim(crane);
  const auto drive = Optimum(p);
  rfekit::crane::SimulationResult r;
  for (auto _ : state) {
    sim.Run(drive, rfekit::crane::SimulationOptions(), nullptr, &r);
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["dof"] = crane.Dof();
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["rhs"] = static_cast<double>(r.rhs_evaluations);
}
BENCHMARK(BM_OnshoreLift)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OnshoreLift)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_OnshoreLift)->Arg(500)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
