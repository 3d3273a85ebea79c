// Behaviour of the onshore crane against closed forms and independent computations
// (docs/onshore-crane.md). Every trajectory is also checked for validity (rope never pushes, deck
// never pulls).
#include "crane/onshore/onshore_crane.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crane/onshore/onshore_model.h"
#include "crane/simulator.h"
#include "crane/trajectory.h"
#include "crane_test_util.h"
#include "rfe/rk4_integrator.h"

namespace rfekit::crane {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;
using onshore::OnshoreCraneParams;
using onshore::OnshoreModel;
using testing::ConstantDrive;
using testing::DefaultCriteria;
using testing::InitialDrives;
using testing::PhysicallyValid;

const ModelOptions kRigid = testing::Rigid();
const ModelOptions kModal3 = testing::Modal(3);
const ModelOptions kFull20 = testing::Full();

TEST(OnshoreCrane, CoordinatesAndSizes) {
  const OnshoreCraneParams p;
  const OnshoreModel rigid(p, kRigid), modal(p, kModal3), full(p, kFull20);
  EXPECT_EQ(rigid.Dof(), 4);
  EXPECT_EQ(modal.Dof(), 7);
  EXPECT_EQ(full.Dof(), 24);
  EXPECT_EQ(modal.StateSize(), 14);
  EXPECT_EQ(modal.CoordinateNames(),
            (std::vector<std::string>{"phi", "alpha", "x_N", "y_N", "p_1", "p_2", "p_3"}));
  EXPECT_EQ(full.StateName(24 + 4), "phi_1_dot");
  EXPECT_EQ(rigid.Name(), "rigid");
  EXPECT_EQ(modal.Name(), "modal-3");
  EXPECT_EQ(full.Name(), "full-20");
  EXPECT_EQ(rigid.Variant(), onshore::kTorqueVariant);  // the kind's default
  const OnshoreModel accel(p, testing::Modal(3, 0, onshore::kAccelerationVariant));
  EXPECT_EQ(accel.Dof(), 6);  // alpha is prescribed
  EXPECT_EQ(accel.StateSize(), 14);
}

TEST(OnshoreCrane, InvalidOptionsAndParametersNameTheField) {
  const OnshoreCraneParams p;
  try {
    OnshoreModel c(p, testing::Modal(0));
    FAIL() << "modes = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("modes must be >= 1"), std::string::npos) << e.what();
  }
  try {
    OnshoreModel c(p, testing::Modal(30));
    FAIL() << "modes > elements accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("modes must be <= the boom's elements (20), got 30"),
              std::string::npos)
        << e.what();
  }
  OnshoreCraneParams bad = p;
  bad.rope.EA = -1.0;
  try {
    OnshoreModel c(bad, kRigid);
    FAIL() << "negative EA accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rope.EA must be > 0 N, got -1"), std::string::npos)
        << e.what();
  }
  const OnshoreModel crane(p, kRigid);
  Simulator sim(crane, DefaultCriteria(crane));
  const std::vector<optim::DriveFunction> zero{ConstantDrive(0.0)};
  SimulationOptions o;
  o.dt = -1e-3;
  EXPECT_THROW(sim.Run(zero, o), std::invalid_argument);
}

// The initial state is a static equilibrium (docs/onshore-crane.md, analytic checks); with m = 0
// the luffing tension follows from the moment balance about the foot,
// S_L = g S_1 cos(phi0) / (e_L . dr_T/dphi), about 52.1 kN with the default data, and the hoist
// rope is just taut.
TEST(OnshoreCrane, InitialStateIsTheStaticEquilibrium) {
  const OnshoreCraneParams p;
  const double c = std::cos(p.phi0), s = std::sin(p.phi0);
  const double L = 30.0;
  const Vector2d tip(L * c, L * s);
  const Vector2d e_L = (p.luffing.anchor - tip).normalized();
  const double S_1 = 8000.0 * 15.0 + 500.0 * 30.0;  // kg m, uniform boom + tip mass
  const double S_L = p.gravity * S_1 * c / e_L.dot(Vector2d(-L * s, L * c));
  const OnshoreModel rigid(p, kRigid);
  constexpr double kRoundOff = 1e-9;  // relative; closed form vs Newton on the same equations
  EXPECT_NEAR(rigid.Equilibrium().luffing_tension, S_L, kRoundOff * S_L);
  EXPECT_NEAR(S_L, 52.1e3, 0.05e3);  // docs/onshore-crane.md, analytic checks
  const double y_N = p.deck.mean_level + p.deck.heave_amplitude - p.load.mass * p.gravity /
                                                                    p.deck.contact_stiffness;
  const double l_u0 = (p.winch.drum - tip).norm() + (tip.y() - y_N);
  EXPECT_NEAR(rigid.Equilibrium().hoist_unstretched, l_u0, 1e-9 * l_u0);

  for (const ModelOptions& o : {kRigid, kModal3, kFull20}) {
    const OnshoreModel crane(p, o);
    const std::vector<optim::DriveFunction> no_torque{ConstantDrive(0.0)};
    auto system = crane.MakeSystem();
    system->SetDrives(no_torque);
    const VectorXd& x0 = crane.InitialState();
    VectorXd xdot(x0.size());
    ASSERT_TRUE(system->Derivative(p.lift.t_A, x0, xdot));
    const int nq = crane.CoordinateCount();
    // Accelerations vanish up to the Newton tolerance (residual / inertia ~1e-12).
    constexpr double kStatic = 1e-8;  // 1/s^2
    EXPECT_LT(xdot.tail(nq).lpNorm<Eigen::Infinity>(), kStatic) << ToString(o.form);
    VectorXd out(onshore::kOutputCount);
    ASSERT_TRUE(system->Outputs(p.lift.t_A, x0, out));
    EXPECT_EQ(out[onshore::kRopeForce], 0.0);
    EXPECT_NEAR(out[onshore::kContactForce], p.load.mass * p.gravity, 1e-6);
    EXPECT_NEAR(out[onshore::kXN], out[onshore::kXT], 1e-12);
    EXPECT_NEAR(out[onshore::kYNDot], out[onshore::kYDDot], 1e-12);
  }
  // The boom sags under its weight the same in both forms (m = 3 keeps 99.9 % of the static
  // compliance, docs/rfe-model.md sec. 10; the modal form also lacks the P-delta effect, ~3 %).
  const OnshoreModel modal(p, kModal3), full(p, kFull20);
  EXPECT_GT(modal.Equilibrium().tip_deflection, 0.0);
  EXPECT_NEAR(modal.Equilibrium().tip_deflection, full.Equilibrium().tip_deflection,
              0.05 * std::abs(full.Equilibrium().tip_deflection));
}

// Static hang (docs/onshore-crane.md, analytic checks): drum locked, no heave, load off the deck at
// rest: after the damped transients the elongation is m_N g / k_r, i.e. the ratio of (17) is 1.
void CheckStaticHang(const ModelOptions& form) {
  OnshoreCraneParams p;
  p.deck.heave_amplitude = 0.0;
  p.luffing.stiffness = 1e9;  // tip nearly fixed: no luffing sway to wait for
  p.luffing.damping = 1e6;
  ModelOptions o = form;
  o.variant = onshore::kAccelerationVariant;  // alpha'' = 0 from rest: drum locked
  const OnshoreModel crane(p, o);
  const std::vector<optim::DriveFunction> locked{ConstantDrive(0.0)};
  Simulator sim(crane, DefaultCriteria(crane));
  // Lift the load 0.5 m above the deck and wind the rope so that S = m_N g there.
  VectorXd x = crane.InitialState();
  x[3] += 0.5;
  VectorXd out(onshore::kOutputCount);
  ASSERT_TRUE(sim.system().Outputs(0.0, x, out));
  const double l_g = out[onshore::kRopeElongation] + out[onshore::kRopeUnstretched];
  const double l_u = l_g * p.rope.EA / (p.rope.EA + p.load.mass * p.gravity);  // k dl = m g
  x[1] = (crane.Equilibrium().hoist_unstretched - l_u) / p.winch.radius;
  ASSERT_TRUE(sim.system().Outputs(0.0, x, out));
  EXPECT_NEAR(out[onshore::kElongationRatio], 1.0, 1e-12);

  // Integrate the hang ourselves from that state (the simulator starts from the crane's x0).
  rfe::Rk4Integrator rk4;
  auto system = crane.MakeSystem();
  system->SetDrives(locked);
  const auto summary = rk4.Integrate(*system, 0.0, 40.0, x);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  ASSERT_TRUE(system->Outputs(40.0, x, out));
  // Transients (rope-load 8 rad/s at 4 %, boom modes at 2 %) decay below e^-12 in 40 s.
  constexpr double kSettled = 1e-6;
  EXPECT_NEAR(out[onshore::kElongationRatio], 1.0, kSettled) << ToString(form.form);
  EXPECT_NEAR(out[onshore::kRopeElongation],
              p.load.mass * p.gravity / out[onshore::kRopeStiffness], 1e-6 * 0.15);
  EXPECT_EQ(out[onshore::kContactForce], 0.0);
}

TEST(OnshoreCrane, StaticHangElongationIsTheStaticOne) {
  CheckStaticHang(kRigid);
  CheckStaticHang(kModal3);
}

// Constant-speed kinematic lift from a fixed deck, rigid boom, no damping (docs/onshore-crane.md):
// Omega = 1 + v omega / g with omega = sqrt(k_r / m_N) at lift-off.
TEST(OnshoreCrane, KinematicLiftOverloadFactorMatchesClosedForm) {
  OnshoreCraneParams p = testing::Undamped(OnshoreCraneParams());
  p.deck.heave_amplitude = 0.0;
  p.deck.contact_stiffness = 1e9;  // a practically rigid deck: the closed form has a fixed support
  p.luffing.stiffness = 1e9;       // and a fixed tip
  const double v = 0.5;            // m/s, rope speed
  ModelOptions o = kRigid;
  o.variant = onshore::kAccelerationVariant;
  const OnshoreModel crane(p, o);
  // Start the drum at constant speed v / r_b: modify the initial state, integrate directly.
  VectorXd x = crane.InitialState();
  x[crane.CoordinateCount() + 1] = v / p.winch.radius;
  const std::vector<optim::DriveFunction> no_acceleration{ConstantDrive(0.0)};
  auto system = crane.MakeSystem();
  system->SetDrives(no_acceleration);
  struct Max final : rfe::IntegrationObserver {
    System* sys = nullptr;
    VectorXd out = VectorXd(onshore::kOutputCount);
    double omega_max = 0.0, k_lift = 0.0, t_lift = -1.0;
    bool OnStep(double t, Eigen::Ref<const VectorXd> x, std::int64_t,
                const rfe::DenseOutput*) override {
      sys->Outputs(t, x, out);
      omega_max = std::max(omega_max, out[onshore::kElongationRatio]);
      if (t_lift < 0.0 && out[onshore::kContactForce] == 0.0) {
        t_lift = t;
        k_lift = out[onshore::kRopeStiffness];
      }
      return true;
    }
  } max;
  max.sys = system.get();
  rfe::Rk4Integrator rk4(rfe::Rk4Options{.step = 1e-4});
  ASSERT_TRUE(rk4.Integrate(*system, 0.0, 1.5, x, &max).IsUsable());
  ASSERT_GT(max.t_lift, 0.0);
  const double omega = std::sqrt(max.k_lift / p.load.mass);
  const double expected = 1.0 + v * omega / p.gravity;  // 1.415 here
  // 1 % (docs/onshore-crane.md); the remaining differences are the stiff but finite deck and tip
  // and the ~0.2 % change of k_r during the overshoot.
  EXPECT_NEAR(max.omega_max, expected, 0.01 * expected);
}

// An independent research simulation of this proposed model (docs/onshore-crane.md): the
// initial torque drive gives Omega = 1.7089 (m = 0, infeasible) and the reported optimum 1.2926
// (m = 0) and 1.2821 (m = 3), feasible. Those are 4-digit values of another code; 0.1 % covers
// rounding and the small differences of the modal constants.
TEST(OnshoreCrane, ReferenceValuesOfTheProposedModel) {
  constexpr double kReference = 1e-3;
  const OnshoreCraneParams p;
  const OnshoreModel rigid(p, kRigid), modal(p, kModal3);
  Simulator sim_rigid(rigid, DefaultCriteria(rigid)), sim_modal(modal, DefaultCriteria(modal));
  const std::vector<optim::DriveFunction> initial_drive = InitialDrives(rigid);
  const SimulationResult initial = sim_rigid.Run(initial_drive);
  ASSERT_TRUE(PhysicallyValid(initial));
  EXPECT_NEAR(initial.objective, 1.7089, kReference * 1.7089);
  EXPECT_FALSE(initial.feasible);
  const std::vector<optim::DriveFunction> opt = testing::LiftDrives(p, testing::ReferenceOptimum());
  const SimulationResult r0 = sim_rigid.Run(opt);
  const SimulationResult r3 = sim_modal.Run(opt);
  ASSERT_TRUE(PhysicallyValid(r0));
  ASSERT_TRUE(PhysicallyValid(r3));
  EXPECT_NEAR(r0.objective, 1.2926, kReference * 1.2926);
  EXPECT_NEAR(r3.objective, 1.2821, kReference * 1.2821);
  EXPECT_TRUE(r0.feasible) << r0.BriefReport();
  EXPECT_TRUE(r3.feasible) << r3.BriefReport();
  EXPECT_NEAR(r0.MetricOr("final_height"), 0.065, 0.005);  // reference: y_N(t_B) = 0.065 m
  EXPECT_GT(r0.MetricOr("lift_off_time"), 0.0);
  EXPECT_LT(r0.MetricOr("lift_off_time"), p.lift.t_R);
  EXPECT_EQ(r0.constraints.size(), 4u);
  EXPECT_EQ(r0.steps, 9000);
}

// The acceleration variant: the needed torque is J_b alpha'' + S r_b + b_alpha alpha', the
// trapezoid ends at rest (alpha'(t_B) = 0 exactly), and the torque bounds are checked.
TEST(OnshoreCrane, AccelerationVariantComputesTheNeededTorque) {
  const OnshoreCraneParams p;
  const OnshoreModel crane(p, testing::Modal(3, 0, onshore::kAccelerationVariant));
  Simulator sim(crane, DefaultCriteria(crane));
  const std::vector<optim::DriveFunction> drive = InitialDrives(crane);
  ASSERT_EQ(drive.size(), 1u);
  struct Sink final : TrajectorySink {
    double max_error = 0.0;
    const OnshoreCraneParams* p = nullptr;
    const optim::DriveFunction* drive = nullptr;
    void OnRow(double t, std::span<const double> row) override {
      const double M =
          p->winch.inertia * drive->Value(t) + row[onshore::kRopeForce] * p->winch.radius;
      max_error = std::max(max_error, std::abs(M - row[onshore::kTorque]));
    }
  } sink;
  sink.p = &p;
  sink.drive = &drive[0];
  const SimulationResult r = sim.Run(drive, SimulationOptions(), &sink);
  ASSERT_TRUE(PhysicallyValid(r));
  EXPECT_LT(sink.max_error, 1e-9 * testing::StaticTorque(p));
  // alpha'' piecewise linear, integrated by RK4 exactly (alpha' is a quadratic spline in t).
  EXPECT_NEAR(r.MetricOr("final_rope_speed"), 0.0, 1e-9);
  EXPECT_GT(r.MetricOr("final_height"), p.deck.mean_level);
  // hoisting 10 t needs more than m g r_b
  EXPECT_GT(r.MetricOr("max_torque"), testing::StaticTorque(p));
}

// Rows every output_dt with the trajectory columns of docs/architecture.md (t and the output
// channels marked for the trajectory), first at t_A, last at t_B.
TEST(Simulator, TrajectoryRows) {
  const OnshoreCraneParams p;
  const OnshoreModel crane(p, kRigid);
  Simulator sim(crane, DefaultCriteria(crane));
  Trajectory trajectory(crane.Outputs());
  TrajectoryRecorder rows(&trajectory);
  const SimulationResult r = sim.Run(InitialDrives(crane), SimulationOptions(), &rows);
  ASSERT_TRUE(PhysicallyValid(r));
  ASSERT_EQ(trajectory.rows(), 901);
  EXPECT_DOUBLE_EQ(trajectory.time(0), 0.0);
  EXPECT_NEAR(trajectory.time(900), 9.0, 1e-12);
  EXPECT_NEAR(trajectory.time(100), 1.0, 1e-9);
  // trajectory.csv: t, then the channels marked for it.
  const std::vector<int> columns = crane.Outputs().TrajectoryIndices();
  EXPECT_EQ(1 + columns.size(), 12u);
  ASSERT_GT(columns.size(), 7u);
  EXPECT_EQ(crane.Outputs()[columns[7]].name, "elongation_ratio");  // csv column 8
}

// The full form with RK4 at 1 ms is far above its stability limit (highest sde frequency of the
// 20-element boom ~7e3 rad/s): the run warns and stops with a divergence status naming the time,
// step and component; the objective is not a number.
TEST(Simulator, DivergenceIsAStatusNotANumber) {
  const OnshoreCraneParams p;
  const OnshoreModel crane(p, kFull20);
  EXPECT_GT(crane.HighestBoomFrequency() * p.integration.dt, 2.78);
  Simulator sim(crane, DefaultCriteria(crane));
  SimulationOptions o;
  o.integrator = IntegratorKind::kRk4;
  const SimulationResult r = sim.Run(InitialDrives(crane), o);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("stability limit"), std::string::npos);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.integration.termination, rfe::IntegrationTermination::kNonFiniteState);
  EXPECT_GE(r.integration.failed_component, 0);
  EXPECT_GT(r.integration.failure_time, 0.0);
  EXPECT_TRUE(std::isnan(r.objective));
  EXPECT_FALSE(r.feasible);
}

// Reuse across candidates: the same simulator gives the same result twice.
TEST(Simulator, RunsAreRepeatable) {
  const OnshoreCraneParams p;
  const OnshoreModel crane(p, kModal3);
  Simulator sim(crane, DefaultCriteria(crane));
  const std::vector<optim::DriveFunction> initial = InitialDrives(crane);
  const std::vector<optim::DriveFunction> optimum =
      testing::LiftDrives(p, testing::ReferenceOptimum());
  SimulationResult a, b;
  sim.Run(initial, SimulationOptions(), nullptr, &a);
  sim.Run(optimum, SimulationOptions(), nullptr, &b);
  sim.Run(initial, SimulationOptions(), nullptr, &b);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.MetricOr("max_rope_force"), b.MetricOr("max_rope_force"));
}

}  // namespace
}  // namespace rfekit::crane
