// The O(n) clamped modes (rfe/clamped_modes.h, docs/rfe-model.md sec. 12) against dense solves
// computed here from RfeModel::MassMatrix: the lowest modes by Lanczos, the Sturm count, every
// frequency by bisection, the highest frequency of a uniform chain against Eigen's generalized
// solver; and the two facts the count rests on (H(0)'s clamped block is M; the armature
// recursion with zero armature solves M x = y).
#include "rfe/clamped_modes.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rfe/planar_chain.h"
#include "rfe/rfe_model.h"
#include "tests/support/clamped_reference.h"

namespace rfekit::rfe {
namespace {

// Frequencies of the O(n) paths against the dense ones: both are exact to round-off (Lanczos
// residual 1e-13, whose frequency error is its square over the gap; bisection to a relative
// width 1e-12; the dense inverse form to ~1e-15 n), so 1e-10 leaves a margin of 100 over the
// bisection's width.
constexpr double kFrequencyTolerance = 1e-10;
// Mode shapes: a Ritz vector's error is its residual over the gap to the next mu, ~1e-13 /
// (1 - (omega_k / omega_{k+1})^2) for these well separated modes; 1e-9 on |v^T M v_dense| - 1.
constexpr double kShapeTolerance = 1e-9;

// The dense reference's own accuracy (tests/support/clamped_reference.h): the energy quotients
// of its shapes agree with the bisection to 4e-13 (measured, every mode at n = 60 and 200).
constexpr double kReferenceTolerance = 1e-11;

// The stepped boom of damping_model_test.cpp (docs/onshore-crane.md's boom with a second,
// lighter and softer section and a tip mass), so the sdes differ.
BeamSpec SteppedBoom(int elements) {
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

BeamSpec UniformBoom(int elements) {
  BeamSpec spec;
  spec.elements = elements;
  BeamSection s;
  s.length = 30.0;
  s.EI = 1.5e9;
  s.mass_per_length = 266.0;
  spec.sections = {s};
  return spec;
}

double Relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

using test::ClampedEnergyQuotient;
using DenseModes = test::DenseClampedModes;

DenseModes DenseClampedModes(const RfeModel& model) { return test::SolveDenseClampedModes(model); }

TEST(ClampedModes, MassMatrixIsTheClampedBlockOfH0AndTheArmatureRecursionInvertsIt) {
  const RfeModel model = RfeModel::Build(SteppedBoom(60));
  const int n = model.ElementCount();
  PlanarChainWorkspace ws(model);
  Eigen::MatrixXd h(n + 1, n + 1);
  ChainMassMatrix(model, ws, Eigen::VectorXd::Zero(n + 1), h);
  const Eigen::MatrixXd m = model.MassMatrix();
  // Two sums of the same products in different orders: round-off of the largest entry.
  EXPECT_LE((h.bottomRightCorner(n, n) - m).cwiseAbs().maxCoeff(), 1e-13 * m.cwiseAbs().maxCoeff());
  // Zero armature, joint 0 held, q = 0: y = M^-1 r. The residual M y - r against r, to the
  // round-off of M's condition (~1e8 here) times 1e-16.
  ChainArmatureFactor factor(model);
  ChainArmatureFactorize(model, Eigen::VectorXd::Zero(n + 1), Eigen::VectorXd::Zero(n + 1), true,
                         factor);
  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n + 1, -1.0, 2.0).array().sin();
  r[0] = 0.0;
  Eigen::VectorXd y(n + 1);
  ChainArmatureSolve(model, factor, r, y);
  EXPECT_EQ(y[0], 0.0);
  const Eigen::VectorXd x = m.llt().solve(r.tail(n));
  EXPECT_LE((y.tail(n) - x).norm(), 1e-7 * x.norm());
  // And its pivots are positive (M is positive definite): no mode above omega = infinity.
  for (int i = 1; i <= n; ++i) EXPECT_GT(factor.d_inv[static_cast<size_t>(i)], 0.0);
}

TEST(ClampedModes, LowestModesMatchTheDenseSolver) {
  constexpr int kModes = 4;
  for (const int n : {60, 200}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const RfeModel model = RfeModel::Build(SteppedBoom(n));
    const DenseModes dense = DenseClampedModes(model);
    const LowestClampedModesResult low = LowestClampedModes(model, kModes, true);
    ASSERT_TRUE(low.converged) << low.message;
    ASSERT_EQ(low.omega.size(), kModes);
    ASSERT_EQ(low.shapes.cols(), kModes);
    const Eigen::MatrixXd m = model.MassMatrix();
    for (int k = 0; k < kModes; ++k) {
      EXPECT_LT(Relative(low.omega[k], dense.omega[k]), kFrequencyTolerance) << "mode " << k + 1;
      const Eigen::VectorXd v = low.shapes.col(k);
      EXPECT_NEAR(v.dot(m * v), 1.0, kShapeTolerance) << "mode " << k + 1;
      EXPECT_NEAR(std::abs(v.dot(m * dense.shapes.col(k))), 1.0, kShapeTolerance)
          << "mode " << k + 1;
    }
    // Without vectors: the same frequencies, no shapes.
    const LowestClampedModesResult values = LowestClampedModes(model, kModes, false);
    EXPECT_EQ(values.shapes.size(), 0);
    EXPECT_LT(Relative(values.omega[0], dense.omega[0]), kFrequencyTolerance);
  }
}

TEST(ClampedModes, SturmCountIsTheNumberOfDenseFrequenciesAbove) {
  const RfeModel model = RfeModel::Build(SteppedBoom(60));
  const int n = model.ElementCount();
  const DenseModes dense = DenseClampedModes(model);
  ClampedSturmWorkspace ws(model);
  // Between neighbours (their geometric mean), below the lowest and above the highest.
  EXPECT_EQ(ClampedModesAbove(model, 0.5 * dense.omega[0], ws), n);
  EXPECT_EQ(ClampedModesAbove(model, 2.0 * dense.omega[n - 1], ws), 0);
  for (int k = 0; k + 1 < n; ++k) {
    const double between = std::sqrt(dense.omega[k] * dense.omega[k + 1]);
    EXPECT_EQ(ClampedModesAbove(model, between, ws), n - 1 - k) << "between modes " << k + 1;
  }
}

TEST(ClampedModes, BisectionGivesEveryFrequencyOfTheDenseSolver) {
  for (const int n : {60, 200}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const RfeModel model = RfeModel::Build(SteppedBoom(n));
    const DenseModes dense = DenseClampedModes(model);
    std::vector<int> ks;
    if (n == 60) {
      for (int k = 1; k <= n; ++k) ks.push_back(k);
    } else {
      ks = {1, 2, 3, 4, 100, 198, 199, 200};
    }
    for (const int k : ks) {
      const ClampedFrequencyBracket b = BisectClampedFrequency(model, k);
      const double w = dense.omega[k - 1];
      EXPECT_LT(Relative(b.Value(), w), kFrequencyTolerance) << "mode " << k;
      EXPECT_LE(b.upper - b.lower, kClampedBisectionTolerance * b.upper) << "mode " << k;
      // The bracket holds the reference to the reference's own accuracy.
      EXPECT_GE(b.upper, w * (1.0 - kReferenceTolerance)) << "mode " << k;
      EXPECT_LE(b.lower, w * (1.0 + kReferenceTolerance)) << "mode " << k;
      EXPECT_LE(b.counts, 100) << "mode " << k;
    }
  }
}

TEST(ClampedModes, HighestFrequencyOfAUniformChainMatchesTheDenseGeneralizedSolver) {
  // omega_n from K v = omega^2 M v directly (Eigen: Cholesky of M, then the standard problem), an
  // independent route from the inverse form, and the energy quotient of its eigenvector
  // (tests/support/clamped_reference.h). On this uniform boom mode n stands 22 % above mode n - 1
  // (modes n - 3..n - 1 lie within 5e-4 of each other at n = 300), and an isolated top eigenvalue
  // is accurate in this form: measured 2e-13 against the bisection, so 1e-10 applies to both.
  // (On the stepped boom with its tip mass mode n is itself in the cluster, 4e-5 from mode n - 1
  // at n = 1000, and the dense eigenvalues there are off by up to 3e-9 at n = 200: that case is
  // BisectionGivesEveryFrequencyOfTheDenseSolver's, against the quotients. The bisection does not
  // depend on the gaps.)
  for (const int n : {60, 300}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const RfeModel model = RfeModel::Build(UniformBoom(n));
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(model.StiffnessMatrix(),
                                                                        model.MassMatrix());
    const double w_n = std::sqrt(eig.eigenvalues()[n - 1]);
    const double w_n1 = std::sqrt(eig.eigenvalues()[n - 2]);
    const double w_q = std::sqrt(ClampedEnergyQuotient(model, eig.eigenvectors().col(n - 1)));
    const ClampedFrequencyBracket b = BisectClampedFrequency(model, n);
    std::ostringstream errors;
    errors << std::scientific << (b.upper - w_n) / w_n << " " << (b.upper - w_q) / w_q;
    RecordProperty("generalized_and_quotient_error_n" + std::to_string(n), errors.str());
    EXPECT_LT(Relative(b.upper, w_n), kFrequencyTolerance);
    EXPECT_LT(Relative(b.upper, w_q), kFrequencyTolerance);
    // A Rayleigh quotient never exceeds omega_n^2: the bracket's upper end is above it.
    EXPECT_GE(b.upper, w_q * (1.0 - 1e-14));
    EXPECT_GT(w_n - w_n1, 0.1 * w_n);  // isolated, as said above
  }
}

TEST(ClampedModes, RefusesModeIndicesOutsideTheChain) {
  const RfeModel model = RfeModel::Build(SteppedBoom(60));
  EXPECT_THAT([&] { LowestClampedModes(model, 0, false); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr("k must be in [1, n - 1 = 59]")));
  EXPECT_THAT([&] { LowestClampedModes(model, 60, false); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("got 60")));
  EXPECT_THAT([&] { BisectClampedFrequency(model, 61); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr("k must be in [1, n = 60], got 61")));
}

}  // namespace
}  // namespace rfekit::rfe
