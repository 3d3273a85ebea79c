#pragma once
// Option handling of the subcommands: one place that declares every option with what it expects
// (type, unit, range), parses with Boost.Program_options, prints --help, and reports every
// problem naming the option as the user typed it ("--dt must be in [1e-07, 0.1] s, got 5";
// "--dt expects a number (s), got 'abc'").

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "crane/crane_definition.h"
#include "tools/io/model_file.h"
#include "tools/study/checks.h"
#include "tools/study/solve.h"

namespace rfekit::cli {

namespace po = boost::program_options;

class OptionSet {
 public:
  OptionSet& Flag(const std::string& name, const std::string& help);
  OptionSet& Text(const std::string& name, const std::string& help,
                  std::optional<std::string> fallback = std::nullopt);
  OptionSet& Integer(const std::string& name, const std::string& help,
                     std::optional<int> fallback = std::nullopt);
  OptionSet& Unsigned(const std::string& name, const std::string& help, std::uint64_t fallback);
  // An option that may be given several times (--axis A=1,2 --axis B=3): its values in order.
  OptionSet& TextList(const std::string& name, const std::string& help);
  // A number with its unit ("s", "-").
  OptionSet& Real(const std::string& name, const std::string& unit, const std::string& help,
                  std::optional<double> fallback = std::nullopt);

  const po::options_description& description() const { return description_; }
  // "an integer", "a number (s)", ...
  std::string Expected(const std::string& name) const;

  // What each option holds, for code that reads every option of a set (the CLI-parser fuzz
  // target): name -> kind.
  enum class Kind { kFlag, kText, kTextList, kInteger, kUnsigned, kReal };
  const std::map<std::string, Kind>& Kinds() const { return kinds_; }

 private:
  po::options_description description_{"options"};
  std::map<std::string, std::string> expected_;
  std::map<std::string, Kind> kinds_;
};

// A subcommand's command line: its name ("simulate", "map build"), synopsis, example and options.
// Each command builds its own (the *Spec functions of cli.h) and parses with it; the CLI-parser
// fuzz target (tests/fuzz/command_line_fuzzer.cpp) parses with every one of them.
struct CommandSpec {
  std::string command;
  std::string usage;    // the synopsis after "rfekit COMMAND"
  std::string example;  // an example invocation, printed by --help
  OptionSet options;
};

class ParsedCommandLine {
 public:
  std::optional<std::string> model;  // the positional MODEL argument, when given
  bool help_printed = false;         // --help was asked for and printed: exit 0

  bool Has(const std::string& name) const { return vm_.count(name) > 0; }
  bool Given(const std::string& name) const { return Has(name) && !vm_[name].defaulted(); }
  bool Flag(const std::string& name) const { return vm_[name].as<bool>(); }
  std::string Text(const std::string& name) const { return vm_[name].as<std::string>(); }
  std::uint64_t Unsigned(const std::string& name) const { return vm_[name].as<std::uint64_t>(); }
  // The values of a TextList option (empty when not given).
  std::vector<std::string> TextList(const std::string& name) const {
    return Has(name) ? vm_[name].as<std::vector<std::string>>() : std::vector<std::string>{};
  }
  // Throw UsageError("--NAME must be in [low, high], got value") when out of range.
  int Integer(const std::string& name, int low, int high) const;
  double Real(const std::string& name, double low, double high) const;
  // One of `choices`, else UsageError("--NAME must be one of a, b, got 'x'").
  std::string Choice(const std::string& name, const std::vector<std::string>& choices) const;

  po::variables_map vm_;
  const OptionSet* options_ = nullptr;
};

// Parses `args` of `rfekit COMMAND`. `usage` is the synopsis line printed by --help, `example`
// an example invocation. Adds --help; at most one positional argument (MODEL). Throws
// UsageError on bad usage, naming the option.
ParsedCommandLine ParseCommandLine(const std::string& command, const std::string& usage,
                                   const OptionSet& options, const std::vector<std::string>& args,
                                   const std::string& example = {});

// The same with a command's spec; `spec` must outlive the result.
ParsedCommandLine ParseCommandLine(const CommandSpec& spec, const std::vector<std::string>& args);

// Throws UsageError("--NAME must be ...") unless low <= value <= high.
void RequireRange(const std::string& option, double value, double low, double high);

// The model a command runs: the MODEL file, or the built-in default model.
io::LoadedModel LoadCommandModel(const ParsedCommandLine& parsed);

// --variant for `crane` ("" = its default); UsageError naming its variants otherwise.
std::string ParseVariant(const crane::CraneDefinition& crane, const std::string& text);

// --boom / --modes (with --elements checked against the boom): the model options of a form.
// `allow_full` false: only the reduced forms (the optimisation's).
crane::ModelOptions ParseForm(const ParsedCommandLine& parsed, const crane::CraneDefinition& crane,
                              bool allow_full);

int DefaultThreads();

// Checks before any work that the folder of option `option` (e.g. "out") can be written, creating
// it when missing; UsageError naming the option, the folder and the reason otherwise (exit 2).
void CheckOutputFolder(const std::string& option, const std::filesystem::path& folder);

// After the outputs are written: prints each failed check on stderr ("rfekit COMMAND: check
// failed: ...", with its likely cause) and returns kExitCheckFailed, or kExitSuccess when none
// failed.
int ReportFailedChecks(const std::string& command, const std::vector<study::FailedCheck>& failed);

// `rfekit optimize --robust-phase K` (tools/cli/robust_phase_command.cpp): the worst case over K
// start phases; `study` resolved.
int RunRobustPhase(const ParsedCommandLine& parsed, const io::LoadedModel& file,
                   const study::StudyOptions& study);

}  // namespace rfekit::cli
