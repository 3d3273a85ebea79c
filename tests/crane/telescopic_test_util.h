#pragma once
// Shared pieces of the telescopic crane's tests: a metric of a result by name, and an observer
// of the whole crane's energy and angular-momentum balances along an integration.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crane/crane_model.h"
#include "crane/simulator.h"
#include "crane/telescopic/telescopic_model.h"
#include "rfe/integrator.h"

namespace rfekit::crane::telescopic::testing {

// The metric `name` of a result (a test failure and NaN when it has none).
inline double Metric(const SimulationResult& r, const std::string& name) {
  for (const MetricValue& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return std::nan("");
}

// Records after every accepted step the largest deviations of
//   the total energy E from E(0) + W_drive - W_dissipated, and
//   L_z (angular momentum about the slewing axis) from L_z(0) + the impulse of M - b_s psi'
// (the only moments about that axis with the crane's c_a = 0), with W_drive the work of
// `slewing_power` (M psi'), W_dissipated that of `dissipation`, both and the impulse by the
// trapezoid rule over the steps; and the largest kinetic energy and |L_z| as scales.
class BalanceObserver final : public rfe::IntegrationObserver {
 public:
  BalanceObserver(System* system, int outputs, double slewing_damping)
      : system_(system), e_(static_cast<int>(kEnergyCount)), y_(outputs), b_(slewing_damping) {}
  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
              const rfe::DenseOutput* /*dense*/) override {
    system_->Energies(t, x, e_);
    system_->Outputs(t, x, y_);
    const double drive = y_[kSlewPower], dissipation = y_[kDissipation];
    const double moment = y_[kSlewTorque] - b_ * y_[kPsiDot];
    if (step > 0) {
      const double half = 0.5 * (t - t_);
      drive_work_ += half * (drive + drive_);
      dissipated_work_ += half * (dissipation + dissipation_);
      impulse_ += half * (moment + moment_);
    } else {
      e0_ = e_.sum();
      l0_ = y_[kAngularMomentum];
    }
    t_ = t;
    drive_ = drive;
    dissipation_ = dissipation;
    moment_ = moment;
    energy_error_ =
        std::max(energy_error_, std::abs(e_.sum() - e0_ - (drive_work_ - dissipated_work_)));
    momentum_error_ = std::max(momentum_error_, std::abs(y_[kAngularMomentum] - l0_ - impulse_));
    largest_kinetic_ = std::max(largest_kinetic_, e_[kKinetic]);
    largest_momentum_ = std::max(largest_momentum_, std::abs(y_[kAngularMomentum]));
    return true;
  }
  double energy_error_ = 0.0, momentum_error_ = 0.0;       // J, N m s
  double drive_work_ = 0.0, dissipated_work_ = 0.0;        // J
  double largest_kinetic_ = 0.0, largest_momentum_ = 0.0;  // J, N m s

 private:
  System* system_;
  Eigen::VectorXd e_, y_;
  double b_;  // N m s/rad
  double t_ = 0.0, drive_ = 0.0, dissipation_ = 0.0, moment_ = 0.0, impulse_ = 0.0, e0_ = 0.0,
         l0_ = 0.0;
};

}  // namespace rfekit::crane::telescopic::testing
