// The telescopic crane on the rigid boom (docs/telescopic-crane.md) against references the code
// did not produce: an independent implementation's values (docs/telescopic-crane.md), the naive
// trapezoid's closed form, the input-shaping result, the linear pendulum's closed form, and the
// energy balance of the load.
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crane/simulator.h"
#include "crane/telescopic/telescopic_crane.h"
#include "crane/telescopic/telescopic_model.h"
#include "crane/trajectory.h"
#include "optim/drive_function.h"
#include "tests/crane/telescopic_test_util.h"

namespace rfekit::crane::telescopic {
namespace {

constexpr double kPi = std::numbers::pi;

ModelOptions RigidOptions() {
  ModelOptions o;
  o.form = BoomForm::kRigid;
  return o;
}

// The result of a drive on the rigid crane, with every integration step recorded when asked.
SimulationResult Simulate(const TelescopicCrane& crane,
                          const std::vector<optim::DriveFunction>& drives,
                          Trajectory* trajectory = nullptr) {
  const auto model = crane.Build(RigidOptions());
  Simulator simulator(*model, crane.DefaultCriteria(""));
  SimulationOptions options;
  if (trajectory == nullptr) return simulator.Run(drives, options);
  *trajectory = Trajectory(model->Outputs());
  TrajectoryRecorder recorder(trajectory);
  options.output_dt = model->DefaultStep();
  return simulator.Run(drives, options, &recorder);
}

std::vector<optim::DriveFunction> NaiveDrives(const TelescopicCrane& crane) {
  const auto model = crane.Build(RigidOptions());
  const DriveProblem problem = crane.DefaultProblem(*model);
  return problem.parameterisation.Build(problem.initial_decision);
}

using testing::Metric;

// The independent reference of docs/telescopic-crane.md, "Verification" (an implementation of the
// rigid-boom acceleration variant written apart from this code, RK4 at 1 ms; 0.5 ms agrees to 7
// digits), at the defaults with the naive trapezoid. The values are given to 5-6 digits: the
// tolerances are half a unit of the last digit given.
TEST(TelescopicCrane, NaiveTrapezoidMatchesTheIndependentReference) {
  const TelescopicCrane crane{TelescopicParams{}};
  ASSERT_DOUBLE_EQ(crane.Params().BoomLength(), 30.0);  // 10.5 + 9 + 8 + 7 - 3 x 1.5
  // The trapezoid's a: psi'' = a on [0, 3], ramps to 0 on [3, 4], coasts, mirrors on [8, 12]:
  // psi(T) = 89/3 a = pi/2 (worked out in docs/telescopic-crane.md, "The drive problem").
  const Eigen::VectorXd naive = crane.NaiveTrapezoid();
  EXPECT_NEAR(naive[0], 0.0529482, 5e-8);
  EXPECT_NEAR(naive[0], (kPi / 2.0) / (89.0 / 3.0), 1e-14);
  const SimulationResult r = Simulate(crane, NaiveDrives(crane));
  ASSERT_TRUE(r.ok) << r.integration.message;
  EXPECT_NEAR(r.objective, 2.31964, 5e-6);
  EXPECT_NEAR(r.objective_time, 14.71, 5e-3);
  EXPECT_NEAR(Metric(r, "residual_energy"), 6563.1, 0.05);
  EXPECT_NEAR(Metric(r, "max_slew_rate"), 0.18532, 5e-6);
  EXPECT_NEAR(Metric(r, "max_rope_force"), 20827.0, 0.5);
  // The end conditions hold exactly (the drive's own integrals).
  EXPECT_NEAR(Metric(r, "final_angle"), kPi / 2.0, 1e-12);
  EXPECT_NEAR(Metric(r, "final_rate"), 0.0, 1e-14);
  EXPECT_TRUE(r.feasible);
}

TEST(TelescopicCrane, StartsAtRestBelowTheTip) {
  const TelescopicParams p;
  const TelescopicModel model(p, RigidOptions());
  const Eigen::VectorXd x0 = model.InitialState();
  // Tip: A + L (cos 50, 0, sin 50); the load hangs l_u + m g / k below it.
  const double c = std::cos(50.0 * kDegree), s = std::sin(50.0 * kDegree);
  const double stretch = 2000.0 * 9.81 / (2.0e7 / 12.0);
  EXPECT_NEAR(x0[0], 1.5 + 30.0 * c, 1e-12);
  EXPECT_NEAR(x0[1], 0.0, 1e-15);
  EXPECT_NEAR(x0[2], 2.5 + 30.0 * s - 12.0 - stretch, 1e-12);
  EXPECT_EQ(x0.tail<3>().norm(), 0.0);
  // Held at rest (no drive), it stays there: the rope carries exactly m g.
  const auto system = model.MakeSystem();
  Eigen::VectorXd xdot(6);
  ASSERT_TRUE(system->Derivative(0.0, x0, xdot));
  EXPECT_NEAR(xdot.tail<3>().norm(), 0.0, 1e-12);
}

TEST(TelescopicCrane, HasTheRigidModalAndFullForms) {
  const TelescopicCrane crane{TelescopicParams{}};
  EXPECT_TRUE(crane.HasForm(BoomForm::kRigid));
  EXPECT_TRUE(crane.HasForm(BoomForm::kModal));  // tests/crane/telescopic_modal_test.cpp
  EXPECT_TRUE(crane.HasForm(BoomForm::kFull));   // tests/crane/telescopic_full_test.cpp
}

// The rigid and modal forms (run by RK4) compute the derivative with the outputs and keep it
// for the next step's first stage: that derivative must be bit for bit the one Derivative alone
// computes, and a different state or time at the next call must not reuse it.
TEST(TelescopicCrane, OutputsKeepTheDerivativeBitForBitForTheSameStateOnly) {
  const TelescopicCrane crane{TelescopicParams{}};
  for (const std::string& variant : crane.Variants()) {
    for (const BoomForm form : {BoomForm::kRigid, BoomForm::kModal}) {
      SCOPED_TRACE(std::string(ToString(form)) + ", " + variant);
      ModelOptions o;
      o.form = form;
      o.variant = variant;
      const auto model = crane.Build(o);
      const DriveProblem problem = crane.DefaultProblem(*model);
      const std::vector<optim::DriveFunction> drives =
          problem.parameterisation.Build(problem.initial_decision);
      const auto fused = model->MakeSystem(), alone = model->MakeSystem();
      fused->SetDrives(drives);
      alone->SetDrives(drives);
      Eigen::VectorXd x = model->InitialState();
      x.tail(x.size() / 2).setConstant(0.01);  // every rate non-zero
      const int n = static_cast<int>(x.size());
      Eigen::VectorXd y(model->Outputs().size()), kept(n), direct(n);
      const double t = 3.7;
      ASSERT_TRUE(fused->Outputs(t, x, y));
      ASSERT_TRUE(fused->Derivative(t, x, kept));
      ASSERT_TRUE(alone->Derivative(t, x, direct));
      for (int i = 0; i < n; ++i) EXPECT_EQ(kept[i], direct[i]) << model->StateName(i);
      // Another state, then another time, after the outputs at (t, x).
      Eigen::VectorXd x2 = x;
      x2[n - 1] += 1e-3;
      ASSERT_TRUE(fused->Outputs(t, x, y));
      ASSERT_TRUE(fused->Derivative(t, x2, kept));
      ASSERT_TRUE(alone->Derivative(t, x2, direct));
      EXPECT_EQ(kept, direct);
      ASSERT_TRUE(fused->Outputs(t, x, y));
      ASSERT_TRUE(fused->Derivative(t + 1e-3, x, kept));
      ASSERT_TRUE(alone->Derivative(t + 1e-3, x, direct));
      EXPECT_EQ(kept, direct);
    }
  }
}

// A slow, small slew on a stiff rope: the linear pendulum. Lengths: l = l_u + the static stretch.
TelescopicParams SlowSlew(double target_degrees) {
  TelescopicParams p;
  p.slewing.target = target_degrees * kDegree;
  p.rope.EA = 1e10;  // N: the rope's bounce at 650 rad/s, stretch 0.02 mm
  p.rope.damping_time = 0.0;
  return p;
}

// The residual sway of the linear pendulum of length l driven at its suspension by the tip's
// tangential acceleration R psi''(t) on [0, T], from rest: x'' + w^2 x = -R psi'', so after T
// the swing's amplitude is |integral_0^T R psi''(t) e^{-i w t} dt| / w. The integral by the
// composite Simpson rule on a fine grid of the drive (independent of the simulator).
double LinearPendulumSway(const optim::DriveFunction& drive, double T, double R, double w) {
  const int n = 200000;
  const double h = T / n;
  std::complex<double> sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * h;
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += weight * R * drive.Value(t) * std::exp(std::complex<double>(0.0, -w * t));
  }
  return std::abs(sum * (h / 3.0)) / w;
}

TEST(TelescopicCrane, NaiveTrapezoidOnASlowSlewFollowsTheLinearPendulum) {
  const TelescopicCrane crane{SlowSlew(10.0)};
  const auto model = crane.Build(RigidOptions());
  const auto& m = dynamic_cast<const TelescopicModel&>(*model);
  const std::vector<optim::DriveFunction> drives = NaiveDrives(crane);
  const SimulationResult r = Simulate(crane, drives);
  ASSERT_TRUE(r.ok);
  const Eigen::Vector3d tip = TipAtZero(crane.Params());
  const double R = std::hypot(tip.x(), tip.y());
  const double l = crane.Params().rope.length + m.StaticStretch();
  const double w = std::sqrt(crane.Params().gravity / l);
  const double closed_form = LinearPendulumSway(drives[0], crane.Params().motion.T, R, w);
  // The 2 %: what the linearisation leaves out (the swing's amplitude over the rope
  // length, about 1 %, and the centrifugal pull psi'^2 R, under 1 % of the tangential drive here).
  EXPECT_NEAR(r.objective, closed_form, 0.02 * closed_form) << "closed form " << closed_form;
  EXPECT_GT(closed_form, 0.05);  // a sway worth comparing
}

// The input-shaping result: an acceleration pulse lasting whole pendulum periods leaves the
// pendulum at rest. psi'' = a on [0, tau], down to 0 over delta, coasting, and the mirror image;
// tau + delta / 2 = one period, so each pulse has no content at the pendulum's frequency.
double ShapedOverNaiveSway(double target_degrees) {
  TelescopicParams p = SlowSlew(target_degrees);
  const TelescopicModel probe(p, RigidOptions());
  const double l = p.rope.length + probe.StaticStretch();
  const double period = 2.0 * kPi * std::sqrt(l / p.gravity);
  const double delta = 0.01;
  const double tau = period - 0.5 * delta;
  const double coast = 1.0;
  p.motion.t_R = period + 0.5 * delta;
  p.motion.t_H = p.motion.t_R + coast;
  p.motion.T = p.motion.t_H + period + 0.5 * delta;
  const TelescopicCrane crane{p};
  const double t1 = tau, t2 = tau + delta, t3 = p.motion.t_H, t4 = t3 + delta, t5 = p.motion.T;
  const Eigen::VectorXd times = (Eigen::VectorXd(6) << 0.0, t1, t2, t3, t4, t5).finished();
  const Eigen::VectorXd shape = (Eigen::VectorXd(6) << 1.0, 1.0, 0.0, 0.0, -1.0, -1.0).finished();
  optim::DriveFunction unit;
  unit.SetPiecewiseLinear(times, shape);
  const double a = p.slewing.target / unit.DoubleIntegral(t5);  // psi(T) = psi_T
  optim::DriveFunction f;
  f.SetPiecewiseLinear(times, a * shape);
  const SimulationResult shaped = Simulate(crane, {f});
  EXPECT_TRUE(shaped.ok);
  EXPECT_NEAR(Metric(shaped, "final_rate"), 0.0, 1e-12);
  // The naive trapezoid of the same slew, for scale.
  const SimulationResult naive = Simulate(crane, NaiveDrives(crane));
  EXPECT_TRUE(naive.ok);
  return shaped.objective / naive.objective;
}

TEST(TelescopicCrane, PulsesOfWholePendulumPeriodsLeaveNoSway) {
  // What is left is the centrifugal pull psi'^2 R, a radial pulse that is not shaped: against
  // the tangential drive R psi'' it grows with the slew angle, so the ratio of the shaped sway to
  // the naive one falls in proportion to psi_T (measured 5.2 % at 10 degrees, 1.0 % at 2).
  const double at_2 = ShapedOverNaiveSway(2.0), at_10 = ShapedOverNaiveSway(10.0);
  EXPECT_LT(at_2, 0.02);
  EXPECT_NEAR(at_2 / at_10, 0.2, 0.05);
}

// d/dt (kinetic + gravity + rope strain) = sheave power - dissipation, integrated along the
// recorded steps (trapezoid rule, error O(h^2)) against the change of the residual energy.
TEST(TelescopicCrane, EnergyBalanceOfTheLoad) {
  TelescopicParams p;
  p.load.air_damping = 50.0;  // N s/m: every term of the balance at work
  const TelescopicCrane crane{p};
  Trajectory t;
  const SimulationResult r = Simulate(crane, NaiveDrives(crane), &t);
  ASSERT_TRUE(r.ok);
  const ChannelTable& c = t.channels();
  const int e = *c.Find("residual_energy"), in = *c.Find("sheave_power"),
            out = *c.Find("dissipation");
  double work = 0.0, largest = 0.0;
  for (int i = 1; i < t.rows(); ++i) {
    const double h = t.time(i) - t.time(i - 1);
    work +=
        0.5 * h * ((t.value(i, in) - t.value(i, out)) + (t.value(i - 1, in) - t.value(i - 1, out)));
    largest = std::max(largest, std::abs(t.value(i, e) - t.value(0, e)));
    ASSERT_NEAR(t.value(i, e) - t.value(0, e), work, 1e-4 * largest + 1e-6)
        << "at t = " << t.time(i);
  }
  EXPECT_GT(largest, 1e3);  // J: the slew puts kilojoules into the load
}

}  // namespace
}  // namespace rfekit::crane::telescopic
