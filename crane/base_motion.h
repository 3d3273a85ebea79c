#pragma once
// Prescribed motions of a crane's surroundings: the heave of a ship deck,
// y(t) = mean + amplitude sin(frequency t + phase) (paper eq. 15; docs/onshore-crane.md), and a
// vessel that heaves and pitches in its longitudinal plane (docs/aframe-crane.md). Header-only.

#include <cmath>

#include <Eigen/Core>

namespace rfekit::crane {

struct Heave {
  double mean = 0.0;       // m
  double amplitude = 0.0;  // m, r_d
  double frequency = 0.0;  // rad/s, omega
  double phase = 0.0;      // rad, beta

  double Position(double t) const { return mean + amplitude * std::sin(frequency * t + phase); }
  double Velocity(double t) const {
    return amplitude * frequency * std::cos(frequency * t + phase);
  }
};

// A vessel heaving and pitching in its longitudinal plane (x astern, z up, origin at the centre
// of floatation's mean position): z_v = r_h sin(w t + beta_h), theta_v = theta_a sin(w t + beta_p)
// (theta > 0 raises the stern). A point p fixed in the vessel is at (0, z_v) + R(theta_v) p.
class VesselMotion {
 public:
  VesselMotion() = default;
  // r_h (m), theta_a (rad), w (rad/s, both motions), beta_h and beta_p (rad).
  VesselMotion(double heave_amplitude, double pitch_amplitude, double frequency,
               double heave_phase, double pitch_phase)
      : heave_amplitude_(heave_amplitude),
        pitch_amplitude_(pitch_amplitude),
        frequency_(frequency),
        cos_heave_(std::cos(heave_phase)),
        sin_heave_(std::sin(heave_phase)),
        cos_pitch_(std::cos(pitch_phase)),
        sin_pitch_(std::sin(pitch_phase)) {}

  struct State {
    double z = 0.0, z_dot = 0.0, z_ddot = 0.0;              // m, m/s, m/s^2
    double theta = 0.0, theta_dot = 0.0, theta_ddot = 0.0;  // rad, rad/s, rad/s^2
    double cos_theta = 1.0, sin_theta = 0.0;                // of theta
  };
  // Two sine-cosine pairs: of w t (the phases are rotated in) and of theta.
  State At(double t) const {
    const double wt = frequency_ * t;
    return FromPhase(std::cos(wt), std::sin(wt), [](double theta, double* c, double* s) {
      *c = std::cos(theta);
      *s = std::sin(theta);
    });
  }
  // The same with the sines and cosines from two crane::GridSinCos (crane/grid_sincos.h), one
  // for w t and one for theta (each angle changes little from call to call).
  template <class Grid>
  State At(double t, Grid* wt_grid, Grid* theta_grid) const {
    double c = 1.0, n = 0.0;
    wt_grid->Evaluate(frequency_ * t, &n, &c);
    return FromPhase(c, n, [theta_grid](double theta, double* ct, double* st) {
      theta_grid->Evaluate(theta, st, ct);
    });
  }

 private:
  template <class SinCos>
  State FromPhase(double c, double n, SinCos&& theta_sincos) const {
    State s;
    const double sin_a = n * cos_heave_ + c * sin_heave_, cos_a = c * cos_heave_ - n * sin_heave_;
    const double sin_b = n * cos_pitch_ + c * sin_pitch_, cos_b = c * cos_pitch_ - n * sin_pitch_;
    const double w2 = frequency_ * frequency_;
    s.z = heave_amplitude_ * sin_a;
    s.z_dot = heave_amplitude_ * frequency_ * cos_a;
    s.z_ddot = -heave_amplitude_ * w2 * sin_a;
    s.theta = pitch_amplitude_ * sin_b;
    s.theta_dot = pitch_amplitude_ * frequency_ * cos_b;
    s.theta_ddot = -pitch_amplitude_ * w2 * sin_b;
    theta_sincos(s.theta, &s.cos_theta, &s.sin_theta);
    return s;
  }

  double heave_amplitude_ = 0.0, pitch_amplitude_ = 0.0, frequency_ = 0.0;
  double cos_heave_ = 1.0, sin_heave_ = 0.0, cos_pitch_ = 1.0, sin_pitch_ = 0.0;
};

// Position, velocity and acceleration (crane frame) of a point fixed in the vessel at `p`.
struct PointMotion {
  Eigen::Vector2d position, velocity, acceleration;
};
inline PointMotion VesselPoint(const VesselMotion::State& v, const Eigen::Vector2d& p) {
  // Written in scalars: building short vectors from scalars here cost store-forwarding stalls.
  const double c = v.cos_theta, s = v.sin_theta;
  const double rx = c * p.x() - s * p.y(), rz = s * p.x() + c * p.y();  // R(theta) p
  const double w = v.theta_dot, w2 = v.theta_dot * v.theta_dot;
  PointMotion m;
  m.position.x() = rx;
  m.position.y() = v.z + rz;
  m.velocity.x() = -w * rz;  // theta' J R p, J = R(pi/2)
  m.velocity.y() = v.z_dot + w * rx;
  m.acceleration.x() = -v.theta_ddot * rz - w2 * rx;
  m.acceleration.y() = v.z_ddot + v.theta_ddot * rx - w2 * rz;
  return m;
}

}  // namespace rfekit::crane
