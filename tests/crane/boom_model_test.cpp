// crane::BoomModel::Build's highest clamped frequency of the full form (crane/boom.h), which
// sets the RK4 step limit: above rfe::kClampedDenseThreshold sdes the upper end of the O(n)
// Sturm bisection (rfe/clamped_modes.h), against Eigen's dense generalized solver of
// K v = omega^2 M v and the energy quotient of its eigenvector computed here; at and below the
// threshold the dense value itself.
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "crane/boom.h"
#include "crane/onshore/onshore_params.h"
#include "rfe/clamped_modes.h"
#include "tests/support/clamped_reference.h"

namespace rfekit::crane {
namespace {

// The energy quotient of the dense top eigenvector is exact to second order in the vector's
// error (tests/support/clamped_reference.h: 4e-13 from the bisection, measured), the bisection's
// bracket 1e-12 wide: 1e-10 leaves a margin of 100.
constexpr double kFrequencyTolerance = 1e-10;
// The dense eigenvalue itself carries the rounding of M's entries where the top modes cluster
// (tests/support/clamped_reference.h: up to 3e-9 relative at n = 200 on the stepped boom with a
// tip mass, measured), so 3e-8.
constexpr double kDenseTolerance = 3e-8;

TEST(BoomModel, FullFormHighestFrequencyIsTheDenseOneAtEverySize) {
  const rfe::BeamSpec spec = onshore::OnshoreCraneParams{}.boom;  // the built-in boom
  for (const int n : {20, rfe::kClampedDenseThreshold, rfe::kClampedDenseThreshold + 1, 200}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const BoomModel model = BoomModel::Build(spec, BoomForm::kFull, 0, n);
    ASSERT_EQ(model.rfe.ElementCount(), n);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        model.rfe.StiffnessMatrix(), model.rfe.MassMatrix());
    const double dense = std::sqrt(eig.eigenvalues()[n - 1]);
    if (n <= rfe::kClampedDenseThreshold) {
      // The same computation as before the O(n) path existed.
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> values(
          model.rfe.StiffnessMatrix(), model.rfe.MassMatrix(), Eigen::EigenvaluesOnly);
      EXPECT_EQ(model.highest_frequency, std::sqrt(values.eigenvalues().maxCoeff()));
    } else {
      const double quotient =
          std::sqrt(test::ClampedEnergyQuotient(model.rfe, eig.eigenvectors().col(n - 1)));
      EXPECT_LT(std::abs(model.highest_frequency - quotient) / quotient, kFrequencyTolerance);
      EXPECT_LT(std::abs(model.highest_frequency - dense) / dense, kDenseTolerance);
      RecordProperty("dense_error_n" + std::to_string(n),
                     std::to_string(1e12 * (model.highest_frequency - dense) / dense) + "e-12");
      RecordProperty("top_gap_n" + std::to_string(n),
                     std::to_string(1.0 - std::sqrt(eig.eigenvalues()[n - 2]) / dense));
      // The bracket's upper end: never below a Rayleigh quotient (<= omega_n), so the RK4 step
      // it bounds stays inside the stability region.
      EXPECT_GE(model.highest_frequency, quotient * (1.0 - 1e-14));
    }
    EXPECT_EQ(model.highest_frequency_clamped, model.highest_frequency);
  }
}

}  // namespace
}  // namespace rfekit::crane
