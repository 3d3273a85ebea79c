#pragma once
// Shared option handling of the subcommands: parse with Boost.Program_options, print --help,
// and the options every command accepts (--out, --quiet).

#include <optional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "crane/onshore_crane.h"

namespace rfekit::tools {

namespace po = boost::program_options;

struct ParsedCommandLine {
  po::variables_map options;
  std::optional<std::string> model;  // the positional MODEL argument, when given
  bool help_printed = false;         // --help was asked for and printed: exit 0
};

// Parses `args` of `rfekit COMMAND`. `usage` is the synopsis line printed by --help. Adds
// --help; at most one positional argument (MODEL). Throws po::error / UsageError on bad usage.
ParsedCommandLine ParseCommandLine(const std::string& command, const std::string& usage,
                                   const po::options_description& options,
                                   const std::vector<std::string>& args);

// --variant: "torque" or "acceleration"; throws UsageError otherwise.
crane::DriveVariant ParseVariant(const std::string& text);

// Throws UsageError("--NAME must be ...") unless low <= value <= high.
void RequireRange(const std::string& option, double value, double low, double high);

}  // namespace rfekit::tools
