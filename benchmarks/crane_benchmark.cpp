// Timing of the onshore crane (docs/benchmarks.md): one right-hand-side evaluation and one default
// 9 s lift with the reference optimum torque drive, for the rigid boom (m = 0), m = 3 modes (RK4 at
// 1 ms) and the full RFE model at 20, 100, 500, 1000 elements (CVODE BDF, the integrator it needs,
// with its default linear solver: GMRES with the boom's O(n) Newton block, docs/rfe-model.md
// sec. 11), and the full model with CVODE's dense difference-quotient solver for contrast.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_model.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/simulator.h"
#include "optim/drive_function.h"

namespace {

using rfekit::crane::BoomForm;
using rfekit::crane::CraneModel;
using rfekit::crane::ModelOptions;
using rfekit::crane::onshore::OnshoreCrane;
using rfekit::crane::onshore::OnshoreCraneParams;

ModelOptions FormFor(int code) {
  // code: 0 rigid, 3 modal m = 3, otherwise full with `code` elements
  if (code == 0) return {.form = BoomForm::kRigid};
  if (code == 3) return {.form = BoomForm::kModal, .modes = 3};
  return {.form = BoomForm::kFull, .elements = code};
}

// The reference optimum torque drive: the lift's nodal values in units of the static holding
// torque m_N g r_b (the unit of the torque channel), through the kind's drive parameterisation.
std::vector<rfekit::optim::DriveFunction> Optimum(const OnshoreCrane& crane,
                                                  const CraneModel& model) {
  Eigen::VectorXd nodes(8);
  nodes << 0.2797, 0.1, 0.7, 0.9, 1.3, 0.6, 0.3, 0.2;
  return crane.Problem(model).parameterisation.Build(nodes);
}

void BM_OnshoreRhs(benchmark::State& state) {
  const OnshoreCrane crane{OnshoreCraneParams{}};
  const auto model = crane.Build(FormFor(static_cast<int>(state.range(0))));
  const auto drives = Optimum(crane, *model);
  auto system = model->MakeSystem();
  system->SetDrives(drives);
  // The initial state with 0.3 rad of rope wound in: rope taut, every force active.
  const Eigen::VectorXd x = model->RepresentativeState();
  Eigen::VectorXd xdot(x.size());
  double t = 1.0;
  for (auto _ : state) {
    system->Derivative(t, x, xdot);
    benchmark::DoNotOptimize(xdot.data());
    t += 1e-9;
  }
  state.counters["dof"] = model->Dof();
}
BENCHMARK(BM_OnshoreRhs)->Arg(0)->Arg(3)->Arg(20)->Arg(100)->Arg(500)->Unit(benchmark::kNanosecond);

void Lift(benchmark::State& state, const rfekit::crane::SimulationOptions& options) {
  const OnshoreCrane crane{OnshoreCraneParams{}};
  const auto model = crane.Build(FormFor(static_cast<int>(state.range(0))));
  rfekit::crane::Simulator sim(*model, crane.Problem(*model).criteria);
  const auto drives = Optimum(crane, *model);
  rfekit::crane::SimulationResult r;
  for (auto _ : state) {
    sim.Run(drives, options, nullptr, &r);
    benchmark::DoNotOptimize(r.objective);
  }
  if (!r.ok) state.SkipWithError(r.integration.message.c_str());
  state.counters["dof"] = model->Dof();
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["rhs"] = static_cast<double>(r.rhs_evaluations);
  state.counters["linear_iterations"] = static_cast<double>(r.integration.linear_iterations);
}

void BM_OnshoreLift(benchmark::State& state) { Lift(state, rfekit::crane::SimulationOptions()); }
BENCHMARK(BM_OnshoreLift)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OnshoreLift)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_OnshoreLift)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

// The dense reference: CVODE's difference-quotient Jacobian (2n + 8 rhs) and LU (O(n^3)) per
// Jacobian; n = 500 takes about three minutes and is left out.
void BM_OnshoreLiftDenseCvode(benchmark::State& state) {
  rfekit::crane::SimulationOptions options;
  options.cvode_solver = rfekit::crane::CvodeSolverKind::kDense;
  Lift(state, options);
}
BENCHMARK(BM_OnshoreLiftDenseCvode)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
