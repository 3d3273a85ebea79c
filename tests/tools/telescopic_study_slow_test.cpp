// The telescopic crane's study (docs/telescopic-crane.md) on examples/telescopic.toml: the
// optimiser must cut the residual sway of the naive trapezoid to at most 10 % (the issue's
// acceptance; measured below 1e-5 m from 2.32 m), feasible, and the study must replay the
// rigid optimum on the full RFE form (the spatial chain): the replay must run and give a finite
// residual sway, still within 10 % of the naive one. The rigid optimum is not expected to stay
// optimal on the elastic boom; the relative difference and the replay's wall time are printed
// for docs/telescopic-crane.md.
#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "crane/telescopic/telescopic_crane.h"
#include "tools/io/model_file.h"
#include "tools/study/solve.h"

namespace rfekit {
namespace {

TEST(TelescopicStudy, DefaultStudyCutsTheResidualSway) {
  const io::LoadedModel file =
      io::LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/examples/telescopic.toml");
  ASSERT_EQ(file.crane->Kind(), "telescopic");
  // The example loads to exactly the kind's defaults.
  const auto& crane = dynamic_cast<const crane::telescopic::TelescopicCrane&>(*file.crane);
  EXPECT_DOUBLE_EQ(crane.Params().BoomLength(), 30.0);
  study::StudyOptions options;
  options.boom = crane::BoomForm::kRigid;
  options.threads = 2;
  study::StudySummary summary;
  study::Solve(options, study::Study{file.crane.get(), std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  const study::CaseResult& m = summary.main;
  EXPECT_EQ(summary.options.method, "slsqp");  // the kind's suggestion
  EXPECT_NEAR(m.initial.result.objective, 2.31964, 5e-6);
  EXPECT_LE(m.optimal.result.objective, 0.10 * m.initial.result.objective);
  EXPECT_TRUE(m.optimal.result.feasible);
  // The replay on the full RFE form ran. The rigid optimum (a few micrometres of sway) does not
  // stay one on the elastic boom (measured 0.059 m there), so the study's agreement check fails
  // and says so — the two-model approach doing its job — while the full model's sway is still
  // within the 10 % of the naive trapezoid's.
  ASSERT_EQ(summary.failed_checks.size(), 1u);
  EXPECT_EQ(summary.failed_checks[0].check, "verification_agreement");
  EXPECT_EQ(m.verification.name, "verification");
  EXPECT_TRUE(m.verification.result.ok) << m.verification.result.integration.message;
  EXPECT_TRUE(std::isfinite(m.verification.result.objective));
  EXPECT_LE(m.verification.result.objective, 0.10 * m.initial.result.objective);
  EXPECT_TRUE(m.verification.result.feasible);
  EXPECT_EQ(m.full_elements, 30);
  std::cout << "[ measured ] rigid optimum " << m.optimal.result.objective
            << " m, replayed on the full form " << m.verification.result.objective
            << " m (relative difference " << m.relative_difference << "), replay "
            << m.verify_seconds << " s, whole case " << m.wall_seconds << " s\n";
  // The end conditions hold exactly on the optimum.
  EXPECT_NEAR(m.optimal.result.MetricOr("final_angle"), crane.Params().slewing.target, 1e-10);
  EXPECT_NEAR(m.optimal.result.MetricOr("final_rate"), 0.0, 1e-12);
}

}  // namespace
}  // namespace rfekit
