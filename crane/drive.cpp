#include "crane/drive.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace rfekit::crane {

PiecewiseLinearDrive::PiecewiseLinearDrive(std::vector<double> times, std::vector<double> values)
    : times_(std::move(times)), values_(std::move(values)) {
  if (times_.empty() || times_.size() != values_.size()) {
    throw std::invalid_argument("PiecewiseLinearDrive: need as many values as times (got " +
                                std::to_string(times_.size()) + " times, " +
                                std::to_string(values_.size()) + " values, at least 1)");
  }
  for (std::size_t i = 1; i < times_.size(); ++i) {
    if (!(times_[i] > times_[i - 1])) {
      throw std::invalid_argument("PiecewiseLinearDrive: times must increase strictly (times[" +
                                  std::to_string(i) + "] = " + std::to_string(times_[i]) +
                                  " after " + std::to_string(times_[i - 1]) + ")");
    }
  }
}

double PiecewiseLinearDrive::Value(double t) const {
  if (t <= times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  // Few nodes (n1 + n2 + 2 ~ 9): a linear scan beats a binary search and keeps Value() const.
  std::size_t i = 1;
  while (times_[i] < t) ++i;
  const double s = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return values_[i - 1] + s * (values_[i] - values_[i - 1]);
}

std::vector<double> LiftNodeTimes(const LiftParams& lift) {
  if (lift.n1 < 1 || lift.n2 < 1) {
    throw std::invalid_argument("LiftNodeTimes: n1 and n2 must be >= 1 (got n1 = " +
                                std::to_string(lift.n1) + ", n2 = " + std::to_string(lift.n2) + ")");
  }
  if (!(lift.t_A < lift.t_R && lift.t_R <= lift.t_H && lift.t_H < lift.t_B)) {
    throw std::invalid_argument("LiftNodeTimes: need t_A < t_R <= t_H < t_B");
  }
  std::vector<double> t;
  for (int i = 0; i <= lift.n1; ++i) t.push_back(lift.t_A + i * (lift.t_R - lift.t_A) / lift.n1);
  // With t_R == t_H the steady phase is empty and its node coincides with t_R: drop it.
  if (lift.t_H > lift.t_R) t.push_back(lift.t_H);
  for (int j = 1; j <= lift.n2; ++j) t.push_back(lift.t_H + j * (lift.t_B - lift.t_H) / lift.n2);
  return t;
}

PiecewiseLinearDrive LiftDrive(const LiftParams& lift, const std::vector<double>& decision,
                               double scale) {
  const std::size_t expected = static_cast<std::size_t>(lift.n1 + lift.n2 + 1);
  if (decision.size() != expected) {
    throw std::invalid_argument("LiftDrive: expected n1 + n2 + 1 = " + std::to_string(expected) +
                                " decision values, got " + std::to_string(decision.size()));
  }
  std::vector<double> times = LiftNodeTimes(lift);
  std::vector<double> values;
  for (int i = 0; i <= lift.n1; ++i) values.push_back(scale * decision[i]);
  if (lift.t_H > lift.t_R) values.push_back(scale * decision[lift.n1]);  // steady phase, eq. (21)
  for (int j = 1; j <= lift.n2; ++j) values.push_back(scale * decision[lift.n1 + j]);
  return PiecewiseLinearDrive(std::move(times), std::move(values));
}

PiecewiseLinearDrive InitialTorqueDrive(const OnshoreCraneParams& params) {
  const double m_st = params.load.mass * params.gravity * params.winch.radius;
  return LiftDrive(params.lift, params.torque_drive.initial, m_st);
}

PiecewiseLinearDrive InitialAccelerationDrive(const OnshoreCraneParams& params) {
  const LiftParams& lift = params.lift;
  if (!params.acceleration_drive.initial.empty()) {
    return LiftDrive(lift, params.acceleration_drive.initial, 1.0);
  }
  // Trapezoid on the three-phase nodes: start-up nodes 0..n1-1 at +a and node n1 at 0 (so the
  // steady phase has alpha'' = 0), braking nodes 1..n2 at -b. The areas under the piecewise-linear
  // alpha'' are a (t_R - t_A)(n1 - 1/2)/n1 and b (t_B - t_H)(n2 - 1/2)/n2; both must equal the drum
  // speed v / r_b, so that alpha'(t_B) = 0 exactly.
  const double speed = params.acceleration_drive.rope_speed / params.winch.radius;  // rad/s
  const double a = speed / ((lift.t_R - lift.t_A) * (lift.n1 - 0.5) / lift.n1);
  const double b = speed / ((lift.t_B - lift.t_H) * (lift.n2 - 0.5) / lift.n2);
  std::vector<double> decision;
  for (int i = 0; i < lift.n1; ++i) decision.push_back(a);
  decision.push_back(0.0);
  for (int j = 0; j < lift.n2; ++j) decision.push_back(-b);
  return LiftDrive(lift, decision, 1.0);
}

}  // namespace rfekit::crane
