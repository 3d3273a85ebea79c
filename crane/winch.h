#pragma once
// The winch drum every rope-hoisting crane shares: J_b alpha'' = M - S r_b - b_alpha alpha'
// (drive = torque M) or alpha'' = u prescribed (drive = acceleration; the torque it needs is
// then M = J_b u + S r_b + b_alpha alpha'). Header-only, inlined into the right-hand sides.

namespace rfekit::crane {

struct Winch {
  double radius = 0.0;           // m, r_b
  double inertia = 0.0;          // kg m^2, J_b reduced to the drum shaft
  double viscous_damping = 0.0;  // N m s, b_alpha
  bool torque_driven = true;     // the drive is the torque (else the prescribed acceleration)

  // alpha'' (rad/s^2) under the drive (N m or rad/s^2) and the rope tension S (N).
  double Acceleration(double drive, double tension, double alpha_dot) const {
    return torque_driven ? (drive - tension * radius - viscous_damping * alpha_dot) / inertia
                         : drive;
  }
  // The same with 1/J_b given (inverse_inertia, 1/(kg m^2)): a multiplication instead of the
  // division, for the reduced forms' right-hand sides (a division there is not cheap).
  double Acceleration(double drive, double tension, double alpha_dot,
                      double inverse_inertia) const {
    return torque_driven
               ? (drive - tension * radius - viscous_damping * alpha_dot) * inverse_inertia
               : drive;
  }
  // The drum torque (N m): the drive itself, or the torque a prescribed acceleration needs.
  double Torque(double drive, double tension, double alpha_dot) const {
    return torque_driven ? drive
                         : inertia * drive + tension * radius + viscous_damping * alpha_dot;
  }
};

}  // namespace rfekit::crane
