#pragma once
// The modal basis of a clamped RFE boom and the constants of the floating-frame equations
// (docs/rfe-model.md sec. 6). Produced by modal::ComputeModalBasis (modal/modal_analysis.h);
// consumed by the reduced crane models. All quantities are computed from the discrete rfe masses,
// so that with all modes kept the reduced linear model equals the full linear RFE model.

#include <Eigen/Core>

namespace rfekit::modal {

struct ModalBasis {
  int modes = 0;             // m, number of retained modes (0 = rigid boom)
  int elements = 0;          // n, sdes of the RFE model it came from
  double length = 0.0;       // m, L
  double mass = 0.0;         // kg, total boom mass (point masses included)
  double J_O = 0.0;          // kg m^2, moment of inertia about the foot, undeformed
  double S_1 = 0.0;          // kg m, first moment about the foot, undeformed
  Eigen::VectorXd omega;     // rad/s (m), clamped-foot natural frequencies, ascending
  Eigen::MatrixXd shapes;    // rad per unit p (n x m), V_m: sde rotations, V^T M V = I
  Eigen::VectorXd h;         // (m) rotation-deformation coupling h = V_m^T M0
  Eigen::VectorXd d;         // (m) gravity coupling d = V_m^T D1
  Eigen::VectorXd psi_tip;   // m per unit p (m), transverse tip displacement psi_T = V_m^T t
  // 1/s (m x m), C_p = V_m^T D V_m (stiffness model); diag(2 zeta_k omega_k) for the modal and
  // Rayleigh models (rfe::DampingTerms::ModalCoefficient), which are diagonal in the modes.
  Eigen::MatrixXd damping;
};

}  // namespace rfekit::modal
