// The checks a user relies on (tools/study/checks.h) and exit code 3: a study or a replay that
// finishes but fails one writes its outputs, says which check failed, by how much and why, in
// stderr, summary.json and the report, and exits 3 — never 0.
#include "tools/study/checks.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "optim/uniform_layout.h"
#include "tests/support/files.h"
#include "tests/support/run_command.h"
#include "tools/io/model_edit.h"

namespace rfekit::study {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using rfekit::testing::RunRfekit;

using rfekit::testing::ReadAll;

fs::path FreshDir(const std::string& name) {
  return rfekit::testing::FreshTempDir("checks", name, true);
}

TEST(Checks, ViolatedConstraintsSayByHowMuchInTheUnit) {
  std::vector<crane::ConstraintValue> c(3);
  c[0] = {"final_height", 10.07, 25.0, /*upper=*/false, /*satisfied=*/false, "m"};
  c[1] = {"rope_speed", 0.01, 0.05, true, true, "m/s"};
  c[2] = {"torque", 2.5, 1.8, true, false, "-"};
  const auto v = ViolatedConstraints(c);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], "final_height = 10.07 m, limit >= 25 m (short by 14.93 m)");
  EXPECT_EQ(v[1], "torque = 2.5, limit <= 1.8 (over by 0.7)");
}

TEST(Checks, ActiveDriveBoundsCountTheNodesAtEachBound) {
  optim::UniformLayout layout;
  layout.t_start = 0.0;
  layout.t_end = 4.0;
  layout.intervals = 4;
  optim::DriveParameterisation p;
  p.AddChannel({"torque", "m_N g r_b", std::make_shared<optim::UniformLayout>(layout), 0.0, 1.8});
  Eigen::VectorXd decision(5);
  decision << 0.0, 1.8, 1.8 - 1e-7, 0.9, 1.8;
  const auto a = ActiveDriveBounds(p, decision);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0], "drive 'torque' is at its upper bound 1.8 m_N g r_b at 3 of 5 nodes (t = 1 ... 4 s)");
  EXPECT_EQ(a[1], "drive 'torque' is at its lower bound 0 m_N g r_b at 1 of 5 nodes (t = 0 s)");
  decision << 0.1, 0.5, 1.0, 1.5, 1.7;
  EXPECT_TRUE(ActiveDriveBounds(p, decision).empty());
}

// The onshore study with a clearance the torque bound cannot reach (y_min = 25 m): exit 3, every
// output written, the failed checks named with their numbers and the active torque bound as the
// cause; the drive replayed by `verify` fails its check too.
TEST(Checks, AnInfeasibleOptimumExitsThreeAndSaysWhy) {
  const fs::path dir = FreshDir("infeasible");
  const std::string text = ReadAll(fs::path(RFEKIT_SOURCE_DIR) / "examples/onshore.toml");
  std::ofstream(dir / "high.toml") << io::WithModelValue(text, "high.toml", "lift.y_min", 25.0);
  const auto r = RunRfekit("optimize '" + (dir / "high.toml").string() + "' --out '" +
                           (dir / "out").string() + "' --no-rigid --max-evaluations 60");
  ASSERT_EQ(r.exit_code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("INFEASIBLE"));
  EXPECT_THAT(r.output, HasSubstr("check failed (optimum_feasible): the optimum on modal-3 is "
                                  "infeasible: final_height = "));
  EXPECT_THAT(r.output, HasSubstr("limit >= 25 m (short by "));
  EXPECT_THAT(r.output, HasSubstr("likely cause: drive 'torque' is at its upper bound 1.8"));
  EXPECT_THAT(r.output, HasSubstr("check failed (verification_feasible)"));
  EXPECT_THAT(r.output, HasSubstr("(exit code 3)"));
  for (const char* f : {"summary.json", "drive.csv", "optimal.csv", "report.html"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  const auto summary = nlohmann::json::parse(ReadAll(dir / "out/summary.json"));
  EXPECT_FALSE(summary["feasible"].get<bool>());
  EXPECT_FALSE(summary["result_checks"]["passed"].get<bool>());
  ASSERT_EQ(summary["result_checks"]["failed"].size(), 2u);
  EXPECT_EQ(summary["result_checks"]["failed"][0]["check"], "optimum_feasible");
  EXPECT_THAT(summary["result_checks"]["failed"][0]["cause"].get<std::string>(),
              HasSubstr("is at its upper bound"));
  const std::string report = ReadAll(dir / "out/report.html");
  EXPECT_THAT(report, HasSubstr("This result failed 2 checks"));
  EXPECT_THAT(report, HasSubstr("FAILS the checks"));
  // The report states the problem first: the crane, the sea state, the phases, the target.
  EXPECT_THAT(report, HasSubstr("<h2 id=\"problem\">Problem</h2>"));
  EXPECT_THAT(report, HasSubstr("heave 1 m at 0.8 rad/s"));
  EXPECT_THAT(report, HasSubstr("load at least 25 m high at t_B"));
  EXPECT_LT(report.find("id=\"problem\""), report.find("id=\"result\""));

  const auto v = RunRfekit("verify '" + (dir / "high.toml").string() + "' --drive '" +
                           (dir / "out/drive.csv").string() + "' --out '" +
                           (dir / "verify").string() + "'");
  ASSERT_EQ(v.exit_code, 3) << v.output;
  EXPECT_THAT(v.output, HasSubstr("check failed (verification_feasible): replayed on full-20, the "
                                  "drive violates final_height = "));
  const auto vs = nlohmann::json::parse(ReadAll(dir / "verify/summary.json"));
  EXPECT_FALSE(vs["result_checks"]["passed"].get<bool>());
  // verify writes its figures and a short report too, the failed check at its top.
  const std::string verify_report = ReadAll(dir / "verify/report.html");
  EXPECT_THAT(verify_report, HasSubstr("This result failed 1 check"));
  EXPECT_THAT(verify_report, HasSubstr("<td>final_height</td>"));
  EXPECT_THAT(verify_report, HasSubstr("data:image/png;base64,"));
  EXPECT_TRUE(fs::exists(dir / "verify/elongation.png"));
  fs::remove_all(dir);
}

// The verification's agreement check: the default study's 0.004 % difference passes the default
// 5 % and fails a tolerance of 1e-6 %.
TEST(Checks, VerificationAgreementIsCheckedAgainstItsTolerance) {
  const fs::path dir = FreshDir("tolerance");
  const std::string common = " --no-rigid --max-evaluations 40 --out '" + (dir / "out").string() + "'";
  const auto pass = RunRfekit("optimize" + common);
  ASSERT_EQ(pass.exit_code, 0) << pass.output;
  EXPECT_THAT(pass.output, Not(HasSubstr("check failed")));
  const auto ok = nlohmann::json::parse(ReadAll(dir / "out/summary.json"));
  EXPECT_TRUE(ok["result_checks"]["passed"].get<bool>());
  EXPECT_EQ(ok["result_checks"]["verify_tolerance"].get<double>(), 0.05);
  const double difference = ok["verification"]["relative_difference"].get<double>();
  ASSERT_GT(difference, 1e-8);

  const auto fail = RunRfekit("optimize --verify-tolerance 1e-6" + common);
  ASSERT_EQ(fail.exit_code, 3) << fail.output;
  EXPECT_THAT(fail.output, HasSubstr("check failed (verification_agreement): Omega on full-20 is "));
  EXPECT_THAT(fail.output, HasSubstr("above the tolerance 1e-6 %"));
  const auto bad = nlohmann::json::parse(ReadAll(dir / "out/summary.json"));
  EXPECT_EQ(bad["result_checks"]["failed"][0]["check"], "verification_agreement");
  EXPECT_EQ(bad["verification"]["relative_difference"].get<double>(), difference);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rfekit::study
