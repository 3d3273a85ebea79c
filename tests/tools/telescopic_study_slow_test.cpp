// The telescopic crane's study (docs/telescopic-crane.md) on examples/telescopic.toml: on the
// default form (m = 3 spatial modes) the optimiser must cut the residual sway of the naive
// trapezoid to at most 10 % (the acceptance; measured 5e-4 m from 2.40 m), feasible, and
// the replay on the full RFE form (the spatial chain) must confirm it: feasible, within 10 % of
// the naive sway, and within 5 % by the agreement check (the difference against the reduction,
// tools/study/checks.h). An optimum on the rigid boom (a few micrometres of sway) is 0.059 m on
// the elastic boom: the check at a tolerance of 1 % must catch that.
#include <cmath>
#include <fstream>
#include <iterator>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "crane/telescopic/telescopic_crane.h"
#include "tools/io/model_file.h"
#include "tools/study/solve.h"

namespace rfekit {
namespace {

TEST(TelescopicStudy, DefaultStudyCutsTheResidualSwayAndTheFullModelConfirmsIt) {
  const io::LoadedModel file =
      io::LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/examples/telescopic.toml");
  ASSERT_EQ(file.crane->Kind(), "telescopic");
  // The example loads to exactly the kind's defaults.
  const auto& crane = dynamic_cast<const crane::telescopic::TelescopicCrane&>(*file.crane);
  EXPECT_DOUBLE_EQ(crane.Params().BoomLength(), 30.0);
  study::StudyOptions options;  // the default form: modal, m = 3
  options.threads = 2;
  options.optimise_rigid_too = false;
  study::StudySummary summary;
  study::Solve(options, study::Study{file.crane.get(), std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  const study::CaseResult& m = summary.main;
  EXPECT_EQ(summary.options.method, "slsqp");  // the kind's suggestion
  EXPECT_EQ(m.optimal.model, "modal-3");
  EXPECT_NEAR(m.initial.result.objective, 2.3962, 1e-3);  // the rigid boom's 2.31964 + 3.3 %
  EXPECT_LE(m.optimal.result.objective, 0.10 * m.initial.result.objective);
  EXPECT_TRUE(m.optimal.result.feasible);
  EXPECT_EQ(m.verification.name, "verification");
  ASSERT_TRUE(m.verification.result.ok) << m.verification.result.integration.message;
  EXPECT_LE(m.verification.result.objective, 0.10 * m.initial.result.objective);
  EXPECT_TRUE(m.verification.result.feasible);
  EXPECT_EQ(m.full_elements, 30);
  EXPECT_LE(m.agreement, 0.05);
  EXPECT_TRUE(summary.failed_checks.empty()) << summary.failed_checks[0].message;
  std::cout << "[ measured ] modal-3 optimum " << m.optimal.result.objective
            << " m, replayed on the full form " << m.verification.result.objective
            << " m (relative difference " << m.relative_difference << ", agreement " << m.agreement
            << " of " << m.agreement_scale << " m), " << m.optimisation.total_evaluations
            << " evaluations, replay " << m.verify_seconds << " s, whole case " << m.wall_seconds
            << " s\n";
  // The end conditions hold exactly on the optimum.
  EXPECT_NEAR(m.optimal.result.MetricOr("final_angle"), crane.Params().slewing.target, 1e-10);
  EXPECT_NEAR(m.optimal.result.MetricOr("final_rate"), 0.0, 1e-12);
}

// The slewing-torque variant's study (docs/telescopic-crane.md, "The slewing torque variant"):
// from the naive torque trapezoid (which meets the end conditions on the rigid crane, not on the
// elastic one: infeasible there), the optimiser on m = 3 must reach a feasible drive with at most
// 10 % of the naive sway that the full form confirms — feasible (the end conditions within their
// tolerances there too, with the margins on the reduced model), the agreement check passed
// (measured: 4.70 m -> 0.00068 m on m = 3, 0.0018 m on full-30, 600 evaluations).
TEST(TelescopicStudy, TorqueVariantReachesTheTargetWithoutSwayOnTheFullModelToo) {
  const io::LoadedModel file =
      io::LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/examples/telescopic.toml");
  const auto& crane = dynamic_cast<const crane::telescopic::TelescopicCrane&>(*file.crane);
  study::StudyOptions options;
  options.variant = "torque";
  options.threads = 2;
  options.optimise_rigid_too = false;
  study::StudySummary summary;
  study::Solve(options, study::Study{file.crane.get(), std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  const study::CaseResult& m = summary.main;
  EXPECT_EQ(m.optimal.model, "modal-3");
  EXPECT_NEAR(m.initial.result.objective, 4.70, 0.01);
  EXPECT_FALSE(m.initial.result.feasible);
  EXPECT_LE(m.optimal.result.objective, 0.10 * m.initial.result.objective);
  EXPECT_TRUE(m.optimal.result.feasible);
  ASSERT_TRUE(m.verification.result.ok) << m.verification.result.integration.message;
  EXPECT_TRUE(m.verification.result.feasible);
  EXPECT_LE(m.verification.result.objective, 0.10 * m.initial.result.objective);
  EXPECT_LE(m.agreement, 0.05);
  EXPECT_TRUE(summary.failed_checks.empty()) << summary.failed_checks[0].message;
  const crane::telescopic::SlewingParams& s = crane.Params().slewing;
  EXPECT_NEAR(m.verification.result.MetricOr("final_angle"), s.target, s.angle_tolerance);
  EXPECT_LE(std::abs(m.verification.result.MetricOr("final_rate")), s.rate_tolerance);
  EXPECT_LE(m.verification.result.MetricOr("max_torque"), s.max_torque);
  std::cout << "[ measured ] torque variant: naive " << m.initial.result.objective
            << " m, optimum " << m.optimal.result.objective << " m on m = 3, replayed "
            << m.verification.result.objective << " m on full-30 (psi(T) - psi_T "
            << m.verification.result.MetricOr("final_angle") - s.target << " rad, psi'(T) "
            << m.verification.result.MetricOr("final_rate") << " rad/s), "
            << m.optimisation.total_evaluations << " evaluations, " << m.wall_seconds << " s\n";
}

TEST(TelescopicStudy, TheAgreementCheckCatchesTheRigidOptimumOnTheElasticBoom) {
  const io::LoadedModel file =
      io::LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/examples/telescopic.toml");
  study::StudyOptions options;
  options.boom = crane::BoomForm::kRigid;
  options.threads = 2;
  options.verify_tolerance = 0.01;
  study::StudySummary summary;
  study::Solve(options, study::Study{file.crane.get(), std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  const study::CaseResult& m = summary.main;
  EXPECT_NEAR(m.initial.result.objective, 2.31964, 5e-6);  // docs/telescopic-crane.md
  EXPECT_LE(m.optimal.result.objective, 1e-4);
  ASSERT_TRUE(m.verification.result.ok) << m.verification.result.integration.message;
  EXPECT_GT(m.verification.result.objective, 0.03);  // measured 0.059 m
  ASSERT_EQ(summary.failed_checks.size(), 1u);
  EXPECT_EQ(summary.failed_checks[0].check, "verification_agreement");
  std::cout << "[ measured ] rigid optimum " << m.optimal.result.objective
            << " m, replayed on the full form " << m.verification.result.objective
            << " m (agreement " << m.agreement << "): " << summary.failed_checks[0].message << "\n";
}

// The optional lateral tip-deflection limit of examples/telescopic.toml, switched on: the
// default optimum swings the tip 6.4 cm sideways (measured); with |tip lateral| <= 6 cm (and the
// 2 mm margin) the optimum on m = 3 must keep to it, feasible. The limit costs residual sway (the
// boom's sideways swing follows psi'', which the sway's cancellation needs): the optimum must
// still cut it to half the naive trapezoid's; measured below.
TEST(TelescopicStudy, LateralTipDeflectionLimitHolds) {
  std::ifstream in(std::string(RFEKIT_SOURCE_DIR) + "/examples/telescopic.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"[[constraint]]", "name =", "functional =", "channel =", "window =",
                          "max =", "margin ="}) {
    const size_t at = text.find(std::string("# ") + key);
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, 2);  // uncomment
  }
  const io::LoadedModel file = io::LoadModelFromString(text, "telescopic-with-limit");
  study::StudyOptions options;
  options.threads = 2;
  options.verify = false;
  options.optimise_rigid_too = false;
  study::StudySummary summary;
  study::Solve(options, study::Study{file.crane.get(), std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  const study::CaseResult& m = summary.main;
  double lateral = std::nan("");
  for (const crane::ConstraintValue& c : m.optimal.result.constraints) {
    if (c.name == "tip_lateral") lateral = c.value;
  }
  ASSERT_FALSE(std::isnan(lateral)) << "no constraint tip_lateral";
  EXPECT_TRUE(m.optimal.result.feasible);
  EXPECT_LE(lateral, 0.06);
  EXPECT_LE(m.optimal.result.objective, 0.5 * m.initial.result.objective);
  std::cout << "[ measured ] with |tip lateral| <= 6 cm (margin 2 mm): Omega " << m.optimal.result.objective
            << " m, max |tip lateral| " << lateral << " m, "
            << m.optimisation.total_evaluations << " evaluations\n";
}

}  // namespace
}  // namespace rfekit
