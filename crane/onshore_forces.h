#pragma once
// The forces of the onshore crane that do not depend on the boom form (MODELS.md 4.2): luffing
// rope, hoist rope over the tip sheave, deck contact with regularised friction. Internal to
// crane/ (used by the reduced and the full right-hand sides); header-only so that it inlines
// into the right-hand sides.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace rfekit::crane::internal {

// Constants of the environment, ropes, drum and load (copied from OnshoreCraneParams plus the
// unstretched lengths fixed by the initial equilibrium).
struct CraneConstants {
  double g = 9.81;               // m/s^2
  double m_N = 0.0;              // kg
  double EA = 0.0;               // N, hoist rope E_r A_r
  double beta_r = 0.0;           // s, hoist rope damping time, b_r = beta_r k_r
  double r_b = 0.0;              // m, drum radius
  double J_b = 0.0;              // kg m^2, drum inertia
  double b_alpha = 0.0;          // N m s, drum viscous damping
  Eigen::Vector2d P_L{0.0, 0.0};  // m, luffing-rope anchor
  Eigen::Vector2d D{0.0, 0.0};    // m, drum rope departure point
  double k_L = 0.0, b_L = 0.0;   // N/m, N s/m, luffing rope
  double l_L0 = 0.0;             // m, luffing rope unstretched length
  double l_u0 = 0.0;             // m, hoist rope unstretched length at alpha = 0
  double l_u_min = 0.0;          // m, below this the rope counts as fully wound (domain error)
  double y_d0 = 0.0, r_d = 0.0, w_d = 0.0, beta_d = 0.0;  // m, m, rad/s, rad, heave (15)
  double k_c = 0.0, b_c = 0.0;   // N/m, N s/m, deck contact
  double mu = 0.0, v_eps = 1.0;  // -, m/s, friction
  bool torque_variant = true;
};

struct CraneForces {
  Eigen::Vector2d F_tip{0.0, 0.0};   // N, total rope force on the boom tip (luffing + hoist)
  Eigen::Vector2d F_load{0.0, 0.0};  // N, rope + contact + friction on the load (no gravity)
  double S = 0.0;                    // N, hoist rope tension
  double S_L = 0.0;                  // N, luffing rope tension
  double l_L = 0.0;                  // m, luffing rope length
  double dl = 0.0, dl_dot = 0.0;     // m, m/s, hoist rope elongation and its rate
  double l_u = 0.0;                  // m, unstretched hoist rope length
  double k_r = 0.0;                  // N/m
  double F_c = 0.0, F_f = 0.0;       // N, contact normal force and friction
  double y_d = 0.0, y_d_dot = 0.0;   // m, m/s, deck
};

// Returns false when the rope is (almost) fully wound: l_u <= l_u_min.
inline bool ComputeForces(const CraneConstants& c, double t, const Eigen::Vector2d& r_T,
                          const Eigen::Vector2d& v_T, double alpha, double alpha_dot,
                          const Eigen::Vector2d& r_N, const Eigen::Vector2d& v_N,
                          CraneForces* f) {
  // Luffing rope P_L - T: tension-only spring-damper, total force clipped at 0 (MODELS 4.2, 9).
  const Eigen::Vector2d dL = c.P_L - r_T;
  const double l_L = dL.norm();
  const Eigen::Vector2d e_L = dL / l_L;
  const double l_L_dot = -e_L.dot(v_T);
  const double S_L =
      l_L > c.l_L0 ? std::max(0.0, c.k_L * (l_L - c.l_L0) + c.b_L * l_L_dot) : 0.0;
  // Hoist rope D -> T -> N over a massless frictionless sheave (equal tension both sides).
  const Eigen::Vector2d d1 = c.D - r_T;
  const Eigen::Vector2d d2 = r_N - r_T;
  const double l1 = d1.norm();
  const double l2 = d2.norm();
  const Eigen::Vector2d e1 = d1 / l1;
  const Eigen::Vector2d e2 = d2 / l2;
  const double l_u = c.l_u0 - c.r_b * alpha;
  if (!(l_u > c.l_u_min)) return false;
  const double k_r = c.EA / l_u;
  const double dl = l1 + l2 - l_u;
  const double dl_dot = -e1.dot(v_T) + e2.dot(v_N - v_T) + c.r_b * alpha_dot;
  const double S = dl > 0.0 ? std::max(0.0, k_r * (dl + c.beta_r * dl_dot)) : 0.0;
  // Deck (15) and the unilateral contact, delta = y_d - y_N > 0 in contact.
  const double phase = c.w_d * t + c.beta_d;
  const double y_d = c.y_d0 + c.r_d * std::sin(phase);
  const double y_d_dot = c.r_d * c.w_d * std::cos(phase);
  const double delta = y_d - r_N.y();
  const double F_c =
      delta > 0.0 ? std::max(0.0, c.k_c * delta + c.b_c * (y_d_dot - v_N.y())) : 0.0;
  // Regularised Coulomb friction of the heave-only deck: opposes the horizontal load velocity.
  const double F_f = F_c > 0.0 && c.mu > 0.0 ? -c.mu * F_c * std::tanh(v_N.x() / c.v_eps) : 0.0;

  f->F_tip = S_L * e_L + S * (e1 + e2);
  f->F_load = Eigen::Vector2d(F_f, F_c) - S * e2;
  f->S = S;
  f->S_L = S_L;
  f->l_L = l_L;
  f->dl = dl;
  f->dl_dot = dl_dot;
  f->l_u = l_u;
  f->k_r = k_r;
  f->F_c = F_c;
  f->F_f = F_f;
  f->y_d = y_d;
  f->y_d_dot = y_d_dot;
  return true;
}

// Drum: J_b alpha'' = M - S r_b - b_alpha alpha' (torque variant) or alpha'' = u (acceleration
// variant, the needed torque is then M = J_b u + S r_b + b_alpha alpha').
inline double DrumAcceleration(const CraneConstants& c, double drive, double S, double alpha_dot) {
  return c.torque_variant ? (drive - S * c.r_b - c.b_alpha * alpha_dot) / c.J_b : drive;
}
inline double DrumTorque(const CraneConstants& c, double drive, double S, double alpha_dot) {
  return c.torque_variant ? drive : c.J_b * drive + S * c.r_b + c.b_alpha * alpha_dot;
}

}  // namespace rfekit::crane::internal
