// The telescopic crane's slewing-torque variant (docs/telescopic-crane.md, "The slewing torque
// variant") on the rigid and modal forms (the full form's in telescopic_full_slow_test.cpp):
// against an independent rigid model written here, the angular momentum balance about the
// slewing axis, the energy balance with the drive's power, and the acceleration variant's torque
// replayed as the drive.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crane/simulator.h"
#include "crane/telescopic/telescopic_crane.h"
#include "crane/telescopic/telescopic_model.h"
#include "crane/trajectory.h"
#include "optim/drive_function.h"
#include "rfe/integrator.h"
#include "rfe/rk4_integrator.h"
#include "rfe/spatial_chain.h"
#include "rfe/spatial_rfe_model.h"
#include "tests/crane/telescopic_test_util.h"

namespace rfekit::crane::telescopic {
namespace {

ModelOptions Options(BoomForm form, const char* variant = "torque") {
  ModelOptions o;
  o.form = form;
  o.variant = variant;
  return o;
}

optim::DriveFunction Constant(double value, double T) {
  optim::DriveFunction f;
  f.SetPiecewiseLinear(Eigen::Vector2d(0.0, T), Eigen::Vector2d(value, value));
  return f;
}

using testing::BalanceObserver;
using testing::Metric;

// Records, after every step, an output channel's largest deviation from a reference function of
// the step's time and state, and the channel's largest magnitude.
template <typename Reference>
class ChannelObserver final : public rfe::IntegrationObserver {
 public:
  ChannelObserver(System* system, int outputs, int channel, Reference reference)
      : system_(system), y_(outputs), channel_(channel), reference_(reference) {}
  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t /*step*/,
              const rfe::DenseOutput* /*dense*/) override {
    system_->Outputs(t, x, y_);
    largest_error_ = std::max(largest_error_, std::abs(y_[channel_] - reference_(t, x)));
    largest_ = std::max(largest_, std::abs(y_[channel_]));
    return true;
  }
  double largest_error_ = 0.0, largest_ = 0.0;

 private:
  System* system_;
  Eigen::VectorXd y_;
  int channel_;
  Reference reference_;
};

// The torque variant's state: psi first in each half.
TEST(TelescopicTorque, PutsPsiFirstInTheStateAndDrivesByTheTorque) {
  const TelescopicCrane crane{TelescopicParams{}};
  for (const BoomForm form : {BoomForm::kRigid, BoomForm::kModal, BoomForm::kFull}) {
    const auto acceleration = crane.Build(Options(form, "acceleration"));
    const auto torque = crane.Build(Options(form));
    EXPECT_EQ(torque->Dof(), acceleration->Dof() + 1);
    EXPECT_EQ(torque->StateName(0), "psi");
    EXPECT_EQ(torque->StateName(torque->Dof()), "psi_dot");
    EXPECT_EQ(torque->Drives()[0].name, "torque");
    EXPECT_EQ(torque->Drives()[0].unit, "N m");
    EXPECT_EQ(torque->InitialState().tail(torque->StateSize() - 1).head(acceleration->Dof()),
              acceleration->InitialState().head(acceleration->Dof()));
  }
  EXPECT_THROW(crane.Build(Options(BoomForm::kRigid, "force")), std::invalid_argument);
}

// I_b (the model's line integral of the boom's masses) against the rfe chain's L_z turning at
// psi' = 1 about z (an independent route: the bodies' masses, centres and inertia tensors from
// rfe::SpatialRfeModel, the spatial kinematics), at n = 15, 30 and 120, with a foot off the
// x axis and a head with its own inertia; and against this test's own integral at the defaults:
// the sections' mass per length (summed in the overlaps), the head, and the polar rotary inertia
// rho J_0 (steel's (rho / E)(EI + EI_lateral) per length, rfe/beam.h) about the boom axis, which
// makes sin(theta) with the vertical. The chain carries the segments' distributed mass and
// inertia exactly, so they agree at every division: 1e-12 (measured 7e-16; without the polar
// term the two differ by 0.2 % at every n). The modal basis's I_0 is the chain's too.
TEST(TelescopicTorque, BoomSlewInertiaIsTheChainsAndTheLineIntegral) {
  TelescopicParams p;
  const double c = std::cos(p.slewing.luffing_angle), a = p.slewing.foot.x();
  const auto segment = [&](double mu, double s0, double s1) {
    const auto cube = [&](double s) { return std::pow(a + s * c, 3) / (3.0 * c); };
    return mu * (cube(s1) - cube(s0));
  };
  const double sin2 = std::pow(std::sin(p.slewing.luffing_angle), 2);
  double expected = 0.0, start = 0.0;
  for (const rfe::BeamSection& s : p.boom.sections) {
    start -= s.overlap;
    expected += segment(s.mass_per_length, start, start + s.length);
    const double polar = (rfe::kSteelDensity / rfe::kSteelModulus) * (s.EI + *s.EI_lateral);
    expected += sin2 * polar * s.length;
    start += s.length;
  }
  expected += 300.0 * std::pow(a + 30.0 * c, 2);
  const double actual = TelescopicModel(p, Options(BoomForm::kRigid)).BoomSlewInertia();
  std::cout << "[ measured ] I_b " << actual << " kg m^2, line integral " << expected
            << ", relative " << (actual - expected) / expected << "\n";
  EXPECT_NEAR(actual, expected, 1e-12 * expected);

  p.slewing.foot.y() = 0.7;              // m
  p.boom.point_masses.front().inertia = 80.0;  // kg m^2
  for (const int n : {15, 30, 120}) {
    p.boom.elements = n;
    const TelescopicModel modal(p, Options(BoomForm::kModal));
    const rfe::SpatialChain chain = rfe::SpatialChainOf(rfe::SpatialRfeModel::Build(p.boom));
    rfe::SpatialTurntable turntable;
    turntable.mount = LuffingRotation(p);
    turntable.foot = p.slewing.foot;
    rfe::SpatialChainWorkspace ws(chain);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(chain.Dofs());
    const double lz =
        rfe::SpatialChainAngularMomentum(chain, ws, turntable.BaseAt(0.0, 1.0, 0.0), zero, zero).z();
    EXPECT_NEAR(modal.BoomSlewInertia(), lz, 1e-12 * lz) << n;
    EXPECT_NEAR(modal.Modal()->slew_inertia, lz, 1e-12 * lz) << n;
  }
}

// The rigid form needs the boom's masses (I_b), not its spatial stiffnesses: a boom without
// EI_lateral and GJ builds on the rigid form in both variants (EI stands in for the polar rotary
// inertia's steel estimate: I_b within 0.1 % of the default boom's), not on the modal form.
TEST(TelescopicTorque, RigidFormNeedsNoSpatialStiffness) {
  TelescopicParams p;
  for (rfe::BeamSection& s : p.boom.sections) {
    s.EI_lateral.reset();
    s.GJ.reset();
  }
  const TelescopicCrane crane{p};
  const auto reference = TelescopicCrane(TelescopicParams{}).Build(Options(BoomForm::kRigid));
  for (const char* variant : {"acceleration", "torque"}) {
    const auto model = crane.Build(Options(BoomForm::kRigid, variant));
    EXPECT_NEAR(dynamic_cast<const TelescopicModel&>(*model).BoomSlewInertia(),
                dynamic_cast<const TelescopicModel&>(*reference).BoomSlewInertia(),
                1e-3 * dynamic_cast<const TelescopicModel&>(*reference).BoomSlewInertia());
  }
  EXPECT_THROW(crane.Build(Options(BoomForm::kModal)), std::invalid_argument);
}

// An independent rigid crane written here: (J_s + I_b) psi'' = M - b_s psi' + (r_T x S e)_z for
// the upper structure, m_N r_N'' = -S e - c_a r_N' - m_N g e_z for the load, S = max(0, k dl +
// b_r dl') on a taut rope, RK4 at the model's step with the same drive. The model must agree to
// round-off over the slew (1e-9 of psi_T, 1e-8 m in the load's position).
TEST(TelescopicTorque, RigidFormIsTheIndependentRigidCrane) {
  TelescopicParams p;
  p.slewing.damping = 3e4;
  p.load.air_damping = 40.0;
  const TelescopicCrane crane{p};
  const auto model = crane.Build(Options(BoomForm::kRigid));
  const DriveProblem problem = crane.DefaultProblem(*model);
  const std::vector<optim::DriveFunction> drives =
      problem.parameterisation.Build(problem.initial_decision);
  const optim::DriveFunction& torque = drives.front();
  const double T = p.motion.T, h = p.integration.dt;
  const double J =
      p.slewing.inertia + dynamic_cast<const TelescopicModel&>(*model).BoomSlewInertia();
  const double k = p.rope.EA / p.rope.length, b_r = p.rope.damping_time * k, m = p.load.mass;
  const Eigen::Vector3d tip0 = TipAtZero(p);
  using State = Eigen::Matrix<double, 8, 1>;  // psi, r (3), psi', v (3)
  const auto rhs = [&](double t, const State& x) {
    const double psi = x[0], w = x[4];
    const Eigen::Vector3d tip(std::cos(psi) * tip0.x(), std::sin(psi) * tip0.x(), tip0.z());
    const Eigen::Vector3d tip_v(-w * tip.y(), w * tip.x(), 0.0);
    const Eigen::Vector3d d = x.segment<3>(1) - tip;
    const Eigen::Vector3d e = d / d.norm();
    const double dl = d.norm() - p.rope.length;
    const double S = dl > 0.0 ? std::max(0.0, k * dl + b_r * e.dot(x.segment<3>(5) - tip_v)) : 0.0;
    const Eigen::Vector3d pull = S * e;
    State xd;
    xd[0] = w;
    xd.segment<3>(1) = x.segment<3>(5);
    const double moment = tip.x() * pull.y() - tip.y() * pull.x();
    xd[4] = (torque.Value(t) - p.slewing.damping * w + moment) / J;
    xd.segment<3>(5) = (-pull - p.load.air_damping * x.segment<3>(5)) / m;
    xd[7] -= p.gravity;
    return xd;
  };
  State x = State::Zero();
  x.segment<3>(1) = dynamic_cast<const TelescopicModel&>(*model).EquilibriumAt(0.0);
  const int steps = static_cast<int>(std::lround(T / h));
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const State k1 = rhs(t, x), k2 = rhs(t + 0.5 * h, x + 0.5 * h * k1);
    const State k3 = rhs(t + 0.5 * h, x + 0.5 * h * k2), k4 = rhs(t + h, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  Simulator simulator(*model, crane.DefaultCriteria("torque"));
  SimulationOptions options;
  options.t_end = T;
  Trajectory trajectory(model->Outputs());
  TrajectoryRecorder recorder(&trajectory);
  const SimulationResult r = simulator.Run(drives, options, &recorder);
  ASSERT_TRUE(r.ok) << r.integration.message;
  const int last = trajectory.rows() - 1;
  ASSERT_NEAR(trajectory.time(last), T, 1e-9);
  EXPECT_NEAR(trajectory.value(last, kPsi), x[0], 1e-9 * p.slewing.target);
  EXPECT_NEAR(trajectory.value(last, kPsiDot), x[4], 1e-11);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(trajectory.value(last, kXN + a), x[1 + a], 1e-8);
}

// The naive torque trapezoid meets the end conditions on the rigid crane (its Newton solve), and
// after T the brake holds psi.
TEST(TelescopicTorque, NaiveTorqueEndsAtTheTargetAtRestAndTheBrakeHolds) {
  const TelescopicCrane crane{TelescopicParams{}};
  const auto model = crane.Build(Options(BoomForm::kRigid));
  const DriveProblem problem = crane.DefaultProblem(*model);
  Simulator simulator(*model, problem.criteria);
  Trajectory trajectory(model->Outputs());
  TrajectoryRecorder recorder(&trajectory);
  const SimulationResult r = simulator.Run(problem.parameterisation.Build(problem.initial_decision),
                                           SimulationOptions(), &recorder);
  ASSERT_TRUE(r.ok) << r.integration.message;
  const double target = crane.Params().slewing.target;
  EXPECT_NEAR(Metric(r, "final_angle"), target, 1e-9 * target);
  EXPECT_NEAR(Metric(r, "final_rate"), 0.0, 1e-8);
  EXPECT_TRUE(r.feasible);
  for (int row = 0; row < trajectory.rows(); ++row) {
    if (trajectory.time(row) <= crane.Params().motion.T + 1e-6) continue;
    EXPECT_EQ(trajectory.value(row, kPsiDot), 0.0);
    EXPECT_NEAR(trajectory.value(row, kPsi), Metric(r, "final_angle"), 1e-12);
  }
}

// About the vertical slewing axis only the drive and the drive's damping exert a moment (gravity
// is parallel to it, the rope is internal, c_a = 0 here): L_z(t) = L_z(0) + M t - b_s (psi(t) -
// psi(0)) under a constant torque from rest (L_z(0) = 0), and L_z constant without torque and
// damping from a kick psi'(0) = 0.05 rad/s (the load and the boom then swing), on the rigid and
// modal forms (the modal form's L_z is its Lagrangian's dL/dpsi' with the load's). RK4 at 1 ms:
// 1e-7 of the largest |L_z| (measured 2e-15 rigid, 3e-15 modal: round-off).
TEST(TelescopicTorque, AngularMomentumAboutTheSlewingAxisBalancesTheDrive) {
  for (const BoomForm form : {BoomForm::kRigid, BoomForm::kModal}) {
    for (const bool driven : {true, false}) {
      TelescopicParams p;
      const double M = driven ? 5e4 : 0.0;
      p.slewing.damping = driven ? 2e4 : 0.0;
      const TelescopicModel model(p, Options(form));
      const auto system = model.MakeSystem();
      const std::vector<optim::DriveFunction> drives = {Constant(M, p.motion.T)};
      system->SetDrives(drives);
      Eigen::VectorXd x = model.InitialState();
      if (!driven) x[model.Dof()] = 0.05;
      Eigen::VectorXd y(model.Outputs().size());
      system->Outputs(0.0, x, y);
      const double L0 = y[kAngularMomentum];
      // The rigid crane's at the kick: (J_s + I_b) psi'; the modal boom's is J(p0) psi' with
      // its static deflection p0 (I_0 = I_b, the same chain's).
      if (form == BoomForm::kRigid || driven) {
        EXPECT_NEAR(L0, driven ? 0.0 : 0.05 * (p.slewing.inertia + model.BoomSlewInertia()),
                    1e-9 * std::abs(L0));
      } else {
        EXPECT_NEAR(model.Modal()->slew_inertia, model.BoomSlewInertia(),
                    1e-12 * model.BoomSlewInertia());
      }
      const double b = p.slewing.damping;
      const auto reference = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& state) {
        return L0 + M * t - b * state[0];
      };
      ChannelObserver<decltype(reference)> observer(
          system.get(), static_cast<int>(model.Outputs().size()), kAngularMomentum, reference);
      rfe::Rk4Integrator rk4;
      rk4.SetStep(p.integration.dt);
      const rfe::IntegrationSummary s = rk4.Integrate(*system, 0.0, 10.0, x, &observer);
      ASSERT_EQ(s.termination, rfe::IntegrationTermination::kSuccess) << s.message;
      std::cout << "[ measured ] " << ToString(form) << (driven ? " driven" : " kicked")
                << ": largest |L_z - reference| " << observer.largest_error_ << " N m s of "
                << observer.largest_ << "\n";
      EXPECT_LT(observer.largest_error_, 1e-7 * observer.largest_);
      if (!driven) {
        EXPECT_GT(std::abs(x[0]), 0.1);  // it did turn
      }
    }
  }
}

// d/dt (kinetic + gravity + rope + boom strain) = M psi' - (b_s psi'^2 + the rope's, the air's
// and the boom's dissipation), over the naive torque slew with every damping on, and over the
// acceleration variant's naive slew with its slewing_torque output as M (the torque the
// prescribed slew needs: this checks that output, a different formula). The residual is
// the trapezoid rule's for the works over RK4's steps, O(h^2): it must fall by 4 (3 ... 5) from
// 1 ms to 0.5 ms steps (a modelling error would stay), and be below 1e-6 of the drive's work at
// 0.5 ms (measured at 1 ms, torque variant: 6.0e-8 rigid, 1.0e-6 modal; ratios 4.00, 4.00).
TEST(TelescopicTorque, EnergyBalancesTheDrivesPower) {
  for (const char* variant : {"torque", "acceleration"}) {
    for (const BoomForm form : {BoomForm::kRigid, BoomForm::kModal}) {
      double error[2] = {0.0, 0.0}, work = 0.0;
      for (const int halving : {0, 1}) {
        TelescopicParams p;
        p.slewing.damping = 2e4;
        p.load.air_damping = 40.0;
        p.integration.dt = 1e-3 / (1 << halving);
        const TelescopicCrane crane{p};
        const auto model = crane.Build(Options(form, variant));
        const DriveProblem problem = crane.DefaultProblem(*model);
        const std::vector<optim::DriveFunction> drives =
            problem.parameterisation.Build(problem.initial_decision);
        const auto system = model->MakeSystem();
        system->SetDrives(drives);
        Eigen::VectorXd x = model->InitialState();
        BalanceObserver observer(system.get(), static_cast<int>(model->Outputs().size()),
                                 p.slewing.damping);
        rfe::Rk4Integrator rk4;
        rk4.SetStep(p.integration.dt);
        const rfe::IntegrationSummary s = rk4.Integrate(*system, 0.0, p.motion.T, x, &observer);
        ASSERT_EQ(s.termination, rfe::IntegrationTermination::kSuccess) << s.message;
        error[halving] = observer.energy_error_;
        work = observer.drive_work_;
      }
      std::cout << "[ measured ] " << variant << ", " << ToString(form) << ": largest |E - E0 - W| "
                << error[0] << " J at 1 ms, " << error[1] << " J at 0.5 ms, drive's work " << work
                << " J\n";
      EXPECT_GT(work, 1e3);
      EXPECT_GT(error[0] / error[1], 3.0);
      EXPECT_LT(error[0] / error[1], 5.0);
      EXPECT_LT(error[1], 1e-6 * work);
    }
  }
}

// The acceleration variant's slewing_torque output (the torque its prescribed slew needs) as the
// torque variant's drive, piecewise linear through samples every 1 ms, must reproduce the slew:
// psi(T) to 1e-6 rad, psi'(T) to 1e-6 rad/s and the residual sway to 1e-4 m (measured: rigid
// 1.6e-9 rad, modal 2.0e-9 rad; the samples' interpolation error at the drive's kinks).
TEST(TelescopicTorque, AccelerationVariantsTorqueReplaysItsSlew) {
  const TelescopicCrane crane{TelescopicParams{}};
  for (const BoomForm form : {BoomForm::kRigid, BoomForm::kModal}) {
    const auto acceleration = crane.Build(Options(form, "acceleration"));
    const DriveProblem problem = crane.DefaultProblem(*acceleration);
    Trajectory trajectory(acceleration->Outputs());
    TrajectoryRecorder recorder(&trajectory);
    SimulationOptions options;
    options.output_dt = 1e-3;
    const SimulationResult a =
        Simulator(*acceleration, problem.criteria)
            .Run(problem.parameterisation.Build(problem.initial_decision), options, &recorder);
    ASSERT_TRUE(a.ok) << a.integration.message;
    std::vector<double> t, m;
    for (int row = 0; row < trajectory.rows(); ++row) {
      if (trajectory.time(row) > crane.Params().motion.T + 1e-9) break;
      t.push_back(trajectory.time(row));
      m.push_back(trajectory.value(row, kSlewTorque));
    }
    optim::DriveFunction replay;
    replay.SetPiecewiseLinear(Eigen::Map<const Eigen::VectorXd>(t.data(), std::ssize(t)),
                              Eigen::Map<const Eigen::VectorXd>(m.data(), std::ssize(m)));
    const auto torque = crane.Build(Options(form));
    const SimulationResult r =
        Simulator(*torque, crane.DefaultCriteria("torque")).Run({&replay, 1}, SimulationOptions());
    ASSERT_TRUE(r.ok) << r.integration.message;
    std::cout << "[ measured ] " << ToString(form) << ": psi(T) " << Metric(r, "final_angle")
              << " (acceleration variant " << Metric(a, "final_angle") << "), psi'(T) "
              << Metric(r, "final_rate") << ", Omega " << r.objective << " (" << a.objective
              << ")\n";
    EXPECT_NEAR(Metric(r, "final_angle"), Metric(a, "final_angle"), 1e-6);
    EXPECT_NEAR(Metric(r, "final_rate"), 0.0, 1e-6);
    EXPECT_NEAR(r.objective, a.objective, 1e-4);
    EXPECT_NEAR(Metric(r, "max_torque"), Metric(a, "max_torque"), 1e-6 * Metric(a, "max_torque"));
  }
}

}  // namespace
}  // namespace rfekit::crane::telescopic
