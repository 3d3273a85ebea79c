// The telescopic crane through the command line (docs/telescopic-crane.md): its spatial modes by
// plane against an independent beam model, its forms, and a simulation's summary.
#include <fstream>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace rfekit::cli {
namespace {

using rfekit::testing::RunRfekit;
using ::testing::HasSubstr;

const std::string kExample = std::string(RFEKIT_SOURCE_DIR) + "/examples/telescopic.toml";

// The lowest frequency of each plane of the example's stepped telescopic boom at n = 120, against
// the converged Hermite beam finite elements (luffing, lateral; overlaps as summed properties)
// and a linear-element rod (torsion) of tests/rfe/spatial_rfe_model_test.cpp: 13.4412, 10.9745
// and 171.6371 rad/s. The RFE division's own error there is +2.1e-5 (bending, from above) and
// -1.3e-5 (torsion, from below); the references are good to about 5e-8: tolerance 5e-5.
TEST(TelescopicCli, ModesListsEveryPlaneAgainstIndependentBeamModels) {
  const auto r = RunRfekit("modes '" + kExample + "' --elements 120 --modes 7 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const nlohmann::json& s = j.at("spatial");
  const double two_pi = 2.0 * 3.14159265358979323846;
  EXPECT_NEAR(s.at("luffing_hz")[0].get<double>() * two_pi / 13.4412, 1.0, 5e-5);
  EXPECT_NEAR(s.at("lateral_hz")[0].get<double>() * two_pi / 10.9745, 1.0, 5e-5);
  EXPECT_NEAR(s.at("torsion_hz")[0].get<double>() * two_pi / 171.6371, 1.0, 5e-5);
  // Sorted by frequency across the planes: lateral first (the weaker bending), torsion seventh.
  const nlohmann::json& lowest = s.at("lowest");
  ASSERT_EQ(lowest.size(), 7u);
  EXPECT_EQ(lowest[0].at("plane"), "lateral");
  EXPECT_EQ(lowest[1].at("plane"), "luffing");
  EXPECT_EQ(lowest[6].at("plane"), "torsion");
  for (size_t i = 1; i < lowest.size(); ++i) {
    EXPECT_LE(lowest[i - 1].at("hz").get<double>(), lowest[i].at("hz").get<double>());
  }
}

TEST(TelescopicCli, SimulateRunsOnTheModalFormByDefaultAndChecksTheModes) {
  const std::string out = std::string(::testing::TempDir()) + "telescopic_simulate";
  const auto r = RunRfekit("simulate '" + kExample + "' --quiet --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in) << out;
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary.dump().find("modal-3") != std::string::npos, true) << summary.dump(1);
  // Three rotations per sde: 30 sdes carry 90 modes at most.
  const auto many = RunRfekit("simulate '" + kExample + "' --modes 91 --quiet --out '" +
                              std::string(::testing::TempDir()) + "telescopic_modal'");
  EXPECT_EQ(many.exit_code, 2) << many.output;
  EXPECT_THAT(many.output, HasSubstr("at most 3 n = 90"));
}

// --variant torque (docs/telescopic-crane.md, "The slewing torque variant"): the naive torque
// trapezoid on the rigid boom ends at psi_T at rest (its Newton solve), the trajectory carries the
// torque; an unknown variant is a usage error naming both.
TEST(TelescopicCli, SimulateTakesTheTorqueVariant) {
  const std::string out = std::string(::testing::TempDir()) + "telescopic_torque";
  const auto r = RunRfekit("simulate '" + kExample +
                           "' --variant torque --boom rigid --quiet --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in) << out;
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["variant"], "torque");
  EXPECT_EQ(summary["feasible"], true);
  EXPECT_NEAR(summary["final_angle"].get<double>(), std::numbers::pi / 2.0, 1e-8);
  EXPECT_NEAR(summary["final_rate"].get<double>(), 0.0, 1e-8);
  std::ifstream csv(out + "/trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("slewing_torque"));
  const auto bad =
      RunRfekit("simulate '" + kExample + "' --variant force --quiet --out '" + out + "_bad'");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("must be acceleration or torque"));
}

}  // namespace
}  // namespace rfekit::cli
