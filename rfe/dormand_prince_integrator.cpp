#include "rfe/dormand_prince_integrator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rfekit::rfe {
namespace {

// Dormand-Prince 5(4) tableau (Hairer, Norsett & Wanner I, table II.5.2).
constexpr double kC2 = 1.0 / 5.0, kC3 = 3.0 / 10.0, kC4 = 4.0 / 5.0, kC5 = 8.0 / 9.0;
constexpr double kA21 = 1.0 / 5.0;
constexpr double kA31 = 3.0 / 40.0, kA32 = 9.0 / 40.0;
constexpr double kA41 = 44.0 / 45.0, kA42 = -56.0 / 15.0, kA43 = 32.0 / 9.0;
constexpr double kA51 = 19372.0 / 6561.0, kA52 = -25360.0 / 2187.0, kA53 = 64448.0 / 6561.0,
                 kA54 = -212.0 / 729.0;
constexpr double kA61 = 9017.0 / 3168.0, kA62 = -355.0 / 33.0, kA63 = 46732.0 / 5247.0,
                 kA64 = 49.0 / 176.0, kA65 = -5103.0 / 18656.0;
// 5th-order weights (= row 7, FSAL).
constexpr double kA71 = 35.0 / 384.0, kA73 = 500.0 / 1113.0, kA74 = 125.0 / 192.0,
                 kA75 = -2187.0 / 6784.0, kA76 = 11.0 / 84.0;
// Error coefficients b5 - b4 (DOPRI5's e1..e7).
constexpr double kE1 = 71.0 / 57600.0, kE3 = -71.0 / 16695.0, kE4 = 71.0 / 1920.0,
                 kE5 = -17253.0 / 339200.0, kE6 = 22.0 / 525.0, kE7 = -1.0 / 40.0;
// Dense output coefficients (DOPRI5's d1..d7, Shampine 1986).
constexpr double kD1 = -12715105075.0 / 11282082432.0, kD3 = 87487479700.0 / 32700410799.0,
                 kD4 = -10690763975.0 / 1880347072.0, kD5 = 701980252875.0 / 199316789632.0,
                 kD6 = -1453857185.0 / 822651844.0, kD7 = 69997945.0 / 29380423.0;

constexpr double kEps = std::numeric_limits<double>::epsilon();

}  // namespace

bool DormandPrinceOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(rtol >= 0.0) || !std::isfinite(rtol)) {
    out << "DormandPrinceOptions::rtol = " << rtol << "; expected finite >= 0";
  } else if (!(atol > 0.0) || !std::isfinite(atol)) {
    out << "DormandPrinceOptions::atol = " << atol
        << "; expected finite > 0 (it keeps the error weights positive where x = 0)";
  } else if (rtol_vector.size() > 0 && !(rtol_vector.array() >= 0.0).all()) {
    out << "DormandPrinceOptions::rtol_vector has a negative or NaN entry; expected all >= 0";
  } else if (atol_vector.size() > 0 && !(atol_vector.array() > 0.0).all()) {
    out << "DormandPrinceOptions::atol_vector has an entry <= 0 or NaN; expected all > 0";
  } else if (!(initial_step >= 0.0) || !std::isfinite(initial_step)) {
    out << "DormandPrinceOptions::initial_step = " << initial_step
        << " s; expected finite >= 0 (0 = automatic)";
  } else if (!(max_step > 0.0)) {
    out << "DormandPrinceOptions::max_step = " << max_step << " s; expected > 0";
  } else if (!(min_step >= 0.0) || !(min_step < max_step)) {
    out << "DormandPrinceOptions::min_step = " << min_step << " s; expected in [0, max_step)";
  } else if (max_steps < 1) {
    out << "DormandPrinceOptions::max_steps = " << max_steps << "; expected >= 1";
  } else if (!(safety > 0.0 && safety < 1.0)) {
    out << "DormandPrinceOptions::safety = " << safety << "; expected in (0, 1)";
  } else if (!(min_factor > 0.0 && min_factor < 1.0)) {
    out << "DormandPrinceOptions::min_factor = " << min_factor << "; expected in (0, 1)";
  } else if (!(max_factor > 1.0) || !std::isfinite(max_factor)) {
    out << "DormandPrinceOptions::max_factor = " << max_factor << "; expected finite > 1";
  } else if (!(pi_beta >= 0.0 && pi_beta < 0.2)) {
    out << "DormandPrinceOptions::pi_beta = " << pi_beta << "; expected in [0, 0.2)";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

// CONTD5 of DOPRI5: x(t_old + theta h) = x_old + theta (dx + theta1 (b + theta (dx - h k7 - b +
// theta1 r5))) with dx = x_new - x_old, b = h k1 - dx, r5 = h sum d_i k_i, theta1 = 1 - theta.
class DormandPrinceIntegrator::Dense final : public DenseOutput {
 public:
  explicit Dense(DormandPrinceIntegrator& owner) : owner_(owner) {}
  void Set(double t, double h) {
    t_ = t;
    h_ = h;
    have_r5_ = false;
  }
  double StepBegin() const override { return t_; }
  double StepEnd() const override { return t_ + h_; }
  int Order() const override { return 4; }
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> x) const override {
    DormandPrinceIntegrator& o = owner_;
    if (!have_r5_) {  // computed once per step, on the first request
      o.cont_ =
          h_ * (kD1 * o.k1_ + kD3 * o.k3_ + kD4 * o.k4_ + kD5 * o.k5_ + kD6 * o.k6_ + kD7 * o.k7_);
      have_r5_ = true;
    }
    const double theta = std::clamp((t - t_) / h_, 0.0, 1.0);
    const double theta1 = 1.0 - theta;
    // stage_ is free once the step is accepted: dx there.
    o.stage_ = o.x_new_ - o.x_;
    x = o.x_ + theta * (o.stage_ + theta1 * ((h_ * o.k1_ - o.stage_) +
                                             theta * ((2.0 * o.stage_ - h_ * (o.k7_ + o.k1_)) +
                                                      theta1 * o.cont_)));
  }

 private:
  DormandPrinceIntegrator& owner_;
  double t_ = 0.0;
  double h_ = 0.0;
  mutable bool have_r5_ = false;
};

DormandPrinceIntegrator::DormandPrinceIntegrator(const DormandPrinceOptions& options)
    : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

void DormandPrinceIntegrator::Reserve(int n) {
  if (x_.size() == n) return;
  for (Eigen::VectorXd* v : {&x_, &x_new_, &stage_, &error_, &k1_, &k2_, &k3_, &k4_, &k5_, &k6_,
                             &k7_, &cont_, &rtol_, &atol_}) {
    v->setZero(n);
  }
}

double DormandPrinceIntegrator::ErrorNorm(const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                                          const Eigen::VectorXd& b, int* worst) const {
  double sum = 0.0;
  double largest = -1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double sc = atol_[i] + rtol_[i] * std::max(std::abs(a[i]), std::abs(b[i]));
    const double r = v[i] / sc;
    sum += r * r;
    if (worst != nullptr && !(std::abs(r) <= largest)) {  // NaN counts as worst
      largest = std::isnan(r) ? std::numeric_limits<double>::infinity() : std::abs(r);
      *worst = static_cast<int>(i);
    }
  }
  return std::sqrt(sum / static_cast<double>(v.size()));
}

// HINIT of DOPRI5 (Hairer, Norsett & Wanner I, section II.4, "starting step size").
double DormandPrinceIntegrator::InitialStep(OdeSystem& system, double t0, double t_end,
                                            const Eigen::VectorXd& x, IntegrationSummary* summary) {
  const double h_max = std::min(options_.max_step, t_end - t0);
  double dnf = 0.0, dny = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double sk = atol_[i] + rtol_[i] * std::abs(x[i]);
    dnf += (k1_[i] / sk) * (k1_[i] / sk);
    dny += (x[i] / sk) * (x[i] / sk);
  }
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
  h = std::min(h, h_max);
  stage_ = x + h * k1_;
  ++summary->rhs_evaluations;
  if (!system.Derivative(t0 + h, stage_, k2_)) return 1e-3 * h;  // be careful, retry smaller
  double der2 = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double sk = atol_[i] + rtol_[i] * std::abs(x[i]);
    der2 += ((k2_[i] - k1_[i]) / sk) * ((k2_[i] - k1_[i]) / sk);
  }
  der2 = std::sqrt(der2) / h;
  const double der12 = std::max(std::abs(der2), std::sqrt(dnf));
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 1.0 / 5.0);
  if (!std::isfinite(h1)) return 1e-3 * h;
  return std::min({100.0 * h, h1, h_max});
}

IntegrationSummary DormandPrinceIntegrator::Integrate(OdeSystem& system, double t0, double t_end,
                                                      Eigen::Ref<Eigen::VectorXd> x,
                                                      IntegrationObserver* observer) {
  internal::CheckIntegrateArguments("DormandPrinceIntegrator", system, t0, t_end, x);
  const int n = static_cast<int>(x.size());
  for (const auto* v : {&options_.rtol_vector, &options_.atol_vector}) {
    if (v->size() != 0 && v->size() != n) {
      throw std::logic_error(
          std::string("DormandPrinceIntegrator::Integrate: DormandPrinceOptions::") +
          (v == &options_.rtol_vector ? "rtol_vector" : "atol_vector") + " has size " +
          std::to_string(v->size()) + " but the state has size " + std::to_string(n));
    }
  }
  IntegrationSummary summary;
  summary.integrator = "dormand_prince";
  summary.t_start = t0;
  summary.t_end = t_end;
  summary.t_final = t0;
  Reserve(n);
  if (options_.rtol_vector.size() == n)
    rtol_ = options_.rtol_vector;
  else
    rtol_.setConstant(options_.rtol);
  if (options_.atol_vector.size() == n)
    atol_ = options_.atol_vector;
  else
    atol_.setConstant(options_.atol);
  x_ = x;

  auto finish = [&](IntegrationTermination termination, const std::string& message) {
    summary.termination = termination;
    summary.message = message;
    x = x_;
    return summary;
  };

  if (observer != nullptr && !observer->OnStep(t0, x_, 0, nullptr)) {
    return finish(IntegrationTermination::kStoppedByObserver, "stopped by the observer at t0");
  }
  if (t_end == t0) return finish(IntegrationTermination::kSuccess, "reached t_end (= t0)");

  summary.rhs_evaluations = 1;
  if (!system.Derivative(t0, x_, k1_)) {
    summary.failure_time = t0;
    summary.failure_step = 1;
    return finish(IntegrationTermination::kRhsFailure,
                  "the right-hand side failed at the initial state");
  }
  double h = options_.initial_step > 0.0 ? std::min(options_.initial_step, options_.max_step)
                                         : InitialStep(system, t0, t_end, x_, &summary);
  const bool pi = options_.controller == StepController::kPI;
  const double beta = pi ? options_.pi_beta : 0.0;
  const double expo1 = 0.2 - 0.75 * beta;  // DOPRI5's exponent of err (1/5 for beta = 0)
  double err_old = 1e-4;                   // DOPRI5's FACOLD
  bool rejected = false;
  bool rhs_failed = false;  // the last rejection came from the right-hand side
  int worst = -1;           // component with the largest scaled error
  double t = t0;
  Dense dense(*this);

  for (std::int64_t attempts = 0;; ++attempts) {
    if (attempts >= options_.max_steps) {
      std::ostringstream out;
      out << "DormandPrinceOptions::max_steps = " << options_.max_steps
          << " steps (accepted + rejected) done at t = " << t
          << " s before reaching t_end = " << t_end << " s";
      summary.failure_time = t;
      return finish(IntegrationTermination::kMaxStepsExceeded, out.str());
    }
    bool last = false;
    if (t + 1.01 * h >= t_end) {  // DOPRI5: stretch the step to land exactly on t_end
      h = t_end - t;
      last = true;
    }
    const double h_floor = std::max(options_.min_step, 16.0 * kEps * std::abs(t));
    if (h < h_floor && t_end - t > h_floor) {
      internal::SetFailedComponent(system, x_, worst, t, summary.steps + 1, &summary);
      std::ostringstream out;
      out << "step size " << h << " s below the minimum " << h_floor << " s at t = " << t
          << " s, step " << summary.steps + 1;
      if (rhs_failed) {
        out << ": the right-hand side keeps failing";
      } else if (worst >= 0) {
        out << "; largest error in " << summary.failed_component_name << " (x[" << worst
            << "]) = " << summary.failed_value;
      }
      out << ". This usually means the solution diverges (a singularity) or the problem is "
             "too stiff for an explicit method (use CvodeIntegrator)";
      return finish(rhs_failed ? IntegrationTermination::kRhsFailure
                               : IntegrationTermination::kStepSizeTooSmall,
                    out.str());
    }

    // Stages 2..7 (k1 is f(t, x), FSAL).
    bool ok = true;
    stage_ = x_ + h * kA21 * k1_;
    ok = ok && system.Derivative(t + kC2 * h, stage_, k2_);
    if (ok) {
      stage_ = x_ + h * (kA31 * k1_ + kA32 * k2_);
      ok = system.Derivative(t + kC3 * h, stage_, k3_);
    }
    if (ok) {
      stage_ = x_ + h * (kA41 * k1_ + kA42 * k2_ + kA43 * k3_);
      ok = system.Derivative(t + kC4 * h, stage_, k4_);
    }
    if (ok) {
      stage_ = x_ + h * (kA51 * k1_ + kA52 * k2_ + kA53 * k3_ + kA54 * k4_);
      ok = system.Derivative(t + kC5 * h, stage_, k5_);
    }
    if (ok) {
      stage_ = x_ + h * (kA61 * k1_ + kA62 * k2_ + kA63 * k3_ + kA64 * k4_ + kA65 * k5_);
      ok = system.Derivative(t + h, stage_, k6_);
    }
    if (ok) {
      x_new_ = x_ + h * (kA71 * k1_ + kA73 * k3_ + kA74 * k4_ + kA75 * k5_ + kA76 * k6_);
      ok = system.Derivative(last ? t_end : t + h, x_new_, k7_);
    }
    summary.rhs_evaluations += 6;
    double err = std::numeric_limits<double>::infinity();
    if (ok) {
      error_ = h * (kE1 * k1_ + kE3 * k3_ + kE4 * k4_ + kE5 * k5_ + kE6 * k6_ + kE7 * k7_);
      err = ErrorNorm(error_, x_, x_new_, &worst);
    }
    rhs_failed = !ok;
    if (!ok || !std::isfinite(err)) {  // reject and retry much smaller
      ++summary.rejected_steps;
      rejected = true;
      h *= options_.min_factor;
      continue;
    }
    const double fac11 = std::pow(err, expo1);
    if (err <= 1.0) {
      // Accepted. PI: h+ = h safety / (err^expo1 / err_old^beta), clamped (DOPRI5).
      const double fac = fac11 / std::pow(err_old, beta);
      double h_new =
          h * std::clamp(options_.safety / fac, options_.min_factor, options_.max_factor);
      if (err == 0.0) h_new = h * options_.max_factor;
      err_old = std::max(err, 1e-4);
      if (rejected) h_new = std::min(h_new, h);  // no growth right after a rejection
      const double t_new = last ? t_end : t + h;
      ++summary.steps;
      if (!x_new_.allFinite()) {
        internal::ReportNonFinite(system, x_new_, t_new, summary.steps, &summary);
        --summary.steps;
        x = x_;
        return summary;
      }
      summary.last_step_size = h;
      summary.t_final = t_new;
      if (observer != nullptr) {
        dense.Set(t, h);
        if (!observer->OnStep(t_new, x_new_, summary.steps, &dense)) {
          x_.swap(x_new_);
          std::ostringstream out;
          out << "stopped by the observer at t = " << t_new << " s, step " << summary.steps;
          return finish(IntegrationTermination::kStoppedByObserver, out.str());
        }
      }
      x_.swap(x_new_);
      k1_.swap(k7_);  // FSAL
      t = t_new;
      if (last) break;
      h = std::min(h_new, options_.max_step);
      rejected = false;
    } else {
      h *= std::max(options_.min_factor, options_.safety / fac11);
      ++summary.rejected_steps;
      rejected = true;
    }
  }
  return finish(IntegrationTermination::kSuccess, "reached t_end");
}

}  // namespace rfekit::rfe
