#pragma once
// Cubic-spline knot second derivatives by the Thomas algorithm (paper eqs. 8-10;
// docs/rfe-model.md sec. 8).

#include <Eigen/Dense>

namespace rfekit::optim {

// End condition of a cubic spline at one end (paper eq. 10, primes restored: docs/rfe-model.md).
enum class EndCondition {
  kClamped,  // zero slope: M'(t_end) = 0
  kNatural,  // zero curvature: M''(t_end) = 0
};

// Knot second derivatives s_i = M''(t_i), i = 0..p, of the cubic spline through (t_i, M_i).
//
// Equations (docs/rfe-model.md sec. 8, checked against the C2 conditions of eq. 9):
//   interior i = 1..p-1: h_i s_{i-1} + 2(h_i + h_{i+1}) s_i + h_{i+1} s_{i+1}
//                        = 6 [(M_{i+1} - M_i)/h_{i+1} - (M_i - M_{i-1})/h_i]
//   natural start: s_0 = 0;       clamped start (M'(t_0) = 0): 2 h_1 s_0 + h_1 s_1 = 6 (M_1 - M_0)/h_1
//   natural end:   s_p = 0;       clamped end   (M'(t_p) = 0): h_p s_{p-1} + 2 h_p s_p = -6 (M_p - M_{p-1})/h_p
// with h_i = t_i - t_{i-1} > 0. Solved by the Thomas algorithm in O(p); the system is strictly
// diagonally dominant, so no pivoting is needed.
//
// times, values: p+1 entries, p >= 1, times strictly increasing (not checked here; the callers do).
// scratch: at least p+1 entries (modified diagonal), caller-owned so that no allocation happens.
// second_derivatives: p+1 entries, output [unit of M / s^2].
void CubicSplineSecondDerivatives(const Eigen::Ref<const Eigen::VectorXd>& times,
                                  const Eigen::Ref<const Eigen::VectorXd>& values, EndCondition start,
                                  EndCondition end, Eigen::Ref<Eigen::VectorXd> scratch,
                                  Eigen::Ref<Eigen::VectorXd> second_derivatives);

}  // namespace rfekit::optim
