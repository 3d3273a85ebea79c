#pragma once
// Modal analysis of the clamped RFE boom and the modal basis of the floating-frame boom
// (docs/rfe-model.md sec. 6).
//
// The eigenproblem K v = omega^2 M v (K = diag(c_k) > 0, M dense SPD in joint coordinates) is
// solved in its inverse, symmetric form
//     A u = mu u,   A = K^-1/2 M K^-1/2,   mu = 1/omega^2,   v = K^-1/2 u,
// i.e. shift-invert about sigma = 0: the lowest modes are the largest, well separated mu, and
// their relative accuracy does not suffer from omega_max / omega_1 (which grows like n^2).
//  - dense path (n <= ModalOptions::dense_threshold): A formed and solved with
//    Eigen::SelfAdjointEigenSolver, O(n^3);
//  - sparse path: Spectra::SymEigsSolver (implicitly restarted Lanczos) on the operator A
//    (rfe::ClampedInverseOperator, shared with rfe's own O(n) path, rfe/clamped_modes.h),
//    applied in O(n) with RfeModel::ApplyMass (no factorisation at all: K^-1 is diagonal), so the
//    cost is O(n k) per iteration plus O(n k^2) for the orthogonalisation.
// Modes come out ascending, M-normalised (V^T M V = I) and with the tip displacement t^T v > 0.

#include <string>

#include <Eigen/Core>

#include "modal/modal_basis.h"
#include "rfe/rfe_model.h"

namespace rfekit::modal {

enum class EigenMethod { kAuto, kDense, kSparse };

struct ModalOptions {
  EigenMethod method = EigenMethod::kAuto;
  // kAuto uses the dense path for n <= dense_threshold sdes, the sparse one above. Measured
  // (10 modes, benchmarks/modal_benchmark.cpp, CPU time on the 2-core machine): dense 0.18 ms at
  // n = 50, 9.5 ms at 200, 0.5 s at 800 (O(n^3)); sparse 0.07 ms at 50, 0.17 ms at 200, 4.6 ms at
  // 5000 (~O(n)). The dense path stays for the small models where it costs nothing.
  int dense_threshold = 40;  // sdes, >= 0
  double tolerance = 1e-13;   // relative residual of the Lanczos Ritz pairs, in (0, 1e-2]
  int max_iterations = 1000;  // Lanczos restarts, >= 1
  int lanczos_vectors = 0;    // ncv of the Krylov basis; 0 = min(n, max(2k + 1, k + 20))
  // Returns false and sets *error (naming the field, its value and the rule) when invalid.
  bool IsValid(std::string* error) const;
};

enum class ModalStatus { kNotRun, kSuccess, kNotConverged, kNumericalIssue };

struct ModalResult {
  Eigen::VectorXd omega;   // rad/s (k), ascending
  Eigen::MatrixXd shapes;  // rad (n x k), sde rotations per unit modal coordinate, V^T M V = I
  std::string method;      // "dense" or "sparse"
  ModalStatus status = ModalStatus::kNotRun;
  std::string message = "ModalAnalysis was not called";
  int iterations = 0;          // Lanczos restarts (0 for dense)
  int operator_products = 0;   // applications of A (0 for dense)
  bool Ok() const { return status == ModalStatus::kSuccess; }
};

// The k lowest clamped bending modes of `model` (1 <= k <= n). Throws std::invalid_argument for
// bad k or options; a solver that fails reports it in status/message (shapes then empty).
ModalResult ModalAnalysis(const rfe::RfeModel& model, int k, const ModalOptions& options = {});

// The m lowest modes (0 <= m <= n; m = 0 is the rigid boom) and the floating-frame constants
// J_O, S_1, h = V^T M0, d = V^T D1, psi_tip = V^T t, C_p = V^T D V, all from the discrete rfe
// masses (rfe::RfeModel::RotationCoupling etc.), so that with m = n the reduced linear model is
// the full linear RFE model exactly. Throws std::runtime_error if the eigen-solver fails.
ModalBasis ComputeModalBasis(const rfe::RfeModel& model, int m, const ModalOptions& options = {});

// Expansion of modal coordinates p (m) back to the RFE boom.
Eigen::VectorXd SdeAngles(const ModalBasis& basis, const Eigen::Ref<const Eigen::VectorXd>& p);
// Transverse deflection w(x) (m) of the boom axis at x in [0, L] in the floating frame,
// w = t(x)^T V p with t_j(x) = max(0, x - x_j) (docs/rfe-model.md sec. 5, small deformation).
double TransverseDeflection(const rfe::RfeModel& model, const ModalBasis& basis,
                            const Eigen::Ref<const Eigen::VectorXd>& p, double x);
// Tip deflection w_T = psi_tip . p (m).
double TipDeflection(const ModalBasis& basis, const Eigen::Ref<const Eigen::VectorXd>& p);

}  // namespace rfekit::modal
