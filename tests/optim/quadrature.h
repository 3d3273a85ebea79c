#pragma once
// Reference quadrature for the drive tests: composite Simpson rules that see a DriveFunction only
// through Value(), independently of its stored piece integrals.

#include <algorithm>
#include <vector>

#include "optim/drive_function.h"

namespace rfekit::optim::testing {

// integral_a^b g by the composite Simpson rule with `panels` panels on each knot interval of f that
// meets [a, b] (and on the parts of [a, b] outside the knots), so that no panel straddles a knot:
// exact up to round-off for an integrand that is a cubic on each piece.
template <class Integrand>
double PiecewiseSimpson(const DriveFunction& f, double a, double b, int panels, Integrand g) {
  std::vector<double> breaks{a};
  for (const double t : f.Times()) {
    if (t > a && t < b) breaks.push_back(t);
  }
  breaks.push_back(b);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = breaks[k];
    const double h = (breaks[k + 1] - lo) / panels;
    for (int j = 0; j < panels; ++j) {
      const double x0 = lo + j * h;
      sum += h / 6.0 * (g(x0) + 4.0 * g(x0 + 0.5 * h) + g(x0 + h));
    }
  }
  return sum;
}

// integral_{t0}^{t_end} f dt (exact for the piecewise cubics up to round-off).
inline double SimpsonIntegral(const DriveFunction& f, double t0, double t_end) {
  return PiecewiseSimpson(f, t0, t_end, 8, [&](double t) { return f.Value(t); });
}

// integral_{t0}^{t_end} integral_{t0}^{s} f dtau ds = integral_{t0}^{t_end} (t_end - tau) f(tau)
// dtau (Cauchy's formula for repeated integration). The integrand is a quartic on each piece, so
// the Simpson error is (b - a) H^4 max|4 f'''| / 2880 with H the panel width: 400 panels per
// interval.
inline double SimpsonDoubleIntegral(const DriveFunction& f, double t0, double t_end) {
  return PiecewiseSimpson(f, t0, t_end, 400, [&](double t) { return (t_end - t) * f.Value(t); });
}

}  // namespace rfekit::optim::testing
