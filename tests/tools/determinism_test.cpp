// Determinism (issue 7): the same inputs and options give byte-identical CSV files and identical
// summary.json numbers across runs and thread counts. Only the fields that measure or describe the
// run itself may differ: wall times (wall_seconds, timings), provenance (host, start time) and the
// echoed --threads/--out.
//
// The study compared across thread counts must actually run work concurrently: Hooke-Jeeves
// with a multi-start of more starts than threads, so that with --threads 2 two starts run at
// once on worker threads and finish in an order that varies from run to run (a single COBYLA
// start runs on one thread whatever --threads says, and would compare nothing).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/files.h"
#include "tests/support/run_command.h"

namespace rfekit::cli {
namespace {

namespace fs = std::filesystem;
using rfekit::testing::RunRfekit;

using rfekit::testing::ReadAll;

// Removes, at every depth, the keys that describe the run rather than its result.
void StripRunFields(nlohmann::json& j) {
  static const std::set<std::string> kRunKeys = {"wall_seconds", "provenance", "started_utc",
                                                  "timings"};  // timings: stage wall times
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (kRunKeys.count(it.key())) {
        it = j.erase(it);
      } else {
        StripRunFields(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) StripRunFields(e);
  }
}

// Multi-start runs of the short study: more than any thread count compared below.
constexpr int kStarts = 3;

// A short study (Hooke-Jeeves, kStarts starts of 40 evaluations each, no extra rigid
// optimisation, a 10-sde verification model).
fs::path RunShortStudy(const std::string& name, int threads) {
  const fs::path out = fs::temp_directory_path() /
                       ("rfekit_determinism_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = RunRfekit("optimize --method hooke-jeeves --starts " + std::to_string(kStarts) +
                           " --seed 7 --max-evaluations 40 --no-rigid --elements 10 --quiet "
                           "--threads " + std::to_string(threads) + " --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

TEST(Determinism, OptimizeGivesIdenticalResultsAcrossRunsAndThreadCounts) {
  const std::vector<fs::path> runs = {RunShortStudy("t1", 1), RunShortStudy("t2", 2),
                                      RunShortStudy("t2_again", 2)};
  std::vector<nlohmann::json> summaries;
  for (const auto& dir : runs) {
    ASSERT_TRUE(fs::exists(dir / "summary.json")) << dir;
    summaries.push_back(nlohmann::json::parse(ReadAll(dir / "summary.json")));
  }
  // The runs are what they claim: Hooke-Jeeves, every start run (starts > threads).
  for (const auto& s : summaries) {
    EXPECT_EQ(s["method"], "hooke-jeeves");
    ASSERT_TRUE(s["optimisation"]["starts"].is_array());
    EXPECT_EQ(s["optimisation"]["starts"].size(), static_cast<std::size_t>(kStarts));
  }
  EXPECT_EQ(summaries[1]["options"]["threads"], 2);
  EXPECT_LT(summaries[1]["options"]["threads"].get<int>(), kStarts);
  // The decision vector (the optimal nodal values) first, explicitly, then every other number.
  ASSERT_TRUE(summaries[0].contains("decision"));
  ASSERT_GT(summaries[0]["decision"].size(), 0u);
  EXPECT_EQ(summaries[1]["optimisation"]["best_start"], summaries[0]["optimisation"]["best_start"]);
  for (std::size_t i = 1; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].string());
    EXPECT_EQ(summaries[i]["decision"], summaries[0]["decision"]);
    EXPECT_EQ(summaries[i]["objective_optimal"], summaries[0]["objective_optimal"]);
    EXPECT_EQ(summaries[i]["evaluations"], summaries[0]["evaluations"]);
    EXPECT_EQ(summaries[i]["verification"]["objective"], summaries[0]["verification"]["objective"]);
    nlohmann::json a = summaries[0];
    nlohmann::json b = summaries[i];
    StripRunFields(a);
    StripRunFields(b);
    // The echoed options differ in --threads and --out only.
    ASSERT_TRUE(a.contains("options") && b.contains("options"));
    for (const char* key : {"threads", "out"}) {
      a["options"].erase(key);
      b["options"].erase(key);
    }
    EXPECT_TRUE(a == b) << "diff: " << nlohmann::json::diff(a, b).dump(1);
  }
  // CSV files byte-identical.
  int csv_files = 0;
  for (const auto& e : fs::directory_iterator(runs[0])) {
    if (e.path().extension() != ".csv") continue;
    ++csv_files;
    const std::string reference = ReadAll(e.path());
    for (std::size_t i = 1; i < runs.size(); ++i) {
      EXPECT_TRUE(ReadAll(runs[i] / e.path().filename()) == reference)
          << e.path().filename() << " differs in " << runs[i];
    }
  }
  EXPECT_EQ(csv_files, 4);  // drive, initial, optimal, verification
  for (const auto& dir : runs) fs::remove_all(dir);
}

// The simulation alone, twice: trajectory.csv byte-identical, summary numbers identical.
TEST(Determinism, SimulateGivesIdenticalTrajectories) {
  std::vector<std::string> trajectories;
  std::vector<nlohmann::json> summaries;
  for (int run = 0; run < 2; ++run) {
    const fs::path out = fs::temp_directory_path() / ("rfekit_determinism_sim" + std::to_string(run) +
                                                      "_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const auto r = RunRfekit("simulate --quiet --out '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    trajectories.push_back(ReadAll(out / "trajectory.csv"));
    summaries.push_back(nlohmann::json::parse(ReadAll(out / "summary.json")));
    StripRunFields(summaries.back());
    fs::remove_all(out);
  }
  EXPECT_FALSE(trajectories[0].empty());
  EXPECT_TRUE(trajectories[0] == trajectories[1]);
  EXPECT_TRUE(summaries[0] == summaries[1])
      << "diff: " << nlohmann::json::diff(summaries[0], summaries[1]).dump(1);
}

}  // namespace
}  // namespace rfekit::cli
