// The command-line contract (docs/architecture.md): --help, --version, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rfekit/version.h"
#include "tests/support/run_command.h"

namespace rfekit::cli {
namespace {

using ::testing::HasSubstr;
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
  const auto r = RunRfekit("optimise");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("unknown command 'optimise'"));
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
