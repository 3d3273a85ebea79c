// ReducedBoom's accelerations under a tip load given by its generalised forces
// (TipProjection + AccelerationsUnderTipLoad, the onshore crane's reduced right-hand side),
// against the floating-frame equations of crane/reduced_boom.h solved here as a dense
// (1 + m) x (1 + m) system, for the rigid boom, m = 3 (fixed-size types) and m = 8 (run-time
// size).
#include "crane/reduced_boom.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

#include "crane/boom.h"
#include "crane/onshore/onshore_params.h"

namespace rfekit::crane {
namespace {

constexpr double kGravity = 9.81;

// The dense solve and the class's reassociated one round differently; the accelerations are
// sums of terms up to ~1e3 times the result, so 1e-11 relative to the largest term's scale.
constexpr double kRelative = 1e-11;

template <int M>
void CheckAgainstDenseSolve(BoomForm form, int modes) {
  const BoomModel model = BoomModel::Build(onshore::OnshoreCraneParams{}.boom, form, modes, 0);
  const modal::ModalBasis& b = model.basis;
  ASSERT_EQ(b.modes, modes);
  ReducedBoom<M> boom(model, kGravity);

  // A state with every term active: a luffing boom, deformed and vibrating.
  const double theta = 0.7, theta_dot = -0.15;
  Eigen::VectorXd p(modes), p_dot(modes);
  for (int i = 0; i < modes; ++i) {
    p[i] = 0.02 / (i + 1) * (i % 2 == 0 ? 1.0 : -1.0);
    p_dot[i] = 0.3 / (i + 1) * (i % 3 == 0 ? -1.0 : 1.0);
  }
  boom.SetState(theta, theta_dot, p.data(), p_dot.data());

  // Two tensions along two directions (a luffing rope and a hoist rope's two falls).
  const Eigen::Vector2d d1 = Eigen::Vector2d(-0.8, -0.6);
  const Eigen::Vector2d d2 = Eigen::Vector2d(-0.9, -1.4);
  const double S1 = 3.1e5, S2 = 1.2e5;
  Eigen::Vector2d Q = S1 * boom.TipProjection(d1);
  Q += S2 * boom.TipProjection(d2);
  Eigen::VectorXd acc(1 + modes);
  acc[0] = boom.AccelerationsUnderTipLoad(Q, acc.data() + 1);

  // The equations written out from the basis:
  //   (J_O + p.p) theta'' + h.p'' = -2 theta' p.p' - g (S_1 cos - sin d.p) + F . dr_T/dtheta
  //   h theta'' + p''             = theta'^2 p - Omega^2 p - C p' - g cos d + psi_T (F . e_n)
  const double c = std::cos(theta), s = std::sin(theta);
  const double w = modes > 0 ? b.psi_tip.dot(p) : 0.0;
  const Eigen::Vector2d dr_dtheta(-s * b.length - c * w, c * b.length - s * w);
  const Eigen::Vector2d e_n(-s, c);
  const Eigen::Vector2d F = S1 * d1 + S2 * d2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(1 + modes, 1 + modes);
  Eigen::VectorXd rhs(1 + modes);
  A(0, 0) = b.J_O + p.squaredNorm();
  rhs[0] =
      -2.0 * theta_dot * p.dot(p_dot) - kGravity * (b.S_1 * c - s * b.d.dot(p)) + F.dot(dr_dtheta);
  if (modes > 0) {
    A.block(0, 1, 1, modes) = b.h.transpose();
    A.block(1, 0, modes, 1) = b.h;
    rhs.tail(modes) = theta_dot * theta_dot * p -
                      b.omega.array().square().matrix().cwiseProduct(p) - b.damping * p_dot -
                      kGravity * c * b.d + F.dot(e_n) * b.psi_tip;
  }
  const Eigen::VectorXd expected = A.partialPivLu().solve(rhs);
  const double scale = rhs.cwiseAbs().maxCoeff() / A.diagonal().cwiseAbs().minCoeff();
  for (int i = 0; i <= modes; ++i) {
    EXPECT_NEAR(acc[i], expected[i], kRelative * scale) << "m = " << modes << ", coordinate " << i;
  }

  // Accelerations(F) is the same call with Q = TipProjection(F).
  Eigen::VectorXd acc_force(1 + modes);
  acc_force[0] = boom.Accelerations(F, acc_force.data() + 1);
  for (int i = 0; i <= modes; ++i) {
    EXPECT_NEAR(acc_force[i], expected[i], kRelative * scale) << "m = " << modes << ", " << i;
  }
}

TEST(ReducedBoom, TipLoadAccelerationsSolveTheFloatingFrameEquations) {
  CheckAgainstDenseSolve<0>(BoomForm::kRigid, 0);
  CheckAgainstDenseSolve<3>(BoomForm::kModal, 3);
  CheckAgainstDenseSolve<Eigen::Dynamic>(BoomForm::kModal, 8);
}

// TipProjection(F) = (F . dr_T/dtheta, F . e_n), with dr_T/dtheta from central differences of
// the tip position (O(eps^2) = 1e-12 of L, the round-off of the difference ~1e-16 L / eps).
TEST(ReducedBoom, TipProjectionIsTheTipsVirtualDisplacement) {
  const BoomModel model =
      BoomModel::Build(onshore::OnshoreCraneParams{}.boom, BoomForm::kModal, 3, 0);
  ReducedBoom<3> boom(model, kGravity);
  const double p[3] = {0.03, -0.01, 0.004}, p_dot[3] = {0.0, 0.0, 0.0};
  const double theta = 1.1, eps = 1e-6;
  boom.SetState(theta + eps, 0.0, p, p_dot);
  const Eigen::Vector2d plus = boom.TipPosition();
  boom.SetState(theta - eps, 0.0, p, p_dot);
  const Eigen::Vector2d minus = boom.TipPosition();
  boom.SetState(theta, 0.0, p, p_dot);
  const Eigen::Vector2d dr = (plus - minus) / (2.0 * eps);
  const Eigen::Vector2d F(2.0e5, -7.0e4);
  const Eigen::Vector2d Q = boom.TipProjection(F);
  EXPECT_NEAR(Q.x(), F.dot(dr), 1e-7 * F.norm() * model.basis.length);
  EXPECT_NEAR(Q.y(), F.dot(Eigen::Vector2d(-std::sin(theta), std::cos(theta))), 1e-12 * F.norm());
}

}  // namespace
}  // namespace rfekit::crane
