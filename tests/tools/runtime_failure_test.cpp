// Failures at run time (issue 7, docs/reliability.md): a diverging simulation exits with code 1 and
// a message naming the time, the step and the offending state component; the RK4 stability limit
// predicted from the model agrees with the modal analysis; a run killed with SIGINT/SIGTERM (at
// any moment, including while it writes its outputs) leaves the earlier results of its output
// folder intact or complete new ones, and no temporary file.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/files.h"
#include "tests/support/run_command.h"

namespace rfekit::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using rfekit::testing::CommandResult;
using rfekit::testing::RunRfekit;

const fs::path kDataDir = RFEKIT_TEST_DATA_DIR;

fs::path FreshDir(const std::string& name) {
  return rfekit::testing::FreshTempDir("runtime_failure", name, false);
}

using rfekit::testing::ReadAll;

std::map<std::string, std::string> ReadFolder(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    files[e.path().filename().string()] = ReadAll(e.path());
  }
  return files;
}

// The full 20-sde boom integrated by RK4 at the model's dt = 1 ms: far above RK4's limit
// 2.78 / omega_max (omega_max ~ 7e3 rad/s), so the state blows up within a few steps.
const std::string kDivergingSimulate =
    "simulate --boom full --integrator rk4 --dt 1e-3 --drive '" +
    (kDataDir / "drive_good.csv").string() + "'";

TEST(RuntimeFailure, DivergenceExitsOneNamingTimeStepAndComponent) {
  const fs::path out = FreshDir("diverge");
  const CommandResult r = RunRfekit(kDivergingSimulate + " --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("rfekit simulate: run failed: simulation failed: non-finite state"));
  // Time, step and the offending component of the state vector.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(at t = [0-9.e-]+ s, step [0-9]+: \w+ \(x\[[0-9]+\]\))")))
      << r.output;
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("Omega")));  // no objective printed as if valid
  fs::remove_all(out);
}

TEST(RuntimeFailure, DivergenceIsReportedUnderQuietToo) {
  const fs::path out = FreshDir("diverge_quiet");
  const CommandResult r = RunRfekit(kDivergingSimulate + " --quiet --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("run failed: simulation failed: non-finite state at t = "));
  fs::remove_all(out);
}

// The warning's limit is 2.78 / omega_max; omega_max from `rfekit modes` (the modal analysis of the
// same clamped boom, an independent eigen-solver path) must give the same step.
TEST(RuntimeFailure, Rk4StabilityLimitIsPredictedFromTheHighestFrequencyOfTheModel) {
  const fs::path out = FreshDir("limit");
  const CommandResult r = RunRfekit(kDivergingSimulate + " --out '" + out.string() + "'");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m,
                                std::regex(R"(RK4 step 0\.001 s is above the stability limit ([0-9.e-]+) s of the model's highest frequency ([0-9.e+]+) rad/s)")))
      << r.output;
  const double limit = std::stod(m[1].str());
  const double omega = std::stod(m[2].str());

  const CommandResult modes = RunRfekit("modes --elements 20 --modes 20 --method dense --json -");
  ASSERT_EQ(modes.exit_code, 0) << modes.output;
  const nlohmann::json json = nlohmann::json::parse(modes.output);
  const double f_max = json["frequencies_hz"].back().get<double>();
  const double omega_max = 2.0 * std::numbers::pi * f_max;
  // The warning prints 6 significant digits; both paths solve the same 20x20 eigenproblem.
  constexpr double kPrintedRelativeTolerance = 1e-5;
  EXPECT_NEAR(omega, omega_max, kPrintedRelativeTolerance * omega_max);
  constexpr double kRk4ImaginaryAxisLimit = 2.78;  // h omega <= 2 sqrt(2) = 2.828, margin 2 %
  EXPECT_NEAR(limit, kRk4ImaginaryAxisLimit / omega_max, kPrintedRelativeTolerance * limit);
  EXPECT_LT(limit, 1e-3);
  fs::remove_all(out);
}

// Without --drive (the model's initial drive) the RK4 stability prediction is reported before
// integrating, as the issue asks (it used to be lost when building the drive problem simulated
// the initial drive and threw on the divergence first).
TEST(RuntimeFailure, StabilityLimitIsReportedBeforeIntegratingTheInitialDrive) {
  const fs::path out = FreshDir("limit_initial");
  const CommandResult r =
      RunRfekit("simulate --boom full --integrator rk4 --dt 1e-3 --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("above the stability limit"));
  EXPECT_LT(r.output.find("stability limit 0.000"), r.output.find("run failed")) << r.output;
  fs::remove_all(out);
}

// A failed simulate run writes nothing: summary.json and trajectory.csv of an earlier successful
// run in the same folder stay as they were (issue 7; failed runs used to replace them by their
// failure record).
TEST(RuntimeFailure, FailedRunLeavesEarlierResultsIntact) {
  const fs::path out = FreshDir("keep");
  ASSERT_EQ(RunRfekit("simulate --boom rigid --quiet --out '" + out.string() + "'").exit_code, 0);
  const auto before = ReadFolder(out);
  // trajectory.csv, summary.json, report.html and the figures.
  ASSERT_GE(before.size(), 3u);
  ASSERT_TRUE(before.count("trajectory.csv") && before.count("summary.json") &&
              before.count("report.html"));
  EXPECT_EQ(RunRfekit(kDivergingSimulate + " --quiet --out '" + out.string() + "'").exit_code, 1);
  EXPECT_EQ(ReadFolder(out), before);
  fs::remove_all(out);
}

// An optimisation whose model diverges from the first evaluation (dt = 50 ms on the modal boom)
// fails with exit code 1 and writes no result.
TEST(RuntimeFailure, OptimisationOnADivergingModelFailsAndWritesNothing) {
  const fs::path dir = FreshDir("optimize_diverge");
  fs::create_directories(dir);
  std::string model = ReadAll(fs::path(RFEKIT_SOURCE_DIR) / "examples" / "onshore.toml");
  model = std::regex_replace(model, std::regex(R"(\ndt = 1e-3 )"), "\ndt = 0.05 ");
  model = std::regex_replace(model, std::regex(R"(\noutput_dt = 0.01 )"), "\noutput_dt = 0.05 ");
  ASSERT_THAT(model, HasSubstr("\ndt = 0.05 "));
  std::ofstream(dir / "diverging.toml") << model;
  const fs::path out = dir / "out";
  const CommandResult r = RunRfekit("optimize '" + (dir / "diverging.toml").string() +
                                    "' --max-evaluations 20 --no-rigid --threads 1 --quiet --out '" +
                                    out.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("run failed"));
  EXPECT_THAT(r.output, HasSubstr("non-finite state at t = "));
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Interrupted runs.

// Starts `rfekit ARGS...` as a child process (stdout/stderr to /dev/null).
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string binary = RFEKIT_BINARY;
  argv.push_back(binary.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null != nullptr) {
      ::dup2(::fileno(null), STDOUT_FILENO);
      ::dup2(::fileno(null), STDERR_FILENO);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// A short study: every evaluation cheap, 10 output files (CSV, figures, report, summary).
std::vector<std::string> ShortStudy(const fs::path& out) {
  return {"optimize", "--max-evaluations", "8", "--no-rigid", "--threads", "1", "--elements", "10",
          "--quiet", "--out", out.string()};
}

bool IsTemporary(const std::string& name) { return name.find(".tmp.") != std::string::npos; }

// Kills the study with SIGTERM / SIGINT at delays spread over its whole duration (most of them in
// its last part, where it writes its outputs). After each kill every file of the folder is the
// earlier result or the complete new one; no temporary remains (with `check_figures` false,
// temporaries of the gnuplot figures are tolerated: see the DISABLED_ test below).
void KillSweep(bool check_figures) {
  const fs::path base = FreshDir("interrupt");
  const fs::path reference_dir = base / "reference";
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t ref = Spawn(ShortStudy(reference_dir));
  int status = 0;
  ASSERT_EQ(::waitpid(ref, &status, 0), ref);
  // 8 evaluations may leave the optimum infeasible (exit code 3): the outputs are written all the
  // same, which is what the sweep needs.
  ASSERT_TRUE(WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3)) << status;
  const int reference_status = status;
  const double duration = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto reference = ReadFolder(reference_dir);
  ASSERT_GE(reference.size(), 5u);
  ASSERT_TRUE(reference.count("summary.json"));

  // Earlier results: one sentinel per output file.
  std::map<std::string, std::string> earlier;
  for (const auto& [name, content] : reference) earlier[name] = "earlier " + name + "\n";

  constexpr int kKills = 8;
  int killed = 0;
  for (int k = 0; k < kKills; ++k) {
    SCOPED_TRACE("kill " + std::to_string(k));
    const fs::path out = base / ("run" + std::to_string(k));
    fs::create_directories(out);
    for (const auto& [name, content] : earlier) std::ofstream(out / name) << content;
    // Fractions 0.2 .. 0.93 of the reference duration, denser towards the end (the writes).
    const double fraction = 0.2 + 0.75 * std::sqrt((k + 0.5) / kKills);
    const pid_t pid = Spawn(ShortStudy(out));
    std::this_thread::sleep_for(std::chrono::duration<double>(fraction * duration));
    const int signal_number = k % 2 == 0 ? SIGTERM : SIGINT;
    ::kill(pid, signal_number);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "terminated by signal " << WTERMSIG(status);
    const int code = WEXITSTATUS(status);
    // Finished (0, or 3: the 8-evaluation optimum may be infeasible) or killed.
    const int finished = WEXITSTATUS(reference_status);
    EXPECT_TRUE(code == finished || code == 128 + signal_number) << code;
    if (code != finished) ++killed;

    for (const auto& [name, content] : ReadFolder(out)) {
      if (IsTemporary(name)) {
        const bool figure = name.find(".png.tmp.") != std::string::npos;
        EXPECT_TRUE(figure && !check_figures) << name << " left behind";
        continue;
      }
      ASSERT_TRUE(reference.count(name)) << "unexpected file " << name;
      if (content == earlier[name]) continue;
      if (name == "summary.json" || name == "report.html") {
        // Complete new files, with run-dependent wall times: summary.json parses and holds the
        // verification; report.html is closed.
        if (name == "summary.json") {
          const auto json = nlohmann::json::parse(content, nullptr, /*allow_exceptions=*/false);
          EXPECT_FALSE(json.is_discarded()) << "summary.json is not complete JSON";
          EXPECT_TRUE(json.contains("verification"));
        } else {
          EXPECT_THAT(content, HasSubstr("</html>"));
        }
      } else {
        EXPECT_EQ(content.size(), reference.at(name).size()) << name << " is not complete";
        EXPECT_TRUE(content == reference.at(name)) << name << " differs from the complete result";
      }
    }
    fs::remove_all(out);
  }
  // On a busy machine run times vary: a run may finish before its kill (then its results are
  // complete, checked above), but the sweep must have interrupted some.
  EXPECT_GE(killed, 1) << "no kill landed while the study ran";
  fs::remove_all(base);
}

TEST(Interrupt, KilledStudyLeavesEarlierOrCompleteResultsAndNoTemporaries) { KillSweep(false); }

// gnuplot draws each figure into ".NAME.png.tmp.PID"; the temporary and the gnuplot child are
// registered with the interrupt handler (PendingTemporary), so no figure temporary survives.
TEST(Interrupt, KilledStudyLeavesNoFigureTemporaries) { KillSweep(true); }

// A file-size limit during the outputs (ulimit -f: EFBIG, SIGXFSZ ignored) and an output folder
// that becomes read-only or vanishes mid-run are write errors like any other: exit 1 naming the
// file and the reason, no temporary left, and every file whole — the earlier run's (the same
// study, so the same bytes) or the new one's.
TEST(DiskFaults, AFileSizeLimitEndsWithAClearErrorAndNoPartialFile) {
  const fs::path base = FreshDir("disk_full");
  const fs::path out = base / "out";
  std::string args;
  for (const auto& a : ShortStudy(out)) args += " '" + a + "'";
  const CommandResult first = RunRfekit(args);
  ASSERT_TRUE(first.exit_code == 0 || first.exit_code == 3) << first.output;
  const auto reference = ReadFolder(out);
  // 40 blocks of 512 bytes: drive.csv fits, the trajectories (about 170 kB) do not.
  const CommandResult limited = rfekit::testing::RunShell("ulimit -f 40; '" +
                                                          std::string(RFEKIT_BINARY) + "'" + args);
  EXPECT_EQ(limited.exit_code, 1) << limited.output;
  EXPECT_THAT(limited.output, HasSubstr("run failed: cannot write '" + out.string()));
  EXPECT_THAT(limited.output, HasSubstr("File too large"));
  const auto after = ReadFolder(out);
  EXPECT_EQ(after.size(), reference.size());
  for (const auto& [name, content] : after) {
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    if (reference.count(name) && name != "summary.json" && name != "report.html") {
      EXPECT_EQ(content.size(), reference.at(name).size()) << name;
    }
  }
  EXPECT_EQ(after.at("summary.json").size(), reference.at("summary.json").size());
  fs::remove_all(base);
}

TEST(DiskFaults, AVanishedOutputFolderIsAWriteErrorNamingIt) {
  const fs::path base = FreshDir("vanished");
  const fs::path out = base / "out";
  // The folder is replaced by a file while the study runs (after the check before any work,
  // which creates nothing: the swap lands while it computes, or between its writes).
  std::string args;
  for (const auto& a : ShortStudy(out)) args += " '" + a + "'";
  const CommandResult r = rfekit::testing::RunShell(
      "(('" + std::string(RFEKIT_BINARY) + "'" + args + ") 2>&1 & pid=$!; " +
      "for i in $(seq 1 200); do [ -d '" + out.string() + "' ] && break; sleep 0.01; done; " +
      "rm -rf '" + out.string() + "'; echo x > '" + out.string() + "'; wait $pid)");
  // Either the study wrote before the swap (and then the swap removed it), or it fails naming
  // the path; never a crash, never a temporary next to the file.
  if (r.exit_code != 0 && r.exit_code != 3) {
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr(out.string()));
  }
  for (const auto& e : fs::directory_iterator(base)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
  fs::remove_all(base);
}

}  // namespace
}  // namespace rfekit::cli
