#pragma once
// Modes of the clamped spatial RFE boom and the constants of its equations in a frame that slews
// about the vertical (docs/rfe-model.md sec. 15).
//
// Modes: about the straight boom the three planes decouple (docs/rfe-model.md sec. 13), so the
// luffing and the lateral bending modes are those of the planar division with EI and with
// EI_lateral (modal::ModalAnalysis: dense or sparse path), the torsion modes those of the
// tridiagonal twist chain (eigenvalues by QR, vectors by inverse iteration, O(n) each). The
// lowest m of all three come out ascending, as sde rotations in the chain's coordinates
// q = [phi1 torsion, phi2 lateral, phi3 luffing] per sde, M-normalised (Phi^T M Phi = I with M
// the chain's linearised mass matrix).
//
// Slewing frame: the boom's foot piece is mounted with rotation `mount` at `foot` in the upper
// structure's frame {U}, which turns by psi about the vertical z. With q = Phi p and the
// rope's pull F_U (N, {U} axes) on the tip, the chain's equations H q'' + b = 0
// (rfe/spatial_chain.h), projected on the modes and kept to first order in p (and p') with
// psi' and psi'' of any size, are
//   p'' + (C + psi' G) p' + (Lambda + K_g + psi'' A_a + psi'^2 A_w) p
//       = -(c_g + psi'' b_a + psi'^2 b_w) + J_T(p)^T F_U,
// the tip r_T(p) = r_T0 + T p + 1/2 [p^T G_x p, p^T G_y p, p^T G_z p] (in {U}) and
// J_T = d r_T / dp. Every constant is the exact first derivative of the nonlinear chain's bias
// at p = 0 along the modes (central differences of the recursive Newton-Euler bias, step 1e-5
// rad of the largest sde rotation: truncation ~1e-10 relative), so with all 3n modes the reduced
// linear model is the full chain linearised about its straight shape. The equations are those
// of the Lagrangian with the boom's kinetic energy
//   T = 1/2 p'.p' + psi' p'.(b_a + A_a p) + 1/2 psi'^2 (I_0 - 2 b_w.p - p^T A_w p),
// potential V = V_g0 + c_g.p + 1/2 p^T (Lambda + K_g) p and the tip's r_T(p), hence
// G = A_a - A_a^T (skew), A_w, K_g and the G_a symmetric.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "modal/modal_analysis.h"
#include "rfe/spatial_chain.h"
#include "rfe/spatial_rfe_model.h"

namespace rfekit::modal {

struct SpatialModeSet {
  Eigen::VectorXd omega;                // rad/s (m), ascending
  std::vector<rfe::SpatialAxis> plane;  // the plane of each mode
  Eigen::MatrixXd shapes;               // rad per unit p (3n x m), Phi^T M Phi = I
};

// "torsion", "lateral" or "luffing".
const char* PlaneName(rfe::SpatialAxis plane);

// The m lowest modes of the clamped spatial boom (1 <= m <= 3n). Throws std::invalid_argument
// for a bad m or options, std::runtime_error when an eigen-solver fails.
SpatialModeSet SpatialModalAnalysis(const rfe::SpatialRfeModel& beam, int m,
                                    const ModalOptions& options = {});

struct SlewingModalBasis {
  SpatialModeSet modes;
  Eigen::MatrixXd stiffness;                      // 1/s^2 (m x m), Lambda = diag(omega^2)
  Eigen::MatrixXd damping;                        // 1/s (m x m), C = Phi^T D Phi
  Eigen::VectorXd gravity_load;                   // (m) c_g, the weight of the boom in the modes
  Eigen::MatrixXd gravity_stiffness;              // (m x m) K_g, gravity's geometric stiffness
  Eigen::VectorXd euler_load;                     // (m) b_a per unit psi''
  Eigen::MatrixXd euler_stiffness;                // (m x m) A_a per unit psi''
  Eigen::VectorXd centrifugal_load;               // (m) b_w per unit psi'^2
  Eigen::MatrixXd centrifugal_stiffness;          // (m x m) A_w per unit psi'^2 (spin softening and
                                                  // the centrifugal tension's stiffening)
  Eigen::MatrixXd gyroscopic;                     // (m x m) G per unit psi' (Coriolis), skew
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  // m, r_T0: the undeformed tip in {U}
  Eigen::Matrix3Xd tip_shapes;                    // m per unit p (3 x m), T
  std::array<Eigen::MatrixXd, 3> tip_curvature;   // (m x m each) G_x, G_y, G_z
  double slew_inertia = 0.0;    // kg m^2, I_0: the undeformed boom's inertia about the z axis
  double gravity_energy = 0.0;  // J, V_g0: the undeformed boom's gravity potential
};

// The constants above for `modes` of `chain` (rfe::SpatialChainOf of the beam the modes came
// from), mounted by `mount` at `foot` in {U}, under `gravity` (m/s^2, {U}: (0, 0, -g)). O(m n)
// for the loads, O(m^2 n) for the matrices.
SlewingModalBasis ComputeSlewingModalBasis(const rfe::SpatialChain& chain, SpatialModeSet modes,
                                           const Eigen::Matrix3d& mount,
                                           const Eigen::Vector3d& foot,
                                           const Eigen::Vector3d& gravity);

}  // namespace rfekit::modal
