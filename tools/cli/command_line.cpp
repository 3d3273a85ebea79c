#include "tools/cli/command_line.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "tools/cli/cli.h"
#include "tools/io/input_error.h"
#include "tools/io/output.h"
#include "tools/io/plausibility.h"

namespace rfekit::cli {

OptionSet& OptionSet::Flag(const std::string& name, const std::string& help) {
  description_.add_options()(name.c_str(), po::bool_switch(), help.c_str());
  expected_[name] = "no value";
  kinds_[name] = Kind::kFlag;
  return *this;
}

OptionSet& OptionSet::Text(const std::string& name, const std::string& help,
                           std::optional<std::string> fallback) {
  auto* v = po::value<std::string>();
  if (fallback) v->default_value(*fallback);
  description_.add_options()(name.c_str(), v, help.c_str());
  expected_[name] = "a value";
  kinds_[name] = Kind::kText;
  return *this;
}

OptionSet& OptionSet::TextList(const std::string& name, const std::string& help) {
  description_.add_options()(name.c_str(), po::value<std::vector<std::string>>()->composing(),
                             help.c_str());
  expected_[name] = "a value";
  kinds_[name] = Kind::kTextList;
  return *this;
}

OptionSet& OptionSet::Integer(const std::string& name, const std::string& help,
                              std::optional<int> fallback) {
  auto* v = po::value<int>();
  if (fallback) v->default_value(*fallback);
  description_.add_options()(name.c_str(), v, help.c_str());
  expected_[name] = "an integer";
  kinds_[name] = Kind::kInteger;
  return *this;
}

OptionSet& OptionSet::Unsigned(const std::string& name, const std::string& help,
                               std::uint64_t fallback) {
  description_.add_options()(name.c_str(), po::value<std::uint64_t>()->default_value(fallback),
                             help.c_str());
  expected_[name] = "a non-negative integer";
  kinds_[name] = Kind::kUnsigned;
  return *this;
}

OptionSet& OptionSet::Real(const std::string& name, const std::string& unit,
                           const std::string& help, std::optional<double> fallback) {
  auto* v = po::value<double>();
  // Shown as written ("0.1"), not as Boost's 17 digits ("0.10000000000000001").
  if (fallback) v->default_value(*fallback, io::FormatNumber(*fallback));
  const std::string text = help + (unit == "-" ? "" : " [" + unit + "]");
  description_.add_options()(name.c_str(), v, text.c_str());
  expected_[name] = unit == "-" ? "a number" : "a number (" + unit + ")";
  kinds_[name] = Kind::kReal;
  return *this;
}

std::string OptionSet::Expected(const std::string& name) const {
  const auto it = expected_.find(name);
  return it == expected_.end() ? "a valid value" : it->second;
}

int ParsedCommandLine::Integer(const std::string& name, int low, int high) const {
  const int v = vm_[name].as<int>();
  RequireRange(name, v, low, high);
  return v;
}

double ParsedCommandLine::Real(const std::string& name, double low, double high) const {
  const double v = vm_[name].as<double>();
  RequireRange(name, v, low, high);
  return v;
}

std::string ParsedCommandLine::Choice(const std::string& name,
                                      const std::vector<std::string>& choices) const {
  const std::string v = Text(name);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  }
  throw UsageError("--" + name + " must be " + list + ", got '" + v + "'");
}

namespace {

// Boost 1.74's error messages substitute placeholders (%value%, %canonical_option%, ...) in a loop
// that never ends when the user's token itself holds one: `rfekit simulate --dt %value%` hung
// (found by the command-line fuzzer, tests/fuzz/regressions/command_line/). Boost therefore never
// sees a '%': each is swapped for a private-use character (U+E000) in the arguments and swapped
// back in every text value and message.
constexpr std::string_view kPercent = "%";
constexpr std::string_view kPercentStandIn = "\xEE\x80\x80";

std::string Swap(std::string_view text, std::string_view from, std::string_view to) {
  std::string out;
  out.reserve(text.size());
  size_t start = 0;
  for (size_t at = text.find(from); at != std::string_view::npos; at = text.find(from, start)) {
    out.append(text.substr(start, at - start)).append(to);
    start = at + from.size();
  }
  out.append(text.substr(start));
  return out;
}

void RestorePercent(po::variables_map& vm) {
  for (auto& [name, variable] : vm) {
    boost::any& value = variable.value();
    if (auto* text = boost::any_cast<std::string>(&value)) {
      *text = Swap(*text, kPercentStandIn, kPercent);
    } else if (auto* list = boost::any_cast<std::vector<std::string>>(&value)) {
      for (auto& item : *list) item = Swap(item, kPercentStandIn, kPercent);
    }
  }
}

}  // namespace

ParsedCommandLine ParseCommandLine(const std::string& command, const std::string& usage,
                                   const OptionSet& options, const std::vector<std::string>& raw_args,
                                   const std::string& example) {
  std::vector<std::string> args;
  for (const auto& a : raw_args) args.push_back(Swap(a, kPercent, kPercentStandIn));
  po::options_description all("options");
  all.add_options()("help,h", "print this help and exit")(
      "strict", po::bool_switch(), "plausibility warnings of the model file are errors (exit 2)");
  all.add(options.description());
  po::options_description hidden;
  hidden.add_options()("model", po::value<std::string>(), "model file");
  po::options_description parse_set;
  parse_set.add(all).add(hidden);
  po::positional_options_description positional;
  positional.add("model", 1);

  ParsedCommandLine parsed;
  parsed.options_ = &options;
  // No guessing of abbreviated options: `--thread 2` is an error, not a silent `--threads 2`.
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  try {
    po::store(po::command_line_parser(args).options(parse_set).positional(positional).style(style).run(),
              parsed.vm_);
    if (parsed.vm_.count("help")) {
      std::cout << "usage: rfekit " << command << " " << usage << "\n\n" << all << "\n";
      if (!example.empty()) std::cout << "example:\n  " << example << "\n";
      parsed.help_printed = true;
      return parsed;
    }
    po::notify(parsed.vm_);
    RestorePercent(parsed.vm_);
  } catch (const po::invalid_option_value& e) {
    std::string name = Swap(e.get_option_name(), kPercentStandIn, kPercent);
    while (!name.empty() && name.front() == '-') name.erase(0, 1);
    std::string value = Swap(e.what(), kPercentStandIn, kPercent);
    const auto a = value.find("('"), b = value.find("')");
    value = a != std::string::npos && b != std::string::npos && b > a ? value.substr(a + 2, b - a - 2) : "?";
    throw UsageError("--" + name + " expects " + options.Expected(name) + ", got '" + value + "'");
  } catch (const po::error& e) {
    throw UsageError(Swap(e.what(), kPercentStandIn, kPercent));
  }
  if (parsed.vm_.count("model")) parsed.model = parsed.vm_["model"].as<std::string>();
  return parsed;
}

ParsedCommandLine ParseCommandLine(const CommandSpec& spec, const std::vector<std::string>& args) {
  return ParseCommandLine(spec.command, spec.usage, spec.options, args, spec.example);
}

void RequireRange(const std::string& option, double value, double low, double high) {
  if (!std::isfinite(value) || value < low || value > high) {
    std::ostringstream os;
    os << "--" << option << " must be in [" << low << ", " << high << "], got " << value;
    throw UsageError(os.str());
  }
}

io::LoadedModel LoadCommandModel(const ParsedCommandLine& parsed) {
  io::LoadedModel model = parsed.model ? io::LoadModel(*parsed.model) : io::LoadBuiltinModel();
  // Valid but implausible values (a unit mistake, usually) before any work: warnings, or with
  // --strict the first one as an error.
  if (parsed.Flag("strict")) io::RequirePlausible(model);
  for (const auto& warning : io::PlausibilityWarnings(model)) {
    std::fprintf(stderr, "%s\n", warning.c_str());
  }
  return model;
}

std::string ParseVariant(const crane::CraneDefinition& crane, const std::string& text) {
  const std::vector<std::string> variants = crane.Variants();
  if (text.empty()) return variants.front();
  for (const auto& v : variants) {
    if (v == text) return v;
  }
  std::string list;
  for (size_t i = 0; i < variants.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == variants.size() ? " or " : ", ") + variants[i];
  }
  throw UsageError("--variant must be " + list + " for the " + std::string(crane.Kind()) +
                   " crane, got '" + text + "'");
}

crane::ModelOptions ParseForm(const ParsedCommandLine& parsed, const crane::CraneDefinition& crane,
                              bool allow_full) {
  crane::ModelOptions o;
  std::string boom = parsed.Text("boom");
  const int modes = parsed.vm_["modes"].as<int>();
  // A kind without the modal form runs on its first form when the user names none.
  if (!parsed.Given("boom") && !parsed.Given("modes") && !crane.HasForm(crane::BoomForm::kModal)) {
    boom = crane::ToString(crane.Forms().front());
  }
  if (boom == "rigid") {
    o.form = crane::BoomForm::kRigid;
    if (parsed.Given("modes") && modes != 0) {
      throw UsageError("--boom rigid contradicts --modes " + std::to_string(modes));
    }
  } else if (boom == "full" && allow_full) {
    o.form = crane::BoomForm::kFull;
    if (parsed.Given("modes")) throw UsageError("--boom full contradicts --modes (it keeps every sde)");
  } else if (boom == "modal") {
    RequireRange("modes", modes, 0, 100000);
    o.form = modes == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    o.modes = modes;
  } else {
    throw UsageError(allow_full ? "--boom must be rigid, modal or full, got '" + boom + "'"
                                : "--boom must be rigid or modal (the full model is used for the "
                                  "verification), got '" + boom + "'");
  }
  if (!crane.HasForm(o.form)) {
    std::string forms;
    for (const crane::BoomForm f : crane.Forms())
      forms += std::string(forms.empty() ? "" : ", ") + crane::ToString(f);
    throw UsageError(
        "the " + std::string(crane.Kind()) + " crane is built on the " + forms +
        " boom only, got --boom " + crane::ToString(o.form) +
        (o.form == crane::BoomForm::kModal ? " (--modes " + std::to_string(o.modes) + ")" : "") +
        ": its other forms are not built yet");
  }
  if (parsed.Has("elements")) o.elements = parsed.Integer("elements", 1, 100000);
  if (o.form == crane::BoomForm::kModal && crane.Boom() != nullptr) {
    const int n = o.elements > 0 ? o.elements : crane.Boom()->elements;
    if (o.modes > n) {
      throw UsageError("--modes " + std::to_string(o.modes) + " exceeds the " + std::to_string(n) +
                       " sdes of the boom");
    }
  }
  return o;
}

int DefaultThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void CheckOutputFolder(const std::string& option, const std::filesystem::path& folder) {
  try {
    io::CheckWritableDirectory(folder);
  } catch (const std::runtime_error& e) {
    throw UsageError("--" + option + " '" + folder.string() + "' cannot be used: " + e.what());
  }
}

int ReportFailedChecks(const std::string& command, const std::vector<study::FailedCheck>& failed) {
  std::fflush(stdout);  // after the run's own summary lines
  for (const auto& f : failed) {
    std::fprintf(stderr, "rfekit %s: check failed (%s): %s\n", command.c_str(), f.check.c_str(),
                 f.message.c_str());
    if (!f.cause.empty()) std::fprintf(stderr, "  likely cause: %s\n", f.cause.c_str());
  }
  if (failed.empty()) return kExitSuccess;
  std::fprintf(stderr,
               "rfekit %s: the outputs are written, but the result failed %zu check(s): do not "
               "use it as a good result (exit code 3)\n",
               command.c_str(), failed.size());
  return kExitCheckFailed;
}

}  // namespace rfekit::cli
