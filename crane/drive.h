#pragma once
// The drive seen by a crane model: one scalar function of time, either the drum torque M(t)
// (variant 1, N m) or the prescribed drum angular acceleration alpha''(t) (variant 2, rad/s^2).
// crane/ does not depend on optim/: the tools layer adapts optim's drive parameterisations to
// this interface. Value() is called from the right-hand side, so it must be cheap, must not
// allocate, and must be safe to call concurrently (it is const).

#include <vector>

#include "crane/onshore_params.h"

namespace rfekit::crane {

class Drive {
 public:
  virtual ~Drive() = default;
  virtual double Value(double t) const = 0;  // N m (torque variant) or rad/s^2 (acceleration)
};

// M(t) = value for all t.
class ConstantDrive final : public Drive {
 public:
  explicit ConstantDrive(double value) : value_(value) {}
  double Value(double) const override { return value_; }

 private:
  double value_;
};

// Piecewise-linear interpolation of (times, values), held constant outside [times.front(),
// times.back()] (seed eq. 21/22). Throws std::invalid_argument unless the times are strictly
// increasing and the sizes match (at least one node).
class PiecewiseLinearDrive final : public Drive {
 public:
  PiecewiseLinearDrive(std::vector<double> times, std::vector<double> values);
  double Value(double t) const override;
  const std::vector<double>& Times() const { return times_; }
  const std::vector<double>& Values() const { return values_; }

 private:
  std::vector<double> times_;   // s
  std::vector<double> values_;  // unit of the drive
};

// Node times of the three-phase lift (MODELS.md 1.3): t_i = t_A + i (t_R - t_A)/n1 (i = 0..n1),
// t_{n1+1} = t_H, t_{n1+1+j} = t_H + j (t_B - t_H)/n2 (j = 1..n2): n1 + n2 + 2 values.
std::vector<double> LiftNodeTimes(const LiftParams& lift);

// The piecewise-linear three-phase drive from the n1 + n2 + 1 decision values
// [M_0..M_{n1}, M_{n1+2}..M_{n1+n2+1}] (the node at t_H repeats M_{n1}), each multiplied by
// `scale` (e.g. m_N g r_b for torques given in units of the static holding torque).
// Throws std::invalid_argument when the number of values is not n1 + n2 + 1.
PiecewiseLinearDrive LiftDrive(const LiftParams& lift, const std::vector<double>& decision,
                               double scale);

// The model's initial torque drive: params.torque_drive.initial in units of m_N g r_b (N m).
PiecewiseLinearDrive InitialTorqueDrive(const OnshoreCraneParams& params);

// The model's initial acceleration drive (rad/s^2): params.acceleration_drive.initial when given,
// otherwise the naive trapezoid of DESIGN.md 5.1 — constant drum acceleration over the start-up
// phase up to the rope speed `rope_speed`, constant speed, constant deceleration over the braking
// phase to rest at t_B — written on the same three-phase nodes.
PiecewiseLinearDrive InitialAccelerationDrive(const OnshoreCraneParams& params);

}  // namespace rfekit::crane
