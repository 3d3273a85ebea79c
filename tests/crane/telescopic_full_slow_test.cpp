// Whole slews of the telescopic crane's full RFE form (docs/telescopic-crane.md, "The full RFE
// form"), each a CVODE run of tens of seconds: the rigid form as the limit of a very stiff boom,
// the energy balance of the whole crane, and the default 27 s run whose wall time the docs quote.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crane/simulator.h"
#include "crane/telescopic/telescopic_crane.h"
#include "crane/telescopic/telescopic_model.h"
#include "crane/trajectory.h"
#include "rfe/cvode_integrator.h"
#include "rfe/integrator.h"
#include "optim/drive_function.h"
#include "tests/crane/telescopic_test_util.h"

namespace rfekit::crane::telescopic {
namespace {

ModelOptions FormOptions(BoomForm form) {
  ModelOptions o;
  o.form = form;
  return o;
}

std::vector<optim::DriveFunction> NaiveDrives(const TelescopicCrane& crane) {
  const auto model = crane.Build(FormOptions(BoomForm::kRigid));
  const DriveProblem problem = crane.DefaultProblem(*model);
  return problem.parameterisation.Build(problem.initial_decision);
}

using testing::BalanceObserver;
using testing::Metric;

// With EI, EI_lateral and GJ x 1e4 the boom is rigid for the load (its deflection 1e-4 of the
// default's); the naive trapezoid's residual sway and rope force must be the rigid form's. 0.1 %
// is the brief's acceptance; what is left is the boom's residual elasticity and the two
// integrators (RK4 at 1 ms against CVODE at rtol 1e-6).
TEST(TelescopicFull, VeryStiffBoomGivesTheRigidFormsSwayAndRopeForce) {
  TelescopicParams p;
  for (rfe::BeamSection& s : p.boom.sections) {
    s.EI *= 1e4;
    *s.EI_lateral *= 1e4;
    *s.GJ *= 1e4;
  }
  const TelescopicCrane crane{p};
  const std::vector<optim::DriveFunction> drives = NaiveDrives(crane);
  const auto rigid = crane.Build(FormOptions(BoomForm::kRigid));
  const auto full = crane.Build(FormOptions(BoomForm::kFull));
  const SimulationResult r = Simulator(*rigid, crane.DefaultCriteria("")).Run(drives, {});
  const auto start = std::chrono::steady_clock::now();
  const SimulationResult f = Simulator(*full, crane.DefaultCriteria("")).Run(drives, {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r.ok && f.ok) << f.integration.message;
  EXPECT_NEAR(f.objective, r.objective, 1e-3 * r.objective);
  EXPECT_NEAR(Metric(f, "max_rope_force"), Metric(r, "max_rope_force"),
              1e-3 * Metric(r, "max_rope_force"));
  std::cout << "[ measured ] stiff boom: Omega rigid " << r.objective << " m, full " << f.objective
            << " m (" << (f.objective - r.objective) / r.objective << "), max S rigid "
            << Metric(r, "max_rope_force") << " N, full " << Metric(f, "max_rope_force")
            << " N; full run " << seconds << " s, " << f.steps << " steps\n";
}

// The whole crane without a slew (psi'' = 0: the foot is clamped and puts no power in), the load
// started 0.5 m along the boom's plan and 1 m sideways off its rest: the total energy (kinetic and
// gravity of chain and load, rope and boom strain) is constant without damping, and falls by
// exactly the dissipated work (the boom's sdes, the rope's and the air's damping) with it, over
// 1 s. Undamped, the bound is 1e-6 of the largest kinetic energy: CVODE at rtol 1e-8 (measured
// 8e-8). Damped, 1e-4 of the dissipated work: the trapezoid rule for the work over steps of up
// to 1 ms, O(h^2) on the quickly decaying sde transients (measured 2.5e-5).
TEST(TelescopicFull, WholeCraneEnergyIsConservedOrDissipatedWithoutASlew) {
  constexpr double kUndamped = 1e-6, kDamped = 1e-4;
  for (const bool damped : {false, true}) {
    TelescopicParams p;
    p.boom.damping_ratio = damped ? 0.02 : 0.0;
    p.rope.damping_time = damped ? 0.01 : 0.0;
    p.load.air_damping = damped ? 50.0 : 0.0;
    const TelescopicModel model(p, FormOptions(BoomForm::kFull));
    const auto system = model.MakeSystem();
    system->SetDrives({});
    Eigen::VectorXd x = model.InitialState();
    const int nphi = model.Dof() - 3;
    x[nphi + 0] += 0.5;  // m
    x[nphi + 1] += 1.0;  // m (the rope stays taut: the load moves on a sphere about the tip)
    rfe::CvodeOptions o;
    o.rtol = 1e-8;
    o.atol = 1e-9;
    o.max_step = 1e-3;
    o.linear_solver = rfe::CvodeLinearSolver::kKrylov;  // the chain's O(n) Newton block
    rfe::CvodeIntegrator cvode(o);
    BalanceObserver observer(system.get(), static_cast<int>(model.Outputs().size()), 0.0);
    const rfe::IntegrationSummary summary = cvode.Integrate(*system, 0.0, 1.0, x, &observer);
    ASSERT_EQ(summary.termination, rfe::IntegrationTermination::kSuccess) << summary.message;
    EXPECT_EQ(observer.drive_work_, 0.0);
    EXPECT_LT(observer.energy_error_, damped ? kDamped * observer.dissipated_work_
                                             : kUndamped * observer.largest_kinetic_);
    if (damped) {
      EXPECT_GT(observer.dissipated_work_, 1e-2 * observer.largest_kinetic_);
    } else {
      EXPECT_EQ(observer.dissipated_work_, 0.0);
    }
    std::cout << "[ measured ] " << (damped ? "damped" : "undamped")
              << ": largest |E + W - E0| = " << observer.energy_error_
              << " J, largest kinetic energy " << observer.largest_kinetic_ << " J, dissipated "
              << observer.dissipated_work_ << " J, " << summary.steps << " steps\n";
  }
}

// The full form's slew (4 s of the naive drive, every damping on but the air's) in both variants:
// the torque variant's psi'' from the chain on the free turntable, the acceleration variant's
// slewing_torque from two free-turntable passes. Energy and L_z balance the drive. CVODE at rtol
// 1e-8 with steps of at most 1 ms: 1e-5 of the drive's work and of the largest |L_z| (measured:
// torque 1.5e-7 and 4.5e-9, acceleration 7.5e-8 and 1.4e-7).
TEST(TelescopicFull, SlewBalancesTheDrivesEnergyAndAngularMomentumInBothVariants) {
  TelescopicParams p;
  p.slewing.damping = 2e4;
  const TelescopicCrane crane{p};
  for (const char* variant : {"torque", "acceleration"}) {
    ModelOptions options = FormOptions(BoomForm::kFull);
    options.variant = variant;
    const auto model = crane.Build(options);
    const DriveProblem problem = crane.DefaultProblem(*model);
    const std::vector<optim::DriveFunction> drives =
        problem.parameterisation.Build(problem.initial_decision);
    const auto system = model->MakeSystem();
    system->SetDrives(drives);
    Eigen::VectorXd x = model->InitialState();
    rfe::CvodeOptions o;
    o.rtol = 1e-8;
    o.atol = 1e-9;
    o.max_step = 1e-3;
    o.linear_solver = rfe::CvodeLinearSolver::kKrylov;
    rfe::CvodeIntegrator cvode(o);
    BalanceObserver observer(system.get(), static_cast<int>(model->Outputs().size()),
                             p.slewing.damping);
    const rfe::IntegrationSummary summary = cvode.Integrate(*system, 0.0, 4.0, x, &observer);
    ASSERT_EQ(summary.termination, rfe::IntegrationTermination::kSuccess) << summary.message;
    std::cout << "[ measured ] " << variant << ": energy residual "
              << observer.energy_error_ / observer.drive_work_ << " of the drive's work "
              << observer.drive_work_ << " J, L_z residual "
              << observer.momentum_error_ / observer.largest_momentum_ << " of "
              << observer.largest_momentum_ << " N m s, " << summary.steps << " steps\n";
    EXPECT_GT(observer.drive_work_, 1e3);
    EXPECT_LT(observer.energy_error_, 1e-5 * observer.drive_work_);
    EXPECT_LT(observer.momentum_error_, 1e-5 * observer.largest_momentum_);
  }
}

// One 27 s run of the naive trapezoid on the default full form (n = 30, 186 states): its wall
// time is a number for docs/telescopic-crane.md, not an assertion; the run must succeed and stay
// near the rigid form's sway (the boom's elasticity changes it by a few per cent, measured), and
// the reduced model with m = 3 spatial modes must give the full form's residual sway within 2 %
// (issue 12's acceptance; the modal form is linear in the modes, the chain exact).
TEST(TelescopicFull, DefaultFullFormRunsTheNaiveTrapezoidAndModalThreeAgrees) {
  const TelescopicCrane crane{TelescopicParams{}};
  const std::vector<optim::DriveFunction> drives = NaiveDrives(crane);
  const auto rigid = crane.Build(FormOptions(BoomForm::kRigid));
  const auto full = crane.Build(FormOptions(BoomForm::kFull));
  const SimulationResult r = Simulator(*rigid, crane.DefaultCriteria("")).Run(drives, {});
  const auto start = std::chrono::steady_clock::now();
  Trajectory t(full->Outputs());
  TrajectoryRecorder recorder(&t);
  const SimulationResult f =
      Simulator(*full, crane.DefaultCriteria("")).Run(drives, {}, &recorder);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(f.ok) << f.integration.message;
  EXPECT_EQ(f.integrator, "cvode_bdf");
  ModelOptions modal;
  modal.form = BoomForm::kModal;
  modal.modes = 3;
  const SimulationResult m =
      Simulator(*crane.Build(modal), crane.DefaultCriteria("")).Run(drives, {});
  ASSERT_TRUE(m.ok) << m.integration.message;
  EXPECT_NEAR(m.objective / f.objective, 1.0, 0.02)
      << "modal-3 " << m.objective << " m, full " << f.objective << " m";
  std::cout << "[ measured ] modal-3 Omega " << m.objective
            << " m: " << (m.objective - f.objective) / f.objective << " of the full form's\n";
  EXPECT_TRUE(std::isfinite(f.objective));
  EXPECT_NEAR(f.objective, r.objective, 0.1 * r.objective);
  const int lateral = *t.channels().Find("tip_lateral_deflection");
  double largest_lateral = 0.0;
  for (int i = 0; i < t.rows(); ++i) {
    largest_lateral = std::max(largest_lateral, std::abs(t.value(i, lateral)));
  }
  EXPECT_GT(largest_lateral, 0.0);
  std::cout << "[ measured ] default full form: Omega " << f.objective << " m (rigid "
            << r.objective << " m, " << (f.objective - r.objective) / r.objective
            << "), max rope force " << Metric(f, "max_rope_force") << " N (rigid "
            << Metric(r, "max_rope_force") << "), largest |tip lateral| " << largest_lateral
            << " m; wall " << seconds << " s, " << f.steps << " steps ("
            << f.integration.rejected_steps << " rejected), " << f.rhs_evaluations
            << " rhs, " << f.integration.jacobian_evaluations << " Jacobians\n";
}

}  // namespace
}  // namespace rfekit::crane::telescopic
