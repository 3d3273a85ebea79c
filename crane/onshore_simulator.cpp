#include "crane/onshore_simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rfe/cvode_integrator.h"
#include "rfe/dormand_prince_integrator.h"
#include "rfe/rk4_integrator.h"

namespace rfekit::crane {
namespace {

// Times closer than this (relative to the step) count as equal when matching output and
// constraint times to integration steps (RK4 steps end exactly on t0 + k h up to round-off).
constexpr double kTimeTolerance = 1e-9;
// RK4's stability limit on the imaginary axis: h omega_max <= 2 sqrt(2); warn above 2.78 (the
// real-axis limit, the smaller of the two).
constexpr double kRk4StabilityLimit = 2.78;

std::string Num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

const char* ToString(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kDefault: return "default";
    case IntegratorKind::kRk4: return "rk4";
    case IntegratorKind::kDormandPrince: return "dormand_prince";
    case IntegratorKind::kCvode: return "cvode";
  }
  return "?";
}

bool SimulationOptions::IsValid(std::string* error) const {
  std::string e;
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    e = "dt must be >= 0 s (0 = the model's integration.dt), got " + Num(dt);
  } else if (!(rtol > 0.0)) {
    e = "rtol must be > 0, got " + Num(rtol);
  } else if (!(atol > 0.0)) {
    e = "atol must be > 0, got " + Num(atol);
  } else if (!(max_step >= 0.0)) {
    e = "max_step must be >= 0 s (0 = unbounded), got " + Num(max_step);
  } else if (!(output_dt >= 0.0) || !std::isfinite(output_dt)) {
    e = "output_dt must be >= 0 s, got " + Num(output_dt);
  } else if (!std::isnan(t_end) && !std::isfinite(t_end)) {
    e = "t_end must be finite (or NaN for t_B), got " + Num(t_end);
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  if (!ok) {
    os << "simulation failed: " << integration.BriefReport();
    return os.str();
  }
  os << "Omega = " << objective << (feasible ? ", feasible" : ", infeasible");
  for (const ConstraintValue& c : constraints) {
    os << "; " << c.name << " = " << c.value << (c.upper ? " <= " : " >= ") << c.limit
       << (c.satisfied ? "" : " (violated)");
  }
  os << "; lift-off " << lift_off_time << " s; max rope force " << max_rope_force << " N; "
     << steps << " steps, " << rhs_evaluations << " rhs, " << wall_seconds << " s (" << integrator
     << ")";
  return os.str();
}

const std::vector<std::string>& TrajectoryColumns() {
  static const std::vector<std::string> columns{
      "t",      "phi", "alpha",           "alpha_dot",     "x_N",    "y_N",
      "y_d",    "rope_force", "elongation_ratio", "contact_force", "torque", "tip_deflection"};
  return columns;
}

std::vector<double> TrajectoryValues(const CraneOutputs& r) {
  return {r.t,          r.phi,  r.alpha,      r.alpha_dot,         r.x_N,
          r.y_N,        r.y_d,  r.rope_force, r.elongation_ratio,  r.contact_force,
          r.torque,     r.tip_deflection};
}

// Evaluates (17)-(20) and the event statistics from the accepted steps; emits trajectory rows.
class OnshoreSimulator::Observer final : public rfe::IntegrationObserver {
 public:
  Observer(OnshoreSystem* system, int state_size, double r_b)
      : system_(system), buffer_(state_size), r_b_(r_b) {}

  void Reset(double t0, double t_B, double t_end, double output_dt, TrajectorySink* sink,
             SimulationResult* result) {
    t0_ = t0;
    t_B_ = t_B;
    t_end_ = t_end;
    output_dt_ = output_dt;
    sink_ = sink;
    r_ = result;
    next_output_ = 0;
    lifted_ = false;
    captured_final_ = false;
    domain_error_ = false;
    first_ = true;
    max_recontact_force_ = 0.0;
  }

  bool DomainError() const { return domain_error_; }

  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
              const rfe::DenseOutput* dense) override {
    if (!system_->Outputs(t, x, &out_)) {
      domain_error_ = true;
      return false;
    }
    const double eps = kTimeTolerance * std::max(1.0, std::abs(t));
    if (sink_ != nullptr) EmitRows(t, step, dense, eps);
    // Constraints (18), (19) at t_B: the step state if the step ends there, else the dense output.
    if (!captured_final_ && t >= t_B_ - eps) {
      captured_final_ = true;
      const CraneOutputs* at_B = &out_;
      if (dense != nullptr && t > t_B_ + eps) {
        dense->Evaluate(t_B_, buffer_);
        if (system_->Outputs(t_B_, buffer_, &row_)) at_B = &row_;
      }
      r_->final_height = at_B->y_N;
      r_->final_rope_speed = r_b_ * at_B->alpha_dot;
    }
    // Functional (17) on [t_A, t_B): the elastic rope elongation over the static one.
    if (t < t_B_ - eps && (first_ || out_.elongation_ratio > r_->objective)) {
      r_->objective = out_.elongation_ratio;
      r_->objective_time = t;
    }
    if (first_) {
      r_->max_rope_force = r_->min_rope_force = out_.rope_force;
      r_->min_contact_force = out_.contact_force;
      r_->max_torque = r_->min_torque = out_.torque;
      first_ = false;
    } else {
      r_->max_rope_force = std::max(r_->max_rope_force, out_.rope_force);
      r_->min_rope_force = std::min(r_->min_rope_force, out_.rope_force);
      r_->min_contact_force = std::min(r_->min_contact_force, out_.contact_force);
      if (t <= t_B_ + eps) {
        r_->max_torque = std::max(r_->max_torque, out_.torque);
        r_->min_torque = std::min(r_->min_torque, out_.torque);
      }
    }
    if (!lifted_ && step > 0 && out_.contact_force <= 0.0) {
      lifted_ = true;
      r_->lift_off_time = t;
    } else if (lifted_ && out_.contact_force > 0.0) {
      r_->recontact = true;
      max_recontact_force_ = std::max(max_recontact_force_, out_.contact_force);
    }
    return true;
  }

  double MaxRecontactForce() const { return max_recontact_force_; }

 private:
  void EmitRows(double t, std::int64_t step, const rfe::DenseOutput* dense, double eps) {
    // Rows at t0 + k output_dt (k = 0, 1, ...) and at t_end.
    while (true) {
      double t_out = t0_ + static_cast<double>(next_output_) * output_dt_;
      if (t_out > t_end_ - eps) t_out = t_end_;
      if (t_out > t + eps) return;
      if (std::abs(t_out - t) <= eps || dense == nullptr || step == 0) {
        sink_->OnRow(out_);
      } else {  // a row inside the step, from the dense output
        dense->Evaluate(t_out, buffer_);
        if (system_->Outputs(t_out, buffer_, &row_)) sink_->OnRow(row_);
      }
      if (t_out >= t_end_) {
        next_output_ = std::numeric_limits<std::int64_t>::max() / 2;
        return;
      }
      ++next_output_;
    }
  }

  OnshoreSystem* system_;
  Eigen::VectorXd buffer_;
  double r_b_;  // m, drum radius
  double max_recontact_force_ = 0.0;  // N
  CraneOutputs out_, row_;
  double t0_ = 0.0, t_B_ = 0.0, t_end_ = 0.0, output_dt_ = 0.01;
  TrajectorySink* sink_ = nullptr;
  SimulationResult* r_ = nullptr;
  std::int64_t next_output_ = 0;
  bool lifted_ = false, captured_final_ = false, domain_error_ = false, first_ = true;
};

OnshoreSimulator::OnshoreSimulator(const OnshoreCrane& crane)
    : crane_(&crane),
      system_(crane.MakeSystem(null_drive_)),
      observer_(std::make_unique<Observer>(system_.get(), crane.StateSize(),
                                           crane.Params().winch.radius)),
      x_(crane.StateSize()) {}

OnshoreSimulator::~OnshoreSimulator() = default;

SimulationResult OnshoreSimulator::Run(const Drive& drive, const SimulationOptions& options,
                                       TrajectorySink* sink) {
  SimulationResult result;
  Run(drive, options, sink, &result);
  return result;
}

void OnshoreSimulator::Run(const Drive& drive, const SimulationOptions& options,
                           TrajectorySink* sink, SimulationResult* result) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SimulationOptions: " + error);
  const auto start = std::chrono::steady_clock::now();
  const OnshoreCraneParams& params = crane_->Params();
  const LiftParams& lift = params.lift;
  const double t0 = lift.t_A;
  const double t_end = std::isnan(options.t_end) ? lift.t_B : options.t_end;
  if (!(t_end > t0)) {
    throw std::invalid_argument("SimulationOptions: t_end must be > t_A = " + Num(t0) + " s, got " +
                                Num(t_end));
  }
  const double dt = options.dt > 0.0 ? options.dt : params.integration.dt;
  const double output_dt =
      options.output_dt > 0.0 ? options.output_dt : params.integration.output_dt;
  IntegratorKind kind = options.integrator;
  if (kind == IntegratorKind::kDefault) {
    kind = crane_->Options().form == BoomForm::kFull ? IntegratorKind::kCvode : IntegratorKind::kRk4;
  }

  SimulationResult& r = *result;
  r.ok = false;
  r.objective = r.objective_time = std::numeric_limits<double>::quiet_NaN();
  r.constraints.clear();
  r.feasible = false;
  r.lift_off_time = std::numeric_limits<double>::quiet_NaN();
  r.recontact = false;
  r.warnings.clear();
  r.final_height = r.final_rope_speed = std::numeric_limits<double>::quiet_NaN();
  r.dof = crane_->Dof();
  r.integration = rfe::IntegrationSummary();

  system_->SetDrive(drive);
  x_ = crane_->InitialState();
  observer_->Reset(t0, lift.t_B, t_end, output_dt, sink, &r);

  rfe::Integrator* integrator = nullptr;
  if (kind == IntegratorKind::kRk4) {
    if (!rk4_) rk4_ = std::make_unique<rfe::Rk4Integrator>();
    auto* rk4 = static_cast<rfe::Rk4Integrator*>(rk4_.get());
    rk4->SetStep(dt);
    integrator = rk4;
    const double omega = std::max({crane_->HighestBoomFrequency(), crane_->ContactFrequency(),
                                   crane_->RopeFrequency()});
    if (omega * dt > kRk4StabilityLimit) {
      r.warnings.push_back("RK4 step " + Num(dt) + " s is above the stability limit " +
                           Num(kRk4StabilityLimit / omega) + " s of the model's highest frequency " +
                           Num(omega) + " rad/s (" + std::string(ToString(crane_->Options().form)) +
                           " boom); expect divergence or use the cvode integrator");
    }
  } else if (kind == IntegratorKind::kDormandPrince) {
    rfe::DormandPrinceOptions o;
    o.rtol = options.rtol;
    o.atol = options.atol;
    if (options.max_step > 0.0) o.max_step = options.max_step;
    dormand_prince_ = std::make_unique<rfe::DormandPrinceIntegrator>(o);
    integrator = dormand_prince_.get();
  } else {
    rfe::CvodeOptions o;
    o.rtol = options.rtol;
    o.atol = options.atol;
    o.max_step = options.max_step;
    if (!cvode_ || static_cast<rfe::CvodeIntegrator*>(cvode_.get())->Options().rtol != o.rtol ||
        static_cast<rfe::CvodeIntegrator*>(cvode_.get())->Options().atol != o.atol ||
        static_cast<rfe::CvodeIntegrator*>(cvode_.get())->Options().max_step != o.max_step) {
      cvode_ = std::make_unique<rfe::CvodeIntegrator>(o);
    }
    integrator = cvode_.get();
  }

  r.integration = integrator->Integrate(*system_, t0, t_end, x_, observer_.get());
  r.integrator = r.integration.integrator;
  r.steps = r.integration.steps;
  r.rhs_evaluations = r.integration.rhs_evaluations;
  r.ok = r.integration.termination == rfe::IntegrationTermination::kSuccess &&
         !observer_->DomainError();
  if (observer_->DomainError()) {
    r.integration.message += "; the hoist rope was wound up completely (l_u <= 0)";
  }
  r.rope_never_pushed = r.min_rope_force >= 0.0;
  r.deck_never_pulled = r.min_contact_force >= 0.0;
  if (r.ok) {
    const double m_st = params.load.mass * params.gravity * params.winch.radius;  // N m
    const auto add = [&](const char* name, double value, double limit, bool upper) {
      ConstraintValue c;
      c.name = name;
      c.value = value;
      c.limit = limit;
      c.upper = upper;
      c.satisfied = upper ? value <= limit : value >= limit;
      r.constraints.push_back(c);
    };
    add("final_height", r.final_height, lift.y_min, false);                               // (18)
    add("final_rope_speed", std::abs(r.final_rope_speed), lift.rope_speed_tolerance, true);  // (19)
    add("max_torque", r.max_torque, params.torque_drive.max * m_st, true);                // (20)
    add("min_torque", r.min_torque, params.torque_drive.min * m_st, false);               // (20)
    if (lift.no_recontact) add("no_recontact", observer_->MaxRecontactForce(), 0.0, true);
    r.feasible = std::all_of(r.constraints.begin(), r.constraints.end(),
                             [](const ConstraintValue& c) { return c.satisfied; });
  } else {
    r.objective = r.objective_time = std::numeric_limits<double>::quiet_NaN();
  }
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace rfekit::crane
