#include "tools/command_line.h"

#include <cmath>
#include <iostream>
#include <sstream>

#include "tools/cli.h"

namespace rfekit::tools {

ParsedCommandLine ParseCommandLine(const std::string& command, const std::string& usage,
                                   const po::options_description& options,
                                   const std::vector<std::string>& args) {
  po::options_description all("options");
  all.add_options()("help,h", "print this help and exit");
  all.add(options);
  po::options_description hidden;
  hidden.add_options()("model", po::value<std::string>(), "model file");
  po::options_description parse_set;
  parse_set.add(all).add(hidden);
  po::positional_options_description positional;
  positional.add("model", 1);

  ParsedCommandLine parsed;
  // No guessing of abbreviated options: `--thread 2` is an error, not a silent `--threads 2`.
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  po::store(po::command_line_parser(args).options(parse_set).positional(positional).style(style).run(),
            parsed.options);
  if (parsed.options.count("help")) {
    std::cout << "usage: rfekit " << command << " " << usage << "\n\n" << all << "\n";
    parsed.help_printed = true;
    return parsed;
  }
  po::notify(parsed.options);
  if (parsed.options.count("model")) parsed.model = parsed.options["model"].as<std::string>();
  return parsed;
}

crane::DriveVariant ParseVariant(const std::string& text) {
  if (text == "torque") return crane::DriveVariant::kTorque;
  if (text == "acceleration") return crane::DriveVariant::kAcceleration;
  throw UsageError("--variant must be torque or acceleration, got '" + text + "'");
}

void RequireRange(const std::string& option, double value, double low, double high) {
  if (!std::isfinite(value) || value < low || value > high) {
    std::ostringstream os;
    os << "--" << option << " must be in [" << low << ", " << high << "], got " << value;
    throw UsageError(os.str());
  }
}

}  // namespace rfekit::tools
