// Modal analysis and modal basis of the clamped RFE boom (docs/rfe-model.md sec. 6): closed-form
// and tabulated references, orthogonality, dense/sparse agreement, and the floating-frame system.
#include "modal/modal_analysis.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rfe/planar_chain.h"

namespace rfekit::modal {
namespace {

using rfe::BeamSection;
using rfe::BeamSpec;
using rfe::PointMass;
using rfe::RfeModel;

// Orthogonality is exact up to the eigen-solver's round-off (1e-13 requested).
constexpr double kOrthogonality = 1e-10;
// Dense (QR) and sparse (Lanczos, tol 1e-13) are two independent solvers of one problem.
constexpr double kPathAgreement = 1e-8;
// Table values of docs/rfe-model.md sec. 10 are printed to 6 significant digits.
constexpr double kTable = 2e-6;

BeamSpec Uniform(int n) {
  BeamSpec spec;
  spec.elements = n;
  spec.sections = {BeamSection{1.0, 1.0, {}, {}, {}, 1.0, 0, 0.0, {}}};
  return spec;
}

BeamSpec Stepped(int n) {
  BeamSpec spec;
  spec.elements = n;
  spec.sections = {BeamSection{12.0, 4e8, {}, {}, {}, 300.0, 0, 0.0, {}},
                   BeamSection{10.0, 2e8, {}, {}, {}, 220.0, 0, 0.0, {}},
                   BeamSection{8.0, 8e7, {}, {}, {}, 150.0, 0, 0.0, {}}};
  spec.point_masses = {PointMass{30.0, 400.0, 25.0}};
  spec.damping_ratio = 0.02;
  return spec;
}

ModalOptions With(EigenMethod method) {
  ModalOptions o;
  o.method = method;
  return o;
}

double Relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(ModalAnalysis, UniformCantileverFrequenciesOnBothPaths) {
  const RfeModel model = RfeModel::Build(Uniform(20));
  const double table[4] = {3.51803, 22.07845, 61.89879, 121.45115};  // docs/rfe-model.md sec. 10
  for (EigenMethod m : {EigenMethod::kDense, EigenMethod::kSparse}) {
    const ModalResult r = ModalAnalysis(model, 4, With(m));
    ASSERT_TRUE(r.Ok()) << r.message;
    EXPECT_EQ(r.method, m == EigenMethod::kDense ? "dense" : "sparse");
    for (int j = 0; j < 4; ++j) EXPECT_LT(Relative(r.omega[j], table[j]), kTable) << j;
  }
}

TEST(ModalAnalysis, ModesAreMassNormalisedAndStiffnessOrthogonal) {
  const RfeModel model = RfeModel::Build(Stepped(300));
  const Eigen::MatrixXd m = model.MassMatrix();
  const Eigen::MatrixXd k = model.StiffnessMatrix();
  for (EigenMethod method : {EigenMethod::kDense, EigenMethod::kSparse}) {
    const ModalResult r = ModalAnalysis(model, 10, With(method));
    ASSERT_TRUE(r.Ok()) << r.message;
    const Eigen::MatrixXd& v = r.shapes;
    const Eigen::MatrixXd gm = v.transpose() * m * v;
    const Eigen::MatrixXd gk = v.transpose() * k * v;
    const Eigen::MatrixXd omega2 = r.omega.cwiseAbs2().asDiagonal();
    EXPECT_LT((gm - Eigen::MatrixXd::Identity(10, 10)).norm(), kOrthogonality) << r.method;
    EXPECT_LT((gk - omega2).norm(), kOrthogonality * omega2.norm()) << r.method;
    for (int j = 1; j < 10; ++j) EXPECT_GT(r.omega[j], r.omega[j - 1]);
    const Eigen::VectorXd tip = v.transpose() * model.TransverseInfluence(30.0);
    EXPECT_GT(tip.minCoeff(), 0.0);  // sign convention
  }
}

TEST(ModalAnalysis, DenseAndSparsePathsAgree) {
  for (int n : {60, 300, 700}) {
    const RfeModel model = RfeModel::Build(Stepped(n));
    const ModalResult d = ModalAnalysis(model, 10, With(EigenMethod::kDense));
    const ModalResult s = ModalAnalysis(model, 10, With(EigenMethod::kSparse));
    ASSERT_TRUE(d.Ok() && s.Ok());
    for (int j = 0; j < 10; ++j) {
      EXPECT_LT(Relative(s.omega[j], d.omega[j]), kPathAgreement) << n << " " << j;
      EXPECT_LT((s.shapes.col(j) - d.shapes.col(j)).norm(),
                kPathAgreement * d.shapes.col(j).norm())
          << n << " " << j;
    }
  }
}

TEST(ModalAnalysis, AutomaticChoiceFollowsTheThreshold) {
  ModalOptions o;
  o.dense_threshold = 50;
  EXPECT_EQ(ModalAnalysis(RfeModel::Build(Uniform(50)), 3, o).method, "dense");
  EXPECT_EQ(ModalAnalysis(RfeModel::Build(Uniform(51)), 3, o).method, "sparse");
  // Too small for a Lanczos basis: dense whatever is asked.
  EXPECT_EQ(ModalAnalysis(RfeModel::Build(Uniform(3)), 3, With(EigenMethod::kSparse)).method,
            "dense");
  const ModalResult one = ModalAnalysis(RfeModel::Build(Uniform(1)), 1);
  EXPECT_NEAR(one.omega[0], std::sqrt(24.0), 1e-12);  // docs/rfe-model.md sec. 10, n = 1
}

TEST(ModalAnalysis, BadArgumentsThrow) {
  const RfeModel model = RfeModel::Build(Uniform(10));
  EXPECT_THROW(ModalAnalysis(model, 0), std::invalid_argument);
  EXPECT_THROW(ModalAnalysis(model, 11), std::invalid_argument);
  EXPECT_THROW(ComputeModalBasis(model, -1), std::invalid_argument);
  ModalOptions o;
  o.tolerance = 0.0;
  try {
    ModalAnalysis(model, 2, o);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("ModalOptions.tolerance must be in (0, 1e-2]"));
  }
}

TEST(ModalBasis, ConstantsMatchTheContinuumTable) {
  // docs/rfe-model.md sec. 10 (L = rhoA = EI = 1, n = 20): psi(L), int psi = d, and the tip values.
  const RfeModel model = RfeModel::Build(Uniform(20));
  const ModalBasis b = ComputeModalBasis(model, 4);
  const double psi_l[4] = {2.00057, 2.00197, 2.00308, 2.00382};
  const double int_psi[4] = {0.78265, 0.43293, 0.25277, 0.17956};
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(b.psi_tip[j], psi_l[j], 1e-5) << j;       // table digits
    EXPECT_NEAR(std::abs(b.d[j]), int_psi[j], 1e-5) << j;
  }
  EXPECT_NEAR(b.J_O, 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(b.S_1, 0.5, 1e-14);
  EXPECT_NEAR(b.mass, 1.0, 1e-14);
  EXPECT_NEAR(TipDeflection(b, Eigen::Vector4d(1, 0, 0, 0)), b.psi_tip[0], 1e-15);
  const Eigen::Vector4d p(0.3, -0.2, 0.1, 0.05);
  EXPECT_NEAR(TransverseDeflection(model, b, p, 1.0), TipDeflection(b, p), 1e-14);
  // Inside rfe i the axis is straight: w linear between sdes.
  const double w1 = TransverseDeflection(model, b, p, 0.43);
  const double w2 = TransverseDeflection(model, b, p, 0.44);
  const double w3 = TransverseDeflection(model, b, p, 0.45);
  EXPECT_NEAR(w2, 0.5 * (w1 + w3), 1e-15);
  EXPECT_THROW(TransverseDeflection(model, b, p, 1.5), std::invalid_argument);
}

TEST(ModalBasis, RotationCouplingIsTheFirstMomentOfTheModes) {
  // h_k = sum_i [m_i x_Ci w_Ci + I_Ci theta_i] -> int x psi dm: docs/rfe-model.md sec. 10 (n = 20
  // RFE 0.56877, 0.09089, 0.03257, 0.01670; exact 0.568826, 0.090767, 0.032416, 0.016542). The
  // error is O(1/n^2): from n = 20 to 80 it must fall by more than 10 (16 asymptotically; 14.7 for
  // mode 4 measured).
  const double rfe20[4] = {0.56877, 0.09089, 0.03257, 0.01670};
  const double exact[4] = {0.568826, 0.090767, 0.032416, 0.016542};
  const ModalBasis b20 = ComputeModalBasis(RfeModel::Build(Uniform(20)), 4);
  const ModalBasis b80 = ComputeModalBasis(RfeModel::Build(Uniform(80)), 4);
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(std::abs(b20.h[j]), rfe20[j], 1e-5) << j;  // table digits
    const double e20 = std::abs(std::abs(b20.h[j]) - exact[j]);
    const double e80 = std::abs(std::abs(b80.h[j]) - exact[j]);
    EXPECT_LT(e80, e20 / 10.0) << j;
  }
}

TEST(ModalBasis, RigidBoomHasNoModes) {
  const ModalBasis b = ComputeModalBasis(RfeModel::Build(Stepped(20)), 0);
  EXPECT_EQ(b.modes, 0);
  EXPECT_EQ(b.shapes.rows(), 20);
  EXPECT_EQ(b.shapes.cols(), 0);
  EXPECT_EQ(b.h.size(), 0);
  EXPECT_GT(b.J_O, 0.0);
  EXPECT_EQ(TipDeflection(b, Eigen::VectorXd(0)), 0.0);
}

TEST(ModalBasis, StiffnessProportionalDampingIsBetaOmegaSquared) {
  const RfeModel model = RfeModel::Build(Stepped(40));
  const ModalBasis b = ComputeModalBasis(model, 5);
  const Eigen::MatrixXd expected = model.DampingBeta() * b.omega.cwiseAbs2().asDiagonal();
  EXPECT_LT((b.damping - expected).norm(), kOrthogonality * expected.norm());
  EXPECT_NEAR(b.damping(0, 0) / (2 * b.omega[0]), 0.02, 1e-12);  // zeta_1 as specified
}

TEST(ModalBasis, TipComplianceTruncationMatchesTable) {
  // docs/rfe-model.md sec. 10: sum_k psi_Tk^2 / omega_k^2 over t^T K^-1 t, m = 1..4.
  const RfeModel model = RfeModel::Build(Uniform(20));
  const ModalBasis b = ComputeModalBasis(model, 20);
  const Eigen::VectorXd t = model.TransverseInfluence(1.0);
  const double full = t.cwiseQuotient(model.StiffnessMatrix().diagonal()).dot(t);
  const double table[4] = {0.97074, 0.99542, 0.99856, 0.99938};
  double sum = 0.0;
  for (int m = 1; m <= 20; ++m) {
    sum += std::pow(b.psi_tip[m - 1] / b.omega[m - 1], 2);
    if (m <= 4) {
      EXPECT_NEAR(sum / full, table[m - 1], 1e-5) << m;
    }
  }
  EXPECT_NEAR(sum / full, 1.0, 1e-12);  // all modes: the full static compliance
}

// Coupled [phi, p] system of a boom with a free foot (docs/rfe-model.md sec. 6): mass
// [[J_O, h^T],[h, I]], stiffness diag(0, Omega^2); the flexible frequencies (rigid mode dropped)
// by the Schur complement on phi: K_p v = w^2 (I - h h^T / J_O) v.
Eigen::VectorXd FloatingFrameFrequencies(const ModalBasis& b) {
  const int m = b.modes;
  const Eigen::MatrixXd mass =
      Eigen::MatrixXd::Identity(m, m) - b.h * b.h.transpose() / b.J_O;
  const Eigen::VectorXd s = b.omega.cwiseInverse();
  const Eigen::MatrixXd a = s.asDiagonal() * mass * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  Eigen::VectorXd w(m);
  for (int j = 0; j < m; ++j) w[j] = 1.0 / std::sqrt(es.eigenvalues()[m - 1 - j]);
  return w;
}

TEST(ModalBasis, FloatingFrameConvergesToThePinnedFreeBeam) {
  const RfeModel model = RfeModel::Build(Uniform(20));
  const double m1[1] = {20.4876};
  const double m3[3] = {15.4194, 50.1303, 159.48};
  const double m4[3] = {15.4184, 49.9863, 104.762};
  const double m6[3] = {15.4182, 49.9657, 104.270};
  EXPECT_NEAR(FloatingFrameFrequencies(ComputeModalBasis(model, 1))[0], m1[0], 1e-4);
  const Eigen::VectorXd w2 = FloatingFrameFrequencies(ComputeModalBasis(model, 2));
  EXPECT_NEAR(w2[0], 15.4353, 1e-4);
  EXPECT_NEAR(w2[1], 73.3797, 1e-4);
  const Eigen::VectorXd w3 = FloatingFrameFrequencies(ComputeModalBasis(model, 3));
  const Eigen::VectorXd w4 = FloatingFrameFrequencies(ComputeModalBasis(model, 4));
  const Eigen::VectorXd w6 = FloatingFrameFrequencies(ComputeModalBasis(model, 6));
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(w3[j], m3[j], j < 2 ? 1e-4 : 1e-2) << j;
    EXPECT_NEAR(w4[j], m4[j], 1e-3) << j;
    EXPECT_NEAR(w6[j], m6[j], 1e-3) << j;
  }
}

TEST(ModalBasis, AllModesReproduceTheFullLinearModel) {
  // With m = n the congruence diag(1, V) maps the modal [phi, p] system onto the full linear RFE
  // system in [theta_0, phi_1..phi_n]: mass [[J_O, M0^T],[M0, M]], so its frequencies (and
  // the mass block itself) agree to round-off.
  constexpr double kFullModel = 1e-9;  // docs/rfe-model.md sec. 10
  const RfeModel model = RfeModel::Build(Stepped(30));
  const ModalBasis b = ComputeModalBasis(model, 30);
  const Eigen::MatrixXd v = b.shapes;
  EXPECT_LT((v.transpose() * model.MassMatrix() * v - Eigen::MatrixXd::Identity(30, 30)).norm(),
            kFullModel);
  const Eigen::VectorXd m0 = model.RotationCoupling();
  const Eigen::MatrixXd full_mass = model.MassMatrix() - m0 * m0.transpose() / model.FootInertia();
  const Eigen::VectorXd c = model.StiffnessMatrix().diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.asDiagonal() * full_mass *
                                                          c.asDiagonal());
  const Eigen::VectorXd w = FloatingFrameFrequencies(b);
  for (int j = 0; j < 30; ++j) {
    const double full = 1.0 / std::sqrt(es.eigenvalues()[29 - j]);
    EXPECT_LT(Relative(w[j], full), kFullModel) << j;
  }
}

TEST(ModalBasis, AllModesEqualTheLinearisedPlanarChain) {
  // The nonlinear chain (rfe/planar_chain.h) linearised at q = 0 with theta_0 free: its mass
  // matrix H(0) transformed by diag(1, V) must be the modal block [[J_O, h^T], [h, I]], and its
  // flexible frequencies (stiffness diag(0, c) from finite differences of the bias) those of the
  // floating-frame system with m = n, to 1e-9 (docs/rfe-model.md sec. 10).
  constexpr double kFullModel = 1e-9;
  const RfeModel model = RfeModel::Build(Stepped(24));
  const int n = model.ElementCount();
  const ModalBasis b = ComputeModalBasis(model, n);
  rfe::PlanarChainWorkspace ws(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n + 1);
  Eigen::MatrixXd h(n + 1, n + 1);
  rfe::ChainMassMatrix(model, ws, zero, h);
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n + 1, n + 1);
  t(0, 0) = 1.0;
  t.bottomRightCorner(n, n) = b.shapes;
  Eigen::MatrixXd modal = Eigen::MatrixXd::Identity(n + 1, n + 1);
  modal(0, 0) = b.J_O;
  modal.block(1, 0, n, 1) = b.h;
  modal.block(0, 1, 1, n) = b.h.transpose();
  EXPECT_LT((t.transpose() * h * t - modal).norm(), kFullModel * modal.norm());
  // Linearised stiffness of the chain (no gravity): central differences of the bias.
  Eigen::MatrixXd k(n + 1, n + 1);
  const double step = 1e-7;
  for (int j = 0; j <= n; ++j) {
    Eigen::VectorXd qp = zero, qm = zero, bp(n + 1), bm(n + 1);
    qp[j] = step;
    qm[j] = -step;
    rfe::ChainBiasForces(model, ws, qp, zero, Eigen::Vector2d::Zero(), {}, bp);
    rfe::ChainBiasForces(model, ws, qm, zero, Eigen::Vector2d::Zero(), {}, bm);
    k.col(j) = (bp - bm) / (2 * step);
  }
  EXPECT_LT(k.col(0).norm(), 1e-6 * k.norm());  // theta_0 is free
  const Eigen::MatrixXd m_eff = h.bottomRightCorner(n, n) -
                                h.block(1, 0, n, 1) * h.block(0, 1, 1, n) / h(0, 0);
  const Eigen::VectorXd c = k.bottomRightCorner(n, n).diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.asDiagonal() * m_eff * c.asDiagonal(),
                                                          Eigen::EigenvaluesOnly);
  const Eigen::VectorXd w = FloatingFrameFrequencies(b);
  // The stiffness comes from finite differences (relative error ~1e-10 at this step).
  for (int j = 0; j < n; ++j) {
    EXPECT_LT(Relative(w[j], 1.0 / std::sqrt(es.eigenvalues()[n - 1 - j])), kFullModel) << j;
  }
}

}  // namespace
}  // namespace rfekit::modal
