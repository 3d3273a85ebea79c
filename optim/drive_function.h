#pragma once
// A drive function M(t) (torque, force or prescribed acceleration) as a piecewise cubic on knots:
// piecewise linear (paper eq. 21) or cubic spline (eqs. 8-10). Cheap to evaluate inside a
// right-hand side: evaluation allocates nothing and, with a caller-kept cursor, locating the
// interval at monotonically increasing t is O(1) amortised.

#include <vector>

#include <Eigen/Dense>

#include "optim/cubic_spline.h"

namespace rfekit::optim {

class DriveFunction {
 public:
  DriveFunction() = default;

  // Piecewise linear through (times_i, values_i), paper eq. (21). p+1 >= 2 knots, strictly
  // increasing finite times [s]. Reuses the storage of earlier calls (no allocation when the
  // knot count does not grow). Throws std::invalid_argument on bad knots.
  void SetPiecewiseLinear(const Eigen::Ref<const Eigen::VectorXd>& times,
                          const Eigen::Ref<const Eigen::VectorXd>& values);

  // Cubic spline through (times_i, values_i), eqs. (8)-(10), with the given end conditions.
  // Same requirements and storage reuse as SetPiecewiseLinear.
  void SetCubicSpline(const Eigen::Ref<const Eigen::VectorXd>& times,
                      const Eigen::Ref<const Eigen::VectorXd>& values, EndCondition start,
                      EndCondition end);

  // Appends the pieces of `other` after the last knot of this function; other's first knot must
  // equal this function's last knot (values may differ: a jump is allowed but then the function
  // is discontinuous). Used to glue the three phases. No allocation if capacity suffices.
  void Append(const DriveFunction& other);

  // Number of knots (p + 1); 0 when not set.
  int KnotCount() const { return static_cast<int>(times_.size()); }
  double StartTime() const { return times_.front(); }  // t_0 [s]
  double EndTime() const { return times_.back(); }     // t_p [s]
  const std::vector<double>& Times() const { return times_; }

  // Value M(t), derivative M'(t) and integral of M over [t_0, t]. Outside [t_0, t_p] the function
  // is held constant at its end value (derivative 0, integral grows linearly).
  // `cursor` (optional): an interval index kept by the caller between calls (start it at 0);
  // it makes evaluation at increasing t O(1) amortised. Without it, a binary search is used.
  double Value(double t, int* cursor = nullptr) const;
  double Derivative(double t, int* cursor = nullptr) const;
  double SecondDerivative(double t, int* cursor = nullptr) const;
  double Integral(double t, int* cursor = nullptr) const;
  // Repeated integral integral_{t_0}^{t} integral_{t_0}^{s} M dtau ds [unit s^2], exact on every
  // piece (e.g. an angle from a prescribed acceleration); continued outside [t_0, t_p] like Integral.
  double DoubleIntegral(double t, int* cursor = nullptr) const;
  // Value and derivative together (one interval search).
  void Evaluate(double t, double* value, double* derivative, int* cursor = nullptr) const;

 private:
  // Piece i covers [times_[i], times_[i+1]]: M = d + tau (c + tau (b + tau a)), tau = t - times_[i].
  struct Piece {
    double a;  // cubic coefficient [unit/s^3]
    double b;  // quadratic coefficient [unit/s^2]
    double c;  // slope at the left knot [unit/s]
    double d;  // value at the left knot [unit]
  };
  int Locate(double t, int* cursor) const;  // piece index for t inside [t_0, t_p]
  void CheckKnots(const Eigen::Ref<const Eigen::VectorXd>& times,
                  const Eigen::Ref<const Eigen::VectorXd>& values) const;
  void FinishIntegrals();  // cumulative (repeated) integrals at the knots

  std::vector<double> times_;       // knots t_0..t_p [s]
  std::vector<Piece> pieces_;       // p pieces
  std::vector<double> integrals_;   // integral over [t_0, t_i], i = 0..p [unit s]
  std::vector<double> double_integrals_;  // repeated integral over [t_0, t_i], i = 0..p [unit s^2]
  double end_value_ = 0.0;          // M(t_p) [unit]
  Eigen::VectorXd spline_scratch_;  // Thomas algorithm work space
  Eigen::VectorXd spline_s_;        // knot second derivatives
};

}  // namespace rfekit::optim
