// No heap allocation in the hot paths: RK4 and Dormand-Prince integrations (after the workspace
// is sized by a first call), MassMatrixSystem::Accelerations and the constrained solve (4); CVODE
// allocates nothing per step with an analytic Jacobian. Counted by interposing malloc
// (tests/support/allocation_counter.h; skipped under sanitizers).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "rfe/constrained_system.h"
#include "rfe/cvode_integrator.h"
#include "rfe/dormand_prince_integrator.h"
#include "rfe/rk4_integrator.h"
#include "rfe/spatial_chain.h"
#include "tests/rfe/integrator_test_systems.h"
#include "tests/support/allocation_counter.h"

namespace rfekit::rfe {
namespace {

using ::rfekit::testing::Allocations;

// 7 coupled oscillators, 14 states (the size of a reduced crane model).
class Linear14 final : public OdeSystem {
 public:
  Linear14() : a_(Eigen::MatrixXd::Zero(14, 14)) {
    for (int i = 0; i < 7; ++i) {
      a_(i, 7 + i) = 1.0;
      a_(7 + i, i) = -(1.0 + i) * (1.0 + i);
      a_(7 + i, 7 + i) = -0.05;
    }
  }
  int StateSize() const override { return 14; }
  bool Derivative(double, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot.noalias() = a_ * x;
    return true;
  }
  bool HasJacobian() const override { return true; }
  bool Jacobian(double, Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<Eigen::MatrixXd> j) override {
    j = a_;
    return true;
  }

 private:
  Eigen::MatrixXd a_;
};

class MaxObserver final : public IntegrationObserver {
 public:
  bool OnStep(double, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t,
              const DenseOutput* dense) override {
    max_ = std::max(max_, x.cwiseAbs().maxCoeff());
    if (dense != nullptr) dense->Evaluate(0.5 * (dense->StepBegin() + dense->StepEnd()), mid_);
    return true;
  }
  double max_ = 0.0;
  Eigen::VectorXd mid_ = Eigen::VectorXd::Zero(14);
};

// The counter itself: it sees an allocation (so that a zero below means none, not a dead hook).
TEST(Allocation, TheCounterCountsAnAllocation) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  static void* volatile escaped = nullptr;  // the compiler may not drop a malloc that escapes
  EXPECT_EQ(Allocations([] {
              escaped = std::malloc(64);
              std::free(escaped);
            }),
            1);
}

TEST(Allocation, Rk4IntegrateAllocatesNothingOnceSized) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  Linear14 system;
  Rk4Integrator rk4(Rk4Options{.step = 1e-3});
  Eigen::VectorXd x = Eigen::VectorXd::Constant(14, 0.1);
  MaxObserver observer;
  rk4.Integrate(system, 0.0, 0.01, x, &observer);  // sizes the workspace
  IntegrationSummary summary;
  EXPECT_EQ(Allocations([&] { summary = rk4.Integrate(system, 0.0, 9.0, x, &observer); }), 0);
  EXPECT_EQ(summary.steps, 9000);
}

TEST(Allocation, DormandPrinceIntegrateAllocatesNothingOnceSized) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  Linear14 system;
  DormandPrinceIntegrator dopri;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(14, 0.1);
  MaxObserver observer;
  dopri.Integrate(system, 0.0, 0.01, x, &observer);
  IntegrationSummary summary;
  EXPECT_EQ(Allocations([&] { summary = dopri.Integrate(system, 0.0, 9.0, x, &observer); }), 0);
  EXPECT_GT(summary.steps, 100);
}

TEST(Allocation, CvodeAllocatesNothingPerStep) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  // CVODE may allocate in CVodeReInit; what matters is that the count does not grow with steps.
  // With the analytic Jacobian: SUNDIALS 6.4's difference-quotient Jacobian (cvLsDenseDQJac)
  // clones an empty N_Vector, i.e. allocates 3 small blocks, per Jacobian evaluation.
  Linear14 system;
  CvodeOptions options;
  options.jacobian = CvodeJacobian::kSystem;
  CvodeIntegrator cvode(options);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(14, 0.1);
  cvode.Integrate(system, 0.0, 0.01, x);
  IntegrationSummary short_run, long_run;
  const long a = Allocations([&] { short_run = cvode.Integrate(system, 0.0, 1.0, x); });
  const long b = Allocations([&] { long_run = cvode.Integrate(system, 0.0, 9.0, x); });
  EXPECT_GT(long_run.steps, 2 * short_run.steps);
  EXPECT_EQ(a, b);
}

// A one-dof pendulum as a constrained point mass: q = (x, y), g = (x^2 + y^2 - L^2) / 2.
class PointPendulum final : public ConstrainedSystem {
 public:
  int Dof() const override { return 2; }
  int ConstraintCount() const override { return 1; }
  bool MassMatrix(double, Eigen::Ref<const Eigen::VectorXd>,
                  Eigen::Ref<Eigen::MatrixXd> a) override {
    a.setIdentity();
    return true;
  }
  bool Forces(double, Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd>,
              Eigen::Ref<Eigen::VectorXd> f) override {
    f << 0.0, -9.81;
    return true;
  }
  bool ConstraintJacobian(double, Eigen::Ref<const Eigen::VectorXd> q,
                          Eigen::Ref<Eigen::MatrixXd> d) override {
    d = q;
    return true;
  }
  bool ConstraintRhs(double, Eigen::Ref<const Eigen::VectorXd>, Eigen::Ref<const Eigen::VectorXd> v,
                     Eigen::Ref<Eigen::VectorXd> rhs) override {
    rhs[0] = -v.squaredNorm();
    return true;
  }
  bool Constraints(double, Eigen::Ref<const Eigen::VectorXd> q,
                   Eigen::Ref<Eigen::VectorXd> g) override {
    g[0] = 0.5 * (q.squaredNorm() - 1.0);
    return true;
  }
};

TEST(Allocation, ConstrainedSolveAllocatesNothing) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  PointPendulum model;
  for (SaddlePointSolver solver : {SaddlePointSolver::kSchurComplement, SaddlePointSolver::kLu}) {
    ConstrainedMechanicalSystem system(
        model, ConstraintOptions{.baumgarte_alpha = 1.0, .baumgarte_beta = 1.0, .solver = solver});
    SecondOrderOde ode(system);
    Rk4Integrator rk4(Rk4Options{.step = 1e-3});
    Eigen::VectorXd x(4);
    x << 1.0, 0.0, 0.0, 0.0;
    rk4.Integrate(ode, 0.0, 0.01, x);
    EXPECT_EQ(Allocations([&] { rk4.Integrate(ode, 0.0, 1.0, x); }), 0);
    // Energy check of the physics: from rest at height 0, |v|^2 / 2 = -g y (exact to RK4 error).
    EXPECT_NEAR(0.5 * x.tail(2).squaredNorm(), -9.81 * x[1], 1e-6);
  }
}

// The spatial chain's algorithms on a caller-owned workspace (spatial_chain.h): no allocation
// after the workspace, the vectors and the matrix are built.
TEST(Allocation, SpatialChainAlgorithmsAllocateNothing) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const int n = 10;
  std::vector<SpatialChainBody> bodies(n + 1, {1.0, 2.0, 0.5, Eigen::Vector3d(0.1, 0.2, 0.2)});
  std::vector<SpatialChainJoint> joints(
      n, {Eigen::Vector3d(100.0, 200.0, 300.0), Eigen::Vector3d(1.0, 1.0, 1.0)});
  const SpatialChain chain(bodies, joints);
  SpatialChainWorkspace ws(chain);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(3 * n, 0.1);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(3 * n, 0.2);
  const Eigen::VectorXd none;
  Eigen::VectorXd qdd(3 * n), tau(3 * n);
  Eigen::MatrixXd h(3 * n, 3 * n);
  const SpatialChainBase base =
      SpatialChainBase::Slewing(Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitZ(), 0.3, 0.2, 0.1);
  const SpatialPointForce forces[] = {{chain.Length(), Eigen::Vector3d(1e3, -2e3, 5e2)}};
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  SpatialTurntable turntable;
  turntable.foot = Eigen::Vector3d(1.5, 0.0, 2.5);
  turntable.inertia = 4e4;
  SpatialChainArmatureFactor factor(chain);
  const Eigen::VectorXd armature = Eigen::VectorXd::Constant(3 * n, 0.5);
  Eigen::VectorXd y(3 * n);
  double psi_ddot = 0.0;
  EXPECT_EQ(Allocations([&] {
              SpatialChainKinematics(chain, base, q, v, ws);
              SpatialChainForwardDynamics(chain, ws, base, q, v, g, forces, none, qdd);
              SpatialChainInverseDynamics(chain, ws, base, q, v, qdd, g, forces, tau);
              SpatialChainMassMatrix(chain, ws, q, h);
              SpatialChainKineticEnergy(chain, ws, base, q, v);
              psi_ddot = SpatialChainForwardDynamicsOnTurntable(chain, ws, turntable, 0.3, 0.2,
                                                                1e3, q, v, g, forces, none, qdd);
              SpatialChainAngularMomentum(chain, ws, turntable.BaseAt(0.3, 0.2, 0.0), q, v);
              SpatialChainArmatureFactorize(chain, q, armature, factor);
              SpatialChainArmatureSolve(chain, factor, tau, y);
            }),
            0);
  EXPECT_TRUE(qdd.allFinite());
  EXPECT_TRUE(std::isfinite(psi_ddot));
  EXPECT_TRUE(y.allFinite());
}

}  // namespace
}  // namespace rfekit::rfe
