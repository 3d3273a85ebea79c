// The damping models of the boom's deformation (rfe/damping_model.h, docs/rfe-model.md sec. 12):
// the damping ratios of the linearised clamped chain, from the eigenvalues of its dense damped
// state matrix built in this test from the torques the chain receives, against the requested
// ratios and the bound; the stiffness default unchanged; energy balance and angular momentum of
// the pinned nonlinear chain under the new damping; the errors of impossible specs.
#include "rfe/damping_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rfe/planar_chain.h"
#include "rfe/rfe_model.h"
#include "tests/support/clamped_reference.h"

namespace rfekit::rfe {
namespace {

// The damping ratios come from the eigenvalues of a non-symmetric 2n x 2n state matrix whose
// entries span omega_n^2 / omega_1^2 ~ 2e5 (n = 20): the lowest eigenvalues carry a relative
// error of about 1e-16 * 2e5 ~ 2e-11, so 1e-8 on a ratio leaves a wide margin over round-off
// and is still 1e-6 of the ratios themselves.
constexpr double kRatioTolerance = 1e-8;

// The built-in onshore boom (docs/onshore-crane.md): 30 m, EI = 1.5e9 N m^2, 8000 kg uniform
// plus 500 kg at the tip, here with a second, lighter and softer section so that the sdes
// differ (the stiffness-proportional ratios are then not a single closed form).
BeamSpec TestBoom(int elements) {
  BeamSpec spec;
  spec.elements = elements;
  BeamSection a;
  a.length = 18.0;
  a.EI = 1.5e9;
  a.mass_per_length = 300.0;
  BeamSection b;
  b.length = 12.0;
  b.EI = 0.9e9;
  b.mass_per_length = 220.0;
  spec.sections = {a, b};
  spec.point_masses = {PointMass{30.0, 500.0, 40.0}};
  return spec;
}

BeamSpec ModalBoom(int elements, std::vector<double> ratios, double higher) {
  BeamSpec spec = TestBoom(elements);
  spec.damping_model = DampingModel::kModal;
  spec.modal_damping_ratios = std::move(ratios);
  spec.higher_mode_damping_ratio = higher;
  return spec;
}

// The damping matrix the chain sees, column by column: the diagonal sde dampers d_k plus the
// torques of AddDeformationDampingTorques for a unit rate of each sde (not RfeModel's own
// DampingMatrix, so that the operator of the right-hand side is what is tested).
Eigen::MatrixXd AppliedDamping(const RfeModel& model) {
  const int n = model.ElementCount();
  DampingWorkspace ws(model);
  Eigen::MatrixXd d(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd rate = Eigen::VectorXd::Unit(n, j);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
    AddDeformationDampingTorques(model, rate, tau, ws);
    d.col(j) = -tau;
    d(j, j) += model.Sdes()[static_cast<size_t>(j)].damping;
  }
  return d;
}

struct DampedMode {
  double omega;  // rad/s, |lambda|
  double zeta;   // -, -Re(lambda) / |lambda|
};

// Eigenvalues of x' = [[0, I], [-M^-1 K, -M^-1 D]] x: one per underdamped mode (Im > 0), ascending
// in |lambda|. Every mode of these booms is underdamped (all ratios < 1), so there are n.
std::vector<DampedMode> DampedModes(const Eigen::MatrixXd& m, const Eigen::MatrixXd& k,
                                    const Eigen::MatrixXd& d) {
  const Eigen::Index n = m.rows();
  const Eigen::MatrixXd minv = m.inverse();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -minv * k;
  a.bottomRightCorner(n, n) = -minv * d;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  std::vector<DampedMode> modes;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const std::complex<double> l = es.eigenvalues()[i];
    if (l.imag() > 0.0) modes.push_back({std::abs(l), -l.real() / std::abs(l)});
  }
  std::sort(modes.begin(), modes.end(),
            [](const DampedMode& x, const DampedMode& y) { return x.omega < y.omega; });
  return modes;
}

std::vector<DampedMode> ClampedDampedModes(const RfeModel& model) {
  return DampedModes(model.MassMatrix(), model.StiffnessMatrix(), AppliedDamping(model));
}

TEST(DampingModel, ModalGivesTheRequestedRatiosAndBoundsEveryHigherMode) {
  const std::vector<double> ratios = {0.02, 0.03, 0.015};
  constexpr double kHigher = 0.05;
  for (const int n : {6, 20, 45}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const RfeModel model = RfeModel::Build(ModalBoom(n, ratios, kHigher));
    const std::vector<DampedMode> modes = ClampedDampedModes(model);
    ASSERT_EQ(static_cast<int>(modes.size()), n);
    for (size_t k = 0; k < ratios.size(); ++k) {
      EXPECT_NEAR(modes[k].zeta, ratios[k], kRatioTolerance) << "mode " << k + 1;
    }
    for (size_t k = ratios.size(); k < modes.size(); ++k) {
      EXPECT_LE(modes[k].zeta, kHigher + kRatioTolerance) << "mode " << k + 1;
      EXPECT_GT(modes[k].zeta, 0.0) << "mode " << k + 1;
    }
    // The band's two ends carry the bound exactly (docs/rfe-model.md sec. 12), and its minimum
    // is zeta_h 2 sqrt(omega_a omega_b) / (omega_a + omega_b).
    const double wa = modes[ratios.size()].omega;
    const double wb = modes.back().omega;
    EXPECT_NEAR(modes[ratios.size()].zeta, kHigher, kRatioTolerance);
    EXPECT_NEAR(modes.back().zeta, kHigher, kRatioTolerance);
    double lowest = 1.0;
    for (size_t k = ratios.size(); k < modes.size(); ++k) lowest = std::min(lowest, modes[k].zeta);
    EXPECT_GE(lowest, kHigher * 2.0 * std::sqrt(wa * wb) / (wa + wb) - kRatioTolerance);
  }
}

TEST(DampingModel, ModalWithEveryModeGivenSetsEachOne) {
  // r = n: no higher band (alpha = beta = 0), the low-rank part alone.
  const std::vector<double> ratios = {0.01, 0.02, 0.04, 0.08, 0.0};
  const RfeModel model = RfeModel::Build(ModalBoom(5, ratios, 0.3));
  EXPECT_EQ(model.Damping().alpha, 0.0);
  EXPECT_EQ(model.Damping().beta, 0.0);
  const std::vector<DampedMode> modes = ClampedDampedModes(model);
  // The undamped last mode (zeta = 0) is a pure imaginary pair: kept with zeta ~ round-off.
  ASSERT_EQ(modes.size(), ratios.size());
  for (size_t k = 0; k < ratios.size(); ++k) {
    EXPECT_NEAR(modes[k].zeta, ratios[k], kRatioTolerance) << "mode " << k + 1;
  }
}

TEST(DampingModel, RayleighHitsItsTwoModesAndStaysBelowTheirRatiosBetween) {
  BeamSpec spec = TestBoom(20);
  spec.damping_model = DampingModel::kRayleigh;
  spec.rayleigh_modes = {1, 4};
  spec.rayleigh_damping_ratios = {0.02, 0.03};
  const RfeModel model = RfeModel::Build(spec);
  const std::vector<DampedMode> modes = ClampedDampedModes(model);
  EXPECT_NEAR(modes[0].zeta, 0.02, kRatioTolerance);
  EXPECT_NEAR(modes[3].zeta, 0.03, kRatioTolerance);
  for (int k = 1; k < 3; ++k) EXPECT_LT(modes[static_cast<size_t>(k)].zeta, 0.03);
  // Every mode follows zeta = alpha / (2 omega) + beta omega / 2 (the matrix is alpha M + beta K).
  const double alpha = model.Damping().alpha;
  const double beta = model.Damping().beta;
  for (const DampedMode& m : modes) {
    EXPECT_NEAR(m.zeta, alpha / (2.0 * m.omega) + beta * m.omega / 2.0, 1e-7 * (1.0 + m.zeta));
  }
}

TEST(DampingModel, StiffnessDefaultIsTheDiagonalBetaCk) {
  BeamSpec spec = TestBoom(20);
  spec.damping_ratio = 0.02;
  const RfeModel model = RfeModel::Build(spec);
  const double beta = 2.0 * 0.02 / model.FirstClampedFrequency();
  EXPECT_EQ(model.DampingBeta(), beta);
  EXPECT_FALSE(model.Damping().HasNonDiagonalPart());
  for (const SpringDampingElement& s : model.Sdes()) EXPECT_EQ(s.damping, beta * s.stiffness);
  // No torques beyond the diagonal ones, and mode k's ratio beta omega_k / 2 (the unbounded
  // growth that the modal model removes).
  const std::vector<DampedMode> modes = ClampedDampedModes(model);
  EXPECT_NEAR(modes[0].zeta, 0.02, kRatioTolerance);
  EXPECT_NEAR(modes[2].zeta, beta * modes[2].omega / 2.0, kRatioTolerance);
  EXPECT_EQ((model.DampingMatrix() - model.DampingMatrix().diagonal().asDiagonal().toDenseMatrix())
                .cwiseAbs()
                .maxCoeff(),
            0.0);
}

TEST(DampingModel, DampingMatrixIsTheAppliedOperator) {
  const RfeModel model = RfeModel::Build(ModalBoom(20, {0.02, 0.02, 0.03}, 0.05));
  const Eigen::MatrixXd d = model.DampingMatrix();
  EXPECT_LE((d - AppliedDamping(model)).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff());
  // Symmetric positive semi-definite: it dissipates for every rate.
  EXPECT_LE((d - d.transpose()).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d, Eigen::EigenvaluesOnly);
  EXPECT_GE(es.eigenvalues().minCoeff(), -1e-12 * es.eigenvalues().maxCoeff());
}

// Angular momentum about the foot pin (kg m^2/s) from the kinematics in ws.
double AngularMomentum(const RfeModel& model, const PlanarChainWorkspace& ws) {
  double h = 0.0;
  for (size_t i = 0; i < model.Rfes().size(); ++i) {
    const RigidElement& r = model.Rfes()[i];
    const Eigen::Vector2d& c = ws.centroid[i];
    const Eigen::Vector2d& v = ws.centroid_velocity[i];
    h += r.mass * (c.x() * v.y() - c.y() * v.x()) + r.inertia * ws.omega[i];
  }
  return h;
}

// The pinned chain (theta_0 free, no gravity, no forces), spinning and deforming, with the modal
// damping: the damping torques are internal, so the angular momentum about the pin is kept (the
// rigid rotation is not damped), and the energy lost is the integral of phi'^T D phi' with D =
// RfeModel::DampingMatrix (augmented state, the same RK4 steps).
TEST(DampingModel, PinnedChainKeepsItsAngularMomentumAndLosesTheDampingWork) {
  const RfeModel model = RfeModel::Build(ModalBoom(10, {0.05, 0.05, 0.08}, 0.1));
  const int n = model.ElementCount();
  const int nb = n + 1;
  const Eigen::MatrixXd d = model.DampingMatrix();
  PlanarChainWorkspace ws(model);
  DampingWorkspace dws(model);
  const Eigen::Vector2d no_gravity = Eigen::Vector2d::Zero();
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(nb);
  // x = [q, v, W]: W the damping work so far (J).
  const auto rhs = [&](const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    const Eigen::VectorXd q = x.head(nb);
    const Eigen::VectorXd v = x.segment(nb, nb);
    tau.setZero();
    AddDeformationDampingTorques(model, v.tail(n), tau.tail(n), dws);
    Eigen::VectorXd qdd(nb);
    ChainForwardDynamics(model, ws, q, v, no_gravity, {}, tau, qdd);
    dx.resize(2 * nb + 1);
    dx.head(nb) = v;
    dx.segment(nb, nb) = qdd;
    dx[2 * nb] = v.tail(n).dot(d * v.tail(n));
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * nb + 1);
  x[nb] = 0.8;  // rad/s, rigid spin
  for (int k = 1; k <= n; ++k) {
    x[k] = 2e-3 * std::sin(0.7 * k);        // rad, a deformation that excites many modes
    x[nb + k] = 0.3 * std::cos(1.3 * k);  // rad/s
  }
  const auto energy_and_momentum = [&](const Eigen::VectorXd& s) {
    const Eigen::VectorXd q = s.head(nb);
    const Eigen::VectorXd v = s.segment(nb, nb);
    const double e = ChainKineticEnergy(model, ws, q, v) +
                     ChainPotentialEnergy(model, ws, Eigen::Vector2d::Zero(), q, no_gravity);
    ChainKinematics(model, Eigen::Vector2d::Zero(), q, v, ws);
    return std::pair<double, double>(e, AngularMomentum(model, ws));
  };
  const auto [e0, h0] = energy_and_momentum(x);
  // RK4 at dt = 1e-4 s: omega_n dt ~ 0.1 for this chain (omega_n ~ 1e3 rad/s).
  constexpr double kDt = 1e-4;
  constexpr int kSteps = 2000;  // 0.2 s: several periods of mode 1 of the pinned boom
  Eigen::VectorXd k1, k2, k3, k4;
  for (int s = 0; s < kSteps; ++s) {
    rhs(x, k1);
    rhs(x + 0.5 * kDt * k1, k2);
    rhs(x + 0.5 * kDt * k2, k3);
    rhs(x + kDt * k3, k4);
    x += kDt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  const auto [e1, h1] = energy_and_momentum(x);
  const double work = x[2 * nb];
  const auto sci = [](double v) {
    std::ostringstream os;
    os << std::scientific << v;
    return os.str();
  };
  RecordProperty("energy_residual", sci((e0 - e1 - work) / e0));
  RecordProperty("momentum_residual", sci((h1 - h0) / h0));
  // RK4's global error O((omega_n dt)^4) over the run: the measured residual is ~1e-9 of e0
  // (e0 is mostly the rigid spin); 1e-7 of e0 bounds it, while a missing or misapplied damping
  // term would be off by a fraction of `work`, which is thousands of times larger.
  const double tolerance = 1e-7 * e0;
  EXPECT_GT(work, 1e3 * tolerance);
  EXPECT_NEAR(e0 - e1, work, tolerance);
  EXPECT_NEAR(h1, h0, 1e-9 * std::abs(h0));
}

// --- The O(n) path (above kClampedDenseThreshold = 40 sdes, rfe/clamped_modes.h) ---------------

// The dense reference of tests/support/clamped_reference.h: shapes from Eigen's solver of the
// inverse form built from RfeModel::MassMatrix, frequencies as their energy quotients; the O(n)
// build (Lanczos, bisection, ApplyMass) uses none of it.
using DenseModes = test::DenseClampedModes;

DenseModes DenseClampedModes(const RfeModel& model) { return test::SolveDenseClampedModes(model); }

// Coefficients against the dense reference: both sides are exact to about 1e-12 (Lanczos residual
// 1e-13, bisection width 1e-12, the reference's quotients 4e-13 from the bisection measured);
// 1e-10 relative leaves a margin of 100.
constexpr double kTermTolerance = 1e-10;

double Relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(DampingModel, LinearTimePathMatchesTheDenseSolve) {
  const std::vector<double> ratios = {0.02, 0.03, 0.015};
  constexpr double kHigher = 0.05;
  const int r = static_cast<int>(ratios.size());
  for (const int n : {60, 200}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const RfeModel model = RfeModel::Build(ModalBoom(n, ratios, kHigher));
    const DampingTerms& d = model.Damping();
    const DenseModes dense = DenseClampedModes(model);
    const Eigen::MatrixXd m = model.MassMatrix();
    // The reference terms from their definitions (docs/rfe-model.md sec. 12).
    const double wa = dense.omega[r];
    const double wb = dense.omega[n - 1];
    const double alpha = 2.0 * kHigher * wa * wb / (wa + wb);
    const double beta = 2.0 * kHigher / (wa + wb);
    EXPECT_LT(Relative(d.alpha, alpha), kTermTolerance);
    EXPECT_LT(Relative(d.beta, beta), kTermTolerance);
    ASSERT_EQ(d.CorrectedModes(), r);
    Eigen::VectorXd delta(r);
    for (int k = 0; k < r; ++k) {
      const double w = dense.omega[k];
      EXPECT_LT(Relative(d.omega[k], w), kTermTolerance) << "mode " << k + 1;
      delta[k] = 2.0 * ratios[static_cast<size_t>(k)] * w - alpha - beta * w * w;
      // delta is a difference of terms of size 2 zeta omega and alpha: compare on their scale.
      EXPECT_LE(std::abs(d.modal_correction[k] - delta[k]),
                kTermTolerance * (2.0 * ratios[static_cast<size_t>(k)] * w + alpha))
          << "mode " << k + 1;
    }
    // The low-rank part W diag(delta) W^T (sign-free: W's columns may have either sign) and the
    // action D x of the whole damping matrix the chain receives.
    const Eigen::MatrixXd w_ref = m * dense.shapes.leftCols(r);
    const Eigen::MatrixXd low_ref = w_ref * delta.asDiagonal() * w_ref.transpose();
    const Eigen::MatrixXd low = d.mass_modes * d.modal_correction.asDiagonal() *
                                d.mass_modes.transpose();
    EXPECT_LE((low - low_ref).cwiseAbs().maxCoeff(), 1e-9 * low_ref.cwiseAbs().maxCoeff());
    const Eigen::MatrixXd d_ref =
        Eigen::MatrixXd(beta * model.StiffnessMatrix()) + alpha * m + low_ref;
    const Eigen::MatrixXd applied = AppliedDamping(model);
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, 0.3, 4.0).array().cos();
    EXPECT_LE((applied * x - d_ref * x).norm(), 1e-9 * (d_ref * x).norm());
    // On mode 1, where the low-rank part sets the result: D phi_1 = 2 zeta_1 omega_1 M phi_1.
    const Eigen::VectorXd phi1 = dense.shapes.col(0);
    const Eigen::VectorXd target = 2.0 * ratios[0] * dense.omega[0] * (m * phi1);
    EXPECT_LE((applied * phi1 - target).norm(), 1e-8 * target.norm());
  }
}

TEST(DampingModel, RayleighLinearTimePathMatchesTheDenseSolve) {
  // Mode 150 of 200: the bisection reaches any mode in O(n), where Lanczos would need 150.
  BeamSpec spec = TestBoom(200);
  spec.damping_model = DampingModel::kRayleigh;
  spec.rayleigh_modes = {2, 150};
  spec.rayleigh_damping_ratios = {0.02, 0.04};
  const RfeModel model = RfeModel::Build(spec);
  const DenseModes dense = DenseClampedModes(model);
  const double wi = dense.omega[1];
  const double wj = dense.omega[149];
  const double den = wj * wj - wi * wi;
  EXPECT_LT(Relative(model.Damping().alpha, 2.0 * wi * wj * (0.02 * wj - 0.04 * wi) / den),
            kTermTolerance);
  EXPECT_LT(Relative(model.Damping().beta, 2.0 * (0.04 * wj - 0.02 * wi) / den), kTermTolerance);
}

// The modal damping's defining property at n = 500 (built in O(n)), checked in the dense modes
// of the test: Phi^T D Phi has 2 zeta_k omega_k for k <= r, and every sampled higher mode a
// ratio in (0, zeta_h]. Entries of Phi^T D Phi carry the round-off of D's largest entries (beta
// c_k, ~omega_n^2 / omega_1^2 ~ 1e10 times the low modes' own) projected on M-normalised
// shapes: measured 4e-15 on the low ratios, so 1e-8 (kRatioTolerance) is a wide margin.
TEST(DampingModel, ModalPropertyHoldsAtFiveHundredElements) {
  constexpr int kN = 500;
  const std::vector<double> ratios = {0.02, 0.02, 0.03};
  constexpr double kHigher = 0.05;
  const int r = static_cast<int>(ratios.size());
  const RfeModel model = RfeModel::Build(ModalBoom(kN, ratios, kHigher));
  const DenseModes dense = DenseClampedModes(model);
  const Eigen::MatrixXd applied = AppliedDamping(model);
  std::vector<int> sample = {0, 1, 2, 3, 4, 5, 10, 50, 100, 200, 300, 400, 450};
  for (int k = kN - 10; k < kN; ++k) sample.push_back(k);
  double worst_low = 0.0;
  for (const int k : sample) {
    const Eigen::VectorXd phi = dense.shapes.col(k);
    const double c = phi.dot(applied * phi);  // 1/s, the modal damping coefficient
    const double zeta = c / (2.0 * dense.omega[k]);
    if (k < r) {
      const double err = std::abs(zeta - ratios[static_cast<size_t>(k)]);
      worst_low = std::max(worst_low, err);
      EXPECT_LT(err, kRatioTolerance) << "mode " << k + 1;
    } else {
      EXPECT_GT(zeta, 0.0) << "mode " << k + 1;
      EXPECT_LE(zeta, kHigher + kRatioTolerance) << "mode " << k + 1;
    }
  }
  // The two ends of the band carry zeta_h (mode r + 1 and mode n).
  const auto ratio_of = [&](int k) {
    const Eigen::VectorXd phi = dense.shapes.col(k);
    return phi.dot(applied * phi) / (2.0 * dense.omega[k]);
  };
  EXPECT_NEAR(ratio_of(r), kHigher, kRatioTolerance);
  EXPECT_NEAR(ratio_of(kN - 1), kHigher, kRatioTolerance);
  // Off the diagonal, between the corrected modes and a few others: zero to round-off.
  for (int j = 0; j < r; ++j) {
    for (const int k : {0, 1, 2, 3, 50, kN - 1}) {
      if (k == j) continue;
      const double c = dense.shapes.col(j).dot(applied * dense.shapes.col(k));
      EXPECT_LT(std::abs(c) / (2.0 * std::sqrt(dense.omega[j] * dense.omega[k])), kRatioTolerance)
          << "modes " << j + 1 << ", " << k + 1;
    }
  }
  std::ostringstream os;
  os << std::scientific << worst_low;
  RecordProperty("worst_low_ratio_error", os.str());
}

TEST(DampingModel, RefusesSpecsTheModesCannotMeet) {
  const auto message = [](const BeamSpec& spec) {
    try {
      (void)RfeModel::Build(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(ModalBoom(3, {0.02, 0.02, 0.02, 0.02}, 0.05)),
              ::testing::StartsWith("boom.modal_damping_ratios must list between 1 and n = 3"));
  EXPECT_THAT(message(ModalBoom(3, {}, 0.05)),
              ::testing::StartsWith("boom.modal_damping_ratios must list between 1 and n = 3"));
  EXPECT_THAT(message(ModalBoom(8, {0.02, 1.2}, 0.05)),
              ::testing::HasSubstr("boom.modal_damping_ratios[1] must be in [0, 1), got 1.2"));
  EXPECT_THAT(message(ModalBoom(8, {0.02}, -0.1)),
              ::testing::HasSubstr("boom.higher_mode_damping_ratio must be in [0, 1)"));
  BeamSpec mixed = ModalBoom(8, {0.02}, 0.05);
  mixed.damping_ratio = 0.02;
  EXPECT_THAT(message(mixed), ::testing::HasSubstr("belong to the stiffness damping model"));
  BeamSpec rayleigh = TestBoom(8);
  rayleigh.damping_model = DampingModel::kRayleigh;
  rayleigh.rayleigh_modes = {2, 9};
  EXPECT_THAT(message(rayleigh),
              ::testing::StartsWith("boom.rayleigh_modes must be two clamped modes i < j in [1, "
                                    "n = 8], got [2, 9]"));
  // Mode 2 far more damped than mode 3 in proportion: beta would be negative.
  rayleigh.rayleigh_modes = {2, 3};
  rayleigh.rayleigh_damping_ratios = {0.2, 0.01};
  EXPECT_THAT(message(rayleigh),
              ::testing::HasSubstr("need a negative stiffness-proportional coefficient beta"));
  rayleigh.rayleigh_damping_ratios = {0.001, 0.2};
  EXPECT_THAT(message(rayleigh),
              ::testing::HasSubstr("need a negative mass-proportional coefficient alpha"));
}

}  // namespace
}  // namespace rfekit::rfe
