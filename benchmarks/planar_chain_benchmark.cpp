// One evaluation of the planar RFE chain's forward dynamics (O(n) articulated-body algorithm)
// against the number of rfes, with gravity and two tip forces (luffing and hoist rope), as the
// full crane model calls it; and the O(n^2) mass matrix plus dense Cholesky solve for contrast.
// Run: build/<dir>/benchmarks/planar_chain_benchmark
#include <array>

#include <Eigen/Cholesky>
#include <benchmark/benchmark.h>

#include "rfe/planar_chain.h"
#include "crane/onshore/onshore_params.h"
#include "rfe/rfe_model.h"

namespace {

// The built-in model's boom (docs/onshore-crane.md) divided into n segments.
rfekit::rfe::RfeModel Boom(int n) {
  rfekit::rfe::BeamSpec spec = rfekit::crane::onshore::OnshoreCraneParams::DefaultBoom();
  spec.elements = n;
  return rfekit::rfe::RfeModel::Build(spec);
}

struct Fixture {
  explicit Fixture(int n)
      : model(Boom(n)), ws(model), q(Eigen::VectorXd::Constant(n + 1, 1e-3)),
        v(Eigen::VectorXd::Constant(n + 1, 1e-2)), qdd(n + 1) {
    q[0] = 1.0472;  // luffing angle 60 degrees
  }
  rfekit::rfe::RfeModel model;
  rfekit::rfe::PlanarChainWorkspace ws;
  Eigen::VectorXd q, v, qdd;
  std::array<rfekit::rfe::PointForce, 2> forces{
      {{30.0, {-3e5, -2e5}}, {30.0, {0.0, -9.81e4}}}};
};

void BM_ChainForwardDynamics(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  const Eigen::VectorXd none;
  for (auto _ : state) {
    rfekit::rfe::ChainForwardDynamics(f.model, f.ws, f.q, f.v, Eigen::Vector2d(0.0, -9.81),
                                      f.forces, none, f.qdd);
    benchmark::DoNotOptimize(f.qdd.data());
  }
  state.SetComplexityN(state.range(0));
}

void BM_ChainKinematicsAndForwardDynamics(benchmark::State& state) {
  // What one right-hand side of the full crane model costs: kinematics (tip position and
  // velocity for the rope forces) then the forward dynamics.
  Fixture f(static_cast<int>(state.range(0)));
  const Eigen::VectorXd none;
  for (auto _ : state) {
    rfekit::rfe::ChainKinematics(f.model, Eigen::Vector2d::Zero(), f.q, f.v, f.ws);
    benchmark::DoNotOptimize(f.ws.joint.back().data());
    rfekit::rfe::ChainForwardDynamics(f.model, f.ws, f.q, f.v, Eigen::Vector2d(0.0, -9.81),
                                      f.forces, none, f.qdd);
    benchmark::DoNotOptimize(f.qdd.data());
  }
  state.SetComplexityN(state.range(0));
}

void BM_ChainMassMatrixSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fixture f(n);
  Eigen::MatrixXd h(n + 1, n + 1);
  Eigen::VectorXd b(n + 1);
  for (auto _ : state) {
    rfekit::rfe::ChainMassMatrix(f.model, f.ws, f.q, h);
    rfekit::rfe::ChainBiasForces(f.model, f.ws, f.q, f.v, Eigen::Vector2d(0.0, -9.81), f.forces,
                                 b);
    f.qdd = h.llt().solve(-b);
    benchmark::DoNotOptimize(f.qdd.data());
  }
  state.SetComplexityN(state.range(0));
}

BENCHMARK(BM_ChainForwardDynamics)->RangeMultiplier(2)->Range(20, 1280)->Arg(1000)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_ChainKinematicsAndForwardDynamics)->Arg(20)->Arg(100)->Arg(1000)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_ChainMassMatrixSolve)->Arg(20)->Arg(80)->Arg(320)->Complexity(benchmark::oNCubed);

}  // namespace

BENCHMARK_MAIN();
