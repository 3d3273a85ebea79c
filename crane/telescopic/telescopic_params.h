#pragma once
// Parameters of the telescopic truck crane slewing its load to a target with no residual sway
// (the paper's part II; docs/telescopic-crane.md). Plain data read from a model file; every
// default here is written out in examples/telescopic.toml. SI units throughout (angles in rad
// here, in degrees in the file).

#include <numbers>
#include <string>

#include <Eigen/Core>

#include "optim/nodal_layout.h"
#include "rfe/beam.h"

namespace rfekit::crane::telescopic {

inline constexpr double kDegree = std::numbers::pi / 180.0;

// The upper structure turns by the slewing angle psi about the vertical axis z; the boom is
// clamped at its foot A (in the upper structure's frame {U}) at a fixed luffing angle theta (the
// luffing cylinder is locked while slewing).
struct SlewingParams {
  Eigen::Vector3d foot{1.5, 0.0, 2.5};  // m, A in {U} (x along the boom's horizontal direction)
  double luffing_angle = 50.0 * kDegree;  // rad, theta of the boom axis above the horizontal
  double target = 90.0 * kDegree;         // rad, psi_T: the slewing angle at T
  double max_rate = 0.25;                 // rad/s, |psi'| limit
  double max_acceleration = 0.2;          // rad/s^2, bound on the nodal psi''
  double inertia = 4e4;                   // kg m^2, J_s of the upper structure about z
  double damping = 0.0;                   // N m s/rad, b_s of the slewing drive
  // The slewing torque variant ("torque": the drive is the torque M on the upper structure,
  // psi a coordinate): |M| <= max_torque (nodal bounds), and the end conditions, which the torque
  // cannot meet exactly, as constraints |psi(T) - psi_T| <= angle_tolerance and
  // |psi'(T)| <= rate_tolerance. In the acceleration variant max_torque bounds the torque the
  // prescribed slew needs.
  double max_torque = 4.0e5;              // N m, |M| limit
  double angle_tolerance = 0.1 * kDegree;  // rad, on psi(T)
  double rate_tolerance = 1e-4;           // rad/s, on psi'(T)
};

// The hoist rope: one fall from the tip sheave T to the load, drum held while slewing.
struct RopeParams {
  double EA = 2.0e7;           // N, E_r A_r
  double damping_time = 0.01;  // s, beta_r (b_r = beta_r k_r)
  double length = 12.0;        // m, l_u: unstretched length from the sheave to the load
};

struct LoadParams {
  double mass = 2000.0;      // kg, m_N
  double air_damping = 0.0;  // N s/m, c_a of m_N r_N'' = ... - c_a r_N'
};

// The three-phase slew (as the paper's lift): start-up [0, t_R] in n1 sub-intervals, coasting
// [t_R, t_H] at psi'' = 0, braking [t_H, T] in n2 sub-intervals; after T the drive is zero and
// the residual sway is observed over [T, T + T_obs].
struct MotionParams {
  double t_R = 4.0;           // s, end of start-up
  double t_H = 8.0;           // s, start of braking
  double T = 12.0;            // s, end of the slew
  int n1 = 4;                 // start-up sub-intervals
  int n2 = 4;                 // braking sub-intervals
  double observation = 15.0;  // s, T_obs
  optim::DriveInterpolation interpolation = optim::DriveInterpolation::kPiecewiseLinear;
};

struct IntegrationParams {
  double dt = 1e-3;         // s, RK4 step
  double output_dt = 0.02;  // s, trajectory output interval
};

struct TelescopicParams {
  std::string name = "telescopic";
  double gravity = 9.81;  // m/s^2
  rfe::BeamSpec boom = DefaultBoom();
  SlewingParams slewing;
  RopeParams rope;
  LoadParams load;
  MotionParams motion;
  IntegrationParams integration;

  // The boom's extended length along its axis (the sections minus their overlaps), m.
  double BoomLength() const { return boom.Length(); }

  // Four telescopic sections from the base, lengths 10.5, 9, 8, 7 m (30 m extended with the
  // overlaps of 1.5 m each), EI 2.4e9 ... 0.5e9 N m^2, EI_lateral 1.6e9 ... 0.33e9 N m^2, GJ
  // 9e8 ... 1.8e8 N m^2, 230 ... 110 kg/m, a 300 kg head at the tip, 2 % damping, 30 elements.
  static rfe::BeamSpec DefaultBoom();
};

}  // namespace rfekit::crane::telescopic
