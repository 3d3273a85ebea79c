// The command-line contract (docs/architecture.md): --help, --version, exit codes.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rfekit/version.h"
#include "tests/support/run_command.h"

namespace rfekit::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using rfekit::testing::RunRfekit;

TEST(Cli, HelpListsEveryCommandAndExitsZero) {
  const auto r = RunRfekit("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* command : {"modes", "simulate", "optimize", "verify", "bench", "reduction"}) {
    EXPECT_THAT(r.output, HasSubstr(command));
  }
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const auto r = RunRfekit("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(std::string("rfekit ") + kVersion));
}

TEST(Cli, NoArgumentsIsBadUsage) {
  const auto r = RunRfekit("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("usage: rfekit <command>"));
}

TEST(Cli, UnknownCommandExitsTwoAndNamesIt) {
  const auto r = RunRfekit("optimse");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("unknown command 'optimse'"));
  EXPECT_THAT(r.output, HasSubstr("hint: did you mean 'optimize'?"));
}

// The docs' British spelling is an alias of the command.
TEST(Cli, OptimiseIsOptimize) {
  const auto r = RunRfekit("optimise --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("usage: rfekit optimize"));
}

// Defaults are printed as written, and every command's help ends with an example.
TEST(Cli, HelpShowsDefaultsAsWrittenAndAnExample) {
  const auto r = RunRfekit("optimize --help");
  EXPECT_THAT(r.output, HasSubstr("--initial-step arg (=0.1)"));
  EXPECT_THAT(r.output, Not(HasSubstr("0.1000000")));
  for (const char* command : {"modes", "simulate", "optimize", "verify", "bench", "reduction"}) {
    EXPECT_THAT(RunRfekit(std::string(command) + " --help").output,
                HasSubstr(std::string("example:\n  rfekit ") + command))
        << command;
  }
}

// An --out that cannot be written is bad usage found before any computation: exit 2 at once,
// naming the option, nothing computed.
TEST(Cli, UnwritableOutIsRefusedBeforeAnyWork) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("rfekit_cli_out_is_a_file_" + std::to_string(::getpid()));
  std::ofstream(file) << "not a folder\n";
  for (const std::string command : {"optimize", "simulate", "reduction"}) {
    const auto r = RunRfekit(command + " --out '" + (file / "sub").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("--out '" + (file / "sub").string() + "' cannot be used"))
        << command;
    EXPECT_THAT(r.output, Not(HasSubstr("evaluations"))) << command;
  }
  const auto b = RunRfekit("bench --json '" + (file / "b.json").string() + "'");
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_THAT(b.output, HasSubstr("--json"));
  std::filesystem::remove(file);
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* command : {"modes", "simulate", "optimize", "verify", "bench", "reduction"}) {
    const auto r = RunRfekit(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::string("usage: rfekit ") + command)) << command;
    EXPECT_THAT(r.output, HasSubstr("--quiet")) << command;
  }
}

TEST(Cli, UnknownOptionExitsTwoAndNamesTheOption) {
  for (const char* command : {"modes", "simulate", "optimize", "verify", "bench", "reduction"}) {
    const auto r = RunRfekit(std::string(command) + " --no-such-option");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("no-such-option")) << command;
  }
}

TEST(Cli, AbbreviatedOptionsAreNotGuessed) {
  const auto r = RunRfekit("optimize --thread 2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("thread"));
}

}  // namespace
}  // namespace rfekit::cli
