#pragma once
// Newton's method with a forward-difference Jacobian, for the small static problems of a crane's
// initial state (a boom's deflection under its weight and rope forces). Header-only template.

#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/LU>

namespace rfekit::crane {

// Solves residual(z) = 0 from *z. `scale` is the typical size of each unknown (the difference
// step and the convergence test). Returns the iterations used and the final max |residual|;
// throws std::runtime_error when it does not converge in 50 iterations.
template <class Residual>
int SolveNewton(Residual&& residual, const Eigen::VectorXd& scale, Eigen::VectorXd* z,
                double* final_residual) {
  constexpr int kMaxIterations = 50;
  // The unknowns are converged when the Newton step is below 1e-12 of their scale (the static
  // problems are nearly linear: 2-4 iterations).
  constexpr double kStepTolerance = 1e-12;
  constexpr double kFdStep = 1e-7;  // relative to scale; the residuals are smooth and ~linear
  const int n = static_cast<int>(z->size());
  Eigen::VectorXd r(n), r_h(n), z_h(n);
  Eigen::MatrixXd J(n, n);
  for (int it = 1; it <= kMaxIterations; ++it) {
    residual(*z, &r);
    for (int j = 0; j < n; ++j) {
      z_h = *z;
      z_h[j] += kFdStep * scale[j];
      residual(z_h, &r_h);
      J.col(j) = (r_h - r) / (kFdStep * scale[j]);
    }
    const Eigen::VectorXd step = J.partialPivLu().solve(-r);
    *z += step;
    if (!step.allFinite()) break;
    if ((step.array() / scale.array()).abs().maxCoeff() < kStepTolerance) {
      residual(*z, &r);
      *final_residual = r.lpNorm<Eigen::Infinity>();
      return it;
    }
  }
  throw std::runtime_error("Newton's method did not converge");
}

}  // namespace rfekit::crane
