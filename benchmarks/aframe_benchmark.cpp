// Timing of the A-frame crane (docs/benchmarks.md, docs/aframe-crane.md): one right-hand-side
// evaluation and one 16 s simulation of the default model with zero drives (the passive
// response), for the rigid A-frame, m = 3 modes (RK4 at 1 ms) and the full RFE model (CVODE BDF).
// Target: the rigid form's 16 s simulation within 5 ms.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "crane/aframe/aframe_crane.h"
#include "crane/crane_model.h"
#include "crane/simulator.h"
#include "optim/drive_function.h"

namespace {

using rfekit::crane::BoomForm;
using rfekit::crane::ModelOptions;
using rfekit::crane::aframe::AFrameCrane;
using rfekit::crane::aframe::AFrameParams;

ModelOptions FormFor(int code) {
  // code: 0 rigid, 3 modal m = 3, otherwise full with `code` elements
  ModelOptions o;
  o.form = code == 0 ? BoomForm::kRigid : code == 3 ? BoomForm::kModal : BoomForm::kFull;
  o.modes = code == 3 ? 3 : 0;
  o.elements = code > 3 ? code : 0;
  return o;
}

void BM_AFrameRhs(benchmark::State& state) {
  const AFrameCrane crane{AFrameParams{}};
  const auto model = crane.Build(FormFor(static_cast<int>(state.range(0))));
  const auto problem = crane.Problem(*model);
  const auto drives = problem.parameterisation.Build(problem.initial_decision);
  auto system = model->MakeSystem();
  system->SetDrives(drives);
  const Eigen::VectorXd x = model->RepresentativeState();
  Eigen::VectorXd xdot(x.size());
  double t = 1.0;
  for (auto _ : state) {
    system->Derivative(t, x, xdot);  // a new time every call: no cached vessel kinematics
    benchmark::DoNotOptimize(xdot.data());
    t += 1e-9;
  }
  state.counters["dof"] = model->Dof();
}
BENCHMARK(BM_AFrameRhs)->Arg(0)->Arg(3)->Arg(20)->Unit(benchmark::kNanosecond);

void BM_AFrameSimulation(benchmark::State& state) {
  const AFrameCrane crane{AFrameParams{}};
  const auto model = crane.Build(FormFor(static_cast<int>(state.range(0))));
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
BENCHMARK(BM_AFrameSimulation)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AFrameSimulation)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
