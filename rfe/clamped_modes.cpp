// The clamped chain's modes and frequencies in O(n) (rfe/clamped_modes.h, docs/rfe-model.md
// sec. 12): Lanczos for the lowest modes, bisection on the Sturm count for single frequencies.
#include "rfe/clamped_modes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Spectra/SymEigsSolver.h>

namespace rfekit::rfe {

ClampedInverseOperator::ClampedInverseOperator(const RfeModel& model,
                                               const Eigen::VectorXd& k_isqrt)
    : model_(model), k_isqrt_(k_isqrt), x_(k_isqrt.size()), y_(k_isqrt.size()) {}

void ClampedInverseOperator::perform_op(const double* x_in, double* y_out) const {
  const Eigen::Map<const Eigen::VectorXd> in(x_in, rows());
  Eigen::Map<Eigen::VectorXd> out(y_out, rows());
  x_ = in.cwiseProduct(k_isqrt_);
  model_.ApplyMass(x_, y_);
  out = y_.cwiseProduct(k_isqrt_);
}

Eigen::VectorXd InverseSqrtStiffness(const RfeModel& model) {
  const int n = model.ElementCount();
  Eigen::VectorXd k_isqrt(n);
  for (int j = 0; j < n; ++j) {
    k_isqrt[j] = 1.0 / std::sqrt(model.Sdes()[static_cast<size_t>(j)].stiffness);
  }
  return k_isqrt;
}

LowestClampedModesResult LowestClampedModes(const RfeModel& model, int k, bool vectors) {
  const int n = model.ElementCount();
  if (!(k >= 1 && k < n)) {
    throw std::invalid_argument("LowestClampedModes: k must be in [1, n - 1 = " +
                                std::to_string(n - 1) + "] (the dense solver above), got " +
                                std::to_string(k));
  }
  // modal::ModalOptions' defaults: the residual tolerance sits just above round-off, so the
  // frequencies (whose error is the residual squared over the gap) are exact to round-off.
  constexpr double kTolerance = 1e-13;  // relative residual of the Ritz pairs
  constexpr int kMaxRestarts = 1000;
  const int ncv = std::min(n, std::max(2 * k + 1, k + 20));
  const Eigen::VectorXd k_isqrt = InverseSqrtStiffness(model);
  ClampedInverseOperator op(model, k_isqrt);
  Spectra::SymEigsSolver<ClampedInverseOperator> eigs(op, k, ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, kMaxRestarts, kTolerance,
               Spectra::SortRule::LargestAlge);
  LowestClampedModesResult result;
  result.restarts = static_cast<int>(eigs.num_iterations());
  result.operator_products = static_cast<int>(eigs.num_operations());
  if (eigs.info() != Spectra::CompInfo::Successful) {
    result.message = "Lanczos (Spectra::SymEigsSolver) did not converge for the " +
                     std::to_string(k) + " lowest clamped modes in " +
                     std::to_string(result.restarts) + " restarts (n = " + std::to_string(n) +
                     ", ncv = " + std::to_string(ncv) + ")";
    return result;
  }
  // Descending mu = ascending omega; v = K^-1/2 u rescaled to v^T M v = 1 (computed, so that the
  // round-off of u does not leak into the normalisation).
  const Eigen::VectorXd mu = eigs.eigenvalues();
  result.omega = mu.cwiseSqrt().cwiseInverse();
  if (vectors) {
    const Eigen::MatrixXd u = eigs.eigenvectors();
    result.shapes.resize(n, k);
    Eigen::VectorXd v(n), mv(n);
    for (int j = 0; j < k; ++j) {
      v = u.col(j).cwiseProduct(k_isqrt);
      model.ApplyMass(v, mv);
      result.shapes.col(j) = v / std::sqrt(v.dot(mv));
    }
  }
  result.converged = true;
  result.message = "converged";
  return result;
}

ClampedSturmWorkspace::ClampedSturmWorkspace(const RfeModel& model)
    : factor(model),
      q(Eigen::VectorXd::Zero(model.ElementCount() + 1)),
      armature(Eigen::VectorXd::Zero(model.ElementCount() + 1)) {}

int ClampedModesAbove(const RfeModel& model, double omega, ClampedSturmWorkspace& ws) {
  const int n = model.ElementCount();
  // M - tau K with tau = 1/omega^2 (kg m^2 = N m s^2/rad): the armature -tau c_k on sde k.
  const double tau = 1.0 / (omega * omega);
  for (int k = 1; k <= n; ++k) {
    ws.armature[k] = -tau * model.Sdes()[static_cast<size_t>(k - 1)].stiffness;
  }
  // Joint 0 held: the pivots of bodies 1..n are those of the clamped block alone.
  ChainArmatureFactorize(model, ws.q, ws.armature, /*lock_joint0=*/true, ws.factor);
  int negative = 0;
  for (int i = 1; i <= n; ++i) {
    const double d_inv = ws.factor.d_inv[static_cast<size_t>(i)];
    // A zero pivot gives d_inv = inf and every later pivot NaN: the count is then unknown.
    if (!std::isfinite(d_inv) || d_inv == 0.0) return -1;
    if (d_inv < 0.0) ++negative;
  }
  return negative;
}

ClampedFrequencyBracket BisectClampedFrequency(const RfeModel& model, int k) {
  const int n = model.ElementCount();
  if (!(k >= 1 && k <= n)) {
    throw std::invalid_argument("BisectClampedFrequency: k must be in [1, n = " +
                                std::to_string(n) + "], got " + std::to_string(k));
  }
  ClampedSturmWorkspace ws(model);
  ClampedFrequencyBracket b;
  // A count at omega that does not land on an eigenvalue: a zero pivot is moved by a relative
  // 1e-14 (far inside the bisection tolerance), a few times at most.
  const auto count = [&](double& omega) {
    for (int attempt = 0; attempt < 8; ++attempt) {
      ++b.counts;
      const int c = ClampedModesAbove(model, omega, ws);
      if (c >= 0) return c;
      omega *= 1.0 + 1e-14;
    }
    throw std::runtime_error(
        "BisectClampedFrequency: the Sturm count has no finite pivots near omega = " +
        std::to_string(omega) + " rad/s");
  };
  // Start at a lower bound of omega_n: the Rayleigh quotient of the zigzag phi_j = (-1)^j, the
  // shape the highest modes are close to (omega_n^2 >= x^T K x / x^T M x for every x).
  Eigen::VectorXd x(n), mx(n);
  double kx = 0.0;
  for (int j = 0; j < n; ++j) {
    x[j] = (j % 2 == 0) ? 1.0 : -1.0;
    kx += model.Sdes()[static_cast<size_t>(j)].stiffness;
  }
  model.ApplyMass(x, mx);
  double start = std::sqrt(kx / x.dot(mx));
  // Widen by factors of 2 until the bracket holds omega_k: upper has at most n - k modes above
  // it, lower at least n - k + 1. Each of the two ends takes at most log2(omega_n / omega_1) + 1
  // ~ 2 log2(n) + 5 counts.
  b.upper = start;
  while (count(b.upper) > n - k) b.upper *= 2.0;
  b.lower = b.upper;
  do {
    b.lower *= 0.5;
  } while (count(b.lower) < n - k + 1);
  while (b.upper - b.lower > kClampedBisectionTolerance * b.upper) {
    double mid = std::sqrt(b.lower * b.upper);  // geometric mean: bisection in log omega
    if (!(mid > b.lower && mid < b.upper)) break;  // the bracket is at round-off
    if (count(mid) > n - k) {
      b.lower = mid;
    } else {
      b.upper = mid;
    }
  }
  return b;
}

}  // namespace rfekit::rfe
