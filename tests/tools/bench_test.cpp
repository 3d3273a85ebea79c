// `rfekit bench` (docs/architecture.md): the JSON contract (models named rigid, modal-3, full,
// full-5x with {name, dof, rhs_ns, lift_seconds, steps, integrator}, ratios, the same-integrator
// list and the machine), on a 4-element copy of the built-in model with one repetition so that it
// runs in about a second. Timings themselves are never asserted (they are measurements, not
// results).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace rfekit::cli {
namespace {

using rfekit::testing::RunRfekit;

std::string SmallModel(const std::filesystem::path& dir) {
  std::ifstream in(std::string(RFEKIT_SOURCE_DIR) + "/examples/onshore.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string key = "elements = 20";
  const size_t at = s.find(key);
  if (at == std::string::npos) return "";
  s.replace(at, key.size(), "elements = 4");
  std::filesystem::create_directories(dir);
  const auto path = dir / "small.toml";
  std::ofstream(path) << s;
  return path.string();
}

TEST(BenchCommand, JsonContract) {
  const auto dir = std::filesystem::temp_directory_path() / ("rfekit_bench_" + std::to_string(::getpid()));
  const std::string model = SmallModel(dir);
  ASSERT_FALSE(model.empty()) << "examples/onshore.toml no longer has 'elements = 20'";
  const auto json_path = dir / "bench.json";
  const auto r = RunRfekit("bench '" + model + "' --repeat 1 --rhs-loops 1 --quiet --json '" +
                           json_path.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("modal-3"));  // the table on stdout
  std::ifstream in(json_path);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["models"].size(), 4u);
  const char* names[] = {"rigid", "modal-3", "full", "full-5x"};
  const int dofs[] = {4, 7, 4 + 4, 4 + 20};
  for (int i = 0; i < 4; ++i) {
    const auto& m = j["models"][i];
    EXPECT_EQ(m["name"], names[i]);
    EXPECT_EQ(m["dof"], dofs[i]) << names[i];
    for (const char* field : {"rhs_ns", "lift_seconds"}) {
      ASSERT_TRUE(m[field].is_number()) << names[i] << "." << field;
      EXPECT_GT(m[field].get<double>(), 0.0) << names[i] << "." << field;
    }
    EXPECT_GT(m["steps"].get<long>(), 0) << names[i];
    EXPECT_TRUE(m["ok"].get<bool>()) << names[i];
  }
  EXPECT_EQ(j["models"][0]["integrator"], "rk4");
  EXPECT_EQ(j["models"][1]["integrator"], "rk4");
  EXPECT_EQ(j["models"][2]["integrator"], "cvode_bdf");
  EXPECT_EQ(j["models"][3]["integrator"], "cvode_bdf");
  EXPECT_EQ(j["models"][3]["elements"], 20);
  for (const char* ratio : {"full/modal-3", "modal-3/rigid", "full-5x/full"}) {
    ASSERT_TRUE(j["ratios"].contains(ratio)) << ratio;
    EXPECT_GT(j["ratios"][ratio]["rhs_ns"].get<double>(), 0.0) << ratio;
    EXPECT_GT(j["ratios"][ratio]["lift_seconds"].get<double>(), 0.0) << ratio;
  }
  // Same integrator: CVODE for the four models, plus the full model with RK4.
  ASSERT_EQ(j["same_integrator"].size(), 5u);
  int cvode = 0, rk4 = 0;
  for (const auto& m : j["same_integrator"]) {
    cvode += m["integrator"] == "cvode_bdf";
    rk4 += m["integrator"] == "rk4";
  }
  EXPECT_EQ(cvode, 4);
  EXPECT_EQ(rk4, 1);
  EXPECT_TRUE(j["machine"].is_object());
  EXPECT_TRUE(j.contains("provenance"));
  // The reduced RK4 runs against their floor (rhs evaluations x rhs_ns), issue 13.
  ASSERT_EQ(j["reduced_floor"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const auto& f = j["reduced_floor"][i];
    EXPECT_EQ(f["name"], names[i]);
    EXPECT_EQ(f["rhs_evaluations"], j["models"][i]["rhs_evaluations"]);
    EXPECT_NEAR(f["floor_seconds"].get<double>(),
                1e-9 * f["rhs_ns"].get<double>() * f["rhs_evaluations"].get<double>(),
                1e-12 * f["floor_seconds"].get<double>());
    EXPECT_GT(f["floor_ratio"].get<double>(), 0.0);
  }
  EXPECT_EQ(j["reduced_targets"]["model"], "modal-3");
  std::filesystem::remove_all(dir);
}

// --reduced-only times the rigid and modal-3 models alone; --reference writes the m = 3 model's
// constants for benchmarks/python_reference_lift.py.
TEST(BenchCommand, ReducedOnlyAndReferenceConstants) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rfekit_bench_ref_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto json_path = dir / "bench.json";
  const auto ref_path = dir / "reference.json";
  const auto r = RunRfekit("bench --reduced-only --no-same-integrator --repeat 1 --rhs-loops 1 "
                           "--quiet --json '" + json_path.string() + "' --reference '" +
                           ref_path.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(std::ifstream(json_path));
  ASSERT_EQ(j["models"].size(), 2u);
  EXPECT_EQ(j["models"][1]["name"], "modal-3");
  EXPECT_TRUE(j["options"]["reduced_only"].get<bool>());
  const auto ref = nlohmann::json::parse(std::ifstream(ref_path));
  EXPECT_EQ(ref["model"], "modal-3");
  EXPECT_EQ(ref["boom"]["omega"].size(), 3u);
  EXPECT_EQ(ref["boom"]["damping"].size(), 3u);
  EXPECT_EQ(ref["initial_state"].size(), 14u);  // [phi, alpha, x_N, y_N, p_1..p_3] and rates
  EXPECT_EQ(ref["drive"]["interpolation"], "piecewise_linear");
  EXPECT_EQ(ref["drive"]["times"].size(), ref["drive"]["values"].size());
  EXPECT_EQ(ref["t_B"].get<double>(), 9.0);
  // Another crane kind has no reference script.
  const auto aframe = RunRfekit("bench '" + std::string(RFEKIT_SOURCE_DIR) +
                                "/examples/aframe.toml' --reduced-only --quiet --reference '" +
                                ref_path.string() + "'");
  EXPECT_EQ(aframe.exit_code, 2) << aframe.output;
  EXPECT_THAT(aframe.output, ::testing::HasSubstr("only the onshore crane"));
  std::filesystem::remove_all(dir);
}

TEST(BenchCommand, BadRepeatExitsTwo) {
  const auto r = RunRfekit("bench --repeat 0 --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("repeat"));
}

}  // namespace
}  // namespace rfekit::cli
