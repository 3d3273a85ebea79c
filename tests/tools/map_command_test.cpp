// `rfekit map build` / `rfekit map query` (docs/map.md), on tiny grids of the built-in onshore
// model on the rigid boom with 30 evaluations per node: a node's entry is the RunCase of that
// node's model to the last bit, threads and interrupted-then-resumed builds write the same
// numbers, a query at a node returns the node's drive, bad input exits 2 naming the axis.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/map_files.h"
#include "tests/support/run_command.h"
#include "tools/io/map_file.h"
#include "tools/io/model_edit.h"
#include "tools/io/model_file.h"
#include "tools/io/plot.h"
#include "tools/io/study_outputs.h"
#include "tools/study/solve.h"

namespace rfekit::cli {
namespace {

using ::testing::HasSubstr;
using rfekit::testing::RunRfekit;
using rfekit::testing::RunShell;

const std::string kAxes = "--axis load.mass=8000,12000 --axis deck.heave_amplitude=0.5,1,1.5";
const std::string kBudget = "--boom rigid --max-evaluations 30 --quiet";

// The folders of this process, removed when its tests end.
std::vector<std::filesystem::path>& Folders() {
  static std::vector<std::filesystem::path> folders;
  return folders;
}

class RemoveFolders : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    for (const auto& f : Folders()) std::filesystem::remove_all(f, ignored);
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveFolders =
    ::testing::AddGlobalTestEnvironment(new RemoveFolders);

// Per process: ctest runs the tests of this file in parallel processes, each building its maps.
std::filesystem::path Folder(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rfekit_map_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Folders().push_back(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One map of kAxes, built once for the tests that only read it.
const std::filesystem::path& SerialMap() {
  static const std::filesystem::path path = [] {
    const auto dir = Folder("serial");
    const auto r = RunRfekit("map build " + kAxes + " " + kBudget + " --threads 1 --out " +
                             (dir / "map.h5").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir / "map.h5";
  }();
  return path;
}

TEST(MapBuild, ANodeIsTheRunCaseOfItsModelToTheLastBit) {
  const io::MapContents map = io::ReadMapFile(SerialMap());
  ASSERT_EQ(map.nodes.size(), 6u);
  EXPECT_EQ(map.grid.axes[0].key, "load.mass");
  const io::LoadedModel base = io::LoadBuiltinModel();
  EXPECT_EQ(map.model_text, base.text);
  for (const std::int64_t n : {1, 5}) {
    const std::vector<double> p = map.grid.Point(n);
    std::string text = io::WithModelValue(base.text, base.source, "load.mass", p[0]);
    text = io::WithModelValue(text, base.source, "deck.heave_amplitude", p[1]);
    const io::LoadedModel node = io::LoadModelFromString(text);
    study::StudyOptions o;
    o.boom = crane::BoomForm::kRigid;
    o.max_evaluations = 30;
    o.verify = false;
    const study::CaseResult c = study::RunCase(study::Study{node.crane.get(), std::nullopt}, o);
    ASSERT_TRUE(c.ok) << c.message;
    SCOPED_TRACE("node " + std::to_string(n));
    EXPECT_TRUE(rfekit::testing::SameBits(map.nodes[n].decision, c.optimal.decision));
    EXPECT_TRUE(rfekit::testing::SameBits(map.nodes[n].objective_optimal, c.optimal.result.objective));
    EXPECT_TRUE(rfekit::testing::SameBits(map.nodes[n].objective_initial, c.initial.result.objective));
    EXPECT_EQ(map.nodes[n].evaluations, c.optimisation.total_evaluations);
    EXPECT_EQ(map.nodes[n].feasible, c.optimal.result.feasible);
    ASSERT_EQ(map.nodes[n].constraint_values.size(), static_cast<Eigen::Index>(c.optimal.result.constraints.size()));
    for (size_t j = 0; j < c.optimal.result.constraints.size(); ++j) {
      EXPECT_TRUE(rfekit::testing::SameBits(map.nodes[n].constraint_values[j], c.optimal.result.constraints[j].value));
      EXPECT_EQ(map.layout.constraint_names[j], c.optimal.result.constraints[j].name);
    }
  }
  // The page beside the map, with the figure of Omega* over the two axes when gnuplot is there.
  const std::string html = Read(SerialMap().parent_path() / "map.html");
  EXPECT_THAT(html, HasSubstr("Omega* over the grid"));
  if (io::GnuplotAvailable()) {
    EXPECT_TRUE(std::filesystem::exists(SerialMap().parent_path() / "map_figures" /
                                        "omega_load.mass_deck.heave_amplitude.png"));
  }
  // Different conditions, different optima: the axis values reached the model.
  EXPECT_NE(map.nodes[0].objective_optimal, map.nodes[5].objective_optimal);
}

TEST(MapBuild, VerifiedNodesCarryTheReplayOnTheFullModel) {
  const auto dir = Folder("verified");
  const auto r = RunRfekit("map build --axis load.mass=12000 " + kBudget + " --verify --out " +
                           (dir / "map.h5").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("satisfy the constraints on the full model"));
  const io::MapContents map = io::ReadMapFile(dir / "map.h5");
  ASSERT_TRUE(map.verified);
  const io::LoadedModel base = io::LoadBuiltinModel();
  const io::LoadedModel node = io::LoadModelFromString(io::WithModelValue(base.text, base.source, "load.mass", 12000.0));
  study::StudyOptions o;
  o.boom = crane::BoomForm::kRigid;
  o.max_evaluations = 30;
  o.verify = true;
  const study::CaseResult c = study::RunCase(study::Study{node.crane.get(), std::nullopt}, o);
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_TRUE(rfekit::testing::SameBits(map.nodes[0].verification_objective, c.verification.result.objective));
  EXPECT_TRUE(rfekit::testing::SameBits(map.nodes[0].relative_difference, c.relative_difference));
  EXPECT_EQ(map.nodes[0].verification_feasible, c.verification.result.feasible);
}

TEST(MapBuild, TwoThreadsWriteTheSameNumbersAsOne) {
  const auto dir = Folder("threads");
  const auto r = RunRfekit("map build " + kAxes + " " + kBudget + " --threads 2 --out " +
                           (dir / "map.h5").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  rfekit::testing::ExpectSameMap(io::ReadMapFile(SerialMap()), io::ReadMapFile(dir / "map.h5"));
}

TEST(MapBuild, AStoppedBuildResumesWithoutRecomputingAndWritesTheSameMap) {
  const auto dir = Folder("resume");
  const std::string out = " --threads 1 --out " + (dir / "map.h5").string();
  auto r = RunRfekit("map build " + kAxes + " " + kBudget + out + " --max-nodes 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("2 of 6 nodes"));
  EXPECT_FALSE(std::filesystem::exists(dir / "map.h5"));
  r = RunRfekit("map build " + kAxes + " " + kBudget + out + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("6 nodes (4 computed, 2 reused)"));
  EXPECT_FALSE(std::filesystem::exists(dir / "map.h5.nodes"));  // removed once the map is written
  rfekit::testing::ExpectSameMap(io::ReadMapFile(SerialMap()), io::ReadMapFile(dir / "map.h5"));
  const auto summary = nlohmann::json::parse(Read(dir / "map.json"));
  EXPECT_EQ(summary["computed"], 4);
  EXPECT_EQ(summary["reused"], 2);
}

TEST(MapBuild, AKilledBuildResumesFromTheNodesItFinished) {
  const auto dir = Folder("killed");
  // (Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(...) here.)
  std::string build = "'";
  build += RFEKIT_BINARY;
  build += "' map build " + kAxes + " " + kBudget + " --threads 1 --out " + (dir / "map.h5").string();
  const std::string nodes = (dir / "map.h5.nodes").string();
  // Start the build, kill it (SIGKILL: no clean-up at all) once two nodes are on disk.
  const auto k = RunShell("(" + build + " >/dev/null 2>&1 & pid=$!; i=0; "
                          "while [ \"$(ls '" + nodes + "' 2>/dev/null | grep -c '^node-')\" -lt 2 ] "
                          "&& [ $i -lt 600 ]; do sleep 0.02; i=$((i+1)); done; kill -9 $pid; "
                          "wait $pid; echo killed)");
  ASSERT_THAT(k.output, HasSubstr("killed"));
  ASSERT_FALSE(std::filesystem::exists(dir / "map.h5")) << "the build finished before the kill";
  int finished = 0;
  for (const auto& e : std::filesystem::directory_iterator(nodes)) {
    finished += e.path().filename().string().rfind("node-", 0) == 0;
  }
  ASSERT_GE(finished, 2);
  const auto r = RunShell(build + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("6 nodes (" + std::to_string(6 - finished) + " computed, " +
                                  std::to_string(finished) + " reused)"));
  rfekit::testing::ExpectSameMap(io::ReadMapFile(SerialMap()), io::ReadMapFile(dir / "map.h5"));
}

TEST(MapBuild, ResumeWithOtherSettingsIsRefused) {
  const auto dir = Folder("refused");
  const std::string out = " --threads 1 --out " + (dir / "map.h5").string();
  auto r = RunRfekit("map build --axis load.mass=8000,12000 " + kBudget + out + " --max-nodes 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunRfekit("map build --axis load.mass=8000,12000 --boom rigid --max-evaluations 31 --quiet" +
                out + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("other settings"));
  EXPECT_THAT(r.output, HasSubstr("settings.json"));
}

TEST(MapBuild, BadAxesExitTwoNamingTheAxis) {
  const auto dir = Folder("bad");
  const std::string out = " --out " + (dir / "map.h5").string();
  struct Case {
    std::string axes, message;
  };
  for (const Case& c : std::vector<Case>{
           {"--axis load.mass=-1000,8000", "load.mass"},
           {"--axis load.mass=-1000,8000", "positive"},
           {"--axis load.masss=1,2", "load.masss"},
           {"--axis load.mass=8000,abc", "'abc' is not a finite number"},
           {"--axis load.mass=9000,8000", "strictly increasing"},
           {"--axis load.mass", "KEY=V1,V2"},
           {"--axis deck.heave_phase=0,180,360", "deck.heave_phase is periodic"},
           {"--axis lift.t_R=2.5,3", "--axis lift.t_R = 2.5 moves the drive's nodes"},
           {"", "at least one --axis"},
       }) {
    const auto r = RunRfekit("map build " + c.axes + " " + kBudget + out);
    EXPECT_EQ(r.exit_code, 2) << c.axes << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.axes;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "map.h5"));
  // An implausible axis value is warned about at the axis, an error with --strict.
  auto r = RunRfekit("map build --axis load.mass=15,8000 " + kBudget + " --strict" + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("[--axis load.mass = 15]"));
  EXPECT_THAT(r.output, HasSubstr("is it in tonnes?"));
  r = RunRfekit("map build --axis load.mass=8000 " + kBudget + " --out " + (dir / "map.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--out names the map file"));
  r = RunRfekit("map frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("unknown subcommand 'frobnicate'"));
}

TEST(MapQuery, AtANodeItReturnsThatNodesDrive) {
  const io::MapContents map = io::ReadMapFile(SerialMap());
  const auto dir = Folder("query_node");
  const auto r = RunRfekit("map query " + SerialMap().string() +
                           " --at load.mass=12000 --at deck.heave_amplitude=1 --out " + dir.string());
  const study::MapNodeResult& node = map.nodes[4];  // (12000, 1)
  // Exit 3 exactly when the drive is infeasible: here the node's own feasibility.
  ASSERT_EQ(r.exit_code, node.feasible ? 0 : 3) << r.output;
  // The same simulation of the same decision: the node's optimum to the last bit.
  const auto summary = nlohmann::json::parse(Read(dir / "summary.json"));
  EXPECT_TRUE(rfekit::testing::SameBits(summary["interpolated"]["objective"].get<double>(),
                                        node.objective_optimal));
  ASSERT_EQ(summary["nodes"].size(), 1u);
  EXPECT_EQ(summary["nodes"][0]["node"], 4);
  EXPECT_EQ(summary["nodes"][0]["weight"], 1.0);
  // drive.csv is the node's decision, tagged with the kind and variant.
  std::string text = io::WithModelValue(map.model_text, "m", "load.mass", 12000.0);
  text = io::WithModelValue(text, "m", "deck.heave_amplitude", 1.0);
  const io::LoadedModel model = io::LoadModelFromString(text);
  const auto reduced = model.crane->Build({crane::BoomForm::kRigid, 0, 0, "torque"});
  const auto p = model.crane->Problem(*reduced).parameterisation;
  EXPECT_EQ(Read(dir / "drive.csv"), io::DriveCsvOf(p, node.decision, "onshore", "torque"));
  EXPECT_THAT(Read(dir / "drive.csv"), HasSubstr("# kind: onshore"));
}

TEST(MapQuery, BetweenNodesItReportsTheSurroundingOptimaAndRefines) {
  const auto dir = Folder("query_between");
  const auto r = RunRfekit("map query " + SerialMap().string() +
                           " --at load.mass=10000 --at deck.heave_amplitude=0.75 --refine "
                           "--threads 1 --out " + dir.string());
  EXPECT_THAT(r.output, HasSubstr("surrounding node optima"));
  const auto summary = nlohmann::json::parse(Read(dir / "summary.json"));
  // With --refine the check is on the refined drive.
  const bool feasible = summary["refined"]["feasible"].get<bool>();
  ASSERT_EQ(r.exit_code, feasible ? 0 : 3) << r.output;
  EXPECT_EQ(summary["result_checks"]["passed"], feasible);
  EXPECT_EQ(summary["result_checks"]["failed"].size(), feasible ? 0u : 1u);
  ASSERT_EQ(summary["nodes"].size(), 4u);
  double weights = 0.0;
  for (const auto& n : summary["nodes"]) weights += n["weight"].get<double>();
  EXPECT_DOUBLE_EQ(weights, 1.0);
  EXPECT_TRUE(summary["interpolated"]["objective"].is_number());
  ASSERT_TRUE(summary.contains("refined"));
  // The reported difference is the interpolated drive's objective less the refined one's.
  EXPECT_DOUBLE_EQ(summary["refined"]["objective_difference"].get<double>(),
                   summary["interpolated"]["objective"].get<double>() -
                       summary["refined"]["objective"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "refined_drive.csv"));
}

TEST(MapQuery, OutsideTheGridExitsTwoNamingTheAxisAndItsRange) {
  const auto dir = Folder("query_bad");
  auto r = RunRfekit("map query " + SerialMap().string() +
                     " --at load.mass=13000 --at deck.heave_amplitude=1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("load.mass"));
  EXPECT_THAT(r.output, HasSubstr("[8000, 12000]"));
  r = RunRfekit("map query " + SerialMap().string() + " --at load.mass=9000 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("deck.heave_amplitude=V is missing"));
  r = RunRfekit("map query " + SerialMap().string() +
                " --at load.mass=9000 --at deck.heave_amplitude=1 --at deck.heave_phase=3 --out " +
                dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("deck.heave_phase: not an axis of the map"));
  r = RunRfekit("map query " + (dir / "none.h5").string() + " --at load.mass=9000");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("none.h5"));
}

}  // namespace
}  // namespace rfekit::cli
