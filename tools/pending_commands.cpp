// Subcommands whose implementation has not landed yet: they parse the options every command
// accepts, then say so and exit 2 (issue 2 allows this until the issue implementing each lands).
#include <iostream>

#include "tools/cli.h"
#include "tools/command_line.h"

namespace rfekit::tools {
namespace {
int NotYetImplemented(const char* name, const std::vector<std::string>& args) {
  po::options_description options;
  options.add_options()("out", po::value<std::string>(), "output folder")(
      "quiet", po::bool_switch(), "no progress output on stderr");
  const auto parsed = ParseCommandLine(name, "[MODEL] [options]", options, args);
  if (parsed.help_printed) return kExitSuccess;
  std::cerr << "rfekit " << name << ": not yet implemented in this version of rfekit\n";
  return kExitBadInput;
}
}  // namespace

int RunBenchCommand(const std::vector<std::string>& a) { return NotYetImplemented("bench", a); }
int RunReductionCommand(const std::vector<std::string>& a) { return NotYetImplemented("reduction", a); }

}  // namespace rfekit::tools
