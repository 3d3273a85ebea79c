#include "optim/drive_function.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rfekit::optim {

void DriveFunction::CheckKnots(const Eigen::Ref<const Eigen::VectorXd>& times,
                               const Eigen::Ref<const Eigen::VectorXd>& values) const {
  if (times.size() < 2 || times.size() != values.size()) {
    throw std::invalid_argument("DriveFunction: need at least 2 knots and as many values as times (got " +
                                std::to_string(times.size()) + " times, " + std::to_string(values.size()) +
                                " values)");
  }
  for (Eigen::Index i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || !std::isfinite(values[i])) {
      throw std::invalid_argument("DriveFunction: knot " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(times[i] > times[i - 1])) {
      throw std::invalid_argument("DriveFunction: knot times must increase strictly; t[" + std::to_string(i) +
                                  "] = " + std::to_string(times[i]) + " <= t[" + std::to_string(i - 1) +
                                  "] = " + std::to_string(times[i - 1]));
    }
  }
}

void DriveFunction::SetPiecewiseLinear(const Eigen::Ref<const Eigen::VectorXd>& times,
                                       const Eigen::Ref<const Eigen::VectorXd>& values) {
  CheckKnots(times, values);
  const Eigen::Index p = times.size() - 1;
  times_.resize(p + 1);
  pieces_.resize(p);
  for (Eigen::Index i = 0; i <= p; ++i) times_[i] = times[i];
  for (Eigen::Index i = 0; i < p; ++i) {
    pieces_[i] = {0.0, 0.0, (values[i + 1] - values[i]) / (times[i + 1] - times[i]), values[i]};
  }
  end_value_ = values[p];
  FinishIntegrals();
}

void DriveFunction::SetCubicSpline(const Eigen::Ref<const Eigen::VectorXd>& times,
                                   const Eigen::Ref<const Eigen::VectorXd>& values, EndCondition start,
                                   EndCondition end) {
  CheckKnots(times, values);
  const Eigen::Index p = times.size() - 1;
  if (spline_s_.size() != p + 1) {
    spline_s_.resize(p + 1);
    spline_scratch_.resize(p + 1);
  }
  CubicSplineSecondDerivatives(times, values, start, end, spline_scratch_, spline_s_);
  times_.resize(p + 1);
  pieces_.resize(p);
  for (Eigen::Index i = 0; i <= p; ++i) times_[i] = times[i];
  for (Eigen::Index i = 0; i < p; ++i) {
    // The coefficients of docs/rfe-model.md sec. 8 (piece i spans [t_i, t_{i+1}]).
    const double h = times[i + 1] - times[i];
    const double s0 = spline_s_[i];
    const double s1 = spline_s_[i + 1];
    pieces_[i] = {(s1 - s0) / (6.0 * h), 0.5 * s0, (values[i + 1] - values[i]) / h - h * (2.0 * s0 + s1) / 6.0,
                  values[i]};
  }
  end_value_ = values[p];
  FinishIntegrals();
}

void DriveFunction::Append(const DriveFunction& other) {
  if (other.KnotCount() < 2) throw std::invalid_argument("DriveFunction::Append: the other function is not set");
  if (KnotCount() < 2) {
    times_ = other.times_;
    pieces_ = other.pieces_;
    end_value_ = other.end_value_;
    FinishIntegrals();
    return;
  }
  if (other.times_.front() != times_.back()) {
    throw std::invalid_argument("DriveFunction::Append: first knot " + std::to_string(other.times_.front()) +
                                " s differs from the last knot " + std::to_string(times_.back()) + " s");
  }
  times_.insert(times_.end(), other.times_.begin() + 1, other.times_.end());
  pieces_.insert(pieces_.end(), other.pieces_.begin(), other.pieces_.end());
  end_value_ = other.end_value_;
  FinishIntegrals();
}

void DriveFunction::FinishIntegrals() {
  const std::size_t p = pieces_.size();
  integrals_.resize(p + 1);
  double_integrals_.resize(p + 1);
  integrals_[0] = 0.0;
  double_integrals_[0] = 0.0;
  for (std::size_t i = 0; i < p; ++i) {
    const double h = times_[i + 1] - times_[i];
    const Piece& q = pieces_[i];
    integrals_[i + 1] = integrals_[i] + h * (q.d + h * (q.c / 2.0 + h * (q.b / 3.0 + h * q.a / 4.0)));
    double_integrals_[i + 1] =
        double_integrals_[i] + h * (integrals_[i] + h * (q.d / 2.0 + h * (q.c / 6.0 + h * (q.b / 12.0 + h * q.a / 20.0))));
  }
}

int DriveFunction::Locate(double t, int* cursor) const {
  const int last = static_cast<int>(pieces_.size()) - 1;
  if (cursor != nullptr) {
    int i = std::clamp(*cursor, 0, last);
    while (i < last && t >= times_[i + 1]) ++i;
    while (i > 0 && t < times_[i]) --i;
    *cursor = i;
    return i;
  }
  // Largest i with times_[i] <= t, limited to the last piece.
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const int i = static_cast<int>(it - times_.begin()) - 1;
  return std::clamp(i, 0, last);
}

double DriveFunction::Value(double t, int* cursor) const {
  if (t <= times_.front()) return pieces_.front().d;
  if (t >= times_.back()) return end_value_;
  const int i = Locate(t, cursor);
  const Piece& q = pieces_[i];
  const double tau = t - times_[i];
  return q.d + tau * (q.c + tau * (q.b + tau * q.a));
}

double DriveFunction::Derivative(double t, int* cursor) const {
  if (t < times_.front() || t > times_.back()) return 0.0;
  const int i = Locate(t, cursor);
  const Piece& q = pieces_[i];
  const double tau = t - times_[i];
  return q.c + tau * (2.0 * q.b + tau * 3.0 * q.a);
}

double DriveFunction::SecondDerivative(double t, int* cursor) const {
  if (t < times_.front() || t > times_.back()) return 0.0;
  const int i = Locate(t, cursor);
  const Piece& q = pieces_[i];
  return 2.0 * q.b + 6.0 * q.a * (t - times_[i]);
}

void DriveFunction::Evaluate(double t, double* value, double* derivative, int* cursor) const {
  if (t <= times_.front() || t >= times_.back()) {
    *value = t <= times_.front() ? pieces_.front().d : end_value_;
    *derivative = 0.0;
    if (t == times_.front() || t == times_.back()) *derivative = Derivative(t, cursor);
    return;
  }
  const int i = Locate(t, cursor);
  const Piece& q = pieces_[i];
  const double tau = t - times_[i];
  *value = q.d + tau * (q.c + tau * (q.b + tau * q.a));
  *derivative = q.c + tau * (2.0 * q.b + tau * 3.0 * q.a);
}

double DriveFunction::Integral(double t, int* cursor) const {
  if (t <= times_.front()) return (t - times_.front()) * pieces_.front().d;
  if (t >= times_.back()) return integrals_.back() + (t - times_.back()) * end_value_;
  const int i = Locate(t, cursor);
  const Piece& q = pieces_[i];
  const double tau = t - times_[i];
  return integrals_[i] + tau * (q.d + tau * (q.c / 2.0 + tau * (q.b / 3.0 + tau * q.a / 4.0)));
}

double DriveFunction::DoubleIntegral(double t, int* cursor) const {
  // Antiderivative of Integral(): on piece i, I_i + tau (d + tau (c/2 + tau (b/3 + tau a/4))) integrates
  // to J_i + tau (I_i + tau (d/2 + tau (c/6 + tau (b/12 + tau a/20)))).
  if (t <= times_.front()) {
    const double tau = t - times_.front();
    return 0.5 * tau * tau * pieces_.front().d;
  }
  if (t >= times_.back()) {
    const double tau = t - times_.back();
    return double_integrals_.back() + tau * (integrals_.back() + 0.5 * tau * end_value_);
  }
  const int i = Locate(t, cursor);
  const Piece& q = pieces_[i];
  const double tau = t - times_[i];
  return double_integrals_[i] +
         tau * (integrals_[i] + tau * (q.d / 2.0 + tau * (q.c / 6.0 + tau * (q.b / 12.0 + tau * q.a / 20.0))));
}

}  // namespace rfekit::optim
