// The equations of motion of every form against the Lagrange equations of the 2nd kind built
// from explicit kinetic and potential energies written here (docs/rfe-model.md,
// docs/onshore-crane.md):
//   d/dt (dT/dq') - dT/dq + dV/dq = Q_nc
// with T(q, q') = 1/2 q'^T A(q) q' (A from T by polarisation, exact for a quadratic form),
// dA/dt, dT/dq and dV/dq by central differences, at random states with the rope taut and the load
// pressed into the deck, dissipation off. Q_nc = the drum torque M on alpha. The hoist-rope
// stiffness k_r = EA / l_u is a parameter at the current l_u (as in the model: its force is
// S = k_r dl, the drum reaction S r_b).
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "lagrange_check.h"

#include "crane/onshore/onshore_model.h"
#include "optim/drive_function.h"
#include "crane_test_util.h"

namespace rfekit::crane {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;
using onshore::InitialEquilibrium;
using onshore::OnshoreCraneParams;
using onshore::OnshoreModel;

// Central differences with h ~ 1e-6 on energies ~1e6 J: truncation ~h^2 and round-off
// ~1e-16 * 1e6 / 1e-6 = 1e-4 J/unit against terms of 1e4..1e6: 1e-6 relative is a safe bound.
constexpr double kRelativeTolerance = 1e-6;
constexpr double kFdStep = 1e-6;

struct Energy {
  std::function<double(const VectorXd& q, const VectorXd& v)> T;
  std::function<double(const VectorXd& q)> V;
};

// Common potentials: load gravity, luffing rope, hoist rope (k frozen), deck contact at time t.
double CommonPotential(const OnshoreModel& crane, double t, double k_frozen, const VectorXd& q,
                       const Vector2d& r_T) {
  const OnshoreCraneParams& p = crane.Params();
  const InitialEquilibrium& eq = crane.Equilibrium();
  const Vector2d r_N(q[2], q[3]);
  double V = p.load.mass * p.gravity * q[3];
  const double sL = std::max(0.0, (p.luffing.anchor - r_T).norm() - eq.luffing_unstretched);
  V += 0.5 * p.luffing.stiffness * sL * sL;
  const double dl = (p.winch.drum - r_T).norm() + (r_N - r_T).norm() -
                    (eq.hoist_unstretched - p.winch.radius * q[1]);
  V += 0.5 * k_frozen * std::max(0.0, dl) * std::max(0.0, dl);
  const double y_d = p.deck.mean_level +
                     p.deck.heave_amplitude * std::sin(p.deck.heave_frequency * t + p.deck.heave_phase);
  const double delta = std::max(0.0, y_d - q[3]);
  V += 0.5 * p.deck.contact_stiffness * delta * delta;
  return V;
}

double CommonKinetic(const OnshoreCraneParams& p, const VectorXd& v) {
  return 0.5 * p.winch.inertia * v[1] * v[1] + 0.5 * p.load.mass * (v[2] * v[2] + v[3] * v[3]);
}

Energy ReducedEnergy(const OnshoreModel& crane, double t, double k_frozen) {
  const modal::ModalBasis& b = crane.Boom().basis;
  const int m = b.modes;
  const double g = crane.Params().gravity;
  Energy e;
  e.T = [&crane, &b, m](const VectorXd& q, const VectorXd& v) {
    const VectorXd p = q.segment(4, m), pd = v.segment(4, m);
    // docs/rfe-model.md sec. 6: T_boom = 1/2 [(J_O + p.p) phi'^2 + 2 phi' h.p' + p'.p']
    return 0.5 * ((b.J_O + p.squaredNorm()) * v[0] * v[0] + 2.0 * v[0] * b.h.dot(pd) +
                  pd.squaredNorm()) +
           CommonKinetic(crane.Params(), v);
  };
  e.V = [&crane, &b, m, g, t, k_frozen](const VectorXd& q) {
    const VectorXd p = q.segment(4, m);
    const double w = b.psi_tip.dot(p);
    const double c = std::cos(q[0]), s = std::sin(q[0]);
    const Vector2d r_T(c * b.length - s * w, s * b.length + c * w);
    return g * (b.S_1 * s + c * b.d.dot(p)) +
           0.5 * (b.omega.array().square() * p.array().square()).sum() +
           CommonPotential(crane, t, k_frozen, q, r_T);
  };
  return e;
}

// The RFE chain written from scratch: theta_i = phi + sum_{k<=i} phi_k, joint points r_{i+1} =
// r_i + lambda_i e(theta_i), centroid r_i + a_i e(theta_i).
Energy FullEnergy(const OnshoreModel& crane, double t, double k_frozen) {
  const std::vector<rfe::RigidElement>& rfes = crane.Boom().rfe.Rfes();
  const std::vector<rfe::SpringDampingElement>& sdes = crane.Boom().rfe.Sdes();
  const int n = static_cast<int>(sdes.size());
  const double g = crane.Params().gravity;
  Energy e;
  e.T = [&crane, &rfes](const VectorXd& q, const VectorXd& v) {
    return CommonKinetic(crane.Params(), v) + testing::ChainKinetic(rfes, q[0], v[0], q.data() + 4, v.data() + 4);
  };
  e.V = [&crane, &rfes, &sdes, n, g, t, k_frozen](const VectorXd& q) {
    double V = 0.0;
    double th = q[0];
    Vector2d r(0.0, 0.0);
    for (int i = 0; i <= n; ++i) {
      if (i > 0) {
        th += q[3 + i];
        V += 0.5 * sdes[i - 1].stiffness * q[3 + i] * q[3 + i];
      }
      const Vector2d ex(std::cos(th), std::sin(th));
      V += rfes[i].mass * g * (r + rfes[i].centroid * ex).y();
      r += rfes[i].length * ex;
    }
    return V + CommonPotential(crane, t, k_frozen, q, r);
  };
  return e;
}

void CheckLagrange(const OnshoreCraneParams& params, const ModelOptions& options,
                   double deformation_scale) {
  const OnshoreModel crane(params, options);
  const int nq = crane.CoordinateCount();
  // 0.7 m_N g r_b: the torque channel is in units of the static holding torque.
  const double torque = 0.7 * testing::StaticTorque(params);
  const std::vector<optim::DriveFunction> drive{testing::ConstantDrive(0.7)};
  auto system = crane.MakeSystem();
  system->SetDrives(drive);
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    VectorXd x = crane.InitialState();
    const double t = 0.37 + trial;
    x[0] -= 0.02 * std::abs(u(rng));  // lowering the boom keeps the luffing rope taut
    x[1] = 0.5 * u(rng);
    for (int k = 4; k < nq; ++k) x[k] += deformation_scale * u(rng);
    // Fast enough that the velocity-product terms (2 phi' p.p', centripetal) are well above
    // the tolerance.
    for (int k = 0; k < nq; ++k) x[nq + k] = (k < 4 ? 1.0 : 300.0 * deformation_scale) * u(rng);
    // Rope taut (alpha wound in by 0.1 m more) and load pressed 5 mm into the deck.
    VectorXd out(onshore::kOutputCount);
    ASSERT_TRUE(system->Outputs(t, x, out));
    x[1] += (0.1 - out[onshore::kRopeElongation]) / params.winch.radius;
    x[3] = out[onshore::kYD] - 0.005;
    x[2] += 0.2 * u(rng);
    ASSERT_TRUE(system->Outputs(t, x, out));
    ASSERT_GT(out[onshore::kRopeForce], 0.0);
    ASSERT_GT(out[onshore::kContactForce], 0.0);
    ASSERT_GT(out[onshore::kLuffingForce], 0.0);

    VectorXd xdot(2 * nq);
    ASSERT_TRUE(system->Derivative(t, x, xdot));
    const VectorXd q = x.head(nq), v = x.tail(nq), a = xdot.tail(nq);
    const double k_r = out[onshore::kRopeStiffness];
    const Energy e = options.form == BoomForm::kFull ? FullEnergy(crane, t, k_r)
                                                     : ReducedEnergy(crane, t, k_r);
    // Round-off floor of the central differences: 10 eps |E| / h (|V| ~ 3e6 J: ~0.07 N).
    const testing::LagrangeTerms L = testing::LagrangeTermsAt(e.T, e.V, q, v, a, kFdStep);
    for (int k = 0; k < nq; ++k) {
      const double Q_nc = k == 1 ? torque : 0.0;
      const double residual = L.A_a[k] + L.A_dot_v[k] - L.dT_dq[k] + L.dV_dq[k] - Q_nc;
      const double scale = std::abs(L.A_a[k]) + std::abs(L.A_dot_v[k]) + std::abs(L.dT_dq[k]) +
                           std::abs(L.dV_dq[k]) + std::abs(Q_nc);
      EXPECT_LE(std::abs(residual), kRelativeTolerance * scale + L.floor)
          << ToString(options.form) << " trial " << trial << " coordinate "
          << crane.CoordinateNames()[k] << ": A q'' = " << L.A_a[k] << ", dV/dq = " << L.dV_dq[k];
    }
  }
}

TEST(OnshoreLagrange, RigidBoomEquationsFollowFromTheEnergies) {
  CheckLagrange(testing::Undamped(OnshoreCraneParams()), testing::Rigid(), 0.0);
}

TEST(OnshoreLagrange, ModalBoomEquationsFollowFromTheEnergies) {
  CheckLagrange(testing::Undamped(OnshoreCraneParams()), testing::Modal(3),
                0.3);
}

TEST(OnshoreLagrange, FullBoomEquationsFollowFromTheEnergies) {
  // Large sde rotations (0.05 rad each): the full model is exact in rotations.
  CheckLagrange(testing::Undamped(OnshoreCraneParams()),
                testing::Full(6), 0.05);
}

}  // namespace
}  // namespace rfekit::crane
