#pragma once
// sin and cos of an angle that changes little from call to call (the boom's luffing angle, the
// deck's heave phase inside a right-hand side), without a libm call each time: the angle a is
// split into the nearest multiple a_k = k / 256 of 1/256 rad and a remainder delta = a - a_k,
// |delta| <= 1/512 (exact: a_k is a binary fraction next to a), and
//   sin a = sin a_k + (cos a_k delta + (sin a_k (cos delta - 1) + cos a_k (sin delta - delta))),
//   cos a = cos a_k + (-sin a_k delta + (cos a_k (cos delta - 1) - sin a_k (sin delta - delta))),
// with sin a_k, cos a_k from std::sin / std::cos, kept while k stays the same, and
// sin delta - delta = -delta^3/6 (1 - delta^2/20), cos delta - 1 = -delta^2/2 (1 - delta^2/12)
// (truncation below delta^7/7! = 2e-23 and delta^6/6! = 8e-20: far below the rounding of the
// sums). The leading terms come first so that the result is ready a few operations after the
// angle. The result is a function of the angle alone — not of the order of the calls — and agrees
// with std::sin / std::cos to about one unit in the last place (tests/crane/grid_sincos_test.cpp).

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace rfekit::crane {

class GridSinCos {
 public:
  // u = (cos a, sin a) and, when `n` is not null, n = (-sin a, cos a) (u turned by +90 degrees),
  // for an `angle` a in rad. Computed as whole 2-vectors: the rotation of (cos a_k, sin a_k) by
  // delta, u = u_k + (n_k delta + (u_k (cos delta - 1) + n_k (sin delta - delta))), which is the
  // formula above component by component. Angles of 2^40 rad (1.1e12) and more, infinities and
  // NaN go to std::cos / std::sin (the grid's rounding below is exact for |a| 256 < 2^51 only).
  [[gnu::always_inline]] void Evaluate(double angle, Eigen::Vector2d* u, Eigen::Vector2d* n) {
    if (!(std::abs(angle) < kLargestAngle)) [[unlikely]] {
      const double c = std::cos(angle), s = std::sin(angle);
      *u = Eigen::Vector2d(c, s);
      if (n != nullptr) *n = Eigen::Vector2d(-s, c);
      return;
    }
    // Round to the nearest integer by adding and subtracting 1.5 * 2^52 (exact for |x| < 2^51;
    // no libm call, no SSE4.1 rounding instruction needed).
    const double k = (angle * kSteps + kRound) - kRound;
    if (!(k == k_)) {
      k_ = k;
      a_k_ = k * (1.0 / kSteps);
      const double c = std::cos(a_k_), s = std::sin(a_k_);
      u_k_ = Eigen::Vector2d(c, s);
      n_k_ = Eigen::Vector2d(-s, c);
      m_k_ = Eigen::Vector2d(-c, -s);
    }
    // a_k_ (not k) on the path to the result: while k stays the same, delta needs the angle only.
    const double delta = angle - a_k_;
    const double d2 = delta * delta;
    const double sin_d_m_d = -(d2 * delta) * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0));
    const double cos_d_m1 = -0.5 * d2 * (1.0 - d2 * (1.0 / 12.0));
    // One operation per statement: Eigen then inlines each (a nested expression was compiled
    // into an out-of-line assignment loop).
    Eigen::Vector2d small = u_k_ * cos_d_m1;
    small += n_k_ * sin_d_m_d;
    Eigen::Vector2d first = n_k_ * delta;
    first += small;
    *u = u_k_ + first;
    if (n != nullptr) {
      Eigen::Vector2d small_n = n_k_ * cos_d_m1;
      small_n += m_k_ * sin_d_m_d;
      Eigen::Vector2d first_n = m_k_ * delta;
      first_n += small_n;
      *n = n_k_ + first_n;
    }
  }
  // sin and cos of `angle` as scalars.
  [[gnu::always_inline]] void Evaluate(double angle, double* sin_out, double* cos_out) {
    Eigen::Vector2d u;
    Evaluate(angle, &u, nullptr);
    *cos_out = u.x();
    *sin_out = u.y();
  }

 private:
  static constexpr double kSteps = 256.0;                   // grid points per rad
  static constexpr double kLargestAngle = 1099511627776.0;  // rad, 2^40: the grid's range
  static constexpr double kRound = 6755399441055744.0;      // 1.5 * 2^52
  double k_ = std::numeric_limits<double>::quiet_NaN();     // grid index (NaN: none yet)
  double a_k_ = 0.0;                                        // rad, k / 256
  // (cos a_k, sin a_k), (-sin a_k, cos a_k), -(cos a_k, sin a_k)
  Eigen::Vector2d u_k_{1.0, 0.0}, n_k_{0.0, 1.0}, m_k_{-1.0, 0.0};
};

}  // namespace rfekit::crane
