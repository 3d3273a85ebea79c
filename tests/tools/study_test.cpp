// The onshore study end to end (issue 5): a short lift with a small budget through the CLI,
// checking the summary.json contract of docs/optimisation.md and the files written; and the problem
// glue (drive variants, exact drum stop in the acceleration variant) through the library.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crane/onshore/onshore_model.h"
#include "tests/support/onshore.h"
#include "tests/support/run_command.h"
#include "tools/io/model_file.h"
#include "tools/study/crane_problem.h"
#include "tools/study/solve.h"

namespace rfekit::study {
namespace {

namespace fs = std::filesystem;
using rfekit::testing::RunRfekit;

const std::string kShortLift = std::string(RFEKIT_TEST_DATA_DIR) + "/short_lift.toml";

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rfekit_study_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(Study, ShortLiftEndToEndWritesTheContract) {
  const fs::path out = FreshDir("e2e");
  const auto r = RunRfekit("optimize '" + kShortLift +
                           "' --max-evaluations 40 --no-rigid --quiet --threads 2 --out '" +
                           out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"summary.json", "drive.csv", "initial.csv", "optimal.csv", "verification.csv",
                        "report.html"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto s = ReadJson(out / "summary.json");
  for (const char* key : {"variant", "boom", "modes", "method", "objective_initial",
                          "objective_optimal", "evaluations", "wall_seconds", "decision",
                          "constraints", "verification", "rfekit_version", "model", "options"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["variant"], "torque");
  EXPECT_EQ(s["boom"], "modal");
  EXPECT_EQ(s["modes"], 3);
  EXPECT_EQ(s["method"], "cobyla");
  EXPECT_EQ(s["decision"].size(), 5u);  // n1 + n2 + 1
  EXPECT_LE(s["evaluations"].get<int>(), 40);
  EXPECT_LE(s["objective_optimal"].get<double>(), s["objective_initial"].get<double>());
  ASSERT_TRUE(s["constraints"].is_array());
  for (const auto& c : s["constraints"]) {
    for (const char* key : {"name", "value", "limit", "satisfied"}) EXPECT_TRUE(c.contains(key)) << key;
  }
  const auto& v = s["verification"];
  for (const char* key : {"elements", "objective", "relative_difference", "constraints_satisfied",
                          "wall_seconds"}) {
    EXPECT_TRUE(v.contains(key)) << key;
  }
  EXPECT_EQ(v["elements"], 10);
  // The replay differs from the reduced model by the modal truncation only.
  EXPECT_LT(v["relative_difference"].get<double>(), 0.05);
  // The library gives the same study: Solve with the options the command line set.
  const io::LoadedModel file = io::LoadModel(kShortLift);
  StudyOptions options;
  options.max_evaluations = 40;
  options.optimise_rigid_too = false;
  options.threads = 2;
  StudySummary summary;
  Solve(options, Study{file.crane.get(), std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  EXPECT_EQ(summary.kind, "onshore");
  EXPECT_EQ(summary.variant, "torque");
  EXPECT_TRUE(summary.rigid_optimal.name.empty());  // not asked for
  const CaseResult& main = summary.main;
  EXPECT_EQ(main.initial.result.objective, s["objective_initial"].get<double>());
  EXPECT_EQ(main.optimal.result.objective, s["objective_optimal"].get<double>());
  ASSERT_EQ(main.optimal.decision.size(), 5);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(main.optimal.decision[i], s["decision"][i].get<double>()) << i;
  EXPECT_EQ(main.verification.result.objective, v["objective"].get<double>());
  EXPECT_EQ(main.relative_difference, v["relative_difference"].get<double>());
  EXPECT_EQ(main.full_elements, 10);
  EXPECT_FALSE(main.optimal.trajectory.empty());  // Solve records the trajectories
  EXPECT_FALSE(main.verification.trajectory.empty());
  // drive.csv is the optimum's nodes and reads back through simulate --drive to the same Omega.
  const auto replay = RunRfekit("simulate '" + kShortLift + "' --drive '" + (out / "drive.csv").string() +
                                "' --quiet --out '" + (out / "replay").string() + "'");
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  const auto rs = ReadJson(out / "replay" / "summary.json");
  EXPECT_NEAR(rs["objective"].get<double>(), s["objective_optimal"].get<double>(), 1e-12);
  // drive.csv records the crane kind and drive variant it was made for and names its channel
  // (`t,torque`), so that a command of another variant refuses it instead of misreading its unit.
  std::ifstream drive_in(out / "drive.csv");
  const std::string drive((std::istreambuf_iterator<char>(drive_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(drive.find("\n# kind: onshore\n"), std::string::npos) << drive;
  EXPECT_NE(drive.find("\n# variant: torque\n"), std::string::npos) << drive;
  EXPECT_NE(drive.find("\nt,torque\n"), std::string::npos) << drive;
  const fs::path wrong = out / "wrong_variant";
  const auto refused = RunRfekit("simulate '" + kShortLift + "' --variant acceleration --drive '" +
                                 (out / "drive.csv").string() + "' --quiet --out '" +
                                 wrong.string() + "'");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_EQ(refused.output.rfind((out / "drive.csv").string() + ":3:1: error: key 'variant': "
                                 "expected a drive of the acceleration variant", 0),
            0u)
      << refused.output;
  EXPECT_FALSE(fs::exists(wrong));
  fs::remove_all(out);
}

TEST(Study, AccelerationVariantStopsTheDrumExactly) {
  const io::LoadedModel file = io::LoadModel(kShortLift);
  const crane::CraneDefinition& definition = *file.crane;
  const auto params = test::OnshoreParams(file);
  crane::ModelOptions form;
  form.form = crane::BoomForm::kRigid;
  form.variant = crane::onshore::kAccelerationVariant;
  const auto model = definition.Build(form);
  const CraneProblem problem(*model, definition.Problem(*model), ProblemOptions{});
  // One decision fewer than nodes: the drum stop (19) eliminates the steady value.
  EXPECT_EQ(problem.Problem().NumVariables(), problem.Parameterisation().FullSize() - 1);
  // Any optimiser point expands to a drive whose integral over the lift is zero.
  Eigen::VectorXd x = problem.InitialPoint();
  x.setLinSpaced(x.size(), 0.3, -0.4);
  const Eigen::VectorXd decision = problem.FullDecision(x);
  const std::vector<optim::DriveFunction> drives = problem.DrivesOf(decision);
  ASSERT_EQ(drives.size(), 1u);
  EXPECT_NEAR(drives[0].Integral(params.lift.t_B), 0.0, 1e-12);
  const StudyRun run = SimulateDrives(*model, problem.Criteria(), drives, {}, "test", false);
  ASSERT_TRUE(run.result.ok) << run.result.integration.message;
  // RK4 integrates the piecewise-linear alpha'' exactly where steps align with the nodes.
  ASSERT_NE(run.result.Metric("final_rope_speed"), nullptr);
  EXPECT_NEAR(run.result.MetricOr("final_rope_speed"), 0.0, 1e-9);
}

// A drive file that records its variant is run in it when --variant is not given: a drum
// acceleration is never read as a torque.
TEST(Study, SimulateTakesTheDriveFilesVariant) {
  const fs::path dir = fs::temp_directory_path() / "rfekit_study_variant";
  fs::create_directories(dir);
  const fs::path drive = dir / "drive.csv";
  std::ofstream(drive) << "# kind: onshore\n# variant: acceleration\nt,acceleration\n0,0.5\n1.5,0\n3,-0.5\n";
  const fs::path out = dir / "out";
  const auto r = RunRfekit("simulate '" + kShortLift + "' --boom rigid --drive '" + drive.string() +
                           "' --quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["variant"], "acceleration");
  EXPECT_EQ(summary["options"]["variant"], "acceleration");
  fs::remove_all(dir);
}

// The stages of Solve (the main case with its replay, and the rigid-boom optimisation) run at
// once with threads >= 2 (issue 13): the decisions and objectives must be those of the serial
// order bit for bit — RunCase is a pure function of its inputs. Named Study.* so that the tsan
// preset checks the concurrent path for data races.
TEST(Study, ConcurrentStagesGiveTheSerialResults) {
  const io::LoadedModel file = io::LoadModel(kShortLift);
  StudyOptions options;
  options.max_evaluations = 30;
  int progress_calls = 0;
  std::set<std::string> stages;
  options.progress = [&](const std::string& stage, int, double) {
    ++progress_calls;  // a data race here (tsan) if the calls were not serialised
    stages.insert(stage);
  };
  StudySummary serial, concurrent;
  options.threads = 1;
  Solve(options, Study{file.crane.get(), std::nullopt}, &serial);
  ASSERT_TRUE(serial.ok) << serial.message;
  const int serial_calls = progress_calls;
  const std::set<std::string> serial_stages = stages;
  progress_calls = 0;
  stages.clear();
  options.threads = 2;
  Solve(options, Study{file.crane.get(), std::nullopt}, &concurrent);
  ASSERT_TRUE(concurrent.ok) << concurrent.message;
  EXPECT_EQ(progress_calls, serial_calls);
  EXPECT_EQ(stages, serial_stages);
  EXPECT_EQ(concurrent.options.threads, 2);  // the options as asked, not the stages' shares
  const auto same_run = [](const StudyRun& a, const StudyRun& b) {
    ASSERT_EQ(a.name, b.name);
    ASSERT_EQ(a.decision.size(), b.decision.size()) << a.name;
    for (Eigen::Index i = 0; i < a.decision.size(); ++i) EXPECT_EQ(a.decision[i], b.decision[i]) << a.name;
    EXPECT_EQ(a.result.objective, b.result.objective) << a.name;
    EXPECT_EQ(a.result.steps, b.result.steps) << a.name;
    EXPECT_EQ(a.trajectory.rows(), b.trajectory.rows()) << a.name;
  };
  same_run(serial.main.initial, concurrent.main.initial);
  same_run(serial.main.optimal, concurrent.main.optimal);
  same_run(serial.main.verification, concurrent.main.verification);
  ASSERT_FALSE(serial.rigid_optimal.name.empty());
  same_run(serial.rigid_optimal, concurrent.rigid_optimal);
  EXPECT_EQ(serial.main.optimisation.total_evaluations, concurrent.main.optimisation.total_evaluations);
  EXPECT_EQ(serial.rigid_optimisation.total_evaluations, concurrent.rigid_optimisation.total_evaluations);
  EXPECT_EQ(serial.main.relative_difference, concurrent.main.relative_difference);
  EXPECT_EQ(serial.failed_checks.size(), concurrent.failed_checks.size());
}

TEST(Study, OptionsAreValidated) {
  StudyOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.method = "simplex";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("hooke-jeeves"), std::string::npos) << error;
  o = StudyOptions{};
  o.boom = crane::BoomForm::kFull;
  EXPECT_FALSE(o.IsValid(&error));
  const auto r = RunRfekit("optimize --boom rigid --modes 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("contradicts"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rfekit::study
