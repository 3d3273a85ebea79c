#pragma once
// Parameters of the A-frame offshore crane holding its load still while the vessel heaves and
// pitches (the paper's part II; docs/aframe-crane.md). Plain data read from a model file; every
// default here is written out in examples/aframe.toml. SI units throughout (angles in rad here,
// in degrees in the file).

#include <numbers>
#include <string>

#include <Eigen/Core>

#include "optim/nodal_layout.h"
#include "rfe/beam.h"

namespace rfekit::crane::aframe {

inline constexpr double kDegree = std::numbers::pi / 180.0;

// The vessel's prescribed motion: z_v = r_h sin(w t + beta_h), theta_v = theta_a sin(w t + beta_p).
struct VesselParams {
  double heave_amplitude = 1.0;          // m, r_h
  double pitch_amplitude = 3.0 * kDegree;  // rad, theta_a (file: degrees)
  double frequency = 0.8;                // rad/s, w
  double heave_phase = 0.0;              // rad, beta_h (file: degrees)
  double pitch_phase = 90.0 * kDegree;   // rad, beta_p (file: degrees)
};

// The A-frame: a beam hinged on deck at H, leaning by gamma from the vessel's vertical (positive
// astern, over the water), luffed kinematically by its cylinders. Its height is the boom's length.
struct FrameParams {
  Eigen::Vector2d hinge{25.0, 3.0};  // m, H in the vessel's frame (x astern, z up)
  double angle = 10.0 * kDegree;     // rad, gamma_0 at t = 0
  double min_angle = -25.0 * kDegree;  // rad, gamma_min
  double max_angle = 25.0 * kDegree;   // rad, gamma_max
  double max_rate = 0.15;            // rad/s, |gamma'| limit
};

struct WinchParams {
  Eigen::Vector2d drum{18.0, 4.0};  // m, W in the vessel's frame: the rope's departure point
  double radius = 0.5;              // m, r_b
  double inertia = 2e3;             // kg m^2, J_b reduced to the drum shaft
  double max_rope_speed = 1.5;      // m/s, |r_b alpha'| limit
  double min_torque = 0.0;          // -, in units of m_N g r_b: drum torque limits
  double max_torque = 2.0;          // -
};

struct RopeParams {
  double EA = 6e7;               // N, E_r A_r
  double damping_time = 0.01;    // s, beta_r (b_r = beta_r k_r)
  double free_length = 15.0;     // m, unstretched rope below the sheave at t = 0
  double min_tension = 0.1;      // -, S_min in units of m_N g: the rope never goes slack
};

struct LoadParams {
  double mass = 5000.0;  // kg, m_N
  double drag = 0.0;     // N s/m, c_d of a linear drag m_N r_N'' = ... - c_d r_N'
};

// Both drives on uniform nodes over [0, T]: gamma'' (the cylinders) and alpha'' (the winch).
struct MotionParams {
  double duration = 16.0;        // s, T: the window in which the load is held still
  int gamma_intervals = 16;      // p_gamma
  int alpha_intervals = 16;      // p_alpha
  double max_gamma_acceleration = 0.2;  // rad/s^2, bound on the nodal gamma''
  double max_alpha_acceleration = 4.0;  // rad/s^2, bound on the nodal alpha''
  optim::DriveInterpolation interpolation = optim::DriveInterpolation::kPiecewiseLinear;
  // "zero": gamma'(0) = alpha'(0) = 0 (the compensation starts at t = 0); "free": both are two
  // more decision variables (it may already run when the window opens).
  bool free_initial_rates = false;
};

struct IntegrationParams {
  double dt = 1e-3;         // s, RK4 step of the reduced models
  double output_dt = 0.02;  // s, trajectory output interval
};

struct AFrameParams {
  std::string name = "aframe";
  double gravity = 9.81;  // m/s^2
  rfe::BeamSpec boom = DefaultBoom();
  VesselParams vessel;
  FrameParams frame;
  WinchParams winch;
  RopeParams rope;
  LoadParams load;
  MotionParams motion;
  IntegrationParams integration;

  // A 10 m A-frame beam: EI = 6e9 N m^2, 300 kg/m, 500 kg at the top (sheave and head), 2 %
  // damping, 20 elements.
  static rfe::BeamSpec DefaultBoom() {
    rfe::BeamSpec b;
    b.elements = 20;
    rfe::BeamSection s;
    s.length = 10.0;
    s.EI = 6e9;
    s.mass_per_length = 300.0;
    b.sections.push_back(s);
    b.point_masses.push_back({10.0, 500.0, 0.0});
    b.damping_ratio = 0.02;
    return b;
  }
};

}  // namespace rfekit::crane::aframe
