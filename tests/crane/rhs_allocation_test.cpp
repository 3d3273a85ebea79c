// No heap allocation in a crane's hot paths, for every boom form: the right-hand side, the
// outputs and the energies of crane::System, and a whole crane::Simulator run that reuses its
// result (the criteria evaluated at every step included). Counted by interposing malloc (glibc:
// the executable's definition takes precedence over libc's for every library, Eigen's
// aligned_malloc and operator new included). Skipped under sanitizers, which interpose malloc
// themselves.

#include <atomic>
#include <algorithm>
#include <cstddef>

#include <gtest/gtest.h>

#include "crane/boom.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/telescopic/telescopic_crane.h"
#include "crane/simulator.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define RFEKIT_NO_MALLOC_HOOK 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(__GLIBC__)
#define RFEKIT_NO_MALLOC_HOOK 1
#endif

#ifndef RFEKIT_NO_MALLOC_HOOK
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return __libc_malloc(size);
}
#endif

namespace rfekit::crane {
namespace {

template <typename F>
long Allocations(F&& f) {
#ifdef RFEKIT_NO_MALLOC_HOOK
  f();
  return 0;
#else
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
#endif
}

struct Form {
  const char* name;
  ModelOptions options;
};

class CraneAllocation : public ::testing::TestWithParam<Form> {};

TEST_P(CraneAllocation, RightHandSideOutputsEnergiesAndRunsAllocateNothing) {
#ifdef RFEKIT_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc is interposed by the sanitizer";
#endif
  const onshore::OnshoreCrane crane{onshore::OnshoreCraneParams()};
  const auto model = crane.Build(GetParam().options);
  const DriveProblem problem = crane.Problem(*model);
  const std::vector<optim::DriveFunction> drives =
      problem.parameterisation.Build(problem.initial_decision);
  auto system = model->MakeSystem();
  system->SetDrives(drives);
  const Eigen::VectorXd x = model->RepresentativeState();
  Eigen::VectorXd xdot(x.size()), y(model->Outputs().size()), e(model->Energies().size());
  EXPECT_EQ(Allocations([&] {
              for (int k = 0; k < 100; ++k) {
                system->Derivative(1.0 + 1e-3 * k, x, xdot);
                system->Outputs(1.0, x, y);
                system->Energies(1.0, x, e);
              }
            }),
            0);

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
#ifdef RFEKIT_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc is interposed by the sanitizer";
#endif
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
#ifdef RFEKIT_NO_MALLOC_HOOK
  GTEST_SKIP() << "malloc is interposed by the sanitizer";
#endif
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
      auto system = model->MakeSystem();
      system->SetDrives(drives);
      const Eigen::VectorXd x = model->RepresentativeState();
      Eigen::VectorXd xdot(x.size()), y(model->Outputs().size()), e(model->Energies().size());
      EXPECT_EQ(Allocations([&] {
                  for (int k = 0; k < 100; ++k) {
                    system->Derivative(1.0 + 1e-3 * k, x, xdot);
                    system->Outputs(1.0, x, y);
                    system->Energies(1.0, x, e);
                  }
                }),
                0);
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
