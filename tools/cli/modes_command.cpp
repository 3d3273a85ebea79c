// rfekit modes MODEL [--elements N] [--modes K] [--json FILE]: modal analysis of the boom clamped
// at its foot (docs/rfe-model.md sec. 6), with the Euler–Bernoulli frequencies beside it for a
// single uniform section without point masses. A spatial boom (EI_lateral and GJ on every
// section) also gets its lateral-bending and torsion modes, each mode with its plane (the three
// planes decouple about the straight boom: docs/rfe-model.md sec. 13).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "modal/modal_analysis.h"
#include "rfe/rfe_model.h"
#include "rfe/spatial_rfe_model.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/study/euler_bernoulli.h"
#include "tools/io/model_file.h"
#include "tools/io/output.h"

namespace rfekit::cli {
namespace {

// Above this many sdes the torsion modes are left out: their tridiagonal eigenproblem is solved
// whole (O(n^2) for the eigenvalues).
constexpr int kMaxTorsionElements = 20000;

bool IsSpatial(const rfe::BeamSpec& spec) {
  return std::all_of(spec.sections.begin(), spec.sections.end(),
                     [](const rfe::BeamSection& s) { return s.EI_lateral && s.GJ; });
}

// The lowest k torsion frequencies (rad/s) of the clamped spatial boom. In the rfes' absolute
// twist angles the torsion chain has the diagonal mass diag(J_x,i) (rfes 1..n; rfe 0 is clamped)
// and the tridiagonal stiffness of the springs c_x,k between rfes k-1 and k: the symmetric
// tridiagonal M^-1/2 K M^-1/2 has the eigenvalues omega^2.
Eigen::VectorXd TorsionFrequencies(const rfe::SpatialRfeModel& model, int k) {
  const int n = model.ElementCount();
  Eigen::VectorXd diagonal(n), sub(std::max(0, n - 1));
  for (int i = 1; i <= n; ++i) {
    const double J = model.Rfes()[static_cast<size_t>(i)].inertia.x();
    const double c_in = model.Sdes()[static_cast<size_t>(i - 1)].stiffness.x();
    const double c_out = i < n ? model.Sdes()[static_cast<size_t>(i)].stiffness.x() : 0.0;
    diagonal[i - 1] = (c_in + c_out) / J;
    if (i < n)
      sub[i - 1] = -c_out / std::sqrt(J * model.Rfes()[static_cast<size_t>(i + 1)].inertia.x());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
  eig.computeFromTridiagonal(diagonal, sub, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) throw RunError("eigen-solver failed for the torsion modes");
  return eig.eigenvalues().head(k).cwiseSqrt();  // ascending
}

}  // namespace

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

  // A spatial boom: its lateral bending (the luffing division with EI_lateral for EI: the rfes'
  // masses and bending inertias are the same in both planes) and torsion.
  struct PlaneMode {
    double omega;
    const char* plane;
  };
  std::vector<PlaneMode> spatial_modes;
  nlohmann::json spatial;
  if (IsSpatial(spec)) {
    rfe::BeamSpec lateral_spec = spec;
    for (auto& s : lateral_spec.sections) s.EI = *s.EI_lateral;
    const modal::ModalResult lateral =
        modal::ModalAnalysis(rfe::RfeModel::Build(lateral_spec), k, modal_options);
    if (!lateral.Ok())
      throw RunError("eigen-solver failed for the lateral modes: " + lateral.message);
    const auto to_hz = [](const Eigen::VectorXd& omega) {
      std::vector<double> hz_list(static_cast<size_t>(omega.size()));
      for (Eigen::Index i = 0; i < omega.size(); ++i)
        hz_list[static_cast<size_t>(i)] = omega[i] / (2.0 * std::numbers::pi);
      return hz_list;
    };
    spatial["luffing_hz"] = hz;
    spatial["lateral_hz"] = to_hz(lateral.omega);
    for (int i = 0; i < k; ++i) {
      spatial_modes.push_back({result.omega[i], "luffing"});
      spatial_modes.push_back({lateral.omega[i], "lateral"});
    }
    if (model.ElementCount() <= kMaxTorsionElements) {
      const Eigen::VectorXd torsion = TorsionFrequencies(rfe::SpatialRfeModel::Build(spec), k);
      spatial["torsion_hz"] = to_hz(torsion);
      for (int i = 0; i < k; ++i) spatial_modes.push_back({torsion[i], "torsion"});
    } else {
      spatial["torsion_hz"] = nullptr;
      spatial["torsion_note"] = "left out above " + std::to_string(kMaxTorsionElements) + " sdes";
    }
    std::stable_sort(spatial_modes.begin(), spatial_modes.end(),
                     [](const PlaneMode& a, const PlaneMode& b) { return a.omega < b.omega; });
    spatial_modes.resize(static_cast<size_t>(k));
    nlohmann::json list = nlohmann::json::array();
    for (const PlaneMode& m : spatial_modes) {
      list.push_back(
          {{"hz", m.omega / (2.0 * std::numbers::pi)}, {"omega", m.omega}, {"plane", m.plane}});
    }
    spatial["lowest"] = list;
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
  if (!spatial.is_null()) json["spatial"] = spatial;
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
    if (!spatial_modes.empty()) {
      std::printf("spatial boom: the %d lowest modes of the three planes%s\n", k,
                  spatial["torsion_hz"].is_null() ? " (torsion left out: too many sdes)" : "");
      std::printf("%5s %14s %14s  %s\n", "mode", "f [Hz]", "omega [rad/s]", "plane");
      for (int i = 0; i < k; ++i) {
        const PlaneMode& m = spatial_modes[static_cast<size_t>(i)];
        std::printf("%5d %14.6f %14.6f  %s\n", i + 1, m.omega / (2.0 * std::numbers::pi), m.omega,
                    m.plane);
      }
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
