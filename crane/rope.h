#pragma once
// Ropes every crane shares (equations in docs/onshore-crane.md): tension-only
// spring-dampers that never push. Header-only so that they inline into the right-hand sides.

#include <algorithm>

#include <Eigen/Core>

namespace rfekit::crane {

// A tension-only link (rope or tackle) from a fixed anchor to a moving point: force
// S = max(0, k (l - l0) + b l') along the link when l > l0, else 0 (a slack rope carries nothing).
struct TensionOnlyLink {
  Eigen::Vector2d anchor{0.0, 0.0};  // m
  double stiffness = 0.0;            // N/m, k
  double damping = 0.0;              // N s/m, b
  double unstretched = 0.0;          // m, l0
};

struct LinkState {
  double length = 0.0;                        // m, l
  double tension = 0.0;                       // N, S >= 0
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();  // unit, from the point to the anchor
  Eigen::Vector2d force = Eigen::Vector2d::Zero();      // N, on the point: tension direction
};

[[gnu::always_inline]] inline LinkState EvaluateLink(const TensionOnlyLink& link, const Eigen::Vector2d& point,
                              const Eigen::Vector2d& velocity) {
  LinkState s;
  const Eigen::Vector2d d = link.anchor - point;
  s.length = d.norm();
  const Eigen::Vector2d e = d / s.length;
  const double length_rate = -e.dot(velocity);
  s.tension = s.length > link.unstretched
                  ? std::max(0.0, link.stiffness * (s.length - link.unstretched) +
                                      link.damping * length_rate)
                  : 0.0;
  s.direction = e;
  s.force = s.tension * e;
  return s;
}

// A single-fall hoist rope from a winch drum over a massless, frictionless sheave to a load
// (equal tension both sides). Its unstretched length changes with the drum angle alpha,
// l_u = l_u0 - r_b alpha (alpha > 0 winds in), its stiffness with that length, k_r = EA / l_u,
// and its damping is proportional, b_r = beta_r k_r: S = max(0, k_r (dl + beta_r dl')) when
// dl = |D - T| + |N - T| - l_u > 0, else 0.
struct HoistRope {
  Eigen::Vector2d drum{0.0, 0.0};  // m, rope departure point D of a fixed drum
  double EA = 0.0;                 // N, E_r A_r
  double damping_time = 0.0;       // s, beta_r
  double drum_radius = 0.0;        // m, r_b
  double unstretched_at_zero = 0.0;  // m, l_u0: l_u at alpha = 0
  double min_unstretched = 0.0;    // m, below this the rope counts as wound up (domain error)
};

struct HoistRopeState {
  double tension = 0.0;          // N, S >= 0
  double elongation = 0.0;       // m, dl (negative when slack)
  double elongation_rate = 0.0;  // m/s, dl'
  double unstretched = 0.0;      // m, l_u
  double stiffness = 0.0;        // N/m, k_r = EA / l_u
  Eigen::Vector2d sheave_direction = Eigen::Vector2d::Zero();  // e_1 + e_2 (force per unit S)
  Eigen::Vector2d force_on_sheave = Eigen::Vector2d::Zero();  // N, S (e_1 + e_2)
  Eigen::Vector2d force_on_load = Eigen::Vector2d::Zero();    // N, -S e_2
  Eigen::Vector2d force_on_drum = Eigen::Vector2d::Zero();    // N, -S e_1 (on its support)
};

// Returns false when the rope is (almost) wound up: l_u <= min_unstretched. The drum's
// departure point at `drum` moving with `drum_velocity` (a winch on a vessel's deck).
[[gnu::always_inline]] inline bool EvaluateHoistRope(const HoistRope& rope, const Eigen::Vector2d& drum,
                              const Eigen::Vector2d& drum_velocity, const Eigen::Vector2d& sheave,
                              const Eigen::Vector2d& sheave_velocity, double alpha,
                              double alpha_dot, const Eigen::Vector2d& load,
                              const Eigen::Vector2d& load_velocity, HoistRopeState* s) {
  const Eigen::Vector2d d1 = drum - sheave;
  const Eigen::Vector2d d2 = load - sheave;
  // Both lengths with one square root of a 2-vector (bit for bit the two norms).
  const Eigen::Array2d lengths = Eigen::Array2d(d1.squaredNorm(), d2.squaredNorm()).sqrt();
  const double l1 = lengths.x();
  const double l2 = lengths.y();
  const Eigen::Vector2d e1 = d1 / l1;
  const Eigen::Vector2d e2 = d2 / l2;
  const double l_u = rope.unstretched_at_zero - rope.drum_radius * alpha;
  if (!(l_u > rope.min_unstretched)) return false;
  const double k_r = rope.EA / l_u;
  const double dl = l1 + l2 - l_u;
  const double dl_dot = -e1.dot(sheave_velocity - drum_velocity) +
                        e2.dot(load_velocity - sheave_velocity) + rope.drum_radius * alpha_dot;
  const double S = dl > 0.0 ? std::max(0.0, k_r * (dl + rope.damping_time * dl_dot)) : 0.0;
  s->tension = S;
  s->elongation = dl;
  s->elongation_rate = dl_dot;
  s->unstretched = l_u;
  s->stiffness = k_r;
  s->sheave_direction = e1 + e2;
  s->force_on_sheave = S * s->sheave_direction;
  s->force_on_load = -S * e2;
  s->force_on_drum = -S * e1;
  return true;
}

// The same with the drum fixed at rope.drum.
[[gnu::always_inline]] inline bool EvaluateHoistRope(const HoistRope& rope, const Eigen::Vector2d& sheave,
                              const Eigen::Vector2d& sheave_velocity, double alpha,
                              double alpha_dot, const Eigen::Vector2d& load,
                              const Eigen::Vector2d& load_velocity, HoistRopeState* s) {
  return EvaluateHoistRope(rope, rope.drum, Eigen::Vector2d::Zero(), sheave, sheave_velocity,
                           alpha, alpha_dot, load, load_velocity, s);
}

}  // namespace rfekit::crane
