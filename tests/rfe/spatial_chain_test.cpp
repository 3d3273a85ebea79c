// Spatial RFE chain (docs/rfe-model.md sec. 14), against references the code did not produce:
//  (a) in-plane motion equals the planar chain (rfe/planar_chain.h) of the same bodies;
//  (b) forward dynamics against a dense Lagrangian reference written here (mass matrix from
//      geometric body Jacobians, velocity products from finite differences of that matrix);
//  (c) the articulated-body algorithm against the composite-rigid-body matrix and the
//      Newton-Euler bias (three algorithms cross-checked), and the armature recursion of the
//      Newton block against a dense LU of that matrix plus the armature;
//  (d) energy conservation (undamped, RK4 drift shrinking as h^4) and the energy balance with
//      dampers;
//  (e) the linearisation against finite differences of the nonlinear dynamics, and the
//      small-oscillation frequencies sqrt(c / J) of one body on a spherical joint;
//  (f) a bar spun about an axis perpendicular to its joint's: the centrifugal moment in closed
//  form.
#include "rfe/spatial_chain.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "rfe/planar_chain.h"
#include "rfe/rfe_model.h"

namespace rfekit::rfe {
namespace {

// Two O(n) recursions and a dense Cholesky solve of the same equations: round-off, amplified by
// the condition of H (~1e4 at n = 3, ~1e7 at n = 25 for these chains; measured relative errors
// 2e-16 .. 5e-11, the largest at n = 25).
constexpr double kRoundOff = 1e-10;

std::vector<SpatialChainJoint> RandomJoints(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::vector<SpatialChainJoint> joints(n);
  for (SpatialChainJoint& j : joints) {
    j.stiffness = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 800.0;
    j.damping = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3.0;
  }
  return joints;
}

// A chain of n + 1 bodies with unequal lengths, masses, centroids and inertias.
SpatialChain RandomChain(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::vector<SpatialChainBody> bodies(n + 1);
  for (SpatialChainBody& b : bodies) {
    b.length = u(rng);
    b.mass = 5.0 * u(rng);
    b.centroid = 0.3 * b.length * u(rng);
    b.inertia = Eigen::Vector3d(0.05 * u(rng), 0.4 * u(rng), 0.5 * u(rng));
  }
  return SpatialChain(bodies, RandomJoints(n, rng));
}

Eigen::VectorXd RandomAngles(int n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(3 * n);
  for (int i = 0; i < 3 * n; ++i) q[i] = scale * u(rng);
  return q;
}

Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
}

// ---------------------------------------------------------------------------------------------
// (a) In-plane motion equals the planar chain.

BeamSpec Boom(int n) {
  BeamSpec spec;
  spec.elements = n;
  spec.sections = {BeamSection{18.0, 1.5e9, {}, {}, {}, 320.0, 0, 0.0, {}},
                   BeamSection{12.0, 6e8, {}, {}, {}, 200.0, 0, 0.0, {}}};
  spec.point_masses = {PointMass{30.0, 500.0, 12.0}};
  spec.damping_ratio = 0.02;
  return spec;
}

// The planar model's rfes and sdes as spatial bodies and joints: the luffing data on z, arbitrary
// (positive) torsion and lateral data, which in-plane motion must not feel.
SpatialChain FromPlanar(const RfeModel& model) {
  std::vector<SpatialChainBody> bodies;
  for (const RigidElement& r : model.Rfes()) {
    bodies.push_back({r.length, r.mass, r.centroid,
                      Eigen::Vector3d(0.3 * r.inertia + 20.0, 2.0 * r.inertia + 50.0, r.inertia)});
  }
  std::vector<SpatialChainJoint> joints;
  for (const SpringDampingElement& s : model.Sdes()) {
    joints.push_back(
        {Eigen::Vector3d(3e7, 2e8, s.stiffness), Eigen::Vector3d(1e4, 2e4, s.damping)});
  }
  return SpatialChain(bodies, joints);
}

// Two O(n) recursions (planar 3-D and spatial 6-D algebra) of the same equations: round-off. The
// largest term is the sde torques c phi ~ 1e9 N m against accelerations ~1e3 rad/s^2.
constexpr double kPlanarAgreement = 1e-12;

TEST(SpatialChain, InPlaneMotionEqualsThePlanarChain) {
  const RfeModel model = RfeModel::Build(Boom(12));
  const SpatialChain chain = FromPlanar(model);
  PlanarChainWorkspace planar(model);
  SpatialChainWorkspace ws(chain);
  const int n = chain.JointCount();
  ASSERT_EQ(n + 1, planar.bodies);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd q(n + 1), v(n + 1);
    for (int i = 0; i <= n; ++i) {
      q[i] = i == 0 ? 1.2 * u(rng) : 0.1 * u(rng);  // large rotations of the frame and the sdes
      v[i] = i == 0 ? 0.5 * u(rng) : 0.5 * u(rng);
    }
    const double qdd0 = 0.8 * u(rng);
    // The foot: slewing about z (the luffing-plane normal) by theta_0, and for odd trials a
    // translating base (the planar chain takes it as gravity - a_B).
    const Eigen::Vector3d a_base =
        trial % 2 == 1 ? Eigen::Vector3d(1.1 * u(rng), 0.7 * u(rng), 0.0) : Eigen::Vector3d::Zero();
    SpatialChainBase base = SpatialChainBase::Slewing(Eigen::Matrix3d::Identity(),
                                                      Eigen::Vector3d::UnitZ(), q[0], v[0], qdd0);
    base.acceleration = a_base;
    const Eigen::Vector3d g(0.4, -9.81, 0.0);
    const std::vector<PointForce> planar_forces = {
        {30.0, {-2e4, 3e4}}, {model.Sdes()[4].x, {5e3, 1e3}}, {7.3, {0.0, -2e3}}};
    std::vector<SpatialPointForce> forces;
    for (const PointForce& f : planar_forces) {
      forces.push_back({f.x, Eigen::Vector3d(f.force.x(), f.force.y(), 0.0)});
    }
    Eigen::VectorXd qs = Eigen::VectorXd::Zero(3 * n), vs = Eigen::VectorXd::Zero(3 * n);
    for (int k = 1; k <= n; ++k) {
      qs[3 * (k - 1) + 2] = q[k];
      vs[3 * (k - 1) + 2] = v[k];
    }
    Eigen::VectorXd qdd_planar(n + 1), qdd(3 * n);
    ChainKinematics(model, Eigen::Vector2d::Zero(), q, v, planar);
    ChainForwardDynamicsPrescribedAfterKinematics(model, planar, q, v, qdd0,
                                                  g.head<2>() - a_base.head<2>(), planar_forces,
                                                  Eigen::VectorXd(), qdd_planar);
    SpatialChainForwardDynamics(chain, ws, base, qs, vs, g, forces, Eigen::VectorXd(), qdd);
    const double scale = qdd_planar.tail(n).norm();
    for (int k = 1; k <= n; ++k) {
      EXPECT_NEAR(qdd[3 * (k - 1) + 2], qdd_planar[k], kPlanarAgreement * scale)
          << trial << " " << k;
      // In-plane motion stays in the plane: no torsion, no lateral bending.
      EXPECT_NEAR(qdd[3 * (k - 1)], 0.0, kPlanarAgreement * scale) << trial << " " << k;
      EXPECT_NEAR(qdd[3 * (k - 1) + 1], 0.0, kPlanarAgreement * scale) << trial << " " << k;
    }
    // The tip of both chains at the same point.
    SpatialChainKinematics(chain, base, qs, vs, ws);
    EXPECT_LT((ws.joint[n + 1].head<2>() - planar.joint[n + 1]).norm(), 1e-12 * model.Length());
    EXPECT_LT((ws.joint_velocity[n + 1].head<2>() - planar.joint_velocity[n + 1]).norm(),
              1e-12 * planar.joint_velocity[n + 1].norm());
  }
}

// ---------------------------------------------------------------------------------------------
// (b) A dense Lagrangian reference, clamped base (rotation R_0, at rest).

// The reference's own kinematics: R_k = R_{k-1} R_z(phi3) R_y(phi2) R_x(phi1) composed from axis
// rotations; the world axis of each angle from the composition itself (phi3 about the parent's
// z, phi2 about the once-turned y, phi1 about the body's x), not from the code's S(phi).
struct Reference {
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<Eigen::Vector3d> joint, centroid;
  std::vector<Eigen::Matrix3d> axes;  // columns: world axes of phi1, phi2, phi3 of joint k
};

Reference ReferenceKinematics(const SpatialChain& chain, const Eigen::Matrix3d& r0,
                              const Eigen::VectorXd& q) {
  const int nb = chain.BodyCount();
  Reference ref;
  ref.rotation.resize(nb);
  ref.joint.resize(nb + 1);
  ref.centroid.resize(nb);
  ref.axes.resize(nb);
  ref.rotation[0] = r0;
  ref.joint[0].setZero();
  for (int i = 0; i < nb; ++i) {
    if (i > 0) {
      const Eigen::Matrix3d rz =
          Eigen::AngleAxisd(q[3 * i - 1], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d ry =
          Eigen::AngleAxisd(q[3 * i - 2], Eigen::Vector3d::UnitY()).toRotationMatrix();
      const Eigen::Matrix3d rx =
          Eigen::AngleAxisd(q[3 * i - 3], Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Matrix3d& rp = ref.rotation[i - 1];
      ref.axes[i].col(2) = rp.col(2);
      ref.axes[i].col(1) = (rp * rz).col(1);
      ref.axes[i].col(0) = (rp * rz * ry).col(0);
      ref.rotation[i] = rp * rz * ry * rx;
    }
    const SpatialChainBody& b = chain.Bodies()[i];
    ref.centroid[i] = ref.joint[i] + b.centroid * ref.rotation[i].col(0);
    ref.joint[i + 1] = ref.joint[i] + b.length * ref.rotation[i].col(0);
  }
  return ref;
}

// Linear (3 x 3n) Jacobian of a point p fixed on body i: column (k, a) = axis x (p - r_k), k <= i.
Eigen::MatrixXd PointJacobian(const Reference& ref, int dofs, int i, const Eigen::Vector3d& p) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3, dofs);
  for (int k = 1; k <= i; ++k) {
    for (int a = 0; a < 3; ++a) j.col(3 * (k - 1) + a) = ref.axes[k].col(a).cross(p - ref.joint[k]);
  }
  return j;
}

Eigen::MatrixXd AngularJacobian(const Reference& ref, int dofs, int i) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3, dofs);
  for (int k = 1; k <= i; ++k) j.middleCols(3 * (k - 1), 3) = ref.axes[k];
  return j;
}

Eigen::MatrixXd ReferenceMassMatrix(const SpatialChain& chain, const Eigen::Matrix3d& r0,
                                    const Eigen::VectorXd& q) {
  const int dofs = chain.Dofs();
  const Reference ref = ReferenceKinematics(chain, r0, q);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(dofs, dofs);
  for (int i = 1; i < chain.BodyCount(); ++i) {
    const SpatialChainBody& b = chain.Bodies()[i];
    const Eigen::MatrixXd jv = PointJacobian(ref, dofs, i, ref.centroid[i]);
    const Eigen::MatrixXd jw = AngularJacobian(ref, dofs, i);
    const Eigen::Matrix3d inertia =
        ref.rotation[i] * b.inertia.asDiagonal() * ref.rotation[i].transpose();
    h += b.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
  }
  return h;
}

// q'' from Lagrange's equations H q'' + (H' v - 1/2 d/dq (v^T H v)) = Q, the velocity products by
// central differences of H (step kLagrangeStep), Q = sum J^T m g + J^T F - c phi - d phi' + tau.
constexpr double kLagrangeStep = 1e-5;  // rad: truncation ~h^2 = 1e-10, round-off ~eps/h = 2e-11
Eigen::VectorXd LagrangeAccelerations(const SpatialChain& chain, const Eigen::Matrix3d& r0,
                                      const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      const Eigen::Vector3d& g,
                                      const std::vector<SpatialPointForce>& forces,
                                      const Eigen::VectorXd& tau) {
  const int dofs = chain.Dofs();
  const double h = kLagrangeStep;
  const Eigen::MatrixXd hm = ReferenceMassMatrix(chain, r0, q);
  const Eigen::VectorXd hdot_v =
      (ReferenceMassMatrix(chain, r0, q + h * v) - ReferenceMassMatrix(chain, r0, q - h * v)) * v /
      (2 * h);
  Eigen::VectorXd grad(dofs);
  for (int k = 0; k < dofs; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    grad[k] = v.dot((ReferenceMassMatrix(chain, r0, qp) - ReferenceMassMatrix(chain, r0, qm)) * v) /
              (2 * h);
  }
  const Reference ref = ReferenceKinematics(chain, r0, q);
  Eigen::VectorXd gen = tau;
  for (int i = 1; i < chain.BodyCount(); ++i) {
    gen += PointJacobian(ref, dofs, i, ref.centroid[i]).transpose() * (chain.Bodies()[i].mass * g);
  }
  for (const SpatialPointForce& f : forces) {
    const int i = chain.BodyIndexAt(f.x);
    const Eigen::Vector3d p = ref.joint[i] + (f.x - chain.BodyStart(i)) * ref.rotation[i].col(0);
    gen += PointJacobian(ref, dofs, i, p).transpose() * f.force;
  }
  for (int k = 1; k <= chain.JointCount(); ++k) {
    const SpatialChainJoint& j = chain.Joints()[k - 1];
    gen.segment<3>(3 * (k - 1)) -= j.stiffness.cwiseProduct(q.segment<3>(3 * (k - 1))) +
                                   j.damping.cwiseProduct(v.segment<3>(3 * (k - 1)));
  }
  return hm.llt().solve(gen - hdot_v + 0.5 * grad);
}

// The finite differences of H carry ~1e-10 relative error into the velocity products, amplified
// by the condition of H: 1e-7 relative holds with a margin of ~100 (measured 1e-13 at n = 1,
// 2e-11 at n = 3, 7e-10 at n = 8).
constexpr double kLagrangeAgreement = 1e-7;

TEST(SpatialChain, ForwardDynamicsMatchesADenseLagrangianReference) {
  std::mt19937 rng(5);
  for (const int n : {1, 3, 8}) {
    const SpatialChain chain = RandomChain(n, rng);
    SpatialChainWorkspace ws(chain);
    const int dofs = chain.Dofs();
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::Matrix3d r0 = RandomRotation(rng);
      SpatialChainBase base;
      base.rotation = r0;
      base.position = Eigen::Vector3d(1.0, -2.0, 0.5);      // a constant offset changes nothing
      const Eigen::VectorXd q = RandomAngles(n, rng, 0.9);  // large 3-D rotations
      const Eigen::VectorXd v = RandomAngles(n, rng, 2.0);
      const Eigen::VectorXd tau = RandomAngles(n, rng, 50.0);
      const Eigen::Vector3d g(0.5, -9.81, 1.2);
      const std::vector<SpatialPointForce> forces = {
          {chain.Length(), Eigen::Vector3d(30.0, -20.0, 45.0)},
          {0.6 * chain.Length(), Eigen::Vector3d(-10.0, 15.0, 5.0)}};
      Eigen::VectorXd qdd(dofs);
      SpatialChainForwardDynamics(chain, ws, base, q, v, g, forces, tau, qdd);
      const Eigen::VectorXd want = LagrangeAccelerations(chain, r0, q, v, g, forces, tau);
      EXPECT_LT((qdd - want).norm(), kLagrangeAgreement * want.norm())
          << "n = " << n << ", trial " << trial << ": " << (qdd - want).norm() / want.norm();
      // The composite-rigid-body matrix against the Jacobian one (both exact: round-off).
      Eigen::MatrixXd h(dofs, dofs);
      SpatialChainMassMatrix(chain, ws, q, h);
      const Eigen::MatrixXd h_ref = ReferenceMassMatrix(chain, r0, q);
      EXPECT_LT((h - h_ref).norm(), 1e-12 * h_ref.norm()) << "n = " << n;
      // The kinetic energy is 1/2 v^T H v.
      EXPECT_NEAR(SpatialChainKineticEnergy(chain, ws, base, q, v), 0.5 * v.dot(h_ref * v),
                  1e-12 * v.dot(h_ref * v));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// (c) ABA = CRBA^-1 (tau - RNEA bias), with a general driven base.

SpatialChainBase RandomMovingBase(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SpatialChainBase base;
  base.rotation = RandomRotation(rng);
  base.position = Eigen::Vector3d(u(rng), u(rng), u(rng));
  base.angular_velocity = Eigen::Vector3d(u(rng), u(rng), u(rng));
  base.angular_acceleration = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  base.velocity = Eigen::Vector3d(u(rng), u(rng), u(rng));
  base.acceleration = 3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return base;
}

TEST(SpatialChain, ArticulatedBodyEqualsMassMatrixAgainstNewtonEulerBias) {
  std::mt19937 rng(29);
  for (const int n : {1, 3, 8, 25}) {
    const SpatialChain chain = RandomChain(n, rng);
    SpatialChainWorkspace ws(chain);
    const int dofs = chain.Dofs();
    for (int trial = 0; trial < 4; ++trial) {
      const SpatialChainBase base = RandomMovingBase(rng);
      const Eigen::VectorXd q = RandomAngles(n, rng, 1.0);
      const Eigen::VectorXd v = RandomAngles(n, rng, 2.0);
      const Eigen::VectorXd tau = RandomAngles(n, rng, 50.0);
      const Eigen::Vector3d g(0.0, 0.0, -9.81);
      const std::vector<SpatialPointForce> forces = {
          {chain.Length(), Eigen::Vector3d(30.0, -20.0, 45.0)},
          {0.35 * chain.Length(), Eigen::Vector3d(-10.0, 15.0, 5.0)},
          {chain.BodyStart(n), Eigen::Vector3d(4.0, 0.0, -8.0)},
          {0.0, Eigen::Vector3d(1e3, 1e3, 1e3)}};  // on the prescribed body 0: no effect
      Eigen::VectorXd qdd(dofs), b(dofs), tau_back(dofs);
      Eigen::MatrixXd h(dofs, dofs);
      SpatialChainForwardDynamics(chain, ws, base, q, v, g, forces, tau, qdd);
      SpatialChainMassMatrix(chain, ws, q, h);
      SpatialChainBiasForces(chain, ws, base, q, v, g, forces, b);
      const Eigen::VectorXd want = h.llt().solve(tau - b);
      EXPECT_LT((qdd - want).norm(), kRoundOff * want.norm())
          << "n = " << n << ", trial " << trial << ": " << (qdd - want).norm() / want.norm();
      SpatialChainInverseDynamics(chain, ws, base, q, v, qdd, g, forces, tau_back);
      EXPECT_LT((tau_back - tau).norm(), kRoundOff * (tau.norm() + b.norm()))
          << "n = " << n << ": " << (tau_back - tau).norm() / (tau.norm() + b.norm());
    }
  }
}

// The Newton block of an implicit step, (H(q) + diag(a)) y = r, by the armature recursion against
// a dense LU of the CRBA matrix plus the armature: armatures from zero (the plain mass matrix) over
// the tiny ones of a small step (1e-9 of H's diagonal, where the general multi-freedom step
// cancels) to stiff ones (1e3 of it), random bent chains n = 1, 3, 8, 25. Both are exact, so the
// difference is round-off amplified by the condition: the tolerance is 10 eps cond(H + diag(a))
// (the forward-error scale of a backward-stable solve; measured at most 0.42 eps cond, largest
// relative difference 8.9e-11 at n = 25 without armature, where cond = 1.4e7).
TEST(SpatialChain, ArmatureRecursionSolvesTheNewtonBlock) {
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const int n : {1, 3, 8, 25}) {
    const SpatialChain chain = RandomChain(n, rng);
    SpatialChainWorkspace ws(chain);
    SpatialChainArmatureFactor factor(chain);
    const int dofs = chain.Dofs();
    for (const double scale : {0.0, 1e-9, 1e-3, 1.0, 1e3}) {
      const Eigen::VectorXd q = RandomAngles(n, rng, 1.0);
      Eigen::MatrixXd h(dofs, dofs);
      SpatialChainMassMatrix(chain, ws, q, h);
      Eigen::VectorXd a(dofs);
      for (int i = 0; i < dofs; ++i) a[i] = scale * h(i, i) * u(rng);
      if (scale > 0.0) a[dofs / 2] = 0.0;  // an angle without armature among armed ones
      h.diagonal() += a;
      const Eigen::VectorXd lambda =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(h).eigenvalues();
      const double eps_cond = 2.2e-16 * lambda.maxCoeff() / lambda.minCoeff();
      const double bound = 10.0 * eps_cond;
      ASSERT_TRUE(SpatialChainArmatureFactorize(chain, q, a, factor));
      for (int trial = 0; trial < 2; ++trial) {
        const Eigen::VectorXd r = RandomAngles(n, rng, 40.0);
        const Eigen::VectorXd want = h.partialPivLu().solve(r);
        Eigen::VectorXd y(dofs);
        SpatialChainArmatureSolve(chain, factor, r, y);
        EXPECT_LT((y - want).norm(), bound * want.norm())
            << "n = " << n << ", armature scale " << scale << ": "
            << (y - want).norm() / want.norm() << ", eps cond = " << eps_cond;
        Eigen::VectorXd alias = r;  // y may alias r
        SpatialChainArmatureSolve(chain, factor, alias, alias);
        EXPECT_EQ(alias, y);
      }
    }
  }
}

// Point forces are generalised forces J^T F (J the Jacobian of the point, here by finite
// differences of the kinematics: central, step 1e-6, error ~1e-12 of |J|).
TEST(SpatialChain, PointForcesEnterAsJacobianTransposed) {
  std::mt19937 rng(41);
  const SpatialChain chain = RandomChain(6, rng);
  SpatialChainWorkspace ws(chain);
  const int dofs = chain.Dofs();
  const SpatialChainBase base = RandomMovingBase(rng);
  const Eigen::VectorXd q = RandomAngles(6, rng, 1.0), v = RandomAngles(6, rng, 1.0);
  const SpatialPointForce f{0.77 * chain.Length(), Eigen::Vector3d(300.0, -100.0, 250.0)};
  Eigen::MatrixXd jac(3, dofs);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < dofs; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += kStep;
    qm[k] -= kStep;
    SpatialChainKinematics(chain, base, qp, v, ws);
    const Eigen::Vector3d rp = SpatialChainPointPosition(chain, ws, f.x);
    SpatialChainKinematics(chain, base, qm, v, ws);
    jac.col(k) = (rp - SpatialChainPointPosition(chain, ws, f.x)) / (2 * kStep);
  }
  // The point's velocity is J v plus the base's share (the whole chain moving rigidly).
  SpatialChainKinematics(chain, base, q, Eigen::VectorXd::Zero(dofs), ws);
  const Eigen::Vector3d rigid = SpatialChainPointVelocity(chain, ws, f.x);
  SpatialChainKinematics(chain, base, q, v, ws);
  EXPECT_LT((SpatialChainPointVelocity(chain, ws, f.x) - rigid - jac * v).norm(),
            1e-8 * (jac * v).norm());
  Eigen::VectorXd with_force(dofs), with_torque(dofs);
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  SpatialChainForwardDynamics(chain, ws, base, q, v, g, {&f, 1}, Eigen::VectorXd(), with_force);
  SpatialChainForwardDynamics(chain, ws, base, q, v, g, {}, jac.transpose() * f.force, with_torque);
  EXPECT_LT((with_force - with_torque).norm(), 1e-8 * with_force.norm());
}

SpatialChain SoftChain(int n, bool damped);  // (d) below: soft joints that swing visibly

// A tilted turntable with the foot off its axis, inertia and damping.
SpatialTurntable RandomTurntable(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SpatialTurntable t;
  t.axis = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1.0).normalized();
  t.mount = RandomRotation(rng);
  t.foot = Eigen::Vector3d(1.5 + 0.5 * u(rng), 0.4 * u(rng), 2.5);
  t.inertia = 40.0 * (1.5 + u(rng));
  t.damping = 3.0 * (1.0 + u(rng));
  return t;
}

// The turntable's psi'' and the chain's q'' are those of the prescribed foot at that psi'': the
// prescribed ABA at BaseAt(psi, psi', psi'') returns the same q''. And the turntable's own
// equation, checked through the chain's angular momentum about the axis (independent of the
// ABA: kinematics only): d/dt (u . L_chain) = u . (moments of gravity and of the point forces
// about the origin) + (M - b psi' - J_s psi''), the last the turntable's torque on body 0; the
// derivative by central differences along the motion, extrapolated (tolerance 1e-8 of the terms;
// measured at most 2.3e-10).
TEST(SpatialChain, FreeTurntableBalancesTheChainsAngularMomentum) {
  std::mt19937 rng(61);
  for (const int n : {0, 1, 4, 12}) {
    const SpatialChain chain = RandomChain(n, rng);
    SpatialChainWorkspace ws(chain);
    const int dofs = chain.Dofs();
    for (int trial = 0; trial < 3; ++trial) {
      const SpatialTurntable t = RandomTurntable(rng);
      const double psi = 0.9 * trial - 0.4, psi_dot = 0.7 - 0.5 * trial,
                   torque = 150.0 - 90 * trial;
      const Eigen::VectorXd q = RandomAngles(n, rng, 0.8), v = RandomAngles(n, rng, 1.5);
      const Eigen::VectorXd tau = RandomAngles(n, rng, 30.0);
      const Eigen::Vector3d g(0.2, -0.1, -9.81);
      const std::vector<SpatialPointForce> forces = {
          {chain.Length(), Eigen::Vector3d(30.0, -20.0, 45.0)},
          {0.25 * chain.Bodies()[0].length, Eigen::Vector3d(-8.0, 12.0, 3.0)}};  // on body 0
      Eigen::VectorXd qdd(dofs), qdd_prescribed(dofs);
      const double psi_ddot = SpatialChainForwardDynamicsOnTurntable(
          chain, ws, t, psi, psi_dot, torque, q, v, g, forces, tau, qdd);
      const SpatialChainBase base = t.BaseAt(psi, psi_dot, psi_ddot);
      SpatialChainForwardDynamics(chain, ws, base, q, v, g, forces, tau, qdd_prescribed);
      EXPECT_LT((qdd - qdd_prescribed).norm(), kRoundOff * (1.0 + qdd.norm())) << "n = " << n;

      // d/dt (u . L) by central differences along (psi, psi', q, v) -> + h (psi', psi'', v, q''),
      // Richardson-extrapolated from h and h / 2 (error O(h^4) + round-off eps |L| / h).
      constexpr double kH = 1e-5;
      const auto momentum = [&](double h) {
        const SpatialChainBase b = t.BaseAt(psi + h * psi_dot, psi_dot + h * psi_ddot, 0.0);
        const Eigen::VectorXd qh = q + h * v, vh = v + h * qdd;
        return t.axis.dot(SpatialChainAngularMomentum(chain, ws, b, qh, vh));
      };
      const double coarse = (momentum(kH) - momentum(-kH)) / (2.0 * kH);
      const double fine = (momentum(0.5 * kH) - momentum(-0.5 * kH)) / kH;
      const double rate = (4.0 * fine - coarse) / 3.0;
      SpatialChainKinematics(chain, base, q, v, ws);
      Eigen::Vector3d external = Eigen::Vector3d::Zero();
      for (int i = 0; i < chain.BodyCount(); ++i) {
        external += ws.centroid[i].cross(chain.Bodies()[i].mass * g);
      }
      for (const SpatialPointForce& f : forces) {
        external += SpatialChainPointPosition(chain, ws, f.x).cross(f.force);
      }
      const double drive = torque - t.damping * psi_dot - t.inertia * psi_ddot;
      const double want = t.axis.dot(external) + drive;
      EXPECT_LT(std::abs(rate - want), 1e-8 * (std::abs(want) + std::abs(drive) + 1.0))
          << "n = " << n << ", trial " << trial << ": " << rate << " vs " << want;
    }
  }
}

// One rigid body on the turntable (no joints): (J_s + I_u) psi'' = M - b psi' + u . (r_C x m g),
// I_u the body's moment of inertia about the axis (its centroidal inertia turned into the world,
// plus m times the squared distance of the centroid from the axis). Closed form, round-off.
TEST(SpatialChain, RigidBodyOnATurntableTurnsByItsMomentOfInertia) {
  std::mt19937 rng(67);
  const SpatialChainBody body{2.0, 30.0, 0.7, Eigen::Vector3d(0.4, 2.5, 3.1)};
  const SpatialChain chain({body}, {});
  SpatialChainWorkspace ws(chain);
  for (int trial = 0; trial < 4; ++trial) {
    const SpatialTurntable t = RandomTurntable(rng);
    const double psi = 0.6 * trial, psi_dot = 0.3 * trial, torque = 80.0;
    const Eigen::Vector3d g(0.1, 0.3, -9.81);
    Eigen::VectorXd none(0);
    const double psi_ddot = SpatialChainForwardDynamicsOnTurntable(
        chain, ws, t, psi, psi_dot, torque, none, none, g, {}, Eigen::VectorXd(), none);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(psi, t.axis).toRotationMatrix() * t.mount;
    const Eigen::Vector3d c =
        Eigen::AngleAxisd(psi, t.axis).toRotationMatrix() * t.foot + body.centroid * r.col(0);
    const Eigen::Vector3d off_axis = c - t.axis.dot(c) * t.axis;
    const double i_u = t.axis.dot(r * body.inertia.asDiagonal() * r.transpose() * t.axis) +
                       body.mass * off_axis.squaredNorm();
    // The body's gyroscopic moment about the axis vanishes: its angular velocity is along u.
    const double want =
        (torque - t.damping * psi_dot + t.axis.dot(c.cross(body.mass * g))) / (t.inertia + i_u);
    EXPECT_NEAR(psi_ddot, want, 1e-12 * std::abs(want)) << trial;
  }
}

// Undamped, no slewing torque, gravity along the axis: the turntable and the chain conserve
// their angular momentum about the axis and their energy. RK4 written here, 4 joints, 2 s, at
// h = 2 ms and 1 ms: the drifts are RK4's truncation, so they must shrink about 16-fold on halving
// h (accepted 10..40, as UndampedChainConservesEnergyWithFourthOrderDrift) and stay below 1e-6
// of the momentum and of the largest kinetic energy at 1 ms.
struct TurntableDrift {
  double momentum = 0.0, energy = 0.0, start_momentum = 0.0, exchanged = 0.0, kinetic_max = 0.0;
};

TurntableDrift RunFreeTurntable(double dt) {
  const SpatialChain chain = SoftChain(4, false);
  SpatialChainWorkspace ws(chain);
  SpatialTurntable t;
  t.mount = Eigen::AngleAxisd(-0.9, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.foot = Eigen::Vector3d(1.5, 0.0, 2.5);
  t.inertia = 60.0;
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  const int dofs = chain.Dofs();
  // x = [psi, q, psi', v].
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * dofs + 2);
  for (int i = 0; i < dofs; ++i) {
    x[1 + i] = 0.05 * std::sin(1.0 + i);
    x[dofs + 2 + i] = 0.3 * std::cos(i);
  }
  x[dofs + 1] = 0.8;
  const auto derivative = [&](const Eigen::VectorXd& s) {
    Eigen::VectorXd d(s.size()), qdd(dofs);
    const double psi_ddot = SpatialChainForwardDynamicsOnTurntable(
        chain, ws, t, s[0], s[dofs + 1], 0.0, s.segment(1, dofs), s.segment(dofs + 2, dofs), g, {},
        Eigen::VectorXd(), qdd);
    d[0] = s[dofs + 1];
    d.segment(1, dofs) = s.segment(dofs + 2, dofs);
    d[dofs + 1] = psi_ddot;
    d.segment(dofs + 2, dofs) = qdd;
    return d;
  };
  // [momentum about the axis, energy, the chain's kinetic energy].
  const auto invariants = [&](const Eigen::VectorXd& s) {
    const SpatialChainBase b = t.BaseAt(s[0], s[dofs + 1], 0.0);
    const Eigen::VectorXd q = s.segment(1, dofs), v = s.segment(dofs + 2, dofs);
    const double kinetic = SpatialChainKineticEnergy(chain, ws, b, q, v);
    const double momentum =
        t.inertia * s[dofs + 1] + t.axis.dot(SpatialChainAngularMomentum(chain, ws, b, q, v));
    const double energy = 0.5 * t.inertia * s[dofs + 1] * s[dofs + 1] + kinetic +
                          SpatialChainGravityEnergy(chain, ws, b, q, g) +
                          SpatialChainElasticEnergy(chain, q);
    return Eigen::Vector3d(momentum, energy, kinetic);
  };
  const Eigen::Vector3d start = invariants(x);
  TurntableDrift d;
  d.start_momentum = start[0];
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  for (int step = 0; step < steps; ++step) {
    const Eigen::VectorXd k1 = derivative(x), k2 = derivative(x + 0.5 * dt * k1),
                          k3 = derivative(x + 0.5 * dt * k2), k4 = derivative(x + dt * k3);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const Eigen::Vector3d now = invariants(x);
    d.momentum = std::max(d.momentum, std::abs(now[0] - start[0]));
    d.energy = std::max(d.energy, std::abs(now[1] - start[1]));
    d.kinetic_max = std::max(d.kinetic_max, now[2]);
    d.exchanged = std::max(d.exchanged, std::abs(t.inertia * (x[dofs + 1] - 0.8)));
  }
  return d;
}

TEST(SpatialChain, FreeTurntableConservesAngularMomentumAndEnergy) {
  const TurntableDrift coarse = RunFreeTurntable(2e-3), fine = RunFreeTurntable(1e-3);
  // The momentum really moves between the turntable and the chain (else the test is empty).
  EXPECT_GT(fine.exchanged, 1e-2 * std::abs(fine.start_momentum));
  EXPECT_LT(fine.momentum, 1e-6 * std::abs(fine.start_momentum));
  EXPECT_LT(fine.energy, 1e-6 * fine.kinetic_max);
  const double momentum_ratio = coarse.momentum / fine.momentum;
  const double energy_ratio = coarse.energy / fine.energy;
  EXPECT_GT(momentum_ratio, 10.0);
  EXPECT_LT(momentum_ratio, 40.0);
  EXPECT_GT(energy_ratio, 10.0);
  EXPECT_LT(energy_ratio, 40.0);
  std::cout << "[ measured ] free turntable, 2 s at 1 ms: |dL| " << fine.momentum << " of "
            << fine.start_momentum << " N m s (exchanged up to " << fine.exchanged << "), |dE| "
            << fine.energy << " J (kinetic up to " << fine.kinetic_max
            << " J); ratios on halving h: " << momentum_ratio << ", " << energy_ratio << "\n";
}

// ---------------------------------------------------------------------------------------------
// (d) Energy.

SpatialChain SoftChain(int n, bool damped) {
  std::vector<SpatialChainBody> bodies(n + 1);
  for (int i = 0; i <= n; ++i) {
    bodies[i] = {1.0 + 0.1 * i, 2.0 - 0.1 * i, 0.5, Eigen::Vector3d(0.1, 0.15, 0.18)};
  }
  std::vector<SpatialChainJoint> joints(n);
  for (int k = 0; k < n; ++k) {
    joints[k].stiffness = Eigen::Vector3d(150.0, 400.0, 500.0);
    joints[k].damping = damped ? Eigen::Vector3d(0.3, 0.5, 0.8) : Eigen::Vector3d::Zero();
  }
  return SpatialChain(bodies, joints);
}

// Classical RK4 on x = [q, v, W] with W' = the dissipation power (local: the test does not depend
// on the library's integrators).
struct ChainState {
  Eigen::VectorXd q, v;
  double dissipated = 0.0;  // J
};

void Rk4Step(const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialChainBase& base,
             const Eigen::Vector3d& g, double dt, ChainState& s) {
  const int dofs = chain.Dofs();
  const Eigen::VectorXd none;
  Eigen::VectorXd a1(dofs), a2(dofs), a3(dofs), a4(dofs);
  SpatialChainForwardDynamics(chain, ws, base, s.q, s.v, g, {}, none, a1);
  const Eigen::VectorXd q2 = s.q + 0.5 * dt * s.v, v2 = s.v + 0.5 * dt * a1;
  SpatialChainForwardDynamics(chain, ws, base, q2, v2, g, {}, none, a2);
  const Eigen::VectorXd q3 = s.q + 0.5 * dt * v2, v3 = s.v + 0.5 * dt * a2;
  SpatialChainForwardDynamics(chain, ws, base, q3, v3, g, {}, none, a3);
  const Eigen::VectorXd q4 = s.q + dt * v3, v4 = s.v + dt * a3;
  SpatialChainForwardDynamics(chain, ws, base, q4, v4, g, {}, none, a4);
  s.dissipated +=
      dt / 6.0 *
      (SpatialChainDissipationPower(chain, s.v) + 2 * SpatialChainDissipationPower(chain, v2) +
       2 * SpatialChainDissipationPower(chain, v3) + SpatialChainDissipationPower(chain, v4));
  s.q += dt / 6.0 * (s.v + 2 * v2 + 2 * v3 + v4);
  s.v += dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
}

double Energy(const SpatialChain& chain, SpatialChainWorkspace& ws, const SpatialChainBase& base,
              const Eigen::Vector3d& g, const ChainState& s) {
  return SpatialChainKineticEnergy(chain, ws, base, s.q, s.v) +
         SpatialChainGravityEnergy(chain, ws, base, s.q, g) + SpatialChainElasticEnergy(chain, s.q);
}

// A soft 4-joint chain, its foot tilted, released bent and twisted under gravity: a 3-D swing
// with large joint rotations. Returns the largest |E(t) - E(0)| over `seconds` at step dt.
double MaxEnergyDrift(const SpatialChain& chain, double dt, double seconds, double* max_angle,
                      double* dissipated = nullptr) {
  SpatialChainWorkspace ws(chain);
  SpatialChainBase base;
  base.rotation =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  ChainState s{Eigen::VectorXd::Zero(chain.Dofs()), Eigen::VectorXd::Zero(chain.Dofs())};
  for (int k = 0; k < chain.JointCount(); ++k) {
    s.q.segment<3>(3 * k) = Eigen::Vector3d(0.3, -0.2, 0.4);
    s.v.segment<3>(3 * k) = Eigen::Vector3d(1.0, 0.5, -0.5);
  }
  const double e0 = Energy(chain, ws, base, g, s);
  double drift = 0.0;
  *max_angle = 0.0;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int step = 0; step < steps; ++step) {
    Rk4Step(chain, ws, base, g, dt, s);
    drift = std::max(drift, std::abs(Energy(chain, ws, base, g, s) + s.dissipated - e0));
    *max_angle = std::max(*max_angle, s.q.cwiseAbs().maxCoeff());
  }
  if (dissipated != nullptr) *dissipated = s.dissipated;
  return drift;
}

TEST(SpatialChain, UndampedChainConservesEnergyWithFourthOrderDrift) {
  const SpatialChain chain = SoftChain(4, false);
  const double seconds = 3.0;
  double angle = 0.0;
  const double coarse = MaxEnergyDrift(chain, 2e-3, seconds, &angle);
  const double fine = MaxEnergyDrift(chain, 1e-3, seconds, &angle);
  // Energy exchanged: the chain's weight over its length, ~ 9 kg * 9.81 m/s^2 * 2 m.
  const double scale = 170.0;
  EXPECT_GT(angle, 0.5);  // large rotations
  EXPECT_LT(fine, 1e-5 * scale);
  // RK4's error is O(h^4): halving h divides the drift by at least 2^4 = 16 (14 allows for
  // round-off and the next order). For the oscillating modes RK4's energy error is a numerical
  // damping |R(i omega h)|^2 = 1 - (omega h)^6 / 72 per step, i.e. O(h^5) over a fixed time, so
  // the ratio may reach 2^5 = 32 (34 with margin); measured 24.9.
  EXPECT_GT(coarse / fine, 14.0) << coarse << " " << fine;
  EXPECT_LT(coarse / fine, 34.0) << coarse << " " << fine;
}

TEST(SpatialChain, DampedChainBalancesEnergyAndDissipation) {
  // E(t) + integral of the dissipation = E(0), the integral by RK4 on the same steps: the balance
  // holds to the integration error (h^4), far below the energy dissipated.
  const SpatialChain chain = SoftChain(4, true);
  double angle = 0.0, dissipated = 0.0;
  const double drift = MaxEnergyDrift(chain, 2e-3, 3.0, &angle, &dissipated);
  EXPECT_GT(dissipated, 10.0);  // J: the dampers do take energy out
  EXPECT_LT(drift, 1e-5 * 170.0);
  EXPECT_LT(drift, 1e-5 * dissipated);
}

// ---------------------------------------------------------------------------------------------
// (e) Linearisation.

TEST(SpatialChain, LinearisationEqualsFiniteDifferencesOfTheDynamics) {
  std::mt19937 rng(3);
  const SpatialChain chain = RandomChain(6, rng);
  SpatialChainWorkspace ws(chain);
  const int dofs = chain.Dofs();
  const SpatialChainLinearisation lin = LinearizeSpatialChain(chain);
  // M against the composite-rigid-body matrix at phi = 0 (closed form vs recursion: round-off).
  Eigen::MatrixXd h(dofs, dofs);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dofs);
  SpatialChainMassMatrix(chain, ws, zero, h);
  EXPECT_LT((lin.mass - h).norm(), 1e-12 * h.norm());
  // The nonlinear dynamics at rest at phi = 0, clamped (any base rotation), no gravity:
  // dq''/dtau = M^-1 (exact: q'' is linear in tau), dq''/dq = -M^-1 K, dq''/dv = -M^-1 D.
  SpatialChainBase base;
  base.rotation = RandomRotation(rng);
  const Eigen::Vector3d g = Eigen::Vector3d::Zero();
  Eigen::MatrixXd m_inv(dofs, dofs), dq(dofs, dofs), dv(dofs, dofs);
  Eigen::VectorXd ap(dofs), am(dofs);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < dofs; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Unit(dofs, k);
    SpatialChainForwardDynamics(chain, ws, base, zero, zero, g, {}, e, ap);
    m_inv.col(k) = ap;
    SpatialChainForwardDynamics(chain, ws, base, kStep * e, zero, g, {}, Eigen::VectorXd(), ap);
    SpatialChainForwardDynamics(chain, ws, base, -kStep * e, zero, g, {}, Eigen::VectorXd(), am);
    dq.col(k) = (ap - am) / (2 * kStep);
    SpatialChainForwardDynamics(chain, ws, base, zero, kStep * e, g, {}, Eigen::VectorXd(), ap);
    SpatialChainForwardDynamics(chain, ws, base, zero, -kStep * e, g, {}, Eigen::VectorXd(), am);
    dv.col(k) = (ap - am) / (2 * kStep);
  }
  EXPECT_LT((m_inv * lin.mass - Eigen::MatrixXd::Identity(dofs, dofs)).norm(), 1e-10);
  // Central differences: O(h^2) truncation ~1e-12 and round-off eps |q''| / h ~ 1e-10 relative
  // (measured 1.5e-11 for K, 3e-13 for D).
  constexpr double kFiniteDifference = 1e-7;
  EXPECT_LT((-lin.mass * dq - lin.stiffness).norm(), kFiniteDifference * lin.stiffness.norm())
      << (-lin.mass * dq - lin.stiffness).norm() / lin.stiffness.norm();
  EXPECT_LT((-lin.mass * dv - lin.damping).norm(), kFiniteDifference * lin.damping.norm())
      << (-lin.mass * dv - lin.damping).norm() / lin.damping.norm();
}

TEST(SpatialChain, OneBodyOnASphericalJointOscillatesAtSqrtCOverJ) {
  // Body 1 (mass m, centroid a, inertias I) on a spherical joint at the end of the clamped body 0:
  // about the joint, J_x = I_x, J_y = I_y + m a^2, J_z = I_z + m a^2, and at phi = 0 the three
  // axes decouple: omega_a = sqrt(c_a / J_a).
  const double m = 3.0, a = 0.8;
  const Eigen::Vector3d inertia(0.05, 0.9, 1.1), c(40.0, 300.0, 500.0);
  const SpatialChain chain({{1.5, 7.0, 0.7, Eigen::Vector3d(1, 1, 1)}, {2.0, m, a, inertia}},
                           {{c, Eigen::Vector3d::Zero()}});
  const SpatialChainLinearisation lin = LinearizeSpatialChain(chain);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(lin.stiffness, lin.mass);
  std::vector<double> want = {std::sqrt(c.x() / inertia.x()),
                              std::sqrt(c.y() / (inertia.y() + m * a * a)),
                              std::sqrt(c.z() / (inertia.z() + m * a * a))};
  std::sort(want.begin(), want.end());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(eig.eigenvalues()[i]), want[i], 1e-12 * want[i]) << i;
  }
  // The nonlinear chain at a small amplitude oscillates at the same rates: released from
  // phi_a = eps about one axis at a time it returns to eps after one period 2 pi / omega_a
  // (RK4 at 1000 steps per period: phase error ~1e-12; amplitude 1e-4 rad: nonlinear ~1e-8).
  SpatialChainWorkspace ws(chain);
  const SpatialChainBase base;
  const double eps = 1e-4;
  const double omegas[3] = {std::sqrt(c.x() / inertia.x()),
                            std::sqrt(c.y() / (inertia.y() + m * a * a)),
                            std::sqrt(c.z() / (inertia.z() + m * a * a))};
  for (int axis = 0; axis < 3; ++axis) {
    ChainState s{Eigen::VectorXd::Unit(3, axis) * eps, Eigen::VectorXd::Zero(3)};
    const int steps = 1000;
    const double dt = 2.0 * M_PI / omegas[axis] / steps;
    for (int step = 0; step < steps; ++step) {
      Rk4Step(chain, ws, base, Eigen::Vector3d::Zero(), dt, s);
    }
    EXPECT_NEAR(s.q[axis], eps, 1e-7 * eps) << axis;
    EXPECT_NEAR(s.v[axis], 0.0, 1e-6 * eps * omegas[axis]) << axis;
  }
}

// ---------------------------------------------------------------------------------------------
// (f) Rigid rotation about the vertical: centrifugal moment in closed form.

TEST(SpatialChain, BarSpunAboutTheVerticalFeelsTheCentrifugalMoment) {
  // Body 0 is a zero-length mount at the foot with its x axis vertical (world Z), y = world X,
  // z = world Y; it slews about Z at the constant rate Omega. Body 1 (a bar on the spherical
  // joint) is tilted by theta from the vertical by phi3 = theta, at rest relative to the mount:
  // its angular velocity is Omega Z = Omega (cos theta, -sin theta, 0) in its axes. Euler's
  // equations about the fixed joint, J = diag(J_x, J_y, J_z) = diag(I_x, I_y + m a^2, I_z + m a^2):
  //   J_z phi3'' = -(omega x J omega)_z + M_z = Omega^2 (J_y - J_x) sin theta cos theta + M_z,
  // the other two components vanish. So (i) without springs phi'' = (0, 0, Omega^2 (J_y - J_x)
  // sin theta cos theta / J_z); (ii) a luffing spring c_z = Omega^2 (J_y - J_x) sin theta
  // cos theta / theta holds the bar in relative equilibrium, phi'' = 0.
  const double m = 3.0, a = 0.8, omega = 1.7, theta = 0.7;
  const Eigen::Vector3d inertia(0.05, 0.9, 1.1);
  const double jx = inertia.x(), jy = inertia.y() + m * a * a, jz = inertia.z() + m * a * a;
  Eigen::Matrix3d mount;
  mount.col(0) = Eigen::Vector3d::UnitZ();
  mount.col(1) = Eigen::Vector3d::UnitX();
  mount.col(2) = Eigen::Vector3d::UnitY();
  const double moment = omega * omega * (jy - jx) * std::sin(theta) * std::cos(theta);
  const Eigen::Vector3d q(0.0, 0.0, theta);
  const Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const double psi : {0.0, 0.4, 2.5}) {
    const SpatialChainBase base = SpatialChainBase::Slewing(mount, Eigen::Vector3d::UnitZ(), psi,
                                                            omega, 0.0, Eigen::Vector3d(0, 0, 3));
    for (const bool spring : {false, true}) {
      const Eigen::Vector3d c(10.0, 10.0, spring ? moment / theta : 0.0);
      const SpatialChain chain({{0.0, 0.0, 0.0, Eigen::Vector3d::Zero()}, {2.0, m, a, inertia}},
                               {{c, Eigen::Vector3d::Zero()}});
      SpatialChainWorkspace ws(chain);
      Eigen::VectorXd qdd(3);
      SpatialChainForwardDynamics(chain, ws, base, q, v, Eigen::Vector3d::Zero(), {},
                                  Eigen::VectorXd(), qdd);
      const Eigen::Vector3d want(0.0, 0.0, spring ? 0.0 : moment / jz);
      EXPECT_LT((Eigen::Vector3d(qdd) - want).norm(), 1e-13 * std::abs(moment / jz))
          << psi << " " << spring;
      // The tip moves on a horizontal circle about the axis: v = Omega Z x (r - r_foot).
      SpatialChainKinematics(chain, base, q, v, ws);
      const Eigen::Vector3d r = ws.joint[2] - base.position;
      EXPECT_LT((ws.joint_velocity[2] - omega * Eigen::Vector3d::UnitZ().cross(r)).norm(), 1e-14);
      EXPECT_NEAR(r.z(), 2.0 * std::cos(theta), 1e-14);
    }
  }
}

// A slewing foot (prescribed psi, psi', psi'') against the same motion made by a joint: chain B
// is chain A with one more body in front, clamped with rotation T, whose joint turns A's body 0
// about T e_z by phi3 = psi. The foot's motion then enters through the joint recursion instead of
// the base terms, and B's Newton-Euler equations with B's accelerations [0, 0, psi'', q''_A] must
// return A's joint torques at A's joints. Round-off (kRoundOff).
TEST(SpatialChain, SlewingFootEqualsTheSameMotionThroughAJoint) {
  std::mt19937 rng(13);
  const int n = 5;
  const SpatialChain a_chain = RandomChain(n, rng);
  std::vector<SpatialChainBody> bodies = a_chain.Bodies();
  bodies.insert(bodies.begin(), SpatialChainBody{0.0, 0.0, 0.0, Eigen::Vector3d::Zero()});
  std::vector<SpatialChainJoint> joints = a_chain.Joints();
  joints.insert(joints.begin(), SpatialChainJoint{});
  const SpatialChain b_chain(bodies, joints);
  SpatialChainWorkspace wa(a_chain), wb(b_chain);
  const Eigen::Matrix3d tilt = RandomRotation(rng);
  const double psi = 0.7, psi_dot = 1.3, psi_ddot = -2.1;
  const SpatialChainBase a_base = SpatialChainBase::Slewing(tilt, tilt.col(2), psi, psi_dot,
                                                            psi_ddot, Eigen::Vector3d(1, 2, 3));
  SpatialChainBase b_base;
  b_base.rotation = tilt;
  b_base.position = a_base.position;
  const Eigen::VectorXd q = RandomAngles(n, rng, 0.8), v = RandomAngles(n, rng, 1.5);
  const Eigen::VectorXd tau = RandomAngles(n, rng, 50.0);
  const Eigen::Vector3d g(0.3, -0.2, -9.81);
  const std::vector<SpatialPointForce> a_forces = {{a_chain.Length(), Eigen::Vector3d(20, -5, 9)}};
  Eigen::VectorXd qdd(3 * n);
  SpatialChainForwardDynamics(a_chain, wa, a_base, q, v, g, a_forces, tau, qdd);
  Eigen::VectorXd qb(3 * n + 3), vb(3 * n + 3), ab(3 * n + 3), tau_b(3 * n + 3);
  qb << 0.0, 0.0, psi, q;
  vb << 0.0, 0.0, psi_dot, v;
  ab << 0.0, 0.0, psi_ddot, qdd;
  SpatialChainInverseDynamics(b_chain, wb, b_base, qb, vb, ab, g, a_forces, tau_b);
  EXPECT_LT((tau_b.tail(3 * n) - tau).norm(), kRoundOff * tau.norm())
      << (tau_b.tail(3 * n) - tau).norm() / tau.norm();
  // Both place the tip at the same point.
  SpatialChainKinematics(a_chain, a_base, q, v, wa);
  SpatialChainKinematics(b_chain, b_base, qb, vb, wb);
  EXPECT_LT((wa.joint[n + 1] - wb.joint[n + 2]).norm(), 1e-13 * a_chain.Length());
  EXPECT_LT((wa.joint_velocity[n + 1] - wb.joint_velocity[n + 2]).norm(),
            1e-13 * wa.joint_velocity[n + 1].norm());
}

// ---------------------------------------------------------------------------------------------
// Input checks and the joint's own functions.

TEST(SpatialChain, JointSubspaceMapsEulerRatesToRelativeAngularVelocity) {
  // S(phi) phi' = vee(R^T R') with R' by central differences along phi' (step 1e-6: ~1e-11).
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d phi = RandomAngles(1, rng, 1.2), rate = RandomAngles(1, rng, 1.0);
    const double h = 1e-6;
    const Eigen::Matrix3d r = SpatialJointRotation(phi);
    const Eigen::Matrix3d w =
        r.transpose() *
        (SpatialJointRotation(phi + h * rate) - SpatialJointRotation(phi - h * rate)) / (2 * h);
    const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
    EXPECT_LT((SpatialJointSubspace(phi) * rate - omega).norm(), 1e-9) << trial;
  }
}

TEST(SpatialChain, InvalidInputIsRejectedWithTheField) {
  const auto message = [](const auto& build) {
    try {
      build();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const SpatialChainBody body{1.0, 1.0, 0.5, Eigen::Vector3d(0.1, 0.1, 0.1)};
  const SpatialChainJoint joint{Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 0, 0)};
  EXPECT_NE(message([&] {
              SpatialChain({body, body}, {});
            }).find("2 bodies and 0 joints"),
            std::string::npos);
  EXPECT_NE(message([&] { SpatialChain({}, {}); }).find("0 bodies"), std::string::npos);
  SpatialChainBody bad = body;
  bad.mass = -2.0;
  EXPECT_NE(message([&] {
              SpatialChain({body, bad}, {joint});
            }).find("bodies.mass of 1"),
            std::string::npos);
  SpatialChainJoint bad_joint = joint;
  bad_joint.damping.y() = std::nan("");
  EXPECT_NE(message([&] {
              SpatialChain({body, body}, {bad_joint});
            }).find("joints.damping of 0"),
            std::string::npos);
  const SpatialChain chain({body, body}, {joint});
  EXPECT_NE(message([&] { chain.BodyIndexAt(2.5); }).find("outside the chain"), std::string::npos);
  EXPECT_EQ(chain.BodyIndexAt(1.0), 1);
  EXPECT_EQ(chain.BodyIndexAt(2.0), 1);
  EXPECT_EQ(chain.BodyIndexAt(0.3), 0);
  // A wrong size is the caller's programming error (std::logic_error, not invalid_argument).
  SpatialChainWorkspace ws(chain);
  Eigen::VectorXd qdd(3);
  EXPECT_THROW(SpatialChainForwardDynamics(chain, ws, SpatialChainBase(), Eigen::VectorXd(2),
                                           Eigen::VectorXd::Zero(3), Eigen::Vector3d::Zero(), {},
                                           Eigen::VectorXd(), qdd),
               std::logic_error);
}

}  // namespace
}  // namespace rfekit::rfe
