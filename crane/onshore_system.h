#pragma once
// The right-hand side of the onshore crane (any form) as an rfe::OdeSystem, bound to a Drive,
// plus the physical outputs and energies of a state. One object per thread: it owns its
// workspace; Derivative() and Outputs() allocate nothing. Made by OnshoreCrane::MakeSystem().

#include <string>

#include <Eigen/Core>

#include "crane/drive.h"
#include "rfe/dynamic_system.h"

namespace rfekit::crane {

// Everything a functional, a constraint or a trajectory row needs at one state (DESIGN.md 7,
// trajectory.csv columns and more).
struct CraneOutputs {
  double t = 0.0;                 // s
  double phi = 0.0;               // rad, luffing angle (angle of the boom frame at the foot)
  double phi_dot = 0.0;           // rad/s
  double alpha = 0.0;             // rad, drum angle (alpha > 0 winds the rope in)
  double alpha_dot = 0.0;         // rad/s
  double alpha_ddot = 0.0;        // rad/s^2
  double x_N = 0.0, y_N = 0.0;    // m, load position
  double x_N_dot = 0.0, y_N_dot = 0.0;  // m/s
  double x_T = 0.0, y_T = 0.0;    // m, boom tip (sheave) position
  double y_d = 0.0;               // m, deck level (15)
  double y_d_dot = 0.0;           // m/s
  double rope_force = 0.0;        // N, hoist-rope tension S (>= 0)
  double rope_elongation = 0.0;   // m, dl = l_g - l_u (negative when slack)
  double rope_elongation_rate = 0.0;  // m/s, dl'
  double rope_stiffness = 0.0;    // N/m, k_r = EA / l_u
  double rope_unstretched = 0.0;  // m, l_u = l_u0 - r_b alpha
  double elongation_ratio = 0.0;  // -, k_r dl / (m_N g) = dl / dl_stat, the integrand of (17)
  double luffing_force = 0.0;     // N, luffing-rope tension S_L (>= 0)
  double contact_force = 0.0;     // N, deck normal force F_c (>= 0)
  double friction_force = 0.0;    // N, horizontal deck friction on the load
  double torque = 0.0;            // N m, drum torque M: the drive (torque variant) or the torque
                                  // the prescribed alpha'' needs, J_b alpha'' + S r_b + b_a alpha'
  double tip_deflection = 0.0;    // m, transverse tip displacement in the boom frame (rfe 0)
  // Powers (W) for energy balances: of the drive on the drum (M alpha'), of the moving deck on
  // the contact spring (F_c y_d'), and of the change of the rope stiffness with the paid-out
  // length (1/2 dl^2 dk_r/dt, dk_r/dt = EA r_b alpha' / l_u^2), see docs/onshore-crane.md.
  double drive_power = 0.0;
  double deck_power = 0.0;
  double rope_stiffness_power = 0.0;
};

// Mechanical energy of a state (J). Potentials: gravity (y up, O at the origin), boom elastic
// (sdes or modes), luffing rope 1/2 k_L max(0, l_L - l_L0)^2, hoist rope 1/2 k_r max(0, dl)^2
// with the current k_r, deck contact 1/2 k_c max(0, y_d - y_N)^2.
struct CraneEnergies {
  double kinetic = 0.0;
  double gravity = 0.0;
  double boom_elastic = 0.0;
  double luffing_rope = 0.0;
  double hoist_rope = 0.0;
  double contact = 0.0;
  double Total() const {
    return kinetic + gravity + boom_elastic + luffing_rope + hoist_rope + contact;
  }
};

class OnshoreSystem : public rfe::OdeSystem {
 public:
  // Rebinds the drive (must outlive the system); cheap, for reuse across optimiser candidates.
  virtual void SetDrive(const Drive& drive) = 0;
  // Outputs at (t, x); also the accelerations through alpha_ddot. No allocation. Returns false
  // when the state is outside the model's domain (rope fully wound, l_u <= 0).
  virtual bool Outputs(double t, Eigen::Ref<const Eigen::VectorXd> x, CraneOutputs* out) = 0;
  virtual CraneEnergies Energies(double t, Eigen::Ref<const Eigen::VectorXd> x) = 0;
};

}  // namespace rfekit::crane
