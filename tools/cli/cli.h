#pragma once
// The `rfekit` command line: one entry per subcommand (docs/architecture.md). Each command parses
// its own options with Boost.Program_options and returns an exit code:
//   0 success, 1 a run that failed (divergence, solver failure), 2 bad usage or bad input,
//   3 outputs written but the result fails a check the user relies on.

#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace rfekit::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;
// Outputs written, but the result fails a check the user relies on (tools/study/checks.h).
inline constexpr int kExitCheckFailed = 3;

// Thrown for bad command-line usage (unknown option, wrong type, out-of-range or contradictory
// options). Mapped to exit code 2; the message names the option.
// Control characters of the message (an argument quoted back) are escaped (io::PrintableText).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message);
};

// Thrown when a run fails (divergence, solver failure): exit code 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;     // e.g. "modes"
  std::string synopsis; // one line for `rfekit --help`
  // Runs the command on its arguments (the words after the command name).
  std::function<int(const std::vector<std::string>& args)> run;
};

// All subcommands, in the order `rfekit --help` lists them.
const std::vector<Command>& Commands();

// Runs `rfekit ARGS...` (argv without the program name) and returns the exit code; every error is
// reported on stderr as "rfekit: error: ..." and mapped to its exit code.
int RunCli(const std::vector<std::string>& args);

// The command implementations (tools/cli/<name>_command.cpp).
int RunModesCommand(const std::vector<std::string>& args);
int RunSimulateCommand(const std::vector<std::string>& args);
int RunOptimizeCommand(const std::vector<std::string>& args);
int RunVerifyCommand(const std::vector<std::string>& args);
int RunBenchCommand(const std::vector<std::string>& args);
int RunReductionCommand(const std::vector<std::string>& args);
int RunMapCommand(const std::vector<std::string>& args);  // map build, map query

struct CommandSpec;  // tools/cli/command_line.h

// Each command's command line (name, synopsis, example, options), as its Run*Command parses it.
CommandSpec ModesSpec();
CommandSpec SimulateSpec(bool verify);  // verify: `rfekit verify`
CommandSpec OptimizeSpec();
CommandSpec BenchSpec();
CommandSpec ReductionSpec();
CommandSpec MapBuildSpec();
CommandSpec MapQuerySpec();
// All of them, in the order of Commands() (map build and map query for map).
std::vector<CommandSpec> AllCommandSpecs();

}  // namespace rfekit::cli
