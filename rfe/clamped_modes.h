#pragma once
// Eigenvalues and modes of the clamped chain K v = omega^2 M v (docs/rfe-model.md sec. 5 and
// 12) in O(n) memory and time, without forming the dense mass matrix M: for the damping models
// (rfe/damping_model.h) and the full boom's highest frequency (crane/boom.cpp) of large models.
//
//  - The lowest k modes: implicitly restarted Lanczos (Spectra::SymEigsSolver) on the inverse
//    symmetric operator A = K^-1/2 M K^-1/2 (mu = 1/omega^2), applied with RfeModel::ApplyMass in
//    O(n); the lowest modes are its largest, well separated mu (as modal/modal_analysis.h).
//  - Any single frequency, in particular the highest omega_n, and a bracket around it: bisection
//    on the Sturm count. The top of the spectrum clusters (modes n - 3..n - 1 of a uniform boom
//    lie within 5e-4 of each other at n = 300; on a stepped boom with a tip mass mode n is 4e-5
//    from mode n - 1 at n = 1000), where Lanczos would converge slowly and give a lower bound;
//    the count does not depend on the gaps, and its upper end bounds omega_n from above.
//    The armature recursion of rfe/planar_chain.h factorises the clamped block of H(0) +
//    diag(a), with H(0)'s block = M (docs/rfe-model.md sec. 5), as L D L^T: each step of its
//    inertia pass (Featherstone, Rigid Body Dynamics Algorithms, 2008, sec. 7.3) eliminates the
//    most distal joint left from the quadratic form, a Gaussian elimination step with the pivot
//    D_i (no row exchange, so it holds for an indefinite matrix as long as no D_i is 0). With
//    a = -tau c (tau = 1/omega^2) the matrix is M - tau K = K^1/2 (A - tau I) K^1/2, and by
//    Sylvester's law of inertia its number of negative pivots is the number of mu_k < tau, i.e.
//    of clamped modes with omega_k > omega. O(n) per count.
//
// The model only needs its rfes and sdes: RfeModel::Build calls these before its damping is set.

#include <string>

#include <Eigen/Core>

#include "rfe/planar_chain.h"
#include "rfe/rfe_model.h"

namespace rfekit::rfe {

// Up to this many sdes the callers keep the dense O(n^3) eigen-solver (Eigen), so that small
// models give the results they always gave; it is also modal::ModalOptions::dense_threshold's
// default. The dense solve costs 0.1 ms at n = 40 (docs/rfe-model.md sec. 12).
inline constexpr int kClampedDenseThreshold = 40;  // sdes

// y = A x = K^-1/2 M K^-1/2 x (n each) in O(n) by RfeModel::ApplyMass: the operator interface of
// Spectra (rows, cols, perform_op). Holds references to the model and k_isqrt (1/sqrt(c_k),
// sqrt(rad/(N m))), which must outlive it; scratch sized once, so perform_op allocates nothing.
class ClampedInverseOperator {
 public:
  using Scalar = double;
  ClampedInverseOperator(const RfeModel& model, const Eigen::VectorXd& k_isqrt);
  Eigen::Index rows() const { return k_isqrt_.size(); }
  Eigen::Index cols() const { return k_isqrt_.size(); }
  void perform_op(const double* x_in, double* y_out) const;

 private:
  const RfeModel& model_;
  const Eigen::VectorXd& k_isqrt_;
  mutable Eigen::VectorXd x_, y_;  // scratch (n)
};

// 1/sqrt(c_k) of the model's sdes (sqrt(rad/(N m)), n).
Eigen::VectorXd InverseSqrtStiffness(const RfeModel& model);

// The lowest clamped modes by Lanczos. Starts as "not run"; converged tells whether the Ritz
// pairs met the tolerance.
struct LowestClampedModesResult {
  Eigen::VectorXd omega;   // rad/s (k), ascending
  Eigen::MatrixXd shapes;  // rad (n x k), V^T M V = I (M v by ApplyMass); empty unless asked
  bool converged = false;
  int restarts = 0;           // Lanczos restarts
  int operator_products = 0;  // applications of A
  std::string message = "LowestClampedModes was not called";
};

// The k lowest clamped modes, 1 <= k < n (Lanczos needs k < ncv <= n; the caller takes the
// dense path otherwise). ncv = min(n, max(2k + 1, k + 20)) Lanczos vectors, relative residual
// tolerance 1e-13, at most 1000 restarts (modal::ModalOptions' defaults). Memory O(n ncv),
// time O(n ncv) per restart. The signs of the shapes are not fixed. Throws std::invalid_argument
// for k outside [1, n).
LowestClampedModesResult LowestClampedModes(const RfeModel& model, int k, bool vectors);

// Scratch of the Sturm count, sized once from the model.
struct ClampedSturmWorkspace {
  explicit ClampedSturmWorkspace(const RfeModel& model);
  ChainArmatureFactor factor;
  Eigen::VectorXd q;         // rad (n + 1), the undeformed configuration (zeros)
  Eigen::VectorXd armature;  // kg m^2 (n + 1), -c_k / omega^2 on joints 1..n
};

// The number of clamped modes with omega_k > omega (rad/s, > 0), in [0, n]: the negative pivots
// of M - K / omega^2 (header comment). Returns -1 when a pivot is exactly zero or not finite
// (omega is then an eigenvalue to round-off; the caller moves it). Allocates nothing.
int ClampedModesAbove(const RfeModel& model, double omega, ClampedSturmWorkspace& ws);

// A bracket lower <= omega_k <= upper of one clamped frequency, by bisection on the Sturm count
// (in log omega: the spectrum spans omega_n / omega_1 ~ n^2).
struct ClampedFrequencyBracket {
  double lower = 0.0;  // rad/s, ClampedModesAbove(lower) >= n - k + 1
  double upper = 0.0;  // rad/s, ClampedModesAbove(upper) <= n - k
  int counts = 0;      // Sturm counts done (each one O(n) factorisation)
  double Value() const { return 0.5 * (lower + upper); }
};

// Relative width (upper - lower) / upper at which the bisection stops: above the round-off of
// the count (the factorisation's backward error, about 1e-15 relative per pivot, tested against
// the dense solver to 1e-10) and far below what the damping band and an RK4 step need.
inline constexpr double kClampedBisectionTolerance = 1e-12;

// omega_k, the k-th lowest clamped frequency (k in [1, n], 1-based; k = n the highest), by
// about 45 to 80 O(n) counts. Throws std::invalid_argument for k outside [1, n].
ClampedFrequencyBracket BisectClampedFrequency(const RfeModel& model, int k);

}  // namespace rfekit::rfe
