// rfekit modes MODEL [--elements N] [--modes K] [--json FILE]: modal analysis of the boom clamped
// at its foot (DESIGN.md 7), with the Euler–Bernoulli frequencies beside it for a single uniform
// section without point masses.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "modal/modal_analysis.h"
#include "rfe/rfe_model.h"
#include "tools/cli.h"
#include "tools/command_line.h"
#include "tools/euler_bernoulli.h"
#include "tools/model_file.h"
#include "tools/output.h"

namespace rfekit::tools {

int RunModesCommand(const std::vector<std::string>& args) {
  po::options_description options;
  options.add_options()
      ("elements", po::value<int>(), "primary division of the boom (overrides the model's)")
      ("modes", po::value<int>()->default_value(6), "number of modes K")
      ("method", po::value<std::string>()->default_value("auto"),
       "eigen-solver: auto, dense or sparse")
      ("json", po::value<std::string>(), "write the JSON to FILE ('-' for stdout)")
      ("out", po::value<std::string>()->default_value("out/modes"),
       "output folder (modes.json when --json is not given)")
      ("quiet", po::bool_switch(), "no table on stdout");
  const auto parsed = ParseCommandLine("modes", "[MODEL] [options]", options, args);
  if (parsed.help_printed) return kExitSuccess;
  const auto& vm = parsed.options;

  rfe::BeamSpec spec = parsed.model ? LoadBeamSpec(*parsed.model)
                                    : LoadBuiltinOnshoreModel().boom;
  if (vm.count("elements")) {
    const int n = vm["elements"].as<int>();
    RequireRange("elements", n, static_cast<double>(spec.sections.size()), 200000);
    spec.elements = n;
    for (auto& s : spec.sections) s.elements = 0;  // re-share the new total among sections
  }
  const rfe::RfeModel model = rfe::RfeModel::Build(spec);
  const int k = vm["modes"].as<int>();
  RequireRange("modes", k, 1, model.ElementCount());
  modal::ModalOptions modal_options;
  const std::string method = vm["method"].as<std::string>();
  if (method == "dense") {
    modal_options.method = modal::EigenMethod::kDense;
  } else if (method == "sparse") {
    modal_options.method = modal::EigenMethod::kSparse;
  } else if (method != "auto") {
    throw UsageError("--method must be auto, dense or sparse, got '" + method + "'");
  }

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
    for (double w : CantileverFrequencies(k, s.length, s.EI, s.mass_per_length)) {
      eb_hz.push_back(w / (2.0 * std::numbers::pi));
    }
  }

  nlohmann::json json;
  json["elements"] = model.ElementCount();
  json["modes"] = k;
  json["frequencies_hz"] = hz;
  json["method"] = result.method;
  json["wall_seconds"] = wall;
  json["model"] = parsed.model ? *parsed.model : std::string(kBuiltinSourceName);
  json["rfe_count"] = model.ElementCount() + 1;
  if (uniform) json["euler_bernoulli_hz"] = eb_hz;
  json["provenance"] = Provenance();

  const bool json_to_stdout = vm.count("json") && vm["json"].as<std::string>() == "-";
  if (!vm["quiet"].as<bool>() && !json_to_stdout) {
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
        vm.count("json") ? std::filesystem::path(vm["json"].as<std::string>())
                         : std::filesystem::path(vm["out"].as<std::string>()) / "modes.json";
    WriteJsonAtomically(file, json);
    if (!vm["quiet"].as<bool>()) std::printf("wrote %s\n", file.string().c_str());
  }
  return kExitSuccess;
}

}  // namespace rfekit::tools
