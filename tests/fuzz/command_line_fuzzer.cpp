// libFuzzer target: the command-line parser (tools/cli/command_line.cpp) with the option set of
// every subcommand (cli::AllCommandSpecs, the sets the commands parse with). The first byte picks
// the command, the rest is split at '\n' into arguments. Any argument list must either parse —
// and then every declared option reads back as its declared type without an exception — or throw
// cli::UsageError with a one-line, non-empty message free of control characters (arguments are
// quoted back escaped). Anything else (another exception, Boost's bad_any_cast, a crash, a
// sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"

namespace {

using rfekit::cli::OptionSet;

void Check(bool condition) {
  if (!condition) std::abort();
}

void CheckMessage(const rfekit::cli::UsageError& e) {
  const std::string what = e.what();
  Check(!what.empty());
  for (const char ch : what) {
    const auto c = static_cast<unsigned char>(ch);
    Check(c >= 0x20 && c != 0x7f);
  }
}

// Reads every declared option as its kind; a range error names the option.
void ReadAll(const rfekit::cli::CommandSpec& spec, const rfekit::cli::ParsedCommandLine& parsed) {
  constexpr double kHuge = std::numeric_limits<double>::max();
  for (const auto& [name, kind] : spec.options.Kinds()) {
    if (kind == OptionSet::Kind::kFlag) {
      (void)parsed.Flag(name);
      continue;
    }
    if (kind == OptionSet::Kind::kTextList) {
      (void)parsed.TextList(name);
      continue;
    }
    if (!parsed.Has(name)) continue;
    try {
      switch (kind) {
        case OptionSet::Kind::kText: (void)parsed.Text(name); break;
        case OptionSet::Kind::kInteger: (void)parsed.Integer(name, -1000, 1000); break;
        case OptionSet::Kind::kUnsigned: (void)parsed.Unsigned(name); break;
        case OptionSet::Kind::kReal: (void)parsed.Real(name, -kHuge, kHuge); break;
        default: break;
      }
    } catch (const rfekit::cli::UsageError& e) {
      CheckMessage(e);
      Check(std::string(e.what()).find("--" + name) != std::string::npos);
    }
  }
  (void)parsed.Flag("strict");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<rfekit::cli::CommandSpec> specs = rfekit::cli::AllCommandSpecs();
  if (size == 0) return 0;
  const rfekit::cli::CommandSpec& spec = specs[data[0] % specs.size()];
  std::vector<std::string> args;
  std::string current;
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current += static_cast<char>(data[i]);
    }
  }
  if (size > 1) args.push_back(current);
  // --help writes the help to stdout; keep the fuzzer's output readable.
  std::ostringstream help;
  std::streambuf* const out = std::cout.rdbuf(help.rdbuf());
  try {
    const rfekit::cli::ParsedCommandLine parsed = rfekit::cli::ParseCommandLine(spec, args);
    std::cout.rdbuf(out);
    if (!parsed.help_printed) ReadAll(spec, parsed);
  } catch (const rfekit::cli::UsageError& e) {
    std::cout.rdbuf(out);
    CheckMessage(e);
  }
  std::cout.rdbuf(out);
  return 0;
}
