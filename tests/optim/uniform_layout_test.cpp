// UniformLayout: p equal intervals, every nodal value a decision; piecewise linear (eq. 21) or one
// cubic spline through all nodes (eqs. 8-10) with the chosen end conditions. References: the node
// formula, linear interpolation by hand, a cubic with zero end slopes (which the clamped spline
// reproduces exactly) and the end and C2 conditions of the spline.
#include "optim/uniform_layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace rfekit::optim {
namespace {

// A few operations on values of order 1..10.
constexpr double kRoundOff = 1e-12;
// Derivatives of the spline pieces divide by h ~ 0.5 once or twice more than values.
constexpr double kDerivativeRoundOff = 1e-11;
// One-sided derivatives at eps = 1e-7 from a knot differ from the knot value by O(eps M'') (resp.
// O(eps M''')); M'' and M''' stay below 1e2 resp. 1e3 for these decisions.
constexpr double kEps = 1e-7;
constexpr double kValueJump = 1e-5;  // O(eps M'), M' < 1e2
constexpr double kSlopeJump = 1e-4;
constexpr double kCurvatureJump = 1e-3;

UniformLayout Layout(DriveInterpolation interpolation) {
  UniformLayout l;
  l.t_start = -0.5;
  l.t_end = 2.3;
  l.intervals = 6;
  l.interpolation = interpolation;
  return l;
}

Eigen::VectorXd RandomDecision(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = u(rng);
  return d;
}

TEST(UniformLayout, NodesAreEquallySpacedAndTheLastIsExactlyTheEnd) {
  const UniformLayout l = Layout(DriveInterpolation::kPiecewiseLinear);
  EXPECT_EQ(l.DecisionSize(), 7);
  EXPECT_EQ(l.NodeCount(), 7);
  EXPECT_EQ(l.StartTime(), -0.5);
  EXPECT_EQ(l.EndTime(), 2.3);
  const Eigen::VectorXd t = l.NodeTimes();
  ASSERT_EQ(t.size(), 7);
  const double h = 2.8 / 6.0;
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(t[i], -0.5 + i * h, kRoundOff) << "node " << i;
  EXPECT_EQ(t[0], -0.5);
  EXPECT_EQ(t[6], 2.3);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(l.NodeOfDecision(i), i);
  EXPECT_THAT([&] { l.NodeOfDecision(7); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                ::testing::HasSubstr("outside 0..6")));
}

TEST(UniformLayout, PiecewiseLinearIsExactAtNodesAndMidpoints) {
  const UniformLayout l = Layout(DriveInterpolation::kPiecewiseLinear);
  const Eigen::VectorXd d = RandomDecision(l.DecisionSize(), 1);
  const DriveFunction f = l.Build(d);
  const Eigen::VectorXd t = l.NodeTimes();
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(f.Value(t[i]), d[i]) << "node " << i;  // the stored values themselves
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(f.Value(0.5 * (t[i] + t[i + 1])), 0.5 * (d[i] + d[i + 1]), kRoundOff)
        << "interval " << i;
    EXPECT_NEAR(f.Derivative(0.5 * (t[i] + t[i + 1])), (d[i + 1] - d[i]) / (t[i + 1] - t[i]),
                kDerivativeRoundOff);
  }
  EXPECT_EQ(l.NodesToDecision(l.DecisionToNodes(d)), d);
}

TEST(UniformLayout, ClampedSplineReproducesACubicWithZeroEndSlopes) {
  // f = 3 (2 u^3 - 3 u^2) - 1, u = (t - t_start)/(t_end - t_start): f' = 0 at both ends.
  UniformLayout l = Layout(DriveInterpolation::kCubicSpline);
  l.start_condition = EndCondition::kClamped;
  l.end_condition = EndCondition::kClamped;
  const double span = l.t_end - l.t_start;
  auto f = [&](double t) {
    const double u = (t - l.t_start) / span;
    return 3.0 * (2 * u * u * u - 3 * u * u) - 1.0;
  };
  const Eigen::VectorXd t = l.NodeTimes();
  Eigen::VectorXd d(t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) d[i] = f(t[i]);
  const DriveFunction drive = l.Build(d);
  for (int k = 0; k <= 100; ++k) {
    const double tk = l.t_start + span * k / 100.0;
    EXPECT_NEAR(drive.Value(tk), f(tk), kRoundOff) << "t = " << tk;
  }
}

TEST(UniformLayout, SplineMeetsItsEndConditionsAndIsC2AtInnerNodes) {
  for (const auto& [start, end] : {std::pair{EndCondition::kNatural, EndCondition::kNatural},
                                   std::pair{EndCondition::kClamped, EndCondition::kNatural},
                                   std::pair{EndCondition::kNatural, EndCondition::kClamped}}) {
    UniformLayout l = Layout(DriveInterpolation::kCubicSpline);
    l.start_condition = start;
    l.end_condition = end;
    const Eigen::VectorXd d = RandomDecision(l.DecisionSize(), 7);
    const DriveFunction f = l.Build(d);
    // Natural: M'' = 0, clamped: M' = 0 at that end.
    const double at_start =
        start == EndCondition::kNatural ? f.SecondDerivative(l.t_start) : f.Derivative(l.t_start);
    const double at_end =
        end == EndCondition::kNatural ? f.SecondDerivative(l.t_end) : f.Derivative(l.t_end);
    EXPECT_NEAR(at_start, 0.0, kDerivativeRoundOff);
    EXPECT_NEAR(at_end, 0.0, kDerivativeRoundOff);
    const Eigen::VectorXd t = l.NodeTimes();
    for (Eigen::Index i = 1; i + 1 < t.size(); ++i) {
      EXPECT_NEAR(f.Value(t[i]), d[i], kRoundOff);
      EXPECT_NEAR(f.Value(t[i] - kEps), f.Value(t[i] + kEps), kValueJump) << "node " << i;
      EXPECT_NEAR(f.Derivative(t[i] - kEps), f.Derivative(t[i] + kEps), kSlopeJump) << "node " << i;
      EXPECT_NEAR(f.SecondDerivative(t[i] - kEps), f.SecondDerivative(t[i] + kEps), kCurvatureJump)
          << "node " << i;
    }
  }
}

TEST(UniformLayout, OneIntervalWorksForBothInterpolations) {
  UniformLayout l = Layout(DriveInterpolation::kCubicSpline);
  l.intervals = 1;
  l.start_condition = EndCondition::kClamped;
  l.end_condition = EndCondition::kClamped;
  const DriveFunction f = l.Build(Eigen::Vector2d(1.0, 3.0));  // smoothstep 1 -> 3
  EXPECT_NEAR(f.Value(0.5 * (l.t_start + l.t_end)), 2.0, kRoundOff);
  EXPECT_NEAR(f.Derivative(l.t_start), 0.0, kRoundOff);
  l.interpolation = DriveInterpolation::kPiecewiseLinear;
  EXPECT_NEAR(l.IntegralCoefficients(l.t_end).sum(), l.t_end - l.t_start, kRoundOff);
}

TEST(UniformLayout, RejectsBadLayoutsAndDecisions) {
  UniformLayout l = Layout(DriveInterpolation::kPiecewiseLinear);
  std::string error;
  EXPECT_TRUE(l.IsValid(&error));
  l.t_end = l.t_start;
  EXPECT_FALSE(l.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("need t_start < t_end"));
  l = Layout(DriveInterpolation::kPiecewiseLinear);
  l.intervals = 0;
  EXPECT_THAT([&] { l.Validate(); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                         ::testing::HasSubstr("intervals = 0, must be >= 1")));
  l = Layout(DriveInterpolation::kPiecewiseLinear);
  l.t_start = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(l.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("times must be finite"));
  l = Layout(DriveInterpolation::kPiecewiseLinear);
  EXPECT_THAT([&] { l.Build(Eigen::VectorXd::Zero(3)); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("expected intervals + 1 = 7")));
  EXPECT_THAT(
      [&] { l.NodesToDecision(Eigen::VectorXd::Zero(8)); },
      ::testing::ThrowsMessage<std::logic_error>(::testing::HasSubstr("8 nodal values")));
}

}  // namespace
}  // namespace rfekit::optim
