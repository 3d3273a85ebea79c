// The telescopic crane's modal form (docs/telescopic-crane.md, "The modal form") against
// references it did not produce: the full chain's nonlinear static deflection, the rigid form as
// the limit of a very stiff boom, and the energy of the whole crane (boom modes, load, rope)
// conserved once the slew has stopped. The comparison of m = 3 with the full form over the
// default slew is in telescopic_full_slow_test.cpp (the full run takes a minute).
#include <algorithm>
#include <cstdint>
#include <cmath>
#include <iostream>
#include <string>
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

namespace rfekit::crane::telescopic {
namespace {

ModelOptions Modal(int m, int elements = 0) {
  ModelOptions o;
  o.form = BoomForm::kModal;
  o.modes = m;
  o.elements = elements;
  return o;
}

std::vector<optim::DriveFunction> NaiveDrives(const TelescopicCrane& crane) {
  ModelOptions rigid;
  rigid.form = BoomForm::kRigid;
  const auto model = crane.Build(rigid);
  const DriveProblem problem = crane.DefaultProblem(*model);
  return problem.parameterisation.Build(problem.initial_decision);
}

TEST(TelescopicModal, BuildsTheModalFormWithItsStateAndModes) {
  const TelescopicCrane crane{TelescopicParams{}};
  EXPECT_TRUE(crane.HasForm(BoomForm::kModal));
  const auto model = crane.Build(Modal(3));
  EXPECT_EQ(model->Name(), "modal-3");
  EXPECT_EQ(model->Dof(), 6);
  EXPECT_EQ(model->StateSize(), 12);
  EXPECT_EQ(model->StateName(0), "p_1");
  EXPECT_EQ(model->StateName(3), "x_N");
  EXPECT_EQ(model->StateName(6), "p_1_dot");
  EXPECT_EQ(model->StateName(11), "z_N_dot");
  const auto& m = dynamic_cast<const TelescopicModel&>(*model);
  ASSERT_TRUE(m.IsModal());
  // The lowest three: lateral, luffing, lateral (docs/telescopic-crane.md: 10.97, 13.44, 51.6 rad/s
  // on the 4-section boom at n = 30).
  const auto& modes = m.Modal()->modes;
  EXPECT_EQ(modes.plane[0], rfe::SpatialAxis::kLateral);
  EXPECT_EQ(modes.plane[1], rfe::SpatialAxis::kLuffing);
  EXPECT_NEAR(modes.omega[0], 10.97, 0.01);
  EXPECT_NEAR(modes.omega[1], 13.44, 0.01);
  EXPECT_GE(m.HighestFrequency(), modes.omega[2]);
  EXPECT_THROW(crane.Build(Modal(91)), std::invalid_argument);  // 3 per sde, n = 30
  // At rest: the load hangs still below the tip; nothing accelerates.
  const auto system = model->MakeSystem();
  system->SetDrives({});
  Eigen::VectorXd xdot(12);
  ASSERT_TRUE(system->Derivative(0.0, m.InitialState(), xdot));
  EXPECT_LT(xdot.cwiseAbs().maxCoeff(), 1e-9);
}

// The modal statics (linear, all 90 modes) against the full chain's Newton solution of its
// nonlinear statics: they differ by what the linear equations leave out, second order in the sde
// rotations (~1e-3 rad): measured 1.4e-5 of the sag, bound 1e-4. With m = 3 the first luffing
// mode carries the sag within 2 % (measured 0.9 %).
TEST(TelescopicModal, StaticSagMatchesTheFullChain) {
  const TelescopicCrane crane{TelescopicParams{}};
  ModelOptions full;
  full.form = BoomForm::kFull;
  const auto full_model = crane.Build(full);
  const auto& f = dynamic_cast<const TelescopicModel&>(*full_model);
  const Eigen::Vector3d sag_full = f.TipAtRest() - TipAtZero(f.Params());
  for (const int m : {90, 3}) {
    const auto model = crane.Build(Modal(m));
    const auto& modal = dynamic_cast<const TelescopicModel&>(*model);
    const Eigen::Vector3d sag = modal.TipAtRest() - TipAtZero(modal.Params());
    const double error = (sag - sag_full).norm() / sag_full.norm();
    std::cout << "[ measured ] m = " << m << ": sag " << sag.transpose() << " m, full "
              << sag_full.transpose() << " m, relative difference " << error << "\n";
    EXPECT_LT(error, m == 90 ? 1e-4 : 2e-2);
    EXPECT_NEAR(sag.y(), 0.0, 1e-12);
  }
}

// With EI, EI_lateral and GJ x 1e4 the boom is rigid for the load; the naive trapezoid's residual
// sway must be the rigid form's: 1e-3 (what remains is the boom's residual elasticity, ~1e-4 of
// the default deflection, and the same RK4 on both).
TEST(TelescopicModal, VeryStiffBoomGivesTheRigidFormsSway) {
  TelescopicParams p;
  for (rfe::BeamSection& s : p.boom.sections) {
    s.EI *= 1e4;
    s.EI_lateral = *s.EI_lateral * 1e4;
    s.GJ = *s.GJ * 1e4;
  }
  p.integration.dt = 1e-4;  // the stiff boom's modes at 1100 .. 5200 rad/s
  const TelescopicCrane crane{p};
  const std::vector<optim::DriveFunction> drives = NaiveDrives(crane);
  ModelOptions rigid;
  rigid.form = BoomForm::kRigid;
  const SimulationResult r =
      Simulator(*crane.Build(rigid), crane.DefaultCriteria("")).Run(drives, {});
  const SimulationResult m =
      Simulator(*crane.Build(Modal(3)), crane.DefaultCriteria("")).Run(drives, {});
  ASSERT_TRUE(r.ok && m.ok) << m.integration.message;
  EXPECT_NEAR(m.objective / r.objective, 1.0, 1e-3)
      << "modal " << m.objective << " m, rigid " << r.objective << " m";
}

// After T the turntable stands (psi' = psi'' = 0), so without damping the whole crane's energy
// (the modes' kinetic and strain energy, gravity of boom and load, the rope) stays constant: RK4
// at 1 ms conserves it to ~1e-7 of the residual energy (measured, printed); bound 1e-5. The
// slew before T puts ~6 kJ into the load and the boom.
// Records the largest |E - E(T)| of the whole crane after T.
class EnergyAfter final : public rfe::IntegrationObserver {
 public:
  EnergyAfter(System* system, double T) : system_(system), T_(T), e_(kEnergyCount) {}
  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t /*step*/,
              const rfe::DenseOutput* /*dense*/) override {
    if (t < T_ - 1e-9) return true;
    system_->Energies(t, x, e_);
    if (std::isnan(e0_)) e0_ = e_.sum();
    largest_ = std::max(largest_, std::abs(e_.sum() - e0_));
    return true;
  }
  double largest_ = 0.0;

 private:
  System* system_;
  double T_;
  Eigen::VectorXd e_;
  double e0_ = std::nan("");
};

// For m = 6 (the largest mode count on fixed-size types, crane::WithFixedModes) and m = 8 (the
// run-time-size instance of the same system).
TEST(TelescopicModal, WholeCraneEnergyIsConservedAfterTheSlew) {
  TelescopicParams p;
  p.boom.damping_ratio = 0.0;
  p.rope.damping_time = 0.0;
  const TelescopicCrane crane{p};
  const std::vector<optim::DriveFunction> drives = NaiveDrives(crane);
  for (const int modes : {6, 8}) {
    SCOPED_TRACE("m = " + std::to_string(modes));
    const auto model = crane.Build(Modal(modes));
    const SimulationResult r = Simulator(*model, crane.DefaultCriteria("")).Run(drives, {});
    ASSERT_TRUE(r.ok) << r.integration.message;
    const auto system = model->MakeSystem();
    system->SetDrives(drives);
    Eigen::VectorXd x = model->InitialState();
    rfe::Rk4Options o;
    o.step = p.integration.dt;
    rfe::Rk4Integrator rk4(o);
    EnergyAfter observer(system.get(), p.motion.T);
    const double t_end = p.motion.T + p.motion.observation;
    ASSERT_EQ(rk4.Integrate(*system, 0.0, t_end, x, &observer).termination,
              rfe::IntegrationTermination::kSuccess);
    double residual = 0.0;
    for (const MetricValue& m : r.metrics) {
      if (m.name == "residual_energy") residual = m.value;
    }
    std::cout << "[ measured ] m = " << modes << ": largest |E - E(T)| after T "
              << observer.largest_ << " J; residual energy of the load " << residual << " J\n";
    EXPECT_GT(residual, 1e3);
    EXPECT_LT(observer.largest_, 1e-5 * residual);
  }
}

}  // namespace
}  // namespace rfekit::crane::telescopic
