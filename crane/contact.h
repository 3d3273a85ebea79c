#pragma once
// A unilateral compliant contact of a point load with a horizontal moving surface (a ship's
// deck): normal force F_c = max(0, k_c delta + b_c delta') for penetration delta = y_s - y_N > 0,
// else 0 (a deck never pulls), and regularised Coulomb friction F_f = -mu F_c tanh(v_x / v_eps)
// against the load's horizontal velocity. Header-only.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace rfekit::crane {

struct SurfaceContact {
  double stiffness = 0.0;             // N/m, k_c
  double damping = 0.0;               // N s/m, b_c
  double friction_coefficient = 0.0;  // -, mu
  double friction_velocity = 1.0;     // m/s, v_eps
};

struct ContactForces {
  double normal = 0.0;    // N, F_c >= 0
  double friction = 0.0;  // N, horizontal
};

[[gnu::always_inline]] inline ContactForces EvaluateContact(const SurfaceContact& c, double surface,
                                     double surface_velocity, const Eigen::Vector2d& load,
                                     const Eigen::Vector2d& load_velocity) {
  ContactForces f;
  const double delta = surface - load.y();
  f.normal = delta > 0.0
                 ? std::max(0.0, c.stiffness * delta + c.damping * (surface_velocity - load_velocity.y()))
                 : 0.0;
  f.friction = f.normal > 0.0 && c.friction_coefficient > 0.0
                   ? -c.friction_coefficient * f.normal *
                         std::tanh(load_velocity.x() / c.friction_velocity)
                   : 0.0;
  return f;
}

}  // namespace rfekit::crane
