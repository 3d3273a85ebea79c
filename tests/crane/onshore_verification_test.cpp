// Verification of the onshore crane by energy balance, an independently written rigid-boom
// model, reduced vs full forms, and step-size convergence (docs/onshore-crane.md).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crane/onshore/onshore_crane.h"
#include "crane/onshore/onshore_model.h"
#include "crane/simulator.h"
#include "optim/drive_function.h"
#include "crane_test_util.h"
#include "rfe/rk4_integrator.h"

namespace rfekit::crane {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;
using onshore::OnshoreCraneParams;
using onshore::OnshoreModel;
using testing::DefaultCriteria;
using testing::InitialDrives;
using testing::PhysicallyValid;

// x augmented with the work integrals of the drive, the deck and the rope-stiffness change,
// integrated by the same RK4 as the motion (so that the balance has no quadrature error).
class WorkAugmented final : public rfe::OdeSystem {
 public:
  explicit WorkAugmented(System& s) : s_(s), n_(s.StateSize()), out_(onshore::kOutputCount) {}
  int StateSize() const override { return n_ + 3; }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    if (!s_.Derivative(t, x.head(n_), xdot.head(n_))) return false;
    s_.Outputs(t, x.head(n_), out_);
    xdot[n_] = out_[onshore::kDrivePower];
    xdot[n_ + 1] = out_[onshore::kDeckPower];
    xdot[n_ + 2] = out_[onshore::kRopeStiffnessPower];
    return true;
  }

 private:
  System& s_;
  int n_;
  VectorXd out_;
};

// With every damper off: E(t) - E(0) = W_drive + W_deck + W_stiffness over a lift that includes
// the lift-off (and the contact bouncing of the undamped deck), checked at every step.
void CheckEnergyBalance(const ModelOptions& o, double dt, double t_end) {
  OnshoreCraneParams p = testing::Undamped(OnshoreCraneParams());
  p.deck.heave_phase = 0.0;  // deck moving up at 0.8 m/s at t_A: slack rope, snatch, lift-off
  const OnshoreModel crane(p, o);
  // The model's initial drive of its variant (torque list or acceleration trapezoid).
  const std::vector<optim::DriveFunction> drive = InitialDrives(crane);
  auto system = crane.MakeSystem();
  system->SetDrives(drive);
  WorkAugmented augmented(*system);
  const int n = crane.StateSize();
  VectorXd x = VectorXd::Zero(n + 3);
  x.head(n) = crane.InitialState();
  VectorXd energies(onshore::kEnergyCount);
  system->Energies(0.0, x.head(n), energies);
  const double E0 = energies.sum();
  struct Balance final : rfe::IntegrationObserver {
    System* s = nullptr;
    int n = 0;
    VectorXd out = VectorXd(onshore::kOutputCount);
    VectorXd e = VectorXd(onshore::kEnergyCount);
    double E0 = 0.0;
    bool lifted = false;
    bool valid = true;
    double max_imbalance = 0.0;  // J, max |E(t) - E(0) - W(t)| over the steps
    double min_elastic = 1e300, max_elastic = 0.0;  // J, boom elastic energy range
    bool OnStep(double t, Eigen::Ref<const VectorXd> x, std::int64_t,
                const rfe::DenseOutput*) override {
      s->Outputs(t, x.head(n), out);
      lifted = lifted || out[onshore::kContactForce] == 0.0;
      valid = valid && out[onshore::kRopeForce] >= 0.0 && out[onshore::kContactForce] >= 0.0;
      s->Energies(t, x.head(n), e);
      max_imbalance =
          std::max(max_imbalance, std::abs(e.sum() - E0 - (x[n] + x[n + 1] + x[n + 2])));
      min_elastic = std::min(min_elastic, e[onshore::kBoomElastic]);
      max_elastic = std::max(max_elastic, e[onshore::kBoomElastic]);
      return true;
    }
  } observer;
  observer.s = system.get();
  observer.n = n;
  observer.E0 = E0;
  rfe::Rk4Integrator rk4(rfe::Rk4Options{.step = dt});
  ASSERT_TRUE(rk4.Integrate(augmented, 0.0, t_end, x, &observer).IsUsable());
  EXPECT_TRUE(observer.lifted);
  EXPECT_TRUE(observer.valid);
  system->Energies(t_end, x.head(n), energies);
  const double E1 = energies.sum();
  const double work = x[n] + x[n + 1] + x[n + 2];
  // 1e-6 of the drive's work (docs/onshore-crane.md); RK4 at this step is far more accurate away
  // from the kinks of the unilateral forces, where the error is O(h^2) per event.
  constexpr double kBalance = 1e-6;
  EXPECT_NEAR(E1 - E0, work, kBalance * std::abs(x[n]))
      << ToString(o.form) << " " << crane.Variant() << ": W_drive = " << x[n]
      << ", W_deck = " << x[n + 1] << ", W_stiffness = " << x[n + 2];
  EXPECT_LT(observer.max_imbalance, kBalance * std::abs(x[n]))
      << ToString(o.form) << " " << crane.Variant() << ": largest imbalance during the lift";
  EXPECT_GT(std::abs(x[n]), 1e5);  // the drive did real work
  if (o.form != BoomForm::kRigid) {
    // The boom's elastic energy takes part: it changes by more than the tolerance itself.
    EXPECT_GT(observer.max_elastic - observer.min_elastic, 10.0 * kBalance * std::abs(x[n]));
  }
}

TEST(OnshoreVerification, EnergyBalanceRigid) {
  CheckEnergyBalance(testing::Rigid(), 1e-4, 9.0);
  CheckEnergyBalance(testing::Rigid(onshore::kAccelerationVariant), 1e-4, 9.0);
}

TEST(OnshoreVerification, EnergyBalanceModal) {
  CheckEnergyBalance(testing::Modal(3), 1e-4, 9.0);
}

// The full RFE form (rfe's planar chain: exact kinematics, sde springs, gravity on every rfe)
// through the snatch and the lift-off; the undamped 20-element chain's highest frequency is
// 7.4e3 rad/s, so h omega_max = 0.74 at 0.1 ms (RK4's balance error there: 2e-9 of W_drive).
TEST(OnshoreVerification, EnergyBalanceFull) {
  CheckEnergyBalance(testing::Full(20), 1e-4, 9.0);
  CheckEnergyBalance(testing::Full(8, onshore::kAccelerationVariant), 1e-4, 9.0);
}

// ---------------------------------------------------------------------------------------------
// A rigid-boom onshore crane written from scratch here from docs/onshore-crane.md (uniform boom +
// tip mass, J_O = m_B L^2/3 + m_T L^2, S_1 = m_B L/2 + m_T L), integrated by a hand-written RK4.
struct IndependentRigidCrane {
  OnshoreCraneParams p;
  double J_O, S_1, L = 30.0, l_L0, l_u0;
  double alpha_scale;  // M_st
  std::vector<double> t_nodes, M_nodes;

  explicit IndependentRigidCrane(const OnshoreCraneParams& params, std::vector<double> decision)
      : p(params) {
    const double m_B = 8000.0, m_T = 500.0;
    J_O = m_B * L * L / 3.0 + m_T * L * L;
    S_1 = m_B * L / 2.0 + m_T * L;
    const Vector2d T(L * std::cos(p.phi0), L * std::sin(p.phi0));
    const Vector2d eL = (p.luffing.anchor - T).normalized();
    const double S_L =
        p.gravity * S_1 * std::cos(p.phi0) /
        eL.dot(Vector2d(-L * std::sin(p.phi0), L * std::cos(p.phi0)));
    l_L0 = (p.luffing.anchor - T).norm() - S_L / p.luffing.stiffness;
    const double y_N = p.deck.mean_level + p.deck.heave_amplitude * std::sin(p.deck.heave_phase) -
                       p.load.mass * p.gravity / p.deck.contact_stiffness;
    l_u0 = (p.winch.drum - T).norm() + (T.y() - y_N);
    alpha_scale = p.load.mass * p.gravity * p.winch.radius;
    // nodes 0, .75, 1.5, 2.25, 3 | 6 | 7, 8, 9 (n1 = 4, n2 = 3)
    t_nodes = {0.0, 0.75, 1.5, 2.25, 3.0, 6.0, 7.0, 8.0, 9.0};
    M_nodes = {decision[0], decision[1], decision[2], decision[3], decision[4],
               decision[4], decision[5], decision[6], decision[7]};
  }
  double Torque(double t) const {
    for (std::size_t i = 1; i < t_nodes.size(); ++i) {
      if (t <= t_nodes[i]) {
        const double s = (t - t_nodes[i - 1]) / (t_nodes[i] - t_nodes[i - 1]);
        return alpha_scale * (M_nodes[i - 1] + s * (M_nodes[i] - M_nodes[i - 1]));
      }
    }
    return alpha_scale * M_nodes.back();
  }
  // x = [phi, alpha, xN, yN, phid, alphad, xNd, yNd]; returns the ratio k dl / (m g) too.
  void Rhs(double t, const double* x, double* f, double* ratio) const {
    const double g = p.gravity, m = p.load.mass;
    const Vector2d T(L * std::cos(x[0]), L * std::sin(x[0]));
    const Vector2d dT(-L * std::sin(x[0]), L * std::cos(x[0]));
    const Vector2d vT = x[4] * dT;
    const Vector2d N(x[2], x[3]), vN(x[6], x[7]);
    const Vector2d aL = p.luffing.anchor - T;
    const double lL = aL.norm();
    double SL = 0.0;
    if (lL > l_L0) {
      SL = p.luffing.stiffness * (lL - l_L0) + p.luffing.damping * (-(aL / lL).dot(vT));
      if (SL < 0.0) SL = 0.0;
    }
    const Vector2d a1 = p.winch.drum - T, a2 = N - T;
    const double l1 = a1.norm(), l2 = a2.norm();
    const double lu = l_u0 - p.winch.radius * x[1];
    const double k = p.rope.EA / lu;
    const double dl = l1 + l2 - lu;
    const double dld = -(a1 / l1).dot(vT) + (a2 / l2).dot(vN - vT) + p.winch.radius * x[5];
    double S = 0.0;
    if (dl > 0.0) S = std::max(0.0, k * dl + p.rope.damping_time * k * dld);
    *ratio = k * dl / (m * g);
    const double ph = p.deck.heave_frequency * t + p.deck.heave_phase;
    const double yd = p.deck.mean_level + p.deck.heave_amplitude * std::sin(ph);
    const double ydd = p.deck.heave_amplitude * p.deck.heave_frequency * std::cos(ph);
    double Fc = 0.0;
    if (yd - x[3] > 0.0) {
      Fc = std::max(0.0, p.deck.contact_stiffness * (yd - x[3]) +
                             p.deck.contact_damping * (ydd - x[7]));
    }
    const double Ff = Fc > 0.0 ? -p.deck.friction_coefficient * Fc *
                                     std::tanh(x[6] / p.deck.friction_velocity)
                               : 0.0;
    const Vector2d Ftip = SL * aL / lL + S * (a1 / l1 + a2 / l2);
    const Vector2d Fload = -S * a2 / l2 + Vector2d(Ff, Fc);
    f[0] = x[4];
    f[1] = x[5];
    f[2] = x[6];
    f[3] = x[7];
    f[4] = (-g * S_1 * std::cos(x[0]) + Ftip.dot(dT)) / J_O;
    f[5] = (Torque(t) - S * p.winch.radius - p.winch.viscous_damping * x[5]) / p.winch.inertia;
    f[6] = Fload.x() / m;
    f[7] = Fload.y() / m - g;
  }
  double Omega(double dt) const {
    double x[8] = {p.phi0, 0, L * std::cos(p.phi0), 0, 0, 0, 0, 0};
    x[3] = p.deck.mean_level + p.deck.heave_amplitude * std::sin(p.deck.heave_phase) -
           p.load.mass * p.gravity / p.deck.contact_stiffness;
    x[7] = p.deck.heave_amplitude * p.deck.heave_frequency * std::cos(p.deck.heave_phase);
    const int steps = static_cast<int>(std::lround(9.0 / dt));
    double k1[8], k2[8], k3[8], k4[8], y[8], r, omega = 0.0;
    for (int s = 0; s < steps; ++s) {
      const double t = s * dt;
      Rhs(t, x, k1, &r);
      omega = std::max(omega, r);
      for (int i = 0; i < 8; ++i) y[i] = x[i] + 0.5 * dt * k1[i];
      Rhs(t + 0.5 * dt, y, k2, &r);
      for (int i = 0; i < 8; ++i) y[i] = x[i] + 0.5 * dt * k2[i];
      Rhs(t + 0.5 * dt, y, k3, &r);
      for (int i = 0; i < 8; ++i) y[i] = x[i] + dt * k3[i];
      Rhs(t + dt, y, k4, &r);
      for (int i = 0; i < 8; ++i) x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    return omega;
  }
};

TEST(OnshoreVerification, RigidFormMatchesAnIndependentRigidModel) {
  const OnshoreCraneParams p;
  const OnshoreModel crane(p, testing::Rigid());
  Simulator sim(crane, DefaultCriteria(crane));
  for (const std::vector<double>& decision :
       {p.torque_drive.initial, testing::ReferenceOptimum()}) {
    const std::vector<optim::DriveFunction> drive = testing::LiftDrives(p, decision);
    const SimulationResult r = sim.Run(drive);
    ASSERT_TRUE(PhysicallyValid(r));
    const double independent = IndependentRigidCrane(p, decision).Omega(1e-3);
    // Same equations, same RK4 grid; they differ by round-off (rfe J_O vs closed form, order of
    // operations), amplified a little by the max over non-smooth events.
    constexpr double kSameModel = 1e-7;
    EXPECT_NEAR(r.objective, independent, kSameModel * independent);
  }
}

// ---------------------------------------------------------------------------------------------
// With all modes the reduced (floating-frame, linear in the deformation) model has the linear
// dynamics of the full RFE chain. Compared without prestress (tiny gravity, soft luffing rope,
// slack hoist rope), so that the full model's geometric stiffness plays no role: a small initial
// modal velocity gives the same tip vibration.
TEST(OnshoreVerification, AllModesReproduceTheFullModelInSmallMotion) {
  OnshoreCraneParams p;
  p.gravity = 0.01;
  p.luffing.stiffness = 1e3;  // static stretch 5 cm >> vibration: the rope stays taut
  p.deck.heave_amplitude = 0.0;
  const int n = 10;
  const OnshoreModel modal(p, testing::Modal(n, n));
  const OnshoreModel full(p, testing::Full(n));
  const int nq = 4 + n;
  VectorXd p_dot = VectorXd::Zero(n);
  p_dot[0] = 1e-3;
  p_dot[1] = 5e-4;
  VectorXd xm = modal.InitialState(), xf = full.InitialState();
  for (VectorXd* x : {&xm, &xf}) (*x)[1] = -0.1;  // pay out 4 cm: hoist rope slack
  xm.segment(nq + 4, n) += p_dot;
  xf.segment(nq + 4, n) += modal.Boom().basis.shapes * p_dot;
  const std::vector<optim::DriveFunction> zero{testing::ConstantDrive(0.0)};
  auto sm = modal.MakeSystem(), sf = full.MakeSystem();
  sm->SetDrives(zero);
  sf->SetDrives(zero);
  VectorXd om(onshore::kOutputCount), of(onshore::kOutputCount);
  rfe::Rk4Integrator rk4(rfe::Rk4Options{.step = 5e-5});
  double max_diff = 0.0, max_defl = 0.0, t = 0.0;
  for (int k = 0; k < 50; ++k, t += 0.01) {
    ASSERT_TRUE(rk4.Integrate(*sm, t, t + 0.01, xm).IsUsable());
    ASSERT_TRUE(rk4.Integrate(*sf, t, t + 0.01, xf).IsUsable());
    sm->Outputs(t + 0.01, xm, om);
    sf->Outputs(t + 0.01, xf, of);
    max_diff = std::max(max_diff,
                        std::abs(om[onshore::kTipDeflection] - of[onshore::kTipDeflection]));
    max_defl = std::max(max_defl, std::abs(of[onshore::kTipDeflection]));
    EXPECT_EQ(of[onshore::kRopeForce], 0.0);
  }
  ASSERT_GT(max_defl, 1e-5);
  // Nonlinear terms are O(amplitude) relative (~1e-5 here); 1e-3 leaves room for the residual
  // prestress of the tiny gravity.
  EXPECT_LT(max_diff, 1e-3 * max_defl);
}

// A slow lift (the reference optimum): the m = 3 model's rope force agrees with the full
// 20-element model to 1 % (the paper's two-model approach: the reduced model is good enough to
// optimise on).
TEST(OnshoreVerification, ThreeModesAgreeWithTheFullModelOnASlowLift) {
  const OnshoreCraneParams p;
  const OnshoreModel modal(p, testing::Modal(3));
  const OnshoreModel full(p, testing::Full());
  const std::vector<optim::DriveFunction> drive =
      testing::LiftDrives(p, testing::ReferenceOptimum());
  Simulator sm(modal, DefaultCriteria(modal)), sf(full, DefaultCriteria(full));
  const SimulationResult rm = sm.Run(drive), rf = sf.Run(drive);
  ASSERT_TRUE(PhysicallyValid(rm));
  ASSERT_TRUE(PhysicallyValid(rf));
  EXPECT_EQ(rf.integrator, "cvode_bdf");
  constexpr double kReducedVsFull = 0.01;
  EXPECT_NEAR(rm.objective, rf.objective, kReducedVsFull * rf.objective);
  EXPECT_NEAR(rm.MetricOr("max_rope_force"), rf.MetricOr("max_rope_force"),
              kReducedVsFull * rf.MetricOr("max_rope_force"));
  EXPECT_NEAR(rm.MetricOr("final_height"), rf.MetricOr("final_height"), 0.01);
}

// ---------------------------------------------------------------------------------------------
// Step-size convergence of RK4 (2, 1, 0.5 ms). Away from events (a hanging load lifted by a
// constant torque, no contact, rope taut) the error falls as h^4: ratio 16 per halving.
// Across events (the lift with lift-off and slack), Omega agrees to 4 digits.
TEST(OnshoreVerification, ConvergesWithTheStepSize) {
  OnshoreCraneParams p;
  p.deck.mean_level = -30.0;  // deck out of reach after the load is lifted below
  p.deck.heave_amplitude = 0.0;
  const OnshoreModel crane(p, testing::Modal(3));
  // Hanging start: load 0.3 m above its resting place, rope stretched by m g / k.
  VectorXd x0 = crane.InitialState();
  x0[3] += 0.3;
  const double dl = p.load.mass * p.gravity / crane.Equilibrium().rope_stiffness;
  x0[1] = (0.3 + dl) / p.winch.radius;
  // 1.1 m_N g r_b: the torque channel is in units of the static holding torque.
  const std::vector<optim::DriveFunction> torque{testing::ConstantDrive(1.1)};
  auto system = crane.MakeSystem();
  system->SetDrives(torque);
  VectorXd out(onshore::kOutputCount);
  std::vector<double> y;
  for (double h : {2e-3, 1e-3, 5e-4}) {
    VectorXd x = x0;
    rfe::Rk4Integrator rk4(rfe::Rk4Options{.step = h});
    ASSERT_TRUE(rk4.Integrate(*system, 0.0, 2.0, x).IsUsable());
    system->Outputs(2.0, x, out);
    ASSERT_GT(out[onshore::kRopeForce], 0.0);
    ASSERT_EQ(out[onshore::kContactForce], 0.0);
    y.push_back(out[onshore::kRopeForce]);
  }
  // Observed order log2(e(2h)/e(h)): 4 for RK4; at 2 ms h omega_3 = 0.3 is still slightly
  // pre-asymptotic, so accept [3.5, 5].
  const double order = std::log2(std::abs(y[0] - y[1]) / std::abs(y[1] - y[2]));
  EXPECT_GT(order, 3.5);
  EXPECT_LT(order, 5.0);

  const OnshoreCraneParams d;
  const OnshoreModel lift(d, testing::Modal(3));
  Simulator sim(lift, DefaultCriteria(lift));
  const std::vector<optim::DriveFunction> drive = InitialDrives(lift);
  std::vector<double> omega;
  for (double h : {2e-3, 1e-3, 5e-4}) {
    SimulationOptions o;
    o.dt = h;
    const SimulationResult r = sim.Run(drive, o);
    ASSERT_TRUE(PhysicallyValid(r));
    omega.push_back(r.objective);
  }
  // Across the events the max is sampled on the grid: no clean order, but docs/onshore-crane.md
  // (analytic checks) promises 4 digits from 2 ms down.
  constexpr double kFourDigits = 1e-4;
  EXPECT_NEAR(omega[0], omega[2], kFourDigits * omega[2]);
  EXPECT_NEAR(omega[1], omega[2], kFourDigits * omega[2]);
}

}  // namespace
}  // namespace rfekit::crane
