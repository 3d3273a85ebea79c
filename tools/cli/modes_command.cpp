// rfekit modes MODEL [--elements N] [--modes K] [--json FILE]: modal analysis of the boom clamped
// at its foot (docs/rfe-model.md sec. 6), with the Euler–Bernoulli frequencies beside it for a
// single uniform section without point masses.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "modal/modal_analysis.h"
#include "rfe/rfe_model.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/study/euler_bernoulli.h"
#include "tools/io/model_file.h"
#include "tools/io/output.h"

namespace rfekit::cli {

CommandSpec ModesSpec() {
  CommandSpec spec{"modes", "[MODEL] [options]", "rfekit modes examples/onshore.toml --elements 200 --modes 4", {}};
  OptionSet& options = spec.options;
  options.Integer("elements", "primary division of the boom (overrides the model's)")
      .Integer("modes", "number of modes K", 6)
      .Text("method", "eigen-solver: auto, dense or sparse", "auto")
      .Text("json", "write the JSON to FILE ('-' for stdout)")
      .Text("out", "output folder (modes.json when --json is not given)", "out/modes")
      .Flag("quiet", "no table on stdout");
  return spec;
}

int RunModesCommand(const std::vector<std::string>& args) {
  const CommandSpec command_line = ModesSpec();
  const auto parsed = ParseCommandLine(command_line, args);
  if (parsed.help_printed) return kExitSuccess;

  rfe::BeamSpec spec;
  if (parsed.model) {
    spec = io::LoadBeamSpec(*parsed.model);
  } else {
    const io::LoadedModel builtin = io::LoadBuiltinModel();
    spec = *builtin.crane->Boom();
  }
  if (parsed.Has("elements")) {
    spec.elements = parsed.Integer("elements", static_cast<int>(spec.sections.size()), 200000);
    for (auto& s : spec.sections) s.elements = 0;  // re-share the new total among sections
  }
  const rfe::RfeModel model = rfe::RfeModel::Build(spec);
  const int k = parsed.Integer("modes", 1, model.ElementCount());
  modal::ModalOptions modal_options;
  const std::string method = parsed.Choice("method", {"auto", "dense", "sparse"});
  if (method == "dense") modal_options.method = modal::EigenMethod::kDense;
  if (method == "sparse") modal_options.method = modal::EigenMethod::kSparse;

  const auto start = std::chrono::steady_clock::now();
  const modal::ModalResult result = modal::ModalAnalysis(model, k, modal_options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.Ok()) throw RunError("eigen-solver failed: " + result.message);

  std::vector<double> hz(k);
  for (int i = 0; i < k; ++i) hz[i] = result.omega[i] / (2.0 * std::numbers::pi);
  const bool uniform = spec.sections.size() == 1 && spec.point_masses.empty();
  std::vector<double> eb_hz;
  if (uniform) {
    const auto& s = spec.sections.front();
    for (double w : study::CantileverFrequencies(k, s.length, s.EI, s.mass_per_length)) {
      eb_hz.push_back(w / (2.0 * std::numbers::pi));
    }
  }

  nlohmann::json json;
  json["elements"] = model.ElementCount();
  json["modes"] = k;
  json["frequencies_hz"] = hz;
  json["method"] = result.method;
  json["wall_seconds"] = wall;
  json["model"] = parsed.model ? *parsed.model : std::string(io::kBuiltinSourceName);
  json["rfe_count"] = model.ElementCount() + 1;
  if (uniform) json["euler_bernoulli_hz"] = eb_hz;
  json["provenance"] = io::Provenance();

  const bool json_to_stdout = parsed.Has("json") && parsed.Text("json") == "-";
  if (!parsed.Flag("quiet") && !json_to_stdout) {
    std::printf("boom: %s, L = %.6g m, %d sdes (%d rfes), %s eigen-solver, %.3g s\n",
                json["model"].get<std::string>().c_str(), model.Length(), model.ElementCount(),
                model.ElementCount() + 1, result.method.c_str(), wall);
    std::printf("%5s %14s %14s", "mode", "f [Hz]", "omega [rad/s]");
    if (uniform) std::printf(" %14s %10s", "f_EB [Hz]", "error");
    std::printf("\n");
    for (int i = 0; i < k; ++i) {
      std::printf("%5d %14.6f %14.6f", i + 1, hz[i], result.omega[i]);
      if (uniform) std::printf(" %14.6f %+9.4f%%", eb_hz[i], 100.0 * (hz[i] / eb_hz[i] - 1.0));
      std::printf("\n");
    }
  }
  if (json_to_stdout) {
    std::cout << json.dump(2) << "\n";
  } else {
    const std::filesystem::path file =
        parsed.Has("json") ? std::filesystem::path(parsed.Text("json"))
                           : std::filesystem::path(parsed.Text("out")) / "modes.json";
    io::WriteJsonAtomically(file, json);
    if (!parsed.Flag("quiet")) std::printf("wrote %s\n", file.string().c_str());
  }
  return kExitSuccess;
}

}  // namespace rfekit::cli
