#pragma once
// The damping of the boom's deformation (docs/rfe-model.md sec. 2 and 12), beyond the diagonal
// sde dampers d_k = beta c_k of rfe::SpringDampingElement. In the clamped joint coordinates
// phi_1..phi_n (M the clamped mass matrix, K = diag(c_k)) the damping matrix is
//
//     D = beta K + alpha M + W diag(delta) W^T,     W = M Phi_r (n x r)
//
// with Phi_r the lowest r clamped modes (K v = omega^2 M v, M-normalised). In the modal basis
// Phi^T D Phi = diag(alpha + beta omega_k^2 + delta_k [k <= r]): every mode keeps its own ratio.
// The stiffness-proportional default has alpha = 0 and r = 0, so its sde torques are the
// diagonal ones alone; the other models add
//
//     tau_phi = -(alpha M phi' + W diag(delta) W^T phi')
//
// as joint torques on the sdes (internal torques: they act between neighbouring rfes and exert no
// net moment on the boom, so the frame's rigid rotation is never damped), in O(n r) per
// right-hand side: M phi' by RfeModel::ApplyMass (O(n)), W^T phi' and W (.) by r dot products.

#include <vector>

#include <Eigen/Core>

#include "rfe/beam.h"

namespace rfekit::rfe {

class RfeModel;

// Constant data of the damping, built by RfeModel::Build (BuildDampingTerms) and never mutated.
struct DampingTerms {
  DampingModel model = DampingModel::kStiffness;
  double beta = 0.0;   // s, stiffness-proportional part: d_k = beta c_k
  double alpha = 0.0;  // 1/s, mass-proportional part on the clamped deformation: alpha M
  Eigen::MatrixXd mass_modes;        // kg m^2 per unit p (n x r), W = M Phi_r
  Eigen::VectorXd modal_correction;  // 1/s (r), delta_k = 2 zeta_k omega_k - alpha - beta omega_k^2
  Eigen::VectorXd target_ratios;     // - (r), the requested zeta_k of the lowest r modes
  Eigen::VectorXd omega;             // rad/s (r), omega_k of those modes (undamped, clamped)

  // Modes whose ratio is set through the low-rank part (0 for kStiffness and kRayleigh).
  int CorrectedModes() const { return static_cast<int>(modal_correction.size()); }
  // Whether there is anything beyond the diagonal sde dampers (alpha != 0 or r > 0).
  bool HasNonDiagonalPart() const { return alpha != 0.0 || CorrectedModes() > 0; }
  // The modal damping coefficient 2 zeta_k omega_k (1/s) of clamped mode k (0-based) of
  // frequency omega_k (rad/s): the requested 2 zeta_k omega_k for k < r, alpha + beta omega_k^2
  // above. Exact for every model (Phi^T D Phi is diagonal).
  double ModalCoefficient(int k, double omega_k) const;
};

// The coefficients of `spec`'s damping model for the clamped chain of `model` (its rfes and sdes:
// RfeModel::Build calls this before the damping is set): kStiffness uses beta_stiffness (s, from
// damping_ratio or sde_damping_time); kModal and kRayleigh need clamped modes and frequencies
// (docs/rfe-model.md sec. 12). Up to kClampedDenseThreshold sdes (rfe/clamped_modes.h) they come
// from the dense eigenproblem (O(n^3), as always); above, in O(n) memory and time without
// forming M: the lowest r + 1 modes by Lanczos, omega_n and Rayleigh's omega_i, omega_j by
// bisection on the Sturm count, W = M Phi_r by ApplyMass. Throws std::invalid_argument naming the
// boom key when the spec cannot be met (more modes than sdes, a Rayleigh pair that needs a
// negative coefficient), std::runtime_error when Lanczos does not converge.
DampingTerms BuildDampingTerms(const BeamSpec& spec, const RfeModel& model,
                               double beta_stiffness);

// Scratch of AddDeformationDampingTorques, sized once from the model (n and r).
struct DampingWorkspace {
  explicit DampingWorkspace(const RfeModel& model);
  Eigen::VectorXd mass_rate;   // kg m^2/s (n), M phi'
  Eigen::VectorXd modal_rate;  // (r), W^T phi'
};

// tau -= alpha M phi_dot + W diag(delta) W^T phi_dot (N m, n values; phi_dot in rad/s, n): the
// non-diagonal damping torques of model.Damping() on the sdes (the diagonal d_k phi_k' are the
// chain's own). Does nothing when the model has no such part. Allocates nothing.
void AddDeformationDampingTorques(const RfeModel& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& phi_dot,
                                  Eigen::Ref<Eigen::VectorXd> tau, DampingWorkspace& ws);

}  // namespace rfekit::rfe
