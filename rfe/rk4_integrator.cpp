#include "rfe/rk4_integrator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::rfe {

bool Rk4Options::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(step > 0.0) || !std::isfinite(step)) {
    out << "Rk4Options::step = " << step << " s; expected a finite value > 0";
  } else if (max_steps < 1) {
    out << "Rk4Options::max_steps = " << max_steps << "; expected >= 1";
  } else if (!(integer_tolerance >= 0.0 && integer_tolerance < 0.5)) {
    out << "Rk4Options::integer_tolerance = " << integer_tolerance << "; expected in [0, 0.5)";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

// Continuous extension of the step (Hairer, Norsett & Wanner I, section II.6; order 3):
//   x(t + theta h) = x + h [b1(theta) k1 + b2(theta) (k2 + k3) + b4(theta) k4],
//   b1 = theta - 3/2 theta^2 + 2/3 theta^3, b2 = b3 = theta^2 - 2/3 theta^3,
//   b4 = -1/2 theta^2 + 2/3 theta^3   (theta = 1 gives the RK4 weights 1/6, 1/3, 1/3, 1/6).
class Rk4Integrator::Dense final : public DenseOutput {
 public:
  explicit Dense(const Rk4Integrator& owner) : owner_(owner) {}
  void Set(double t, double h) {
    t_ = t;
    h_ = h;
  }
  double StepBegin() const override { return t_; }
  double StepEnd() const override { return t_ + h_; }
  int Order() const override { return 3; }
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> x) const override {
    const double theta = std::clamp((t - t_) / h_, 0.0, 1.0);
    const double theta2 = theta * theta;
    const double theta3 = theta2 * theta;
    const double b1 = theta - 1.5 * theta2 + (2.0 / 3.0) * theta3;
    const double b2 = theta2 - (2.0 / 3.0) * theta3;
    const double b4 = -0.5 * theta2 + (2.0 / 3.0) * theta3;
    x = owner_.x_old_ + h_ * (b1 * owner_.k1_ + b2 * (owner_.k2_ + owner_.k3_) + b4 * owner_.k4_);
  }

 private:
  const Rk4Integrator& owner_;
  double t_ = 0.0;
  double h_ = 0.0;
};

Rk4Integrator::Rk4Integrator(const Rk4Options& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

void Rk4Integrator::SetStep(double step) {
  Rk4Options options = options_;
  options.step = step;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  options_ = options;
}

void Rk4Integrator::Reserve(int state_size) {
  if (k1_.size() == state_size) return;
  for (Eigen::VectorXd* v : {&k1_, &k2_, &k3_, &k4_, &stage_, &x_old_}) v->setZero(state_size);
}

std::int64_t Rk4Integrator::StepCount(double t0, double t_end) const {
  const double ratio = (t_end - t0) / options_.step;
  const double nearest = std::round(ratio);
  if (std::abs(ratio - nearest) <= options_.integer_tolerance) {
    return static_cast<std::int64_t>(nearest);
  }
  return static_cast<std::int64_t>(std::ceil(ratio));
}

IntegrationSummary Rk4Integrator::Integrate(OdeSystem& system, double t0, double t_end,
                                            Eigen::Ref<Eigen::VectorXd> x,
                                            IntegrationObserver* observer) {
  internal::CheckIntegrateArguments("Rk4Integrator", system, t0, t_end, x);
  IntegrationSummary summary;
  summary.integrator = "rk4";
  summary.t_start = t0;
  summary.t_end = t_end;
  summary.t_final = t0;
  Reserve(static_cast<int>(x.size()));

  const double h = options_.step;
  const std::int64_t n = StepCount(t0, t_end);
  if (n > options_.max_steps) {
    summary.termination = IntegrationTermination::kMaxStepsExceeded;
    std::ostringstream out;
    out << "reaching t_end = " << t_end << " s from t0 = " << t0 << " s at step " << h
        << " s needs " << n << " steps > Rk4Options::max_steps = " << options_.max_steps;
    summary.message = out.str();
    return summary;
  }
  if (observer != nullptr && !observer->OnStep(t0, x, 0, nullptr)) {
    summary.termination = IntegrationTermination::kStoppedByObserver;
    summary.message = "stopped by the observer at t0";
    return summary;
  }

  Dense dense(*this);
  std::int64_t evaluations = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * h;
    const double step = (k + 1 == n) ? t_end - t : h;  // last step lands exactly on t_end
    const double half = 0.5 * step;
    x_old_ = x;  // kept to restore the last accepted state and for the dense output
    bool ok = system.Derivative(t, x, k1_);
    if (ok) {
      stage_ = x + half * k1_;
      ok = system.Derivative(t + half, stage_, k2_);
    }
    if (ok) {
      stage_ = x + half * k2_;
      ok = system.Derivative(t + half, stage_, k3_);
    }
    if (ok) {
      stage_ = x + step * k3_;
      ok = system.Derivative(t + step, stage_, k4_);
    }
    evaluations += 4;
    if (!ok) {
      summary.rhs_evaluations = evaluations;
      summary.steps = k;
      summary.failure_time = t;
      summary.failure_step = k + 1;
      summary.termination = IntegrationTermination::kRhsFailure;
      std::ostringstream out;
      out << "the right-hand side failed in step " << k + 1 << " starting at t = " << t
          << " s (a fixed-step integrator cannot shrink the step)";
      summary.message = out.str();
      return summary;
    }
    x += (step / 6.0) * (k1_ + 2.0 * (k2_ + k3_) + k4_);
    const double t_new = (k + 1 == n) ? t_end : t0 + static_cast<double>(k + 1) * h;
    if (!x.allFinite()) {
      summary.rhs_evaluations = evaluations;
      internal::ReportNonFinite(system, x, t_new, k + 1, &summary);
      x = x_old_;  // return the last finite (accepted) state
      return summary;
    }
    summary.t_final = t_new;
    summary.steps = k + 1;
    summary.last_step_size = step;
    if (observer != nullptr) {
      dense.Set(t, step);
      if (!observer->OnStep(t_new, x, k + 1, &dense)) {
        summary.rhs_evaluations = evaluations;
        summary.termination = IntegrationTermination::kStoppedByObserver;
        std::ostringstream out;
        out << "stopped by the observer at t = " << t_new << " s, step " << k + 1;
        summary.message = out.str();
        return summary;
      }
    }
  }
  summary.rhs_evaluations = evaluations;
  summary.termination = IntegrationTermination::kSuccess;
  summary.message = "reached t_end";
  return summary;
}

}  // namespace rfekit::rfe
