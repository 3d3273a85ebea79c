// Integrator throughput (docs/benchmarks.md). Run:
//   build/release/benchmarks/integrator_benchmark
//
//   BM_Rk4LinearSystem14   RK4 on x' = A x, 14 states (the size of a reduced crane model), 9000
//   steps
//                          per iteration (a 9 s lift at 1 ms): steps/s and ns per step.
//   BM_Rk4Overhead14       the same with x' = -x: the integrator's own cost per step.
//   BM_StiffChainCvode     CVODE (BDF, dense DQ Jacobian) on the 50-mass stiff chain of
//                          tests/rfe/stiff_test.cpp, 20 s, slow-mode initial state.
//   BM_StiffChainRk4       RK4 on the same at 0.95 of its stability limit 2.785 / omega_max.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "rfe/cvode_integrator.h"
#include "rfe/rk4_integrator.h"

namespace {

using rfekit::rfe::CvodeIntegrator;
using rfekit::rfe::CvodeOptions;
using rfekit::rfe::OdeSystem;
using rfekit::rfe::Rk4Integrator;
using rfekit::rfe::Rk4Options;

constexpr int kStates = 14;
constexpr int kSteps = 9000;
constexpr double kStep = 1e-3;  // s

// x' = A x with a fixed, lightly damped oscillatory A (7 coupled oscillators).
class Linear14 final : public OdeSystem {
 public:
  Linear14() {
    a_.setZero();
    for (int i = 0; i < 7; ++i) {
      const double w = 1.0 + i;  // rad/s
      a_(i, 7 + i) = 1.0;
      a_(7 + i, i) = -w * w;
      a_(7 + i, 7 + i) = -0.02 * w;
      if (i > 0) a_(7 + i, i - 1) = 0.1;  // coupling
    }
  }
  int StateSize() const override { return kStates; }
  bool Derivative(double, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot.noalias() = a_ * x;
    return true;
  }

 private:
  Eigen::Matrix<double, kStates, kStates> a_;
};

class Decay14 final : public OdeSystem {
 public:
  int StateSize() const override { return kStates; }
  bool Derivative(double, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot = -x;
    return true;
  }
};

template <typename System>
void RunRk4(benchmark::State& state) {
  System system;
  Rk4Integrator rk4(Rk4Options{.step = kStep});
  Eigen::VectorXd x(kStates);
  for (auto _ : state) {
    x.setConstant(0.1);
    const auto summary = rk4.Integrate(system, 0.0, kSteps * kStep, x);
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(summary.steps);
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kSteps, benchmark::Counter::kIsRate);
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kSteps * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Rk4LinearSystem14(benchmark::State& state) { RunRk4<Linear14>(state); }
void BM_Rk4Overhead14(benchmark::State& state) { RunRk4<Decay14>(state); }
BENCHMARK(BM_Rk4LinearSystem14)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Rk4Overhead14)->Unit(benchmark::kMicrosecond);

// ---- the stiff chain (see tests/rfe/stiff_test.cpp for the layout) ----------------------------

constexpr int kMasses = 50;
constexpr double kSoft = 1.0, kStiff = 1e6, kBeta = 1e-4, kEndTime = 20.0;

Eigen::MatrixXd ChainStiffness() {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(kMasses, kMasses);
  k(0, 0) += kSoft;
  for (int i = 0; i + 1 < kMasses; ++i) {
    k(i, i) += kStiff;
    k(i + 1, i + 1) += kStiff;
    k(i, i + 1) -= kStiff;
    k(i + 1, i) -= kStiff;
  }
  return k;
}

class Chain final : public OdeSystem {
 public:
  int StateSize() const override { return 2 * kMasses; }
  bool Derivative(double, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    const auto u = x.head(kMasses);
    const auto v = x.tail(kMasses);
    xdot.head(kMasses) = v;
    for (int i = 0; i < kMasses; ++i) {
      const double s_i = u[i] + kBeta * v[i];
      double f = i == 0 ? -kSoft * s_i : -kStiff * (s_i - (u[i - 1] + kBeta * v[i - 1]));
      if (i + 1 < kMasses) f -= kStiff * (s_i - (u[i + 1] + kBeta * v[i + 1]));
      xdot[kMasses + i] = f;
    }
    return true;
  }
};

struct ChainSetup {
  Eigen::VectorXd x0;
  double omega_max = 0.0;
  ChainSetup() {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ChainStiffness());
    x0 = Eigen::VectorXd::Zero(2 * kMasses);
    x0.head(kMasses) = eig.eigenvectors().col(0) / eig.eigenvectors().col(0).cwiseAbs().maxCoeff();
    omega_max = std::sqrt(eig.eigenvalues()[kMasses - 1]);
  }
};

void BM_StiffChainCvode(benchmark::State& state) {
  const ChainSetup setup;
  Chain chain;
  CvodeOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  CvodeIntegrator cvode(options);
  Eigen::VectorXd x(2 * kMasses);
  std::int64_t steps = 0;
  for (auto _ : state) {
    x = setup.x0;
    steps = cvode.Integrate(chain, 0.0, kEndTime, x).steps;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_StiffChainRk4(benchmark::State& state) {
  const ChainSetup setup;
  Chain chain;
  Rk4Integrator rk4(Rk4Options{.step = 0.95 * 2.785 / setup.omega_max});
  Eigen::VectorXd x(2 * kMasses);
  std::int64_t steps = 0;
  for (auto _ : state) {
    x = setup.x0;
    steps = rk4.Integrate(chain, 0.0, kEndTime, x).steps;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

// The same chain on CVODE's Krylov solver (rfe/cvode_integrator.h, kKrylov) with the exact Newton
// preconditioner through OdeSystem's hooks: eliminating the displacements (docs/rfe-model.md
// sec. 11, with M = I) leaves (I + (gamma beta + gamma^2) K) w = -gamma K (beta r_v + r_q +
// gamma r_v), a tridiagonal system solved by the Thomas algorithm in O(n).
class PreconditionedChain final : public OdeSystem {
 public:
  int StateSize() const override { return chain_.StateSize(); }
  bool Derivative(double t, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    return chain_.Derivative(t, x, xdot);
  }
  bool HasPreconditioner() const override { return true; }
  bool PreconditionerSetup(double, Eigen::Ref<const Eigen::VectorXd>, double gamma) override {
    gamma_ = gamma;
    const double a = gamma * kBeta + gamma * gamma;
    // Forward elimination of the tridiagonal I + a K once per gamma: c' and the pivots.
    for (int i = 0; i < kMasses; ++i) {
      const double diag = 1.0 + a * ((i == 0 ? kSoft : kStiff) + (i + 1 < kMasses ? kStiff : 0.0));
      const double lower = i == 0 ? 0.0 : -a * kStiff;
      pivot_[i] = diag - (i == 0 ? 0.0 : lower * upper_[i - 1]);
      upper_[i] = (i + 1 < kMasses ? -a * kStiff : 0.0) / pivot_[i];
    }
    lower_ = -a * kStiff;
    return true;
  }
  bool PreconditionerSolve(Eigen::Ref<const Eigen::VectorXd> r,
                           Eigen::Ref<Eigen::VectorXd> z) override {
    const auto r_q = r.head(kMasses), r_v = r.tail(kMasses);
    // b = -gamma K s with s = beta r_v + r_q + gamma r_v (K tridiagonal, written out).
    for (int i = 0; i < kMasses; ++i) s_[i] = kBeta * r_v[i] + r_q[i] + gamma_ * r_v[i];
    for (int i = 0; i < kMasses; ++i) {
      double ks = (i == 0 ? kSoft : kStiff) * s_[i] + (i + 1 < kMasses ? kStiff * s_[i] : 0.0);
      if (i > 0) ks -= kStiff * s_[i - 1];
      if (i + 1 < kMasses) ks -= kStiff * s_[i + 1];
      w_[i] = -gamma_ * ks;
    }
    for (int i = 0; i < kMasses; ++i) {
      w_[i] = (w_[i] - (i == 0 ? 0.0 : lower_ * w_[i - 1])) / pivot_[i];
    }
    for (int i = kMasses - 2; i >= 0; --i) w_[i] -= upper_[i] * w_[i + 1];
    z.tail(kMasses) = r_v + w_;
    z.head(kMasses) = r_q + gamma_ * z.tail(kMasses);
    return true;
  }

 private:
  Chain chain_;
  double gamma_ = 0.0, lower_ = 0.0;
  Eigen::VectorXd pivot_ = Eigen::VectorXd::Zero(kMasses), upper_ = Eigen::VectorXd::Zero(kMasses);
  Eigen::VectorXd s_ = Eigen::VectorXd::Zero(kMasses), w_ = Eigen::VectorXd::Zero(kMasses);
};

void BM_StiffChainCvodeKrylov(benchmark::State& state) {
  const ChainSetup setup;
  PreconditionedChain chain;
  CvodeOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  options.linear_solver = rfekit::rfe::CvodeLinearSolver::kKrylov;
  CvodeIntegrator cvode(options);
  Eigen::VectorXd x(2 * kMasses);
  rfekit::rfe::IntegrationSummary summary;
  for (auto _ : state) {
    x = setup.x0;
    summary = cvode.Integrate(chain, 0.0, kEndTime, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps"] = static_cast<double>(summary.steps);
  state.counters["rhs"] = static_cast<double>(summary.rhs_evaluations);
  state.counters["linear_iterations"] = static_cast<double>(summary.linear_iterations);
  // Against the dense run's end state (the same tolerances): a check that the numbers are sane.
  Chain dense_chain;
  CvodeOptions dense = options;
  dense.linear_solver = rfekit::rfe::CvodeLinearSolver::kDense;
  Eigen::VectorXd xd = setup.x0;
  CvodeIntegrator(dense).Integrate(dense_chain, 0.0, kEndTime, xd);
  state.counters["diff_to_dense"] = (x - xd).cwiseAbs().maxCoeff();
}

BENCHMARK(BM_StiffChainCvode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StiffChainCvodeKrylov)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StiffChainRk4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
