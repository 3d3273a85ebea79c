// Drive parameterisations: piecewise linear (eq. 21) and cubic spline (eqs. 8-10, docs/rfe-model.md
// sec. 8), checked against closed-form polynomials that the spline conditions reproduce exactly.
#include "optim/drive_function.h"

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rfekit::optim {
namespace {

// A spline that must reproduce a cubic exactly does so up to round-off of O(10) operations on
// values of order 1..10.
constexpr double kExact = 1e-12;

Eigen::VectorXd NonUniformKnots(double t0, double t1, int p) {
  Eigen::VectorXd t(p + 1);
  for (int i = 0; i <= p; ++i) {
    const double u = static_cast<double>(i) / p;
    t[i] = t0 + (t1 - t0) * (u + 0.15 * std::sin(3.0 * u) * u * (1.0 - u));  // monotone, non-uniform
  }
  return t;
}

TEST(DriveFunction, ClampedSplineReproducesCubicWithZeroEndSlopes) {
  // f(t) = 4 (2 u^3 - 3 u^2) + 1.5, u = (t - 1)/T: f'(1) = f'(1 + T) = 0.
  const double T = 2.5;
  auto f = [&](double t) { const double u = (t - 1.0) / T; return 4.0 * (2 * u * u * u - 3 * u * u) + 1.5; };
  auto df = [&](double t) { const double u = (t - 1.0) / T; return 4.0 * (6 * u * u - 6 * u) / T; };
  auto F = [&](double t) { const double u = (t - 1.0) / T; return T * 4.0 * (0.5 * std::pow(u, 4) - std::pow(u, 3)) + 1.5 * (t - 1.0); };
  const Eigen::VectorXd t = NonUniformKnots(1.0, 1.0 + T, 7);
  Eigen::VectorXd m(t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) m[i] = f(t[i]);
  DriveFunction drive;
  drive.SetCubicSpline(t, m, EndCondition::kClamped, EndCondition::kClamped);
  for (int k = 0; k <= 200; ++k) {
    const double tk = 1.0 + T * k / 200.0;
    EXPECT_NEAR(drive.Value(tk), f(tk), kExact) << "t = " << tk;
    EXPECT_NEAR(drive.Derivative(tk), df(tk), kExact) << "t = " << tk;
    EXPECT_NEAR(drive.Integral(tk), F(tk), kExact) << "t = " << tk;
  }
}

TEST(DriveFunction, ClampedStartNaturalEndReproducesMatchingCubic) {
  // f = t^3 - 3 T t^2: f'(0) = 0 and f''(T) = 6T - 6T = 0.
  const double T = 1.7;
  auto f = [&](double t) { return t * t * t - 3.0 * T * t * t; };
  const Eigen::VectorXd t = NonUniformKnots(0.0, T, 5);
  Eigen::VectorXd m(t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) m[i] = f(t[i]);
  DriveFunction drive;
  drive.SetCubicSpline(t, m, EndCondition::kClamped, EndCondition::kNatural);
  for (int k = 0; k <= 100; ++k) EXPECT_NEAR(drive.Value(T * k / 100.0), f(T * k / 100.0), kExact);
  EXPECT_NEAR(drive.SecondDerivative(T), 0.0, kExact);
  EXPECT_NEAR(drive.Derivative(0.0), 0.0, kExact);
}

TEST(DriveFunction, NaturalSplineThroughCollinearPointsIsTheLine) {
  const Eigen::VectorXd t = NonUniformKnots(-1.0, 3.0, 9);
  const Eigen::VectorXd m = 2.0 - 0.75 * t.array();
  DriveFunction drive;
  drive.SetCubicSpline(t, m, EndCondition::kNatural, EndCondition::kNatural);
  for (int k = 0; k <= 100; ++k) {
    const double tk = -1.0 + 4.0 * k / 100.0;
    EXPECT_NEAR(drive.Value(tk), 2.0 - 0.75 * tk, kExact);
    EXPECT_NEAR(drive.Derivative(tk), -0.75, kExact);
    EXPECT_NEAR(drive.SecondDerivative(tk), 0.0, kExact);
  }
}

TEST(DriveFunction, CubicSplineIsTwiceContinuouslyDifferentiableAtKnots) {
  const Eigen::VectorXd t = NonUniformKnots(0.0, 2.0, 6);
  Eigen::VectorXd m(t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) m[i] = std::cos(3.0 * t[i]) + 0.2 * i;
  DriveFunction drive;
  drive.SetCubicSpline(t, m, EndCondition::kNatural, EndCondition::kClamped);
  for (Eigen::Index i = 1; i + 1 < t.size(); ++i) {
    int left = static_cast<int>(i) - 1;  // cursor on the piece to the left of knot i
    int right = static_cast<int>(i);
    EXPECT_NEAR(drive.Value(t[i]), m[i], kExact);
    // Left piece evaluated at its right end vs right piece at its left end (eq. 9).
    const double eps = 1e-7;  // one-sided evaluation this close to the knot: error O(eps) * M'' ~ 1e-6
    EXPECT_NEAR(drive.Derivative(t[i] - eps, &left), drive.Derivative(t[i] + eps, &right), 1e-5);
    EXPECT_NEAR(drive.SecondDerivative(t[i] - eps, &left), drive.SecondDerivative(t[i] + eps, &right), 1e-4);
  }
  EXPECT_NEAR(drive.SecondDerivative(0.0), 0.0, kExact);
  EXPECT_NEAR(drive.Derivative(2.0), 0.0, kExact);
}

TEST(DriveFunction, PiecewiseLinearInterpolatesAndIntegratesByTrapezoids) {
  Eigen::VectorXd t(4), m(4);
  t << 0.0, 0.5, 2.0, 2.25;
  m << 1.0, 3.0, -1.0, 0.0;
  DriveFunction drive;
  drive.SetPiecewiseLinear(t, m);
  EXPECT_DOUBLE_EQ(drive.Value(0.25), 2.0);
  EXPECT_DOUBLE_EQ(drive.Value(1.25), 1.0);
  EXPECT_DOUBLE_EQ(drive.Derivative(1.25), -4.0 / 1.5);
  const double trapezoids = 0.5 * (1 + 3) / 2 + 1.5 * (3 - 1) / 2 + 0.25 * (-1 + 0) / 2;
  EXPECT_NEAR(drive.Integral(2.25), trapezoids, kExact);
  // Held constant outside the knots.
  EXPECT_DOUBLE_EQ(drive.Value(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(drive.Value(5.0), 0.0);
  EXPECT_DOUBLE_EQ(drive.Derivative(5.0), 0.0);
  EXPECT_NEAR(drive.Integral(3.25), trapezoids, kExact);
}

TEST(DriveFunction, CursorEvaluationMatchesBinarySearchInBothDirections) {
  const Eigen::VectorXd t = NonUniformKnots(0.0, 10.0, 20);
  Eigen::VectorXd m(t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) m[i] = std::sin(t[i]);
  DriveFunction drive;
  drive.SetCubicSpline(t, m, EndCondition::kNatural, EndCondition::kNatural);
  int cursor = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double tk = -0.5 + 11.0 * k / 1000.0;
    double v = 0.0, d = 0.0;
    drive.Evaluate(tk, &v, &d, &cursor);
    EXPECT_EQ(v, drive.Value(tk));
    EXPECT_EQ(d, drive.Derivative(tk));
  }
  for (int k = 1000; k >= 0; --k) {
    const double tk = 11.0 * k / 1000.0 - 0.5;
    EXPECT_EQ(drive.Value(tk, &cursor), drive.Value(tk));
  }
}

TEST(DriveFunction, DoubleIntegralIsTheRepeatedIntegralInClosedForm) {
  // Clamped spline through f = 4 (2 u^3 - 3 u^2) + 1.5, u = (t - 1)/T, reproduces f (as above), so
  // its repeated integral from t = 1 is G = T^2 4 (u^5/10 - u^4/4) + 0.75 (t - 1)^2.
  const double T = 2.5;
  auto f = [&](double t) { const double u = (t - 1.0) / T; return 4.0 * (2 * u * u * u - 3 * u * u) + 1.5; };
  auto G = [&](double t) {
    const double u = (t - 1.0) / T;
    return T * T * 4.0 * (std::pow(u, 5) / 10.0 - std::pow(u, 4) / 4.0) + 0.75 * (t - 1.0) * (t - 1.0);
  };
  const Eigen::VectorXd t = NonUniformKnots(1.0, 1.0 + T, 7);
  Eigen::VectorXd m(t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) m[i] = f(t[i]);
  DriveFunction drive;
  drive.SetCubicSpline(t, m, EndCondition::kClamped, EndCondition::kClamped);
  int cursor = 0;
  for (int k = 0; k <= 200; ++k) {
    const double tk = 1.0 + T * k / 200.0;
    EXPECT_NEAR(drive.DoubleIntegral(tk), G(tk), kExact) << "t = " << tk;
    EXPECT_NEAR(drive.DoubleIntegral(tk, &cursor), G(tk), kExact) << "t = " << tk;
  }
  // Outside the knots f is held at its end values: G continues as a parabola on each side.
  const double f_end = f(1.0 + T);
  const double F_end = -0.5 * T;  // T 4 (1/2 - 1) + 1.5 T
  EXPECT_NEAR(drive.DoubleIntegral(1.0 + T + 0.5), G(1.0 + T) + 0.5 * F_end + 0.125 * f_end, kExact);
  EXPECT_NEAR(drive.DoubleIntegral(0.5), 0.125 * f(1.0), kExact);
}

TEST(DriveFunction, DoubleIntegralOfPiecewiseLinearSumsExactPieces) {
  // M = 2 on [0, 1] rising to 4 at t = 2: G(1) = 1, G(2) = G(1) + F(1) * 1 + 2/2 + 2/6 = 1 + 2 + 1 + 1/3.
  Eigen::VectorXd t(3), m(3);
  t << 0.0, 1.0, 2.0;
  m << 2.0, 2.0, 4.0;
  DriveFunction drive;
  drive.SetPiecewiseLinear(t, m);
  EXPECT_NEAR(drive.DoubleIntegral(1.0), 1.0, kExact);
  EXPECT_NEAR(drive.DoubleIntegral(2.0), 4.0 + 1.0 / 3.0, kExact);
  EXPECT_NEAR(drive.DoubleIntegral(1.5), 1.0 + 2.0 * 0.5 + 0.25 + std::pow(0.5, 3) * 2.0 / 6.0, kExact);
}

TEST(DriveFunction, RejectsBadKnots) {
  DriveFunction drive;
  Eigen::VectorXd t(3), m(3);
  t << 0.0, 1.0, 1.0;
  m << 0.0, 1.0, 2.0;
  EXPECT_THAT([&] { drive.SetPiecewiseLinear(t, m); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("increase strictly")));
  EXPECT_THAT([&] { drive.SetCubicSpline(t.head(1), m.head(1), EndCondition::kNatural, EndCondition::kNatural); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("at least 2 knots")));
}

}  // namespace
}  // namespace rfekit::optim
