// Planar RFE chain (docs/rfe-model.md sec. 4): the O(n) articulated-body forward dynamics against
// the mass matrix and the Newton-Euler bias (two independent formulations), the mass matrix against
// the kinetic energy, Jacobians against finite differences, the linearisation against RfeModel's
// linear matrices, and energy conservation of a free swinging chain in large rotations.
#include "rfe/planar_chain.h"

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

namespace rfekit::rfe {
namespace {

// Two O(n) recursions vs a dense Cholesky solve: agreement to round-off (condition of H).
constexpr double kRoundOff = 1e-10;

BeamSpec Boom(int n, bool damped) {
  BeamSpec spec;
  spec.elements = n;
  spec.sections = {BeamSection{18.0, 1.5e9, {}, {}, {}, 320.0, 0, 0.0, {}},
                   BeamSection{12.0, 6e8, {}, {}, {}, 200.0, 0, 0.0, {}}};
  spec.point_masses = {PointMass{30.0, 500.0, 12.0}};
  if (damped) spec.damping_ratio = 0.02;
  return spec;
}

struct State {
  Eigen::VectorXd q, v;
};

State RandomState(int nb, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s{Eigen::VectorXd(nb), Eigen::VectorXd(nb)};
  for (int i = 0; i < nb; ++i) {
    s.q[i] = i == 0 ? 1.2 * u(rng) : 0.3 * u(rng);  // large rotations
    s.v[i] = i == 0 ? 0.5 * u(rng) : 2.0 * u(rng);
  }
  return s;
}

TEST(PlanarChain, ForwardDynamicsSolvesMassMatrixAgainstBias) {
  const RfeModel model = RfeModel::Build(Boom(12, true));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  std::mt19937 rng(7);
  const Eigen::Vector2d g(0.0, -9.81);
  const std::vector<PointForce> forces = {{30.0, {-2e4, 3e4}}, {30.0, {1e3, -9.81e4}},
                                          {model.Sdes()[4].x, {5e3, 1e3}}, {7.3, {0.0, -2e3}}};
  for (int trial = 0; trial < 10; ++trial) {
    const State s = RandomState(nb, rng);
    Eigen::VectorXd tau = Eigen::VectorXd::Random(nb) * 1e4;
    Eigen::VectorXd qdd(nb), b(nb);
    Eigen::MatrixXd h(nb, nb);
    ChainForwardDynamics(model, ws, s.q, s.v, g, forces, tau, qdd);
    ChainMassMatrix(model, ws, s.q, h);
    ChainBiasForces(model, ws, s.q, s.v, g, forces, b);
    const Eigen::VectorXd expected = h.llt().solve(tau - b);
    EXPECT_LT((qdd - expected).norm(), kRoundOff * expected.norm()) << trial;
    // Inverse dynamics of the result returns the applied torques.
    Eigen::VectorXd tau_back(nb);
    ChainInverseDynamics(model, ws, s.q, s.v, qdd, g, forces, tau_back);
    EXPECT_LT((tau_back - tau).norm(), kRoundOff * (tau.norm() + b.norm())) << trial;
  }
}

// Joint 0 prescribed (a boom luffed by its cylinders): the other accelerations against the dense
// partitioned solve H_rr qdd_r = tau_r - b_r - H_r0 qdd_0, and the returned joint-0 torque
// against the inverse dynamics of the result.
TEST(PlanarChain, PrescribedFirstJointSolvesThePartitionedSystem) {
  const RfeModel model = RfeModel::Build(Boom(12, true));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  std::mt19937 rng(23);
  const Eigen::Vector2d g(0.4, -9.81);  // gravity minus a base acceleration
  const std::vector<PointForce> forces = {{30.0, {-2e4, 3e4}}, {model.Sdes()[5].x, {5e3, -1e3}}};
  for (int trial = 0; trial < 10; ++trial) {
    const State s = RandomState(nb, rng);
    const Eigen::VectorXd tau = Eigen::VectorXd::Random(nb) * 1e4;
    const double qdd0 = 0.7 * (trial - 5);
    Eigen::VectorXd qdd(nb), b(nb);
    Eigen::MatrixXd h(nb, nb);
    ChainKinematics(model, Eigen::Vector2d(3.0, -1.0), s.q, s.v, ws);
    const double torque =
        ChainForwardDynamicsPrescribedAfterKinematics(model, ws, s.q, s.v, qdd0, g, forces, tau, qdd);
    EXPECT_EQ(qdd[0], qdd0);
    ChainMassMatrix(model, ws, s.q, h);
    ChainBiasForces(model, ws, s.q, s.v, g, forces, b);
    const int r = nb - 1;
    const Eigen::VectorXd rest = h.bottomRightCorner(r, r).llt().solve(
        tau.tail(r) - b.tail(r) - h.bottomLeftCorner(r, 1) * qdd0);
    EXPECT_LT((qdd.tail(r) - rest).norm(), kRoundOff * rest.norm()) << trial;
    Eigen::VectorXd tau_back(nb);
    ChainInverseDynamics(model, ws, s.q, s.v, qdd, g, forces, tau_back);
    EXPECT_NEAR(tau_back[0] - tau[0], torque, kRoundOff * (tau.norm() + b.norm())) << trial;
    EXPECT_LT((tau_back.tail(r) - tau.tail(r)).norm(), kRoundOff * (tau.norm() + b.norm())) << trial;
  }
}

// The variant that reuses ChainKinematics' angles: same accelerations (against the dense solve,
// and against ChainForwardDynamics), whatever the base of the kinematics.
TEST(PlanarChain, ForwardDynamicsAfterKinematicsSolvesMassMatrixAgainstBias) {
  const RfeModel model = RfeModel::Build(Boom(12, true));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  std::mt19937 rng(11);
  const Eigen::Vector2d g(0.3, -9.81);
  const std::vector<PointForce> forces = {{30.0, {-2e4, 3e4}}, {model.Sdes()[7].x, {5e3, -1e3}},
                                          {0.0, {1e4, 1e4}}, {11.1, {0.0, -2e3}}};
  for (int trial = 0; trial < 10; ++trial) {
    const State s = RandomState(nb, rng);
    const Eigen::VectorXd tau = Eigen::VectorXd::Random(nb) * 1e4;
    Eigen::VectorXd qdd(nb), qdd_plain(nb), b(nb);
    Eigen::MatrixXd h(nb, nb);
    ChainMassMatrix(model, ws, s.q, h);
    ChainBiasForces(model, ws, s.q, s.v, g, forces, b);
    const Eigen::VectorXd expected = h.llt().solve(tau - b);
    ChainKinematics(model, Eigen::Vector2d(-4.0, 2.5 * trial), s.q, s.v, ws);
    ChainForwardDynamicsAfterKinematics(model, ws, s.q, s.v, g, forces, tau, qdd);
    EXPECT_LT((qdd - expected).norm(), kRoundOff * expected.norm()) << trial;
    ChainForwardDynamics(model, ws, s.q, s.v, g, forces, tau, qdd_plain);
    EXPECT_LT((qdd - qdd_plain).norm(), kRoundOff * expected.norm()) << trial;
    // Without extra torques (empty tau): the sde torques and the forces alone.
    const Eigen::VectorXd expected_free = h.llt().solve(-b);
    ChainKinematics(model, Eigen::Vector2d::Zero(), s.q, s.v, ws);
    ChainForwardDynamicsAfterKinematics(model, ws, s.q, s.v, g, forces, Eigen::VectorXd(), qdd);
    EXPECT_LT((qdd - expected_free).norm(), kRoundOff * expected_free.norm()) << trial;
  }
}

TEST(PlanarChain, MassMatrixIsTheHessianOfTheKineticEnergy) {
  // T = 1/2 v^T H v is quadratic in v: the central second difference is exact up to round-off.
  const RfeModel model = RfeModel::Build(Boom(8, false));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  std::mt19937 rng(3);
  const State s = RandomState(nb, rng);
  Eigen::MatrixXd h(nb, nb);
  ChainMassMatrix(model, ws, s.q, h);
  const double step = 1.0;
  for (int j = 0; j < nb; ++j) {
    for (int k = 0; k < nb; ++k) {
      auto t = [&](double sj, double sk) {
        Eigen::VectorXd v = s.v;
        v[j] += sj;
        v[k] += sk;
        return ChainKineticEnergy(model, ws, s.q, v);
      };
      const double fd = (t(step, step) - t(step, -step) - t(-step, step) + t(-step, -step)) /
                        (4 * step * step);
      EXPECT_NEAR(h(j, k), fd, 1e-9 * h(0, 0)) << j << " " << k;
    }
  }
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(h).info(), Eigen::Success);
}

TEST(PlanarChain, PointJacobianAndVelocityMatchFiniteDifferences) {
  const RfeModel model = RfeModel::Build(Boom(10, false));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  std::mt19937 rng(11);
  const State s = RandomState(nb, rng);
  const Eigen::Vector2d base(1.0, -2.0);
  constexpr double kStep = 1e-6;
  constexpr double kFiniteDifference = 1e-7;  // central differences O(h^2) * |r''| ~ 30 m
  for (double x : {0.0, 4.1, model.Sdes()[3].x, 19.0, 30.0}) {
    ChainKinematics(model, base, s.q, s.v, ws);
    Eigen::MatrixXd jac(2, nb);
    ChainPointJacobian(model, ws, x, jac);
    EXPECT_LE((jac * s.v - ChainPointVelocity(model, ws, x)).norm(), 1e-12 * jac.norm());
    for (int k = 0; k < nb; ++k) {
      Eigen::VectorXd qp = s.q, qm = s.q;
      qp[k] += kStep;
      qm[k] -= kStep;
      ChainKinematics(model, base, qp, s.v, ws);
      const Eigen::Vector2d rp = ChainPointPosition(model, ws, x);
      ChainKinematics(model, base, qm, s.v, ws);
      const Eigen::Vector2d rm = ChainPointPosition(model, ws, x);
      EXPECT_LT(((rp - rm) / (2 * kStep) - jac.col(k)).norm(), kFiniteDifference) << x << " " << k;
    }
  }
  // Straight chain along x: the tip sits at base + (L, 0).
  ChainKinematics(model, base, Eigen::VectorXd::Zero(nb), s.v, ws);
  EXPECT_LT((ws.joint[nb] - base - Eigen::Vector2d(30.0, 0.0)).norm(), 1e-12);
  EXPECT_LT((ChainPointPosition(model, ws, 30.0) - ws.joint[nb]).norm(), 1e-12);
}

TEST(PlanarChain, PointForcesEnterAsJacobianTransposed) {
  // A force F at x is the joint torque J(x)^T F.
  const RfeModel model = RfeModel::Build(Boom(9, true));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  std::mt19937 rng(5);
  const State s = RandomState(nb, rng);
  const Eigen::Vector2d g(0.0, -9.81);
  const PointForce f{21.7, {3e4, -1e4}};
  Eigen::VectorXd with_force(nb), with_torque(nb);
  ChainForwardDynamics(model, ws, s.q, s.v, g, std::span<const PointForce>(&f, 1),
                       Eigen::VectorXd(), with_force);
  ChainKinematics(model, Eigen::Vector2d::Zero(), s.q, s.v, ws);
  Eigen::MatrixXd jac(2, nb);
  ChainPointJacobian(model, ws, f.x, jac);
  const Eigen::VectorXd tau = jac.transpose() * f.force;
  ChainForwardDynamics(model, ws, s.q, s.v, g, {}, tau, with_torque);
  EXPECT_LT((with_force - with_torque).norm(), kRoundOff * with_force.norm());
}

TEST(PlanarChain, LinearisationIsTheLinearRfeModelWithAFreeFoot) {
  // At q = 0, H = [[J_O, M0^T], [M0, M]] and d b / d q = diag(0, c) without gravity.
  const RfeModel model = RfeModel::Build(Boom(15, false));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  Eigen::MatrixXd h(nb, nb);
  ChainMassMatrix(model, ws, Eigen::VectorXd::Zero(nb), h);
  Eigen::MatrixXd expected(nb, nb);
  expected(0, 0) = model.FootInertia();
  expected.block(1, 0, nb - 1, 1) = model.RotationCoupling();
  expected.block(0, 1, 1, nb - 1) = model.RotationCoupling().transpose();
  expected.bottomRightCorner(nb - 1, nb - 1) = model.MassMatrix();
  EXPECT_LT((h - expected).norm(), 1e-13 * expected.norm());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nb);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < nb; ++k) {
    Eigen::VectorXd qp = zero, qm = zero, bp(nb), bm(nb);
    qp[k] = kStep;
    qm[k] = -kStep;
    ChainBiasForces(model, ws, qp, zero, Eigen::Vector2d::Zero(), {}, bp);
    ChainBiasForces(model, ws, qm, zero, Eigen::Vector2d::Zero(), {}, bm);
    const Eigen::VectorXd col = (bp - bm) / (2 * kStep);
    const double c = k == 0 ? 0.0 : model.Sdes()[k - 1].stiffness;
    for (int j = 0; j < nb; ++j) EXPECT_NEAR(col[j], j == k ? c : 0.0, 1e-6 * (c + 1.0));
  }
}

TEST(PlanarChain, StaticTipLoadOfAStiffChainMatchesTheLinearModel) {
  // Small load: Newton on b(q) = 0 (theta_0 clamped by a stiff foot torque -k0 theta_0) must give
  // the linear deflection K^-1 t P up to second-order (geometric) terms, |phi|^2 ~ 1e-8.
  const RfeModel model = RfeModel::Build(Boom(10, false));
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  const double p = -1e3;  // N, downward at the tip, boom horizontal
  const PointForce f{30.0, {0.0, p}};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nb), b(nb);
  Eigen::MatrixXd jac(nb, nb);
  for (int it = 0; it < 8; ++it) {
    ChainBiasForces(model, ws, q, Eigen::VectorXd::Zero(nb), Eigen::Vector2d::Zero(), {&f, 1}, b);
    b[0] = q[0];  // theta_0 = 0
    for (int k = 0; k < nb; ++k) {
      Eigen::VectorXd qp = q, bp(nb);
      qp[k] += 1e-7;
      ChainBiasForces(model, ws, qp, Eigen::VectorXd::Zero(nb), Eigen::Vector2d::Zero(), {&f, 1},
                      bp);
      bp[0] = qp[0];
      jac.col(k) = (bp - b) / 1e-7;
    }
    q -= jac.lu().solve(b);
  }
  const Eigen::VectorXd t = model.TransverseInfluence(30.0);
  const Eigen::VectorXd phi_linear = (p * t).cwiseQuotient(model.StiffnessMatrix().diagonal());
  const Eigen::VectorXd phi = q.tail(nb - 1);
  EXPECT_LT((phi - phi_linear).norm(), 1e-4 * phi_linear.norm());
  ChainKinematics(model, Eigen::Vector2d::Zero(), q, Eigen::VectorXd::Zero(nb), ws);
  EXPECT_NEAR(ws.joint[nb].y(), t.dot(phi_linear), 1e-4 * std::abs(t.dot(phi_linear)));
}

// Classical RK4 for the chain x = [q, v] (local, so the test does not depend on the integrators).
void Rk4Step(const RfeModel& model, PlanarChainWorkspace& ws, const Eigen::Vector2d& g, double dt,
             Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const int nb = ws.bodies;
  const Eigen::VectorXd none;
  Eigen::VectorXd a1(nb), a2(nb), a3(nb), a4(nb);
  ChainForwardDynamics(model, ws, q, v, g, {}, none, a1);
  const Eigen::VectorXd q2 = q + 0.5 * dt * v, v2 = v + 0.5 * dt * a1;
  ChainForwardDynamics(model, ws, q2, v2, g, {}, none, a2);
  const Eigen::VectorXd q3 = q + 0.5 * dt * v2, v3 = v + 0.5 * dt * a2;
  ChainForwardDynamics(model, ws, q3, v3, g, {}, none, a3);
  const Eigen::VectorXd q4 = q + dt * v3, v4 = v + dt * a3;
  ChainForwardDynamics(model, ws, q4, v4, g, {}, none, a4);
  q += dt / 6.0 * (v + 2 * v2 + 2 * v3 + v4);
  v += dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
}

TEST(PlanarChain, FreeUndampedChainConservesEnergyInLargeRotations) {
  // A soft 6-sde chain released horizontally swings through ~180 degrees about its pin with
  // large sde rotations; with RK4 (O(dt^4)) at dt = 2e-4 s the energy drifts < 1e-7 of the
  // energy exchanged.
  BeamSpec spec;
  spec.elements = 6;
  spec.sections = {BeamSection{3.0, 100.0, {}, {}, {}, 2.0, 0, 0.0, {}}};
  spec.point_masses = {PointMass{3.0, 1.0, 0.0}};
  const RfeModel model = RfeModel::Build(spec);
  PlanarChainWorkspace ws(model);
  const int nb = ws.bodies;
  const Eigen::Vector2d g(0.0, -9.81);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nb), v = Eigen::VectorXd::Zero(nb);
  auto energy = [&] {
    return ChainKineticEnergy(model, ws, q, v) +
           ChainPotentialEnergy(model, ws, Eigen::Vector2d::Zero(), q, g);
  };
  const double e0 = energy();
  const double scale = model.TotalMass() * 9.81 * 3.0;  // potential energy exchanged, ~J
  double max_phi = 0.0, min_theta0 = 0.0, max_drift = 0.0;
  const double dt = 2e-4;
  for (int step = 0; step < 10000; ++step) {  // 2 s
    Rk4Step(model, ws, g, dt, q, v);
    max_phi = std::max(max_phi, q.tail(nb - 1).cwiseAbs().maxCoeff());
    min_theta0 = std::min(min_theta0, q[0]);
    if (step % 100 == 0) max_drift = std::max(max_drift, std::abs(energy() - e0));
  }
  EXPECT_LT(min_theta0, -2.5);   // swung through the bottom
  EXPECT_GT(max_phi, 0.05);      // visibly flexible
  EXPECT_LT(max_drift, 1e-7 * scale);
}

// The armature solve (H(q) + diag(a)) y = r of the implicit integrator's Newton system against a
// dense LU solve of ChainMassMatrix + diag(a): two independent routes (the O(n) articulated-body
// recursion, the O(n^2) composite-rigid-body matrix). kRoundOff relative to |y|, as for the
// forward dynamics above: the armatures add to H's diagonal and only improve its condition.
TEST(PlanarChain, ArmatureSolveEqualsDenseMassMatrixPlusDiagonal) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const int n : {1, 5, 30}) {
    const RfeModel model = RfeModel::Build(Boom(n, true));
    PlanarChainWorkspace ws(model);
    ChainArmatureFactor factor(model);
    const int nb = ws.bodies;
    for (int trial = 0; trial < 4; ++trial) {
      const State s = RandomState(nb, rng);
      // Armatures from 0 (the pinned foot: no sde) to well above the rfes' inertias, as
      // gamma d + gamma^2 c spans over the step sizes.
      Eigen::VectorXd a(nb);
      for (int i = 0; i < nb; ++i) a[i] = i == 0 ? 0.0 : std::pow(10.0, 6.0 * u(rng) - 1.0);
      const Eigen::VectorXd r = Eigen::VectorXd::Random(nb) * 1e3;
      Eigen::MatrixXd h(nb, nb);
      ChainMassMatrix(model, ws, s.q, h);
      h.diagonal() += a;
      const Eigen::VectorXd want = h.partialPivLu().solve(r);
      ChainArmatureFactorize(model, s.q, a, false, factor);
      Eigen::VectorXd y(nb);
      ChainArmatureSolve(model, factor, r, y);
      EXPECT_LE((y - want).norm(), kRoundOff * want.norm()) << "n = " << n << ", trial " << trial;
      // Twice on one factor (the Krylov solver's repeated preconditioner solves), and in place.
      Eigen::VectorXd r2 = Eigen::VectorXd::Random(nb);
      const Eigen::VectorXd want2 = h.partialPivLu().solve(r2);
      ChainArmatureSolve(model, factor, r2, r2);
      EXPECT_LE((r2 - want2).norm(), kRoundOff * want2.norm()) << "n = " << n;

      // Joint 0 held: the lower-right block alone (the chain with a prescribed angle), y_0 = 0.
      ChainArmatureFactorize(model, s.q, a, true, factor);
      ChainArmatureSolve(model, factor, r, y);
      const int sdes = nb - 1;  // the sections may round the element count up
      const Eigen::VectorXd want_locked =
          h.bottomRightCorner(sdes, sdes).partialPivLu().solve(r.tail(sdes));
      EXPECT_EQ(y[0], 0.0);
      EXPECT_LE((y.tail(sdes) - want_locked).norm(), kRoundOff * want_locked.norm())
          << "n = " << n;
    }
  }
}

TEST(PlanarChain, SizesAreChecked) {
  const RfeModel model = RfeModel::Build(Boom(4, false));
  PlanarChainWorkspace ws(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4), qdd(5);
  // A wrong size is the caller's programming error (std::logic_error, not the user's input).
  const auto internal_error = [](const auto& call) {
    try {
      call();
    } catch (const std::invalid_argument&) {
      return false;
    } catch (const std::logic_error&) {
      return true;
    }
    return false;
  };
  EXPECT_TRUE(internal_error([&] {
    ChainForwardDynamics(model, ws, q, Eigen::VectorXd::Zero(5), Eigen::Vector2d(0, -9.81), {},
                         Eigen::VectorXd(), qdd);
  }));
  const PointForce outside{31.0, {0, 1}};
  EXPECT_THROW(ChainForwardDynamics(model, ws, Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5),
                                    Eigen::Vector2d(0, -9.81), {&outside, 1}, Eigen::VectorXd(),
                                    qdd),
               std::invalid_argument);
  EXPECT_TRUE(internal_error([&] {
    ChainForwardDynamicsAfterKinematics(model, ws, q, Eigen::VectorXd::Zero(5),
                                        Eigen::Vector2d(0, -9.81), {}, Eigen::VectorXd(), qdd);
  }));
}

}  // namespace
}  // namespace rfekit::rfe
