// Timing of the telescopic crane (docs/benchmarks.md, docs/telescopic-crane.md): building the
// modal form (the spatial modes and the slewing-frame constants from the chain), one
// right-hand-side evaluation and one 27 s simulation of the naive trapezoid (slew 12 s, residual
// sway observed 15 s), for the rigid boom and m = 3 and 6 spatial modes (RK4 at 1 ms); the
// second argument 1 is the slewing-torque variant (its naive torque trapezoid). Target (issue
// 12): the modal m = 3 form's 27 s simulation within 15 ms. The full form's 27 s run (CVODE BDF)
// is timed by `rfekit bench`.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_model.h"
#include "crane/simulator.h"
#include "crane/telescopic/telescopic_crane.h"
#include "optim/drive_function.h"

namespace {

using rfekit::crane::BoomForm;
using rfekit::crane::ModelOptions;
using rfekit::crane::telescopic::TelescopicCrane;
using rfekit::crane::telescopic::TelescopicParams;

ModelOptions FormFor(int modes, int torque = 0) {  // modes 0: the rigid boom
  ModelOptions o;
  o.form = modes == 0 ? BoomForm::kRigid : BoomForm::kModal;
  o.modes = modes;
  o.variant = torque != 0 ? "torque" : "acceleration";
  return o;
}

void BM_TelescopicModalBuild(benchmark::State& state) {
  const TelescopicCrane crane{TelescopicParams{}};
  for (auto _ : state) {
    const auto model = crane.Build(FormFor(static_cast<int>(state.range(0))));
    benchmark::DoNotOptimize(model.get());
  }
}
BENCHMARK(BM_TelescopicModalBuild)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_TelescopicRhs(benchmark::State& state) {
  const TelescopicCrane crane{TelescopicParams{}};
  const auto model =
      crane.Build(FormFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  const auto problem = crane.Problem(*model);
  const auto drives = problem.parameterisation.Build(problem.initial_decision);
  auto system = model->MakeSystem();
  system->SetDrives(drives);
  const Eigen::VectorXd x = model->RepresentativeState();
  Eigen::VectorXd xdot(x.size());
  double t = 1.0;
  for (auto _ : state) {
    system->Derivative(t, x, xdot);  // a new time every call: the slew recomputed
    benchmark::DoNotOptimize(xdot.data());
    t += 1e-9;
  }
  state.counters["dof"] = model->Dof();
}
BENCHMARK(BM_TelescopicRhs)
    ->ArgsProduct({{0, 3, 6}, {0, 1}})
    ->Unit(benchmark::kNanosecond);

void BM_TelescopicSimulation(benchmark::State& state) {
  const TelescopicCrane crane{TelescopicParams{}};
  const auto model =
      crane.Build(FormFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  const auto problem = crane.Problem(*model);
  rfekit::crane::Simulator sim(*model, problem.criteria);
  const auto drives = problem.parameterisation.Build(problem.initial_decision);
  rfekit::crane::SimulationResult r;
  for (auto _ : state) {
    sim.Run(drives, rfekit::crane::SimulationOptions(), nullptr, &r);
    benchmark::DoNotOptimize(r.objective);
  }
  if (!r.ok) state.SkipWithError(r.integration.message.c_str());
  state.counters["dof"] = model->Dof();
  state.counters["steps"] = static_cast<double>(r.steps);
}
BENCHMARK(BM_TelescopicSimulation)
    ->ArgsProduct({{0, 3, 6}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
