#include "optim/cubic_spline.h"

namespace rfekit::optim {

void CubicSplineSecondDerivatives(const Eigen::Ref<const Eigen::VectorXd>& times,
                                  const Eigen::Ref<const Eigen::VectorXd>& values, EndCondition start,
                                  EndCondition end, Eigen::Ref<Eigen::VectorXd> scratch,
                                  Eigen::Ref<Eigen::VectorXd> second_derivatives) {
  const Eigen::Index p = times.size() - 1;
  auto& s = second_derivatives;  // right-hand side first, then overwritten by the solution
  auto& c_prime = scratch;       // Thomas: modified super-diagonal c'_i
  // Row i: lower a_i s_{i-1} + diag b_i s_i + upper c_i s_{i+1} = d_i.
  auto h = [&](Eigen::Index i) { return times[i] - times[i - 1]; };
  auto slope = [&](Eigen::Index i) { return (values[i] - values[i - 1]) / h(i); };
  // Forward sweep.
  double b0 = 1.0;
  double c0 = 0.0;
  double d0 = 0.0;
  if (start == EndCondition::kClamped) {
    b0 = 2.0 * h(1);
    c0 = h(1);
    d0 = 6.0 * slope(1);
  }
  c_prime[0] = c0 / b0;
  s[0] = d0 / b0;
  for (Eigen::Index i = 1; i < p; ++i) {
    const double a = h(i);
    const double b = 2.0 * (h(i) + h(i + 1));
    const double c = h(i + 1);
    const double d = 6.0 * (slope(i + 1) - slope(i));
    const double m = b - a * c_prime[i - 1];
    c_prime[i] = c / m;
    s[i] = (d - a * s[i - 1]) / m;
  }
  double ap = 0.0;
  double bp = 1.0;
  double dp = 0.0;
  if (end == EndCondition::kClamped) {
    ap = h(p);
    bp = 2.0 * h(p);
    dp = -6.0 * slope(p);
  }
  s[p] = (dp - ap * s[p - 1]) / (bp - ap * c_prime[p - 1]);
  // Back substitution.
  for (Eigen::Index i = p - 1; i >= 0; --i) s[i] -= c_prime[i] * s[i + 1];
}

}  // namespace rfekit::optim
