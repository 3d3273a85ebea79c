// One evaluation of the spatial RFE chain's forward dynamics (O(n) articulated-body algorithm in
// 6-D spatial algebra, rfe/spatial_chain.h) against the number of joints n (3n coordinates), on a
// slewing base with gravity and a tip force; and the O(n^2) composite-rigid-body matrix plus a
// dense Cholesky solve (O(n^3)) for contrast. The chain: the built-in boom's length (30 m) and
// mass divided into n + 1 equal rfes, a bent and twisted configuration.
// Run: build/<dir>/benchmarks/spatial_chain_benchmark
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "rfe/spatial_chain.h"

namespace {

// A uniform 30 m boom of 9 t in n + 1 rfes (bar inertias, a tubular section's polar inertia
// about the axis), sdes with EI / Delta, GJ / Delta and 2 % of them as damping.
rfekit::rfe::SpatialChain Boom(int n) {
  const double length = 30.0, mass = 9000.0, radius = 0.6;  // m, kg, m
  const double lambda = length / (n + 1), m = mass / (n + 1);
  std::vector<rfekit::rfe::SpatialChainBody> bodies(
      n + 1, {lambda, m, 0.5 * lambda,
              Eigen::Vector3d(m * radius * radius, m * lambda * lambda / 12.0,
                              m * lambda * lambda / 12.0)});
  const double delta = length / n;
  const Eigen::Vector3d c(8e8 / delta, 1.2e9 / delta, 1.5e9 / delta);  // N m/rad
  std::vector<rfekit::rfe::SpatialChainJoint> joints(n, {c, 0.02 * c});
  return rfekit::rfe::SpatialChain(bodies, joints);
}

struct Fixture {
  explicit Fixture(int n) : chain(Boom(n)), ws(chain), q(3 * n), v(3 * n), qdd(3 * n) {
    for (int k = 0; k < n; ++k) {
      q.segment<3>(3 * k) = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
      v.segment<3>(3 * k) = Eigen::Vector3d(1e-2, 2e-2, -1e-2);
    }
    // Body 0 luffed up 60 degrees on a turntable slewing about the vertical.
    const Eigen::Matrix3d luff =
        Eigen::AngleAxisd(1.0472, Eigen::Vector3d::UnitY()).toRotationMatrix();
    base = rfekit::rfe::SpatialChainBase::Slewing(luff, Eigen::Vector3d::UnitZ(), 0.3, 0.1, 0.05);
    // Luffing and hoist rope at the tip (the summed lengths are 30 m up to round-off).
    forces = {{chain.Length(), Eigen::Vector3d(-3e5, 1e4, -2e5)},
              {chain.Length(), Eigen::Vector3d(0.0, 0.0, -9.81e4)}};
  }
  rfekit::rfe::SpatialChain chain;
  rfekit::rfe::SpatialChainWorkspace ws;
  rfekit::rfe::SpatialChainBase base;
  Eigen::VectorXd q, v, qdd;
  std::vector<rfekit::rfe::SpatialPointForce> forces;
  const Eigen::Vector3d gravity{0.0, 0.0, -9.81};
};

void BM_SpatialChainForwardDynamics(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  const Eigen::VectorXd none;
  for (auto _ : state) {
    rfekit::rfe::SpatialChainForwardDynamics(f.chain, f.ws, f.base, f.q, f.v, f.gravity, f.forces,
                                             none, f.qdd);
    benchmark::DoNotOptimize(f.qdd.data());
  }
  state.SetComplexityN(state.range(0));
}

void BM_SpatialChainInverseDynamics(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  Eigen::VectorXd tau(f.q.size());
  for (auto _ : state) {
    rfekit::rfe::SpatialChainInverseDynamics(f.chain, f.ws, f.base, f.q, f.v, f.qdd, f.gravity,
                                             f.forces, tau);
    benchmark::DoNotOptimize(tau.data());
  }
  state.SetComplexityN(state.range(0));
}

void BM_SpatialChainMassMatrixSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fixture f(n);
  Eigen::MatrixXd h(3 * n, 3 * n);
  Eigen::VectorXd b(3 * n);
  for (auto _ : state) {
    rfekit::rfe::SpatialChainMassMatrix(f.chain, f.ws, f.q, h);
    rfekit::rfe::SpatialChainBiasForces(f.chain, f.ws, f.base, f.q, f.v, f.gravity, f.forces, b);
    f.qdd = h.llt().solve(-b);
    benchmark::DoNotOptimize(f.qdd.data());
  }
  state.SetComplexityN(state.range(0));
}

BENCHMARK(BM_SpatialChainForwardDynamics)->Arg(20)->Arg(100)->Arg(500)->Complexity(benchmark::oN);
BENCHMARK(BM_SpatialChainInverseDynamics)->Arg(20)->Arg(100)->Arg(500)->Complexity(benchmark::oN);
BENCHMARK(BM_SpatialChainMassMatrixSolve)
    ->Arg(20)
    ->Arg(100)
    ->Arg(500)
    ->Complexity(benchmark::oNCubed);

}  // namespace

BENCHMARK_MAIN();
