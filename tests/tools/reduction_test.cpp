// The model-reduction study (tools/reduction_study.h, `rfekit reduction`):
//  - free-foot coupled frequencies (MODELS.md 3.2) of the full RFE chain against the pinned-free
//    Euler-Bernoulli beam (tan(beta L) = tanh(beta L)), with the O(1/n^2) rate of the RFE method;
//  - the reduced model's free-foot frequencies: Rayleigh-Ritz upper bounds that fall
//    monotonically with m and equal the full model's with all modes;
//  - the crane-level linearisation about the hanging load against closed forms (pendulum
//    sqrt(g / l) and rope bounce sqrt(k_r / m_N) when the boom is held still);
//  - `rfekit reduction` end to end on a small model: the JSON, CSV and report outputs.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crane/onshore_crane.h"
#include "modal/modal_analysis.h"
#include "rfe/rfe_model.h"
#include "tests/support/run_command.h"
#include "tools/model_file.h"
#include "tools/reduction_study.h"

namespace rfekit::tools {
namespace {

using Eigen::VectorXd;
using rfekit::testing::RunRfekit;

rfe::BeamSpec UnitBeam(int n) {  // L = rho A = EI = 1 (MODELS.md 3.1 check values)
  rfe::BeamSpec spec;
  spec.elements = n;
  rfe::BeamSection section;
  section.length = 1.0;
  section.EI = 1.0;
  section.mass_per_length = 1.0;
  spec.sections.push_back(section);
  return spec;
}

// Roots beta L of the pinned-free beam, tan x = tanh x, i.e. sin x cosh x - cos x sinh x = 0
// (written without tan's poles), one in each ((k + 1/4) pi +- 0.2) for k = 1, 2, ...
double PinnedFreeRoot(int k) {
  auto f = [](double x) { return std::sin(x) - std::cos(x) * std::tanh(x); };
  double a = (k + 0.25) * std::numbers::pi - 0.2, b = (k + 0.25) * std::numbers::pi + 0.2;
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (a + b);
    (f(a) * f(c) <= 0.0 ? b : a) = c;
  }
  return 0.5 * (a + b);
}

// MODELS.md 2.5: the pinned-free RFE chain converges from below (n = 10: 15.4180, 49.9564,
// 104.16; n = 20: 15.4182, 49.9643, 104.243). Measured here: the error falls by 16 per halving
// of the segments (fourth order), faster than the O(1/n^2) of the clamped beam.
TEST(FreeFootFrequencies, FullChainConvergesToThePinnedFreeBeamFromBelow) {
  const VectorXd f20 = FreeFootFrequencies(rfe::RfeModel::Build(UnitBeam(20)));
  const VectorXd f40 = FreeFootFrequencies(rfe::RfeModel::Build(UnitBeam(40)));
  ASSERT_EQ(f20.size(), 20);
  for (int k = 1; k <= 3; ++k) {
    const double exact = std::pow(PinnedFreeRoot(k), 2);  // units sqrt(EI / (rho A L^4))
    const double e20 = std::abs(f20[k - 1] - exact) / exact;
    const double e40 = std::abs(f40[k - 1] - exact) / exact;
    EXPECT_LT(f20[k - 1], exact) << "mode " << k;  // from below
    EXPECT_LT(f40[k - 1], exact) << "mode " << k;
    constexpr double kRfeN20 = 1e-4;  // discretisation error at n = 20, measured 1e-6 .. 5e-5
    EXPECT_LT(e20, kRfeN20) << "mode " << k;
    // Halving the segment length divides the error by 2^4 = 16 (measured 15.5 .. 16.2).
    EXPECT_GT(e20 / e40, 12.0) << "mode " << k;
    EXPECT_LT(e20 / e40, 20.0) << "mode " << k;
  }
}

TEST(FreeFootFrequencies, ReducedFrequenciesFallMonotonicallyToTheFullModel) {
  constexpr int kN = 20;
  const rfe::RfeModel model = rfe::RfeModel::Build(UnitBeam(kN));
  const VectorXd full = FreeFootFrequencies(model);
  // Round-off of the two dense eigen-solutions (conditioning ~ (omega_n / omega_1)^2 ~ 1e5).
  constexpr double kRoundOff = 1e-9;
  VectorXd previous;
  for (int m = 1; m <= kN; ++m) {
    const VectorXd f = FreeFootFrequencies(modal::ComputeModalBasis(model, m));
    ASSERT_EQ(f.size(), m);
    for (int i = 0; i < m; ++i) {
      // Rayleigh-Ritz: an upper bound of the full model's frequency ...
      EXPECT_GE(f[i], full[i] * (1.0 - kRoundOff)) << "m = " << m << ", mode " << i + 1;
      // ... that falls as the subspace grows (nested subspaces, Courant-Fischer).
      if (i < previous.size()) {
        EXPECT_LE(f[i], previous[i] * (1.0 + kRoundOff)) << "m = " << m << ", mode " << i + 1;
      }
    }
    previous = f;
  }
  // All modes: the reduced model is the full linear chain in another basis.
  for (int i = 0; i < kN; ++i) EXPECT_NEAR(previous[i], full[i], kRoundOff * full[i]) << i;
  // MODELS.md 3.2 table (independent research computation, 6 digits): m = 1 and m = 3.
  constexpr double kTable = 5e-5;
  EXPECT_NEAR(FreeFootFrequencies(modal::ComputeModalBasis(model, 1))[0], 20.4876, kTable * 20.5);
  const VectorXd f3 = FreeFootFrequencies(modal::ComputeModalBasis(model, 3));
  EXPECT_NEAR(f3[0], 15.4194, kTable * 15.4);
  EXPECT_NEAR(f3[1], 50.1303, kTable * 50.1);
  EXPECT_NEAR(f3[2], 159.48, kTable * 159.5);
}

TEST(FreeFootFrequencies, RigidBasisHasNone) {
  const rfe::RfeModel model = rfe::RfeModel::Build(UnitBeam(4));
  EXPECT_EQ(FreeFootFrequencies(modal::ComputeModalBasis(model, 0)).size(), 0);
}

// With a very stiff luffing rope the rigid boom stays put: the hanging load is a pendulum of the
// rope's length below the sheave, sqrt(g / l), and bounces on the rope, sqrt(k_r / m_N) with
// k_r = EA / l_u (the drum is held, so l_u is fixed); |lambda| of a damped 1-dof oscillator is
// its undamped frequency.
TEST(LineariseHangingLoad, RigidCraneWithAStiffLuffingRopeGivesPendulumAndBounce) {
  crane::OnshoreCraneParams p;
  p.luffing.stiffness *= 1e4;  // its static stretch (~2e-5 m) stays above the differencing steps
  crane::OnshoreCraneOptions form;
  form.form = crane::BoomForm::kRigid;
  const CraneLinearisation lin = LineariseHangingLoad(p, form);
  ASSERT_TRUE(lin.ok) << lin.message;
  ASSERT_GE(lin.frequencies.size(), 3);
  form.variant = crane::DriveVariant::kAcceleration;
  const crane::OnshoreCrane crane(p, form);
  const crane::ConstantDrive held(0.0);
  auto system = crane.MakeSystem(held);
  crane::CraneOutputs out;
  ASSERT_TRUE(system->Outputs(p.lift.t_A, lin.state, &out));
  EXPECT_EQ(out.contact_force, 0.0);
  EXPECT_NEAR(out.rope_force, p.load.mass * p.gravity, 1e-6 * p.load.mass * p.gravity);
  const double l = std::hypot(out.x_N - out.x_T, out.y_N - out.y_T);
  const double pendulum = std::sqrt(p.gravity / l);
  const double bounce = std::sqrt(out.rope_stiffness / p.load.mass);
  // The boom's residual compliance on the stiffened rope, O(k_r / (k_L a^2 / L^2)) ~ 1e-4
  // relative in stiffness, plus the finite differences (~1e-8).
  constexpr double kDecoupled = 3e-4;
  EXPECT_NEAR(lin.frequencies[0], pendulum, kDecoupled * pendulum);
  EXPECT_NEAR(lin.frequencies[1], bounce, kDecoupled * bounce);
  EXPECT_GT(lin.frequencies[2], 10.0 * bounce);  // the boom on its stiff rope
}

// All modes in the reduced crane against the full crane: the two differ only by the full
// model's exact large-rotation kinematics, chiefly the geometric softening of the compressed
// boom (MODELS.md 3.4: a few per cent at most for these data).
TEST(LineariseHangingLoad, AllModesAgreeWithTheFullCraneUpToGeometricSoftening) {
  const crane::OnshoreCraneParams p;
  constexpr int kN = 8;
  const CraneLinearisation full = LineariseHangingLoad(p, {.form = crane::BoomForm::kFull, .elements = kN});
  const CraneLinearisation modal =
      LineariseHangingLoad(p, {.form = crane::BoomForm::kModal, .modes = kN, .elements = kN});
  ASSERT_TRUE(full.ok) << full.message;
  ASSERT_TRUE(modal.ok) << modal.message;
  ASSERT_GE(full.frequencies.size(), 5);
  ASSERT_GE(modal.frequencies.size(), 5);
  constexpr double kGeometricSoftening = 0.05;
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(modal.frequencies[i], full.frequencies[i], kGeometricSoftening * full.frequencies[i]) << i;
  }
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rfekit_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(ReductionCommand, SmallModelEndToEnd) {
  const auto out = TempDir("reduction");
  const auto r = RunRfekit("reduction --modes-max 2 --elements 6 --quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = ReadJson(out / "reduction.json");
  EXPECT_EQ(j["command"], "reduction");
  EXPECT_EQ(j["model"], "built-in");
  EXPECT_EQ(j["elements"], 6);
  EXPECT_EQ(j["variant"], "torque");
  ASSERT_EQ(j["models"].size(), 3u);
  for (int m = 0; m <= 2; ++m) {
    const auto& model = j["models"][m];
    EXPECT_EQ(model["modes"], m);
    EXPECT_EQ(model["dof"], 4 + m);
    EXPECT_TRUE(model["ok"].get<bool>());
    EXPECT_EQ(model["clamped_frequencies_hz"].size(), static_cast<size_t>(m));
    EXPECT_TRUE(model["crane"]["ok"].get<bool>()) << model["crane"]["message"];
    EXPECT_GE(model["errors"]["rope_force"]["max"].get<double>(), model["errors"]["rope_force"]["rms"].get<double>());
    EXPECT_GT(model["rhs_ns"].get<double>(), 0.0);
    EXPECT_GT(model["steps"].get<int>(), 0);
  }
  // The clamped frequencies of the basis are the full model's, by construction.
  EXPECT_NEAR(j["models"][2]["clamped_frequencies_hz"][1].get<double>(),
              j["full"]["clamped_frequencies_hz"][1].get<double>(), 1e-9);
  EXPECT_EQ(j["full"]["dof"], 4 + 6);
  EXPECT_TRUE(j["full"]["crane"]["ok"].get<bool>());
  EXPECT_TRUE(j.contains("recommended_modes"));
  EXPECT_TRUE(j["tolerances"].contains("load_height"));
  EXPECT_TRUE(j.contains("provenance"));
  std::ifstream csv(out / "reduction.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 3);
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
  std::filesystem::remove_all(out);
}

TEST(ReductionCommand, BadOptionsExitTwo) {
  auto r = RunRfekit("reduction --modes-max -1 --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("modes-max"));
  r = RunRfekit("reduction --variant sideways --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists("/tmp/rfekit_never"));
}

}  // namespace
}  // namespace rfekit::tools
