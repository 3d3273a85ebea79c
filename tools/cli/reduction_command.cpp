// rfekit reduction [MODEL] [options]: the model-reduction study (tools/study/reduction.h) —
// frequencies, time-domain errors against the full RFE model and cost for m = 0..K, and the
// recommended m. Writes reduction.json, reduction.csv, plots and report.html into --out.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/cli/progress.h"
#include "tools/io/drive_input.h"
#include "tools/io/output.h"
#include "tools/io/reduction_outputs.h"
#include "tools/study/reduction.h"

namespace rfekit::cli {
namespace {

// --tolerance CHANNEL=VALUE (absolute, the channel's unit) or CHANNEL=VALUE% (of the full
// model's range of the channel), comma-separated.
std::vector<crane::ComparedOutput> ParseTolerances(const std::string& text,
                                                   const crane::ChannelTable& outputs) {
  std::vector<crane::ComparedOutput> list;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    const std::string usage = "--tolerance must be CHANNEL=VALUE (absolute) or CHANNEL=PERCENT% "
                              "(of the full model's range), got '" + item + "'";
    if (eq == std::string::npos || eq == 0) throw UsageError(usage);
    crane::ComparedOutput c;
    c.channel = item.substr(0, eq);
    if (!outputs.Find(c.channel)) {
      throw UsageError("--tolerance: no output channel '" + c.channel + "' (channels: " +
                       [&] {
                         std::string s;
                         for (const auto& n : outputs.Names()) s += (s.empty() ? "" : ", ") + n;
                         return s;
                       }() + ")");
    }
    std::string value = item.substr(eq + 1);
    const bool percent = !value.empty() && value.back() == '%';
    if (percent) value.pop_back();
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v) || !(v > 0.0)) {
      throw UsageError(usage);
    }
    (percent ? c.range_fraction : c.tolerance) = percent ? v / 100.0 : v;
    list.push_back(c);
  }
  return list;
}

}  // namespace

CommandSpec ReductionSpec() {
  CommandSpec spec{"reduction", "[MODEL] [options]", "rfekit reduction --modes-max 4 --tolerance y_N=0.002", {}};
  OptionSet& options = spec.options;
  options.Integer("modes-max", "largest m studied (m = 0..K)", 6)
      .Integer("elements", "sdes of the RFE boom (overrides the model's)")
      .Text("drive", "drive CSV (t and one column per drive channel); default: the model's initial drive")
      .Text("variant", "drive variant (default: the kind's first)", "")
      .Text("tolerance", "tolerances of compared outputs replacing the kind's: CHANNEL=VALUE "
                         "(absolute) or CHANNEL=PERCENT% of the full model's range, e.g. "
                         "rope_force=1%,y_N=0.001")
      .Text("out", "output folder", "out/reduction")
      .Flag("quiet", "no progress on stderr, no summary on stdout");
  return spec;
}

int RunReductionCommand(const std::vector<std::string>& args) {
  const CommandSpec command_line = ReductionSpec();
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;

  study::ReductionOptions study;
  study.modes_max = parsed.Integer("modes-max", 0, 1000);
  if (parsed.Has("elements")) study.elements = parsed.Integer("elements", 1, 5000);
  const bool quiet = parsed.Flag("quiet");
  const io::LoadedModel file = LoadCommandModel(parsed);
  const crane::CraneDefinition& crane = *file.crane;
  if (crane.Boom() == nullptr) {
    throw UsageError("the " + std::string(crane.Kind()) + " crane has no RFE boom to reduce");
  }
  study.variant = ParseVariant(crane, parsed.Text("variant"));
  if (parsed.Has("tolerance")) study.tolerances = ParseTolerances(parsed.Text("tolerance"), crane.Outputs());
  std::string drive_source = "initial drive of the model";
  if (parsed.Has("drive")) {
    drive_source = parsed.Text("drive");
    crane::ModelOptions full{crane::BoomForm::kFull, 0, study.elements, study.variant};
    const auto model = crane.Build(full);
    const crane::DriveProblem p = crane.Problem(*model);
    const io::DriveCsv csv = io::ReadDriveCsv(drive_source, io::ChannelNames(p.parameterisation), crane.Kind(), study.variant);
    io::CheckCoversLayouts(csv, p.parameterisation);
    study.drives = io::DrivesFromCsv(csv, p.parameterisation);
  }

  CheckOutputFolder("out", parsed.Text("out"));
  ProgressLine progress(quiet);
  study.progress = [&](const std::string& text) { progress.Update(text, true); };
  const auto start = std::chrono::steady_clock::now();
  study::ReductionResult result;
  try {
    result = study::RunReductionStudy(crane, study);
  } catch (const std::runtime_error& e) {
    progress.Finish();
    throw RunError(e.what());
  }
  progress.Finish();
  nlohmann::json tolerances = nlohmann::json::object();
  for (const auto& t : result.compared) {
    tolerances[t.channel] = {{"tolerance", std::isnan(t.tolerance) ? nlohmann::json(nullptr) : nlohmann::json(t.tolerance)},
                             {"range_fraction", std::isnan(t.range_fraction) ? nlohmann::json(nullptr) : nlohmann::json(t.range_fraction)}};
  }
  const nlohmann::json summary = {
      {"rfekit_version", io::Provenance()["rfekit_version"]},
      {"command", "reduction"},
      {"model", file.source},
      {"drive", drive_source},
      {"options", {{"modes_max", study.modes_max},
                   {"elements", result.elements},
                   {"variant", study.variant},
                   {"tolerances", tolerances},
                   {"compared_frequencies", study.compared_frequencies},
                   {"timing_repeats", study.timing_repeats}}},
      {"wall_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()},
      {"provenance", io::Provenance()}};
  const std::filesystem::path out = parsed.Text("out");
  const std::vector<std::string> plot_warnings =
      io::WriteReductionOutputs(result, file.source, drive_source, summary, out);
  if (!quiet) {
    for (const auto& w : result.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    for (const auto& w : plot_warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    std::printf("%s", io::ReductionTable(result).c_str());
    std::printf("wrote %s\n", (out / "reduction.json").string().c_str());
  }
  return kExitSuccess;
}

}  // namespace rfekit::cli
