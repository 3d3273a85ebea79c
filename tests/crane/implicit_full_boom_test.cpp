// The O(n) implicit integration of the full RFE boom (docs/rfe-model.md sec. 11: CVODE BDF with
// GMRES and the boom's articulated-body Newton block as the preconditioner) against the dense
// reference (CVODE BDF with the dense difference-quotient Jacobian and LU) on the onshore crane's
// lift, the A-frame's lowering and the telescopic crane's slew (its spatial chain, sec. 16). Both
// integrate the same equations at the same tolerances; they differ by how each Newton system is
// solved (exactly, or by GMRES to CVODE's linear tolerance 0.05 of the nonlinear one), so their
// trajectories agree to the integration error.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crane/aframe/aframe_crane.h"
#include "crane/aframe/aframe_model.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/onshore/onshore_model.h"
#include "crane/simulator.h"
#include "crane/telescopic/telescopic_crane.h"
#include "crane/telescopic/telescopic_params.h"
#include "crane/trajectory.h"
#include "crane_test_util.h"

namespace rfekit::crane {
namespace {

using onshore::OnshoreCraneParams;
using onshore::OnshoreModel;

// Both runs at the simulator's rtol = 1e-6. A BDF run's global error is a modest multiple of
// rtol per unit of the solution's scale (the local errors accumulate over ~5000 steps and pass
// the rope's lift-off and the load's landing, where they are amplified); two runs whose Newton
// solves differ to CVODE's linear tolerance take different step sequences and differ by about
// that error. 200 rtol (2e-4 relative) bounds it with margin; a wrong Newton block (a sign, a
// missing gamma) does not show as a small difference but as a failed or much costlier run, and
// a wrong right-hand side is not what is tested here (both share it). Measured: Omega within
// 8e-7..6.3e-6 relative, the positions within 1.3e-6, the rope force within 1.3e-5 and the
// tip deflection (a small quantity: relative to its own largest value) within 2.5e-5.
constexpr double kRtol = 1e-6;
constexpr double kAgreement = 200.0 * kRtol;

struct Run {
  SimulationResult result;
  Trajectory trajectory;
};

Run Simulate(const CraneModel& model, const Criteria& criteria,
             std::span<const optim::DriveFunction> drives, CvodeSolverKind solver) {
  SimulationOptions o;
  o.integrator = IntegratorKind::kCvode;
  o.rtol = kRtol;
  o.cvode_solver = solver;
  Run run{{}, Trajectory(model.Outputs())};
  TrajectoryRecorder recorder(&run.trajectory);
  Simulator sim(model, criteria);
  run.result = sim.Run(drives, o, &recorder);
  return run;
}

// Largest difference of a channel over the output grid, relative to the channel's range.
double ChannelDifference(const Run& a, const Run& b, const std::string& name) {
  const std::vector<double> ya = a.trajectory.Column(name), yb = b.trajectory.Column(name);
  EXPECT_EQ(ya.size(), yb.size()) << name;
  double diff = 0.0, scale = 0.0;
  for (size_t i = 0; i < std::min(ya.size(), yb.size()); ++i) {
    diff = std::max(diff, std::abs(ya[i] - yb[i]));
    scale = std::max(scale, std::abs(yb[i]));
  }
  return scale > 0.0 ? diff / scale : diff;
}

// The two runs of `model` on its kind's initial drive, the default (Krylov) and the dense one.
void CheckAgainstDense(const CraneDefinition& crane, const CraneModel& model,
                       const std::vector<const char*>& channels) {
  const DriveProblem problem = crane.Problem(model);
  const std::vector<optim::DriveFunction> drives =
      problem.parameterisation.Build(problem.initial_decision);
  const Run dense = Simulate(model, problem.criteria, drives, CvodeSolverKind::kDense);
  const Run krylov = Simulate(model, problem.criteria, drives, CvodeSolverKind::kDefault);
  ASSERT_TRUE(dense.result.ok) << dense.result.BriefReport();
  ASSERT_TRUE(krylov.result.ok) << krylov.result.BriefReport();
  // The default for the full boom is the Krylov solver: it reports GMRES iterations.
  EXPECT_GT(krylov.result.integration.linear_iterations, 0);
  EXPECT_EQ(dense.result.integration.linear_iterations, 0);
  EXPECT_NEAR(krylov.result.objective, dense.result.objective,
              kAgreement * std::abs(dense.result.objective))
      << model.Name();
  for (const char* channel : channels) {
    EXPECT_LT(ChannelDifference(krylov, dense, channel), kAgreement)
        << channel << ", " << model.Name();
  }
}

void CheckOnshore(int elements) {
  const OnshoreCraneParams p;
  const onshore::OnshoreCrane crane(p);
  const OnshoreModel model(p, testing::Full(elements));
  CheckAgainstDense(crane, model, {"y_N", "x_N", "phi", "rope_force", "y_T", "tip_deflection"});
}

TEST(ImplicitFullBoom, OnshoreLiftEqualsTheDenseReferenceAt20Elements) { CheckOnshore(20); }
TEST(ImplicitFullBoom, OnshoreLiftEqualsTheDenseReferenceAt50Elements) { CheckOnshore(50); }

// The A-frame: the frame angle prescribed, the boom's block solved with joint 0 held.
TEST(ImplicitFullBoom, AFrameLoweringEqualsTheDenseReference) {
  const aframe::AFrameCrane crane{aframe::AFrameParams()};
  const auto model = crane.Build(testing::Full(20));
  CheckAgainstDense(crane, *model, {"z_N", "displacement", "x_S", "rope_force", "tip_deflection"});
}

// The telescopic crane's spatial chain (docs/rfe-model.md sec. 16): three angles per sde, the
// foot slewing, the Newton block by the spatial armature recursion. n = 10 keeps the dense
// reference (30 angles) quick.
TEST(ImplicitFullBoom, TelescopicSlewEqualsTheDenseReference) {
  const telescopic::TelescopicCrane crane{telescopic::TelescopicParams()};
  const auto model = crane.Build(testing::Full(10));
  CheckAgainstDense(crane, *model,
                    {"x_N", "y_N", "z_N", "sway", "rope_force", "x_T", "tip_lateral_deflection"});
}

}  // namespace
}  // namespace rfekit::crane
