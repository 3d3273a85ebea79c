#pragma once
// Parameters of the onshore boom crane lifting a load off a heaving ship deck (docs/onshore-crane.md;
// the paper's part I). Plain data read from a model file; every default here is written out in
// examples/onshore.toml (the built-in model). SI units throughout.

#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/three_phase_layout.h"
#include "rfe/beam.h"

namespace rfekit::crane::onshore {

// Luffing rope (tackle) from a fixed mast-top anchor P_L to the boom tip: tension-only
// spring-damper; its unstretched length is set by static equilibrium at phi0.
struct LuffingRopeParams {
  Eigen::Vector2d anchor{-5.0, 12.0};  // m, P_L in the crane frame (origin at the foot pin O)
  double stiffness = 5e6;              // N/m, k_L
  double damping = 5e4;                // N s/m, b_L
};

// Winch drum on the base.
struct WinchParams {
  Eigen::Vector2d drum{-3.0, 2.0};  // m, rope departure point D of the drum
  double radius = 0.4;              // m, r_b
  double inertia = 1.5e4;           // kg m^2, J_b reduced to the drum shaft (motor and gear included)
  double viscous_damping = 0.0;     // N m s, b_alpha (bearing/gear losses)
};

// Single-fall hoist rope drum -> tip sheave -> load: k_r = EA / l_u, b_r = beta_r k_r.
struct HoistRopeParams {
  double EA = 3.9e7;           // N, E_r A_r
  double damping_time = 0.01;  // s, beta_r
};

struct LoadParams {
  double mass = 1e4;  // kg, m_N
};

// Ship deck: y_d(t) = mean_level + heave_amplitude sin(heave_frequency t + heave_phase), (15),
// unilateral compliant contact with the load and regularised Coulomb friction.
struct DeckParams {
  double mean_level = -3.0;                          // m, y_d0
  double heave_amplitude = 1.0;                      // m, r_d
  double heave_frequency = 0.8;                      // rad/s, omega
  double heave_phase = std::numbers::pi / 2.0;       // rad, beta
  double contact_stiffness = 1e7;                    // N/m, k_c
  double contact_damping = 1.26e5;                   // N s/m, b_c
  double friction_coefficient = 0.3;                 // -, mu
  double friction_velocity = 0.01;                   // m/s, v_eps of the tanh regularisation
};

// The lifting interval and its three phases (start-up, steady, braking), and the constraints.
struct LiftParams {
  double t_A = 0.0;  // s, start of the lift
  double t_R = 3.0;  // s, end of start-up
  double t_H = 6.0;  // s, start of braking
  double t_B = 9.0;  // s, end of the lift
  int n1 = 4;        // start-up sub-intervals
  int n2 = 3;        // braking sub-intervals
  double y_min = 0.0;                  // m, (18) y_N(t_B) >= y_min
  double rope_speed_tolerance = 0.05;  // m/s, (19) |r_b alpha'(t_B)| <= tolerance
  bool no_recontact = false;           // optional constraint: no deck contact after lift-off
};

using optim::DriveInterpolation;

// Variant 1: drum torque M(t), nodal values in units of the static holding torque m_N g r_b.
struct TorqueDriveParams {
  std::vector<double> initial{0.05, 0.05, 1.0, 1.0, 1.0, 0.9, 0.8, 0.7};  // -, n1 + n2 + 1 values
  double min = 0.0;  // -, M_min / (m_N g r_b), (20)
  double max = 1.8;  // -, M_max / (m_N g r_b), (20)
  DriveInterpolation interpolation = DriveInterpolation::kPiecewiseLinear;
};

// Variant 2: drum angular acceleration alpha''(t), nodal values in rad/s^2.
struct AccelerationDriveParams {
  // The initial drive is a naive trapezoid reaching this rope speed; when `initial` is non-empty
  // it is used instead (n1 + n2 + 1 values, rad/s^2).
  double rope_speed = 0.5;         // m/s
  std::vector<double> initial;     // rad/s^2
  double min = -2.0;               // rad/s^2, bound on nodal values
  double max = 2.0;                // rad/s^2
  DriveInterpolation interpolation = DriveInterpolation::kPiecewiseLinear;
};

struct IntegrationParams {
  double dt = 1e-3;          // s, RK4 step of the reduced models
  double output_dt = 0.01;   // s, trajectory output interval
};

struct OnshoreCraneParams {
  std::string name = "onshore";
  double gravity = 9.81;                         // m/s^2
  double phi0 = 60.0 * std::numbers::pi / 180.0;  // rad, luffing angle at t_A (file: degrees)
  rfe::BeamSpec boom = DefaultBoom();
  LuffingRopeParams luffing;
  WinchParams winch;
  HoistRopeParams rope;
  LoadParams load;
  DeckParams deck;
  LiftParams lift;
  TorqueDriveParams torque_drive;
  AccelerationDriveParams acceleration_drive;
  IntegrationParams integration;

  // L = 30 m, 8000 kg uniform + 500 kg at the tip, EI = 1.5e9 N m^2, 2 % damping.
  static rfe::BeamSpec DefaultBoom() {
    rfe::BeamSpec b;
    b.elements = 20;
    rfe::BeamSection s;
    s.length = 30.0;
    s.EI = 1.5e9;
    s.mass_per_length = 8000.0 / 30.0;
    b.sections.push_back(s);
    b.point_masses.push_back({30.0, 500.0, 0.0});
    b.damping_ratio = 0.02;
    return b;
  }
};

}  // namespace rfekit::crane::onshore
