// No heap allocation in a crane's hot paths, for every boom form: the right-hand side, the
// outputs and the energies of crane::System, and a whole crane::Simulator run that reuses its
// result (the criteria evaluated at every step included). Counted by interposing malloc
// (tests/support/allocation_counter.h; skipped under sanitizers).

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crane/boom.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/simulator.h"
#include "crane/telescopic/telescopic_crane.h"
#include "tests/support/allocation_counter.h"

namespace rfekit::crane {
namespace {

using ::rfekit::testing::Allocations;

// The allocations of 100 calls each of the right-hand side, the outputs and the energies of
// `model`'s system at its representative state (the system built and sized before counting).
long SystemCallAllocations(const CraneModel& model,
                           const std::vector<optim::DriveFunction>& drives) {
  auto system = model.MakeSystem();
  system->SetDrives(drives);
  const Eigen::VectorXd x = model.RepresentativeState();
  Eigen::VectorXd xdot(x.size()), y(model.Outputs().size()), e(model.Energies().size());
  return Allocations([&] {
    for (int k = 0; k < 100; ++k) {
      system->Derivative(1.0 + 1e-3 * k, x, xdot);
      system->Outputs(1.0, x, y);
      system->Energies(1.0, x, e);
    }
  });
}

struct Form {
  const char* name;
  ModelOptions options;
};

class CraneAllocation : public ::testing::TestWithParam<Form> {};

TEST_P(CraneAllocation, RightHandSideOutputsEnergiesAndRunsAllocateNothing) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const onshore::OnshoreCrane crane{onshore::OnshoreCraneParams()};
  const auto model = crane.Build(GetParam().options);
  const DriveProblem problem = crane.Problem(*model);
  const std::vector<optim::DriveFunction> drives =
      problem.parameterisation.Build(problem.initial_decision);
  EXPECT_EQ(SystemCallAllocations(*model, drives), 0);

  // A whole run, reusing the simulator and its result: the second run allocates nothing (the
  // first sizes the workspaces, the result's vectors and their strings). RK4 on every form, so
  // that the full form's run is the same kind of loop, at a step inside its stability limit
  // h rho <= 2.78, rho ~ max(omega_max, beta omega_max^2): the stiffness-proportional sde damping
  // (beta) gives the highest modes real eigenvalues -beta omega^2, and the pinned foot raises the
  // clamped frequencies (a factor of 4 of margin for both); 0.2 s keeps the runs short.
  Simulator simulator(*model, problem.criteria);
  SimulationOptions options;
  options.integrator = IntegratorKind::kRk4;
  options.t_end = 0.2;
  const double omega = model->HighestFrequency();
  const double rho = std::max(omega, model->BoomData()->rfe.DampingBeta() * omega * omega);
  options.dt = std::min(model->DefaultStep(), 0.5 / rho);
  SimulationResult result;
  simulator.Run(drives, options, nullptr, &result);
  ASSERT_TRUE(result.ok) << result.BriefReport();
  EXPECT_EQ(Allocations([&] { simulator.Run(drives, options, nullptr, &result); }), 0);
  EXPECT_TRUE(result.ok);
}

// The full boom with the modal damping model (rfe/damping_model.h): its non-diagonal damping
// torques (ApplyMass and the low-rank product) in the right-hand side allocate nothing either.
TEST(CraneAllocation, FullBoomWithModalDampingAllocatesNothing) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  onshore::OnshoreCraneParams params;
  params.boom.damping_ratio.reset();
  params.boom.damping_model = rfe::DampingModel::kModal;
  params.boom.modal_damping_ratios = {0.02, 0.02, 0.02};
  params.boom.higher_mode_damping_ratio = 0.05;
  const onshore::OnshoreCrane crane{params};
  const auto model = crane.Build({BoomForm::kFull, 0, 0, ""});
  ASSERT_TRUE(model->BoomData()->rfe.Damping().HasNonDiagonalPart());
  const DriveProblem problem = crane.Problem(*model);
  const std::vector<optim::DriveFunction> drives =
      problem.parameterisation.Build(problem.initial_decision);
  auto system = model->MakeSystem();
  system->SetDrives(drives);
  const Eigen::VectorXd x = model->RepresentativeState();
  Eigen::VectorXd xdot(x.size());
  EXPECT_EQ(Allocations([&] {
              for (int k = 0; k < 100; ++k) system->Derivative(1.0 + 1e-3 * k, x, xdot);
            }),
            0);
  EXPECT_TRUE(xdot.allFinite());
}

// The telescopic crane (every form and variant it has): the right-hand side, outputs, energies
// and a second whole run allocate nothing (the torque variant's full form: the free turntable's
// pass and the two passes of the acceleration variant's torque output included).
TEST(CraneAllocation, TelescopicCraneAllocatesNothing) {
  RFEKIT_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const telescopic::TelescopicCrane crane{telescopic::TelescopicParams()};
  for (const std::string& variant : crane.Variants()) {
    for (const BoomForm form : crane.Forms()) {
      SCOPED_TRACE(std::string(ToString(form)) + ", " + variant);
      ModelOptions o;
      o.form = form;
      o.variant = variant;
      const auto model = crane.Build(o);
      const DriveProblem problem = crane.Problem(*model);
      const std::vector<optim::DriveFunction> drives =
          problem.parameterisation.Build(problem.initial_decision);
      EXPECT_EQ(SystemCallAllocations(*model, drives), 0);
      if (form != BoomForm::kRigid) continue;  // CVODE's own setup allocates per run
      Simulator simulator(*model, problem.criteria);
      SimulationOptions options;
      options.t_end = 1.0;
      SimulationResult result;
      simulator.Run(drives, options, nullptr, &result);
      ASSERT_TRUE(result.ok) << result.BriefReport();
      EXPECT_EQ(Allocations([&] { simulator.Run(drives, options, nullptr, &result); }), 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryForm, CraneAllocation,
    ::testing::Values(Form{"rigid", {BoomForm::kRigid, 0, 0, ""}},
                      Form{"modal3", {BoomForm::kModal, 3, 0, ""}},
                      Form{"modal8", {BoomForm::kModal, 8, 0, ""}},  // dynamic-size Eigen
                      Form{"full", {BoomForm::kFull, 0, 0, ""}},
                      Form{"acceleration", {BoomForm::kModal, 3, 0, "acceleration"}}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace rfekit::crane
