#include "tools/study/euler_bernoulli.h"

#include <cmath>
#include <numbers>

namespace rfekit::study {

std::vector<double> CantileverRoots(int k) {
  // f(x) = cos x + 1 / cosh x has the same roots as 1 + cos x cosh x and stays bounded; root k
  // lies in ((k - 1/2) pi - pi/2, (k - 1/2) pi + pi/2) close to (2k - 1) pi / 2.
  auto f = [](double x) { return std::cos(x) + 1.0 / std::cosh(x); };
  std::vector<double> roots;
  for (int i = 1; i <= k; ++i) {
    double lo = (i - 1) * std::numbers::pi;
    double hi = i * std::numbers::pi;
    if (i == 1) lo = 1.0;  // f(0) = 2 > 0, the first root is near 1.875
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((f(lo) > 0.0) == (f(mid) > 0.0)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    roots.push_back(0.5 * (lo + hi));
  }
  return roots;
}

std::vector<double> CantileverFrequencies(int k, double length, double EI,
                                          double mass_per_length) {
  std::vector<double> omega;
  const double scale = std::sqrt(EI / (mass_per_length * std::pow(length, 4)));
  for (double x : CantileverRoots(k)) omega.push_back(x * x * scale);
  return omega;
}

}  // namespace rfekit::study
