// crane::GridSinCos (crane/grid_sincos.h): sin and cos from the nearest 1/256-rad grid angle by the
// addition theorem, against libm's std::sin / std::cos, and independent of the order of the calls.
#include "crane/grid_sincos.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rfekit::crane {
namespace {

// std::sin / std::cos are within one unit in the last place; the grid's sums add a few roundings
// of terms at most |a| <= 1 (the Taylor truncation is below 1e-22): 4 ulp of 1.
constexpr double kUlpTolerance = 4.0 * 2.220446049250313e-16;

TEST(GridSinCos, AgreesWithLibmToAFewUlp) {
  GridSinCos grid;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    // Runs of nearby angles (as in a right-hand side) and jumps between them.
    const double a = (i % 50 == 0) ? angle(random) : angle(random) * 1e-3 + 1.0;
    double s = 0.0, c = 0.0;
    grid.Evaluate(a, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
  }
  EXPECT_LE(worst, kUlpTolerance);
  // On the grid points themselves and half-way between them (the largest remainder, 1/512).
  for (int k = -3000; k <= 3000; ++k) {
    for (const double a : {k / 256.0, (k + 0.5) / 256.0, k / 256.0 + 1e-13}) {
      double s = 0.0, c = 0.0;
      grid.Evaluate(a, &s, &c);
      EXPECT_NEAR(s, std::sin(a), kUlpTolerance) << a;
      EXPECT_NEAR(c, std::cos(a), kUlpTolerance) << a;
    }
  }
}

// Beyond the grid's range (|a| >= 2^40 rad), and for infinities and NaN, libm's own values.
TEST(GridSinCos, HugeAndNonFiniteAnglesAreLibmsValues) {
  GridSinCos grid;
  for (const double a : {1099511627776.0, -3e15, 1e300, 1.5e12 + 0.25}) {
    double s = 0.0, c = 0.0;
    grid.Evaluate(a, &s, &c);
    EXPECT_EQ(s, std::sin(a)) << a;
    EXPECT_EQ(c, std::cos(a)) << a;
  }
  // Just below the range the grid still agrees to a few ulp (k < 2^48: its rounding is exact).
  const double a = 1099511627775.75;
  double s = 0.0, c = 0.0;
  grid.Evaluate(a, &s, &c);
  EXPECT_NEAR(s, std::sin(a), kUlpTolerance);
  EXPECT_NEAR(c, std::cos(a), kUlpTolerance);
  for (const double bad : {std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    grid.Evaluate(bad, &s, &c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << bad;
  }
  grid.Evaluate(0.5, &s, &c);  // and back on the grid
  EXPECT_NEAR(s, std::sin(0.5), kUlpTolerance);
}

TEST(GridSinCos, VectorFormIsTheUnitVectorAndItsNormal) {
  GridSinCos grid;
  for (const double a : {0.0, 0.3, -2.0, 1.0471975511965976, 7.5}) {
    Eigen::Vector2d u, n;
    grid.Evaluate(a, &u, &n);
    double s = 0.0, c = 0.0;
    grid.Evaluate(a, &s, &c);
    EXPECT_EQ(u.x(), c) << a;  // the same arithmetic: bit for bit
    EXPECT_EQ(u.y(), s) << a;
    EXPECT_EQ(n.x(), -s) << a;
    EXPECT_EQ(n.y(), c) << a;
  }
}

// The value is a function of the angle alone: another order of the same calls (another thread's
// history, another optimiser candidate before it) gives the same bits.
TEST(GridSinCos, ResultDoesNotDependOnTheOrderOfTheCalls) {
  std::vector<double> angles;
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  for (int i = 0; i < 5000; ++i) angles.push_back(angle(random));
  GridSinCos forward, backward;
  std::vector<double> s1(angles.size()), c1(angles.size());
  for (size_t i = 0; i < angles.size(); ++i) forward.Evaluate(angles[i], &s1[i], &c1[i]);
  for (size_t i = angles.size(); i-- > 0;) {
    double s = 0.0, c = 0.0;
    backward.Evaluate(angles[i], &s, &c);
    EXPECT_EQ(s, s1[i]);
    EXPECT_EQ(c, c1[i]);
  }
}

}  // namespace
}  // namespace rfekit::crane
