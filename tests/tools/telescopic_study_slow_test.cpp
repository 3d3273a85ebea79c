// The telescopic crane's study (docs/telescopic-crane.md) on examples/telescopic.toml: the
// optimiser must cut the residual sway of the naive trapezoid to at most 10 % (the issue's
// acceptance; measured below 1e-5 m from 2.32 m), feasible, and the study must say that the
// optimum was not replayed on a full model (the kind has only the rigid form so far) instead of
// reporting a verification.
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
  EXPECT_TRUE(summary.failed_checks.empty());
  // No full model: no replay, and the result says why.
  EXPECT_TRUE(m.verification.name.empty());
  EXPECT_NE(m.verification_skipped.find("no full RFE model"), std::string::npos)
      << m.verification_skipped;
  // The end conditions hold exactly on the optimum.
  EXPECT_NEAR(m.optimal.result.MetricOr("final_angle"), crane.Params().slewing.target, 1e-10);
  EXPECT_NEAR(m.optimal.result.MetricOr("final_rate"), 0.0, 1e-12);
}

}  // namespace
}  // namespace rfekit
