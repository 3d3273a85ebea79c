// The model-reduction study (tools/study/reduction.h, `rfekit reduction`):
//  - free-foot coupled frequencies (docs/rfe-model.md sec. 10) of the full RFE chain against an
//    independent dense eigen-solve of the uncondensed chain written here, and against the
//    pinned-free Euler-Bernoulli beam (tan(beta L) = tanh(beta L)), with the rate of the RFE
//    method;
//  - the reduced model's free-foot frequencies: Rayleigh-Ritz upper bounds that fall
//    monotonically with m and equal the full model's with all modes;
//  - the crane-level linearisation about the hanging load against closed forms (pendulum
//    sqrt(g / l) and rope bounce sqrt(k_r / m_N) when the boom is held still);
//  - the time response with all modes (m = n) against the full model;
//  - `rfekit reduction` end to end on a small model: the JSON, CSV and report outputs, the
//    frequencies it reports against independent eigen-solves, and the --tolerance option.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crane/onshore/onshore_crane.h"
#include "modal/modal_analysis.h"
#include "rfe/rfe_model.h"
#include "tests/support/run_command.h"
#include "tools/io/model_file.h"
#include "tools/study/linearisation.h"
#include "tools/study/reduction.h"

namespace rfekit::study {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using crane::onshore::OnshoreCrane;
using crane::onshore::OnshoreCraneParams;
using ::testing::HasSubstr;
using rfekit::testing::RunRfekit;

rfe::BeamSpec UnitBeam(int n) {  // L = rho A = EI = 1 (check values of docs/rfe-model.md sec. 10)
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

// Independent reference for the free-foot frequencies: the generalized eigenproblem of the whole
// (n + 1)-coordinate chain [theta, phi_1..phi_n] with the foot pinned, mass
// [[J_O, M0^T], [M0, M]] and stiffness diag(0, K), NOT condensed (the library condenses the
// pinned rotation out first): with M = L L^T, the eigenvalues of the symmetric L^-1 K L^-T are
// omega^2, the smallest of them the rigid rotation about the pin (0), dropped here.
VectorXd DenseFreeFootFrequencies(const rfe::RfeModel& model) {
  const int n = model.ElementCount();
  MatrixXd mass(n + 1, n + 1);
  mass(0, 0) = model.FootInertia();
  mass.block(1, 0, n, 1) = model.RotationCoupling();
  mass.block(0, 1, 1, n) = model.RotationCoupling().transpose();
  mass.bottomRightCorner(n, n) = model.MassMatrix();
  MatrixXd stiffness = MatrixXd::Zero(n + 1, n + 1);
  stiffness.bottomRightCorner(n, n) = model.StiffnessMatrix();
  const Eigen::LLT<MatrixXd> llt(mass);
  const MatrixXd li = llt.matrixL().solve(MatrixXd::Identity(n + 1, n + 1));
  const MatrixXd a = li * stiffness * li.transpose();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (a + a.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().tail(n).cwiseMax(0.0).cwiseSqrt();  // ascending
}

// The same for the clamped chain (foot rotation held): K v = omega^2 M v in [phi_1..phi_n].
VectorXd DenseClampedFrequencies(const rfe::RfeModel& model) {
  const int n = model.ElementCount();
  const Eigen::LLT<MatrixXd> llt(model.MassMatrix());
  const MatrixXd li = llt.matrixL().solve(MatrixXd::Identity(n, n));
  const MatrixXd a = li * model.StiffnessMatrix() * li.transpose();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (a + a.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

// The built-in model's boom (the default onshore boom) with n sdes.
rfe::BeamSpec BuiltinBoom(int n) {
  rfe::BeamSpec spec = OnshoreCraneParams::DefaultBoom();
  spec.elements = n;
  return spec;
}

// Round-off of two dense eigen-solutions of the same matrices: relative error of omega_1^2 about
// eps (omega_n / omega_1)^2 (1e5 for the unit beam at n = 20, 2e5 for the default boom at n = 20).
constexpr double kDenseRoundOff = 1e-9;

TEST(FreeFootFrequencies, FullChainMatchesAnIndependentDenseEigenSolve) {
  for (const rfe::BeamSpec& spec : {UnitBeam(20), UnitBeam(5), BuiltinBoom(6), BuiltinBoom(20)}) {
    const rfe::RfeModel model = rfe::RfeModel::Build(spec);
    SCOPED_TRACE("n = " + std::to_string(model.ElementCount()));
    const VectorXd f = FreeFootFrequencies(model);
    const VectorXd reference = DenseFreeFootFrequencies(model);
    ASSERT_EQ(f.size(), reference.size());
    ASSERT_GT(reference[0], 0.0);
    for (Eigen::Index i = 0; i < f.size(); ++i) {
      EXPECT_NEAR(f[i], reference[i], kDenseRoundOff * reference[i]) << "mode " << i + 1;
    }
  }
}

// docs/rfe-model.md sec. 10: the pinned-free RFE chain converges from below (n = 10: 15.4180,
// 49.9564, 104.16; n = 20: 15.4182, 49.9643, 104.243). Measured here: the error falls by 16 per
// halving of the segments (fourth order), faster than the O(1/n^2) of the clamped beam.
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
  // docs/rfe-model.md sec. 10 (independent research computation, 6 digits): m = 1 and m = 3.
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

// The crane-level linearisation of a reduction study, on `form` of an onshore crane: the model is
// built in the kind's linearisation variant (the acceleration drive, so that the drum angle is
// prescribed and held) about the kind's operating point (the load hanging clear of the deck).
struct CraneLinearisation {
  Linearisation lin;
  std::unique_ptr<crane::CraneModel> model;
};

CraneLinearisation LineariseOnshore(const OnshoreCraneParams& p, crane::ModelOptions form) {
  const OnshoreCrane definition(p);
  EXPECT_EQ(definition.LinearisationVariant(), crane::onshore::kAccelerationVariant);
  form.variant = definition.LinearisationVariant();
  CraneLinearisation r;
  r.model = definition.Build(form);
  const std::optional<crane::OperatingPoint> point = definition.LinearisationPoint(*r.model);
  if (!point) {
    r.lin.message = "the onshore crane offers no operating point";
    return r;
  }
  // Every coordinate free but the held drum angle alpha (q[1]).
  EXPECT_EQ(std::count(point->free_coordinates.begin(), point->free_coordinates.end(), 1), 0);
  EXPECT_EQ(static_cast<int>(point->free_coordinates.size()), r.model->StateSize() / 2 - 1);
  r.lin = Linearise(*r.model, *point);
  return r;
}

// With a very stiff luffing rope the rigid boom stays put: the hanging load is a pendulum of the
// rope's length below the sheave, sqrt(g / l), and bounces on the rope, sqrt(k_r / m_N) with
// k_r = EA / l_u (the drum is held, so l_u is fixed); |lambda| of a damped 1-dof oscillator is
// its undamped frequency.
TEST(LineariseHangingLoad, RigidCraneWithAStiffLuffingRopeGivesPendulumAndBounce) {
  OnshoreCraneParams p;
  p.luffing.stiffness *= 1e4;  // its static stretch (~2e-5 m) stays above the differencing steps
  const CraneLinearisation r = LineariseOnshore(p, {.form = crane::BoomForm::kRigid});
  const Linearisation& lin = r.lin;
  ASSERT_TRUE(lin.ok) << lin.message;
  ASSERT_GE(lin.frequencies.size(), 3);
  // The outputs at the equilibrium, from a system of the model (not Linearise's own copy).
  const crane::ChannelTable& channels = r.model->Outputs();
  auto system = r.model->MakeSystem();  // no drives: alpha'' = 0, the drum held
  VectorXd out(channels.size());
  ASSERT_TRUE(system->Outputs(r.model->StartTime(), lin.state, out));
  EXPECT_EQ(lin.outputs, out);
  const auto y = [&](const char* name) { return out[channels.Index(name)]; };
  EXPECT_EQ(y("contact_force"), 0.0);
  EXPECT_NEAR(y("rope_force"), p.load.mass * p.gravity, 1e-6 * p.load.mass * p.gravity);
  const double l = std::hypot(y("x_N") - y("x_T"), y("y_N") - y("y_T"));
  const double pendulum = std::sqrt(p.gravity / l);
  const double bounce = std::sqrt(y("rope_stiffness") / p.load.mass);
  // The boom's residual compliance on the stiffened rope, O(k_r / (k_L a^2 / L^2)) ~ 1e-4
  // relative in stiffness, plus the finite differences (~1e-8).
  constexpr double kDecoupled = 3e-4;
  EXPECT_NEAR(lin.frequencies[0], pendulum, kDecoupled * pendulum);
  EXPECT_NEAR(lin.frequencies[1], bounce, kDecoupled * bounce);
  EXPECT_GT(lin.frequencies[2], 10.0 * bounce);  // the boom on its stiff rope
}

// All modes in the reduced crane against the full crane: the two differ only by the full
// model's exact large-rotation kinematics, chiefly the geometric softening of the compressed
// boom (docs/rfe-model.md sec. 7: a few per cent at most for these data).
TEST(LineariseHangingLoad, AllModesAgreeWithTheFullCraneUpToGeometricSoftening) {
  const OnshoreCraneParams p;
  constexpr int kN = 8;
  const CraneLinearisation full = LineariseOnshore(p, {.form = crane::BoomForm::kFull, .elements = kN});
  const CraneLinearisation modal =
      LineariseOnshore(p, {.form = crane::BoomForm::kModal, .modes = kN, .elements = kN});
  ASSERT_TRUE(full.lin.ok) << full.lin.message;
  ASSERT_TRUE(modal.lin.ok) << modal.lin.message;
  ASSERT_GE(full.lin.frequencies.size(), 5);
  ASSERT_GE(modal.lin.frequencies.size(), 5);
  constexpr double kGeometricSoftening = 0.05;
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(modal.lin.frequencies[i], full.lin.frequencies[i],
                kGeometricSoftening * full.lin.frequencies[i])
        << i;
  }
}

// The time response with all modes (m = n): the reduced model then spans every deformation of
// the chain, so what it still differs from the full model by is not truncation but the full
// model's exact large-rotation kinematics (the geometric softening of the compressed boom: the
// static tip deflection is ~2 % larger on the full model) and the two integrators (RK4 at 1 ms,
// CVODE BDF at rtol 1e-6). Measured at n = 4 on the kind's initial drive: rope force 0.22 % of
// its range, y_N 0.39 mm, objective 0.13 %; the rigid boom (m = 0) is off by 1.6 %, 3.6 mm and
// 1.5 %. The bounds are 2.5 times the measured values, and the errors must be at most a quarter
// of the rigid boom's (measured 0.13 for the rope force, 0.11 for y_N).
TEST(ReductionStudy, AllModesReproduceTheFullModelsResponse) {
  constexpr int kN = 4;
  const io::LoadedModel file = io::LoadBuiltinModel();
  ReductionOptions options;
  options.modes_max = kN;
  options.elements = kN;
  options.timing_repeats = 1;
  options.rhs_loops = 1;
  const ReductionResult r = RunReductionStudy(*file.crane, options);
  ASSERT_TRUE(r.full.ok) << r.full.message;
  ASSERT_EQ(r.rows.size(), static_cast<size_t>(kN + 1));
  ASSERT_EQ(r.compared.size(), 3u);
  EXPECT_EQ(r.compared[0].channel, "rope_force");
  EXPECT_EQ(r.compared[1].channel, "y_N");
  EXPECT_EQ(r.compared[2].channel, "tip_deflection");
  const ReductionRow& all = r.rows.back();
  const ReductionRow& rigid = r.rows.front();
  ASSERT_EQ(all.modes, kN);
  ASSERT_TRUE(all.run.ok) << all.run.message;
  ASSERT_TRUE(rigid.run.ok) << rigid.run.message;
  ASSERT_EQ(all.errors.size(), 3u);
  EXPECT_LT(all.errors[0].max, 0.0055 * r.ranges[0]);  // rope force, N
  EXPECT_LT(all.errors[1].max, 1e-3);                  // y_N, m
  EXPECT_LT(std::abs(all.objective_error), 3.2e-3);
  EXPECT_LT(all.errors[0].max, 0.25 * rigid.errors[0].max);
  EXPECT_LT(all.errors[1].max, 0.25 * rigid.errors[1].max);
  EXPECT_TRUE(all.within_tolerance);
  // The frequencies of the basis with all modes are the full clamped model's (an independent
  // dense eigen-solve of the same chain).
  const VectorXd clamped = DenseClampedFrequencies(rfe::RfeModel::Build(BuiltinBoom(kN)));
  ASSERT_EQ(all.clamped_hz.size(), kN);
  for (int i = 0; i < kN; ++i) {
    EXPECT_NEAR(all.clamped_hz[i], clamped[i] / (2.0 * std::numbers::pi),
                kDenseRoundOff * all.clamped_hz[i])
        << i;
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
  constexpr int kN = 6;
  const auto out = TempDir("reduction");
  const auto r = RunRfekit("reduction --modes-max 2 --elements 6 --quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = ReadJson(out / "reduction.json");
  EXPECT_EQ(j["command"], "reduction");
  EXPECT_EQ(j["model"], "built-in");
  EXPECT_EQ(j["kind"], "onshore");
  EXPECT_EQ(j["elements"], kN);
  EXPECT_EQ(j["variant"], "torque");
  // The outputs compared, keyed by channel, with the kind's tolerances: the rope force within
  // 1 % of the full model's range, the load height within 1 mm, the tip deflection reported.
  const std::vector<std::string> channels = {"rope_force", "y_N", "tip_deflection"};
  ASSERT_EQ(j["compared"].size(), channels.size());
  for (size_t i = 0; i < channels.size(); ++i) EXPECT_EQ(j["compared"][i]["channel"], channels[i]);
  const auto& force = j["compared"][0];
  EXPECT_EQ(force["range_fraction"], 0.01);
  EXPECT_GT(force["full_range"].get<double>(), 0.0);
  EXPECT_NEAR(force["tolerance"].get<double>(), 0.01 * force["full_range"].get<double>(),
              1e-12 * force["full_range"].get<double>());
  EXPECT_EQ(j["compared"][1]["tolerance"], 1e-3);
  EXPECT_TRUE(j["compared"][2]["tolerance"].is_null());
  for (const auto& c : channels) EXPECT_TRUE(j["options"]["tolerances"].contains(c)) << c;

  // Independent references for the frequencies the study reports: dense eigen-solves of the
  // same 6-sde chain (clamped, and pinned at the foot without condensation).
  const rfe::RfeModel chain = rfe::RfeModel::Build(BuiltinBoom(kN));
  const VectorXd clamped_hz = DenseClampedFrequencies(chain) / (2.0 * std::numbers::pi);
  const VectorXd free_foot_hz = DenseFreeFootFrequencies(chain) / (2.0 * std::numbers::pi);
  const auto near = [](const nlohmann::json& value, double reference) {
    return std::abs(value.get<double>() - reference) <= kDenseRoundOff * std::abs(reference);
  };
  ASSERT_EQ(j["full"]["clamped_frequencies_hz"].size(), 2u);  // the lowest modes_max
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(near(j["full"]["clamped_frequencies_hz"][i], clamped_hz[i]))
        << i << ": " << j["full"]["clamped_frequencies_hz"][i] << " vs " << clamped_hz[i];
  }
  ASSERT_EQ(j["full"]["free_foot_frequencies_hz"].size(), 5u);  // the lowest compared
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(near(j["full"]["free_foot_frequencies_hz"][i], free_foot_hz[i]))
        << i << ": " << j["full"]["free_foot_frequencies_hz"][i] << " vs " << free_foot_hz[i];
  }

  ASSERT_EQ(j["models"].size(), 3u);
  int first_within = -1;
  for (int m = 0; m <= 2; ++m) {
    SCOPED_TRACE("m = " + std::to_string(m));
    const auto& model = j["models"][m];
    EXPECT_EQ(model["modes"], m);
    EXPECT_EQ(model["dof"], 4 + m);
    EXPECT_TRUE(model["ok"].get<bool>());
    EXPECT_TRUE(model["crane"]["ok"].get<bool>()) << model["crane"]["message"];
    // The basis's clamped frequencies are the full chain's lowest m (against the dense solve).
    ASSERT_EQ(model["clamped_frequencies_hz"].size(), static_cast<size_t>(m));
    for (int i = 0; i < m; ++i) EXPECT_TRUE(near(model["clamped_frequencies_hz"][i], clamped_hz[i])) << i;
    // Its free-foot frequencies: Rayleigh-Ritz upper bounds of the dense reference, and the
    // relative errors reported are against that reference.
    ASSERT_EQ(model["free_foot_frequencies_hz"].size(), static_cast<size_t>(m));
    for (int i = 0; i < m; ++i) {
      const double f = model["free_foot_frequencies_hz"][i].get<double>();
      EXPECT_GE(f, free_foot_hz[i] * (1.0 - kDenseRoundOff)) << i;
      EXPECT_NEAR(model["free_foot_relative_errors"][i].get<double>(),
                  (f - free_foot_hz[i]) / free_foot_hz[i], 1e-8)
          << i;
    }
    for (const auto& c : channels) {
      ASSERT_TRUE(model["errors"].contains(c)) << c;
      EXPECT_TRUE(model["errors"][c]["max"].is_number()) << c;
      EXPECT_TRUE(model["errors"][c]["rms"].is_number()) << c;
    }
    // within_tolerance is the kind's rule applied to the errors reported.
    const bool within = model["errors"]["rope_force"]["max"].get<double>() <= force["tolerance"].get<double>() &&
                        model["errors"]["y_N"]["max"].get<double>() <= 1e-3;
    EXPECT_EQ(model["within_tolerance"].get<bool>(), within);
    if (within && first_within < 0) first_within = m;
    EXPECT_GT(model["rhs_ns"].get<double>(), 0.0);
    EXPECT_GT(model["lift_seconds"].get<double>(), 0.0);
    EXPECT_GT(model["steps"].get<int>(), 0);
  }
  EXPECT_EQ(j["recommended_modes"], first_within);
  EXPECT_EQ(j["full"]["dof"], 4 + kN);
  EXPECT_GT(j["full"]["lift_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(j["full"]["crane"]["ok"].get<bool>());
  EXPECT_THAT(j["operating_point"].get<std::string>(), ::testing::HasSubstr("load hanging"));
  EXPECT_TRUE(j.contains("provenance"));
  std::ifstream csv(out / "reduction.csv");
  std::string header;
  ASSERT_TRUE(std::getline(csv, header));
  for (const auto& c : channels) EXPECT_THAT(header, ::testing::HasSubstr(c + "_max_error")) << c;
  std::string line;
  int lines = 1;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 3);
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
  std::filesystem::remove_all(out);
}

// --tolerance CHANNEL=VALUE (absolute) or CHANNEL=PERCENT% (of the full model's range) replaces
// the kind's tolerances (it replaced --force-tolerance and --height-tolerance).
TEST(ReductionCommand, ToleranceOptionReplacesTheKindsTolerances) {
  const auto out = TempDir("reduction_tolerance");
  const auto r = RunRfekit("reduction --modes-max 1 --elements 4 --tolerance rope_force=2%,y_N=0.004 "
                           "--quiet --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = ReadJson(out / "reduction.json");
  ASSERT_EQ(j["compared"].size(), 3u);
  EXPECT_EQ(j["compared"][0]["channel"], "rope_force");
  EXPECT_EQ(j["compared"][0]["range_fraction"], 0.02);
  EXPECT_EQ(j["compared"][1]["channel"], "y_N");
  EXPECT_EQ(j["compared"][1]["tolerance"], 0.004);
  EXPECT_EQ(j["options"]["tolerances"]["y_N"]["tolerance"], 0.004);
  const double force_tolerance = j["compared"][0]["tolerance"].get<double>();
  int first_within = -1;
  for (int m = 0; m <= 1; ++m) {
    const auto& e = j["models"][m]["errors"];
    const bool within = e["rope_force"]["max"].get<double>() <= force_tolerance &&
                        e["y_N"]["max"].get<double>() <= 0.004;
    EXPECT_EQ(j["models"][m]["within_tolerance"].get<bool>(), within) << m;
    if (within && first_within < 0) first_within = m;
  }
  EXPECT_EQ(j["recommended_modes"], first_within);
  std::filesystem::remove_all(out);
}

// A tolerance no m meets: no recommendation, and advice naming the row that came closest with
// its worst output's error against the tolerance (read back from reduction.json).
TEST(ReductionCommand, NoRecommendationComesWithAdvice) {
  const auto out = TempDir("reduction_advice");
  const auto r = RunRfekit("reduction --modes-max 1 --elements 4 --tolerance y_N=1e-12 --out '" +
                           out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = ReadJson(out / "reduction.json");
  EXPECT_TRUE(j["recommended_modes"].is_null());
  int closest = 0;
  for (int m = 0; m <= 1; ++m) {
    if (j["models"][m]["errors"]["y_N"]["max"].get<double>() <
        j["models"][closest]["errors"]["y_N"]["max"].get<double>()) {
      closest = m;
    }
  }
  EXPECT_THAT(r.output, HasSubstr("no m up to 1 meets the tolerances. The closest is m = " +
                                  std::to_string(closest) + ": y_N is off by "));
  EXPECT_THAT(r.output, HasSubstr("against a tolerance of 1e-12"));
  EXPECT_THAT(r.output, HasSubstr("Try a larger --modes-max"));
  std::filesystem::remove_all(out);
}

TEST(ReductionCommand, BadOptionsExitTwo) {
  using ::testing::HasSubstr;
  auto r = RunRfekit("reduction --modes-max -1 --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("modes-max"));
  r = RunRfekit("reduction --variant sideways --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--variant must be torque or acceleration for the onshore crane, "
                                  "got 'sideways'"));
  r = RunRfekit("reduction --tolerance load_height=1% --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--tolerance: no output channel 'load_height' (channels: phi, "));
  r = RunRfekit("reduction --tolerance rope_force=abc --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--tolerance must be CHANNEL=VALUE (absolute) or CHANNEL=PERCENT% "
                                  "(of the full model's range), got 'rope_force=abc'"));
  r = RunRfekit("reduction --tolerance y_N=-1 --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("got 'y_N=-1'"));
  r = RunRfekit("reduction --force-tolerance 0.01 --quiet --out /tmp/rfekit_never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("force-tolerance"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/rfekit_never"));
}

}  // namespace
}  // namespace rfekit::study
