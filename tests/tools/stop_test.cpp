// Cancellation (issue 16: Ctrl-C in the Python API): study::StudyOptions::stop and
// crane::SimulationOptions::stop end a run at its next step with ok = false and "stopped", and
// a study stops instead of finishing its budget; a flag that stays false changes nothing.
#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "crane/simulator.h"
#include "tools/io/model_file.h"
#include "tools/study/solve.h"

namespace rfekit::study {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(Stop, ASetFlagEndsASimulationAtItsFirstStep) {
  const io::LoadedModel file = io::LoadBuiltinModel();
  const auto model = file.crane->Build({crane::BoomForm::kModal, 3, 0, "torque"});
  const crane::DriveProblem problem = file.crane->Problem(*model);
  std::atomic<bool> stop{true};
  crane::SimulationOptions options;
  options.stop = &stop;
  const StudyRun run = SimulateDrives(*model, problem.criteria,
                                      problem.parameterisation.Build(problem.initial_decision),
                                      options, "stopped", true);
  EXPECT_FALSE(run.result.ok);
  EXPECT_TRUE(run.result.stopped);
  EXPECT_EQ(run.result.integration.message, "stopped");
  EXPECT_EQ(run.result.steps, 0);
  // A flag that stays false: the same numbers as no flag.
  stop = false;
  const StudyRun free_run = SimulateDrives(*model, problem.criteria,
                                           problem.parameterisation.Build(problem.initial_decision),
                                           options, "free", false);
  const StudyRun plain = SimulateDrives(*model, problem.criteria,
                                        problem.parameterisation.Build(problem.initial_decision),
                                        crane::SimulationOptions(), "plain", false);
  ASSERT_TRUE(free_run.result.ok);
  EXPECT_FALSE(free_run.result.stopped);
  EXPECT_EQ(free_run.result.objective, plain.result.objective);
  EXPECT_EQ(free_run.result.steps, plain.result.steps);
}

TEST(Stop, AFlagSetDuringAStudyStopsItPromptly) {
  const io::LoadedModel file = io::LoadBuiltinModel();
  StudyOptions options;
  options.starts = 100;  // 100 x 600 evaluations: minutes of work without the flag
  options.threads = 2;
  std::atomic<bool> stop{false};
  options.stop = &stop;
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  const auto start = std::chrono::steady_clock::now();
  StudySummary summary;
  Solve(options, Study{file.crane.get(), std::nullopt}, &summary);
  const double seconds = SecondsSince(start);
  setter.join();
  EXPECT_FALSE(summary.ok);
  EXPECT_TRUE(summary.stopped);
  EXPECT_EQ(summary.message, "stopped");
  EXPECT_TRUE(summary.main.stopped);
  EXPECT_TRUE(summary.rigid_optimal.name.empty());  // the rigid study is not started
  EXPECT_LT(seconds, 2.0);  // 0.3 s, then the candidates in flight (ms each)
}

TEST(Stop, AFlagThatStaysFalseChangesNoResult) {
  const io::LoadedModel file = io::LoadBuiltinModel();
  StudyOptions options;
  options.max_evaluations = 20;
  options.verify = false;
  const CaseResult plain = RunCase(Study{file.crane.get(), std::nullopt}, options);
  std::atomic<bool> stop{false};
  options.stop = &stop;
  const CaseResult flagged = RunCase(Study{file.crane.get(), std::nullopt}, options);
  ASSERT_TRUE(plain.ok && flagged.ok);
  EXPECT_FALSE(flagged.stopped);
  EXPECT_EQ(plain.optimal.result.objective, flagged.optimal.result.objective);
  EXPECT_EQ(plain.optimal.decision, flagged.optimal.decision);
}

}  // namespace
}  // namespace rfekit::study
