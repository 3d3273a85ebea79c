// Three-phase drive structure (paper section 4, Fig. 3; docs/rfe-model.md sec. 8) and the exact
// elimination of the drum-stop equality (eq. 19) through the integral-coefficient vector.
#include "optim/three_phase_layout.h"

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "optim/linear_elimination.h"

namespace rfekit::optim {
namespace {

constexpr double kRoundOff = 1e-12;  // a few operations on values of order 1..10

ThreePhaseLayout Layout(DriveInterpolation interpolation) {
  ThreePhaseLayout layout;
  layout.t_a = 0.5;
  layout.t_r = 2.0;
  layout.t_h = 4.5;
  layout.t_b = 6.0;
  layout.n1 = 3;
  layout.n2 = 4;
  layout.interpolation = interpolation;
  return layout;
}

Eigen::VectorXd SomeDecision(int n) {
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = std::sin(1.3 * i + 0.4) + 0.1 * i;
  return d;
}

// 3-point Gauss-Legendre on each knot interval: exact for the piecewise cubics (degree <= 5), and
// computed from Value() only, independently of the stored integrals.
double GaussIntegral(const DriveFunction& f, double t_end) {
  const double x[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double sum = 0.0;
  const auto& t = f.Times();
  for (std::size_t i = 0; i + 1 < t.size() && t[i] < t_end; ++i) {
    const double a = t[i];
    const double b = std::min(t[i + 1], t_end);
    for (int k = 0; k < 3; ++k) sum += 0.5 * (b - a) * w[k] * f.Value(0.5 * (a + b) + 0.5 * (b - a) * x[k]);
  }
  return sum;
}

TEST(ThreePhaseLayout, NodeTimesFollowThePhaseStructure) {
  const ThreePhaseLayout layout = Layout(DriveInterpolation::kPiecewiseLinear);
  const Eigen::VectorXd t = layout.NodeTimes();
  ASSERT_EQ(t.size(), 3 + 4 + 2);
  EXPECT_EQ(layout.DecisionSize(), 8);
  for (int i = 0; i <= 3; ++i) EXPECT_NEAR(t[i], 0.5 + i * 0.5, kRoundOff);
  EXPECT_EQ(t[4], 4.5);
  for (int j = 1; j <= 4; ++j) EXPECT_NEAR(t[4 + j], 4.5 + j * 0.375, kRoundOff);
  EXPECT_EQ(t[8], 6.0);
}

TEST(ThreePhaseLayout, DecisionRoundTripsThroughNodalValues) {
  const ThreePhaseLayout layout = Layout(DriveInterpolation::kPiecewiseLinear);
  const Eigen::VectorXd d = SomeDecision(layout.DecisionSize());
  const Eigen::VectorXd nodes = layout.DecisionToNodes(d);
  EXPECT_EQ(nodes[3], d[3]);
  EXPECT_EQ(nodes[4], d[3]);  // M(t_H) = M_{n1}
  EXPECT_EQ(nodes[5], d[4]);  // M_{n1+2} is decision entry n1+1
  EXPECT_EQ(layout.NodesToDecision(nodes), d);
  Eigen::VectorXd broken = nodes;
  broken[4] += 0.1;
  EXPECT_THAT([&] { layout.NodesToDecision(broken); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("steady phase must be constant")));
}

TEST(ThreePhaseLayout, SteadyPhaseIsConstantForBothInterpolations) {
  for (const auto interpolation : {DriveInterpolation::kPiecewiseLinear, DriveInterpolation::kCubicSpline}) {
    const ThreePhaseLayout layout = Layout(interpolation);
    const Eigen::VectorXd d = SomeDecision(layout.DecisionSize());
    const DriveFunction f = layout.Build(d);
    const Eigen::VectorXd t = layout.NodeTimes();
    for (Eigen::Index i = 0; i < t.size(); ++i) EXPECT_NEAR(f.Value(t[i]), layout.DecisionToNodes(d)[i], kRoundOff);
    for (int k = 0; k <= 20; ++k) {
      const double tk = 2.0 + 2.5 * k / 20.0;
      EXPECT_NEAR(f.Value(tk), d[3], kRoundOff);
      // At t_R and t_H a piecewise-linear M has a kink; Derivative() takes the right-hand slope.
      if (interpolation == DriveInterpolation::kCubicSpline || k < 20) {
        EXPECT_NEAR(f.Derivative(tk), 0.0, kRoundOff);
      }
    }
  }
}

TEST(ThreePhaseLayout, CubicSplineJoinsTheSteadyPhaseWithZeroSlope) {
  ThreePhaseLayout layout = Layout(DriveInterpolation::kCubicSpline);
  layout.start_condition = EndCondition::kClamped;
  const DriveFunction f = layout.Build(SomeDecision(layout.DecisionSize()));
  const double eps = 1e-8;  // one-sided: slope error O(eps * M'') << tolerance
  EXPECT_NEAR(f.Derivative(layout.t_r - eps), 0.0, 1e-6);
  EXPECT_NEAR(f.Derivative(layout.t_h + eps), 0.0, 1e-6);
  EXPECT_NEAR(f.Derivative(layout.t_a), 0.0, kRoundOff);
  EXPECT_NEAR(f.SecondDerivative(layout.t_b), 0.0, kRoundOff);  // natural end by default
}

TEST(ThreePhaseLayout, IntegralCoefficientsMatchQuadrature) {
  for (const auto interpolation : {DriveInterpolation::kPiecewiseLinear, DriveInterpolation::kCubicSpline}) {
    const ThreePhaseLayout layout = Layout(interpolation);
    const Eigen::VectorXd d = SomeDecision(layout.DecisionSize());
    const DriveFunction f = layout.Build(d);
    EXPECT_NEAR(layout.IntegralCoefficients().dot(d), GaussIntegral(f, layout.t_b), kRoundOff);
    EXPECT_NEAR(layout.IntegralCoefficients(3.1).dot(d), GaussIntegral(f, 3.1), kRoundOff);
    EXPECT_NEAR(f.Integral(5.2), GaussIntegral(f, 5.2), kRoundOff);
  }
}

TEST(ThreePhaseLayout, PiecewiseLinearIntegralCoefficientsAreTrapezoidWeights) {
  const ThreePhaseLayout layout = Layout(DriveInterpolation::kPiecewiseLinear);
  const double h1 = 0.5, h2 = 0.375, steady = 2.5;
  Eigen::VectorXd expected(8);
  expected << h1 / 2, h1, h1, h1 / 2 + steady + h2 / 2, h2, h2, h2, h2 / 2;
  EXPECT_TRUE(layout.IntegralCoefficients().isApprox(expected, kRoundOff));
}

TEST(ThreePhaseLayout, RejectsUnorderedTimes) {
  ThreePhaseLayout layout = Layout(DriveInterpolation::kPiecewiseLinear);
  layout.t_h = 1.0;
  std::string error;
  EXPECT_FALSE(layout.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("t_a < t_r < t_h < t_b"));
  layout = Layout(DriveInterpolation::kPiecewiseLinear);
  layout.n2 = 0;
  EXPECT_THAT([&] { layout.Validate(); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("n2 = 0")));
}

TEST(LinearElimination, SolvedEntrySatisfiesTheDrumStopEquality) {
  // alpha'' piecewise linear, alpha'(t_A) = 0.3 rad/s: alpha'(t_B) = 0.3 + c . x = 0.
  const ThreePhaseLayout layout = Layout(DriveInterpolation::kPiecewiseLinear);
  const LinearElimination elimination(layout.IntegralCoefficients(), -0.3, layout.DecisionSize() - 1);
  EXPECT_EQ(elimination.ReducedSize(), 7);
  const Eigen::VectorXd reduced = SomeDecision(7);
  const Eigen::VectorXd full = elimination.Expand(reduced);
  const DriveFunction f = layout.Build(full);
  EXPECT_NEAR(0.3 + GaussIntegral(f, layout.t_b), 0.0, kRoundOff);
  EXPECT_EQ(elimination.Reduce(full), reduced);
  EXPECT_NEAR(SolveEliminatedEntry(elimination.coefficients(), -0.3, full, 2), full[2], kRoundOff);
}

TEST(LinearElimination, RejectsAZeroCoefficient) {
  Eigen::VectorXd c(3);
  c << 1.0, 0.0, 2.0;
  EXPECT_THAT([&] { LinearElimination(c, 1.0, 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("cannot be solved for")));
  EXPECT_THAT([&] { LinearElimination(c, 1.0, 3); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("outside 0..2")));
}

}  // namespace
}  // namespace rfekit::optim
