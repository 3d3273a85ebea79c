#include "crane/simulator.h"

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

// Times closer than this (relative to the step) count as equal when matching output times to
// integration steps (RK4 steps end exactly on t0 + k h up to round-off).
constexpr double kTimeTolerance = 1e-9;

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

const char* ToString(CvodeSolverKind kind) {
  switch (kind) {
    case CvodeSolverKind::kDefault: return "default";
    case CvodeSolverKind::kDense: return "dense";
    case CvodeSolverKind::kKrylov: return "krylov";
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
    e = "t_end must be finite (or NaN for the criteria's end), got " + Num(t_end);
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

const MetricValue* SimulationResult::Metric(std::string_view name) const {
  for (const MetricValue& m : metrics) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

double SimulationResult::MetricOr(std::string_view name, double fallback) const {
  const MetricValue* m = Metric(name);
  return m != nullptr ? m->value : fallback;
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  if (!ok) {
    os << "simulation failed: " << integration.BriefReport();
    return os.str();
  }
  os << objective_name << " = " << objective << (feasible ? ", feasible" : ", infeasible");
  for (const ConstraintValue& c : constraints) {
    os << "; " << c.name << " = " << c.value << (c.upper ? " <= " : " >= ") << c.limit
       << (c.satisfied ? "" : " (violated)");
  }
  for (const ConstraintValue& c : checks) {
    if (!c.satisfied) os << "; check " << c.name << " failed (" << c.value << ")";
  }
  for (const MetricValue& m : metrics) os << "; " << m.name << " " << m.value;
  os << "; " << steps << " steps, " << rhs_evaluations << " rhs, " << wall_seconds << " s ("
     << integrator << ")";
  return os.str();
}

// Evaluates the criteria from the accepted steps and emits trajectory rows.
class Simulator::Observer final : public rfe::IntegrationObserver, public OutputProbe {
 public:
  Observer(System* system, int state_size, int outputs, CriteriaEvaluator* criteria)
      : system_(system),
        criteria_(criteria),
        buffer_(state_size),
        out_(outputs),
        row_(outputs),
        probe_(outputs) {}

  void Reset(double t0, double t_end, double output_dt, TrajectorySink* sink,
             const std::atomic<bool>* stop) {
    stop_ = stop;
    stopped_ = false;
    t0_ = t0;
    t_end_ = t_end;
    output_dt_ = output_dt;
    sink_ = sink;
    next_output_ = 0;
    domain_error_ = false;
    dense_ = nullptr;
    criteria_->Reset();
  }

  bool DomainError() const { return domain_error_; }
  bool Stopped() const { return stopped_; }

  bool OnStep(double t, Eigen::Ref<const Eigen::VectorXd> x, std::int64_t step,
              const rfe::DenseOutput* dense) override {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) {
      stopped_ = true;
      return false;
    }
    if (!system_->Outputs(t, x, out_)) {
      domain_error_ = true;
      return false;
    }
    const double eps = kTimeTolerance * std::max(1.0, std::abs(t));
    if (sink_ != nullptr) EmitRows(t, step, dense, eps);
    dense_ = dense;
    probe_time_ = std::numeric_limits<double>::quiet_NaN();
    criteria_->Observe(Sample{t, out_.data(), step}, this);
    return true;
  }

  // OutputProbe: the outputs at time t inside the current step (cached per time).
  bool At(double t, const double** outputs) override {
    if (dense_ == nullptr) return false;
    if (!(t == probe_time_)) {
      dense_->Evaluate(t, buffer_);
      probe_ok_ = system_->Outputs(t, buffer_, probe_);
      probe_time_ = t;
    }
    if (!probe_ok_) return false;
    *outputs = probe_.data();
    return true;
  }

 private:
  void EmitRows(double t, std::int64_t step, const rfe::DenseOutput* dense, double eps) {
    // Rows at t0 + k output_dt (k = 0, 1, ...) and at t_end.
    while (true) {
      double t_out = t0_ + static_cast<double>(next_output_) * output_dt_;
      if (t_out > t_end_ - eps) t_out = t_end_;
      if (t_out > t + eps) return;
      if (std::abs(t_out - t) <= eps || dense == nullptr || step == 0) {
        sink_->OnRow(t, {out_.data(), static_cast<size_t>(out_.size())});
      } else {  // a row inside the step, from the dense output
        dense->Evaluate(t_out, buffer_);
        if (system_->Outputs(t_out, buffer_, row_)) {
          sink_->OnRow(t_out, {row_.data(), static_cast<size_t>(row_.size())});
        }
      }
      if (t_out >= t_end_) {
        next_output_ = std::numeric_limits<std::int64_t>::max() / 2;
        return;
      }
      ++next_output_;
    }
  }

  System* system_;
  CriteriaEvaluator* criteria_;
  Eigen::VectorXd buffer_;
  Eigen::VectorXd out_, row_, probe_;
  double t0_ = 0.0, t_end_ = 0.0, output_dt_ = 0.01;
  TrajectorySink* sink_ = nullptr;
  const rfe::DenseOutput* dense_ = nullptr;
  double probe_time_ = std::numeric_limits<double>::quiet_NaN();
  bool probe_ok_ = false;
  std::int64_t next_output_ = 0;
  bool domain_error_ = false;
  const std::atomic<bool>* stop_ = nullptr;  // SimulationOptions::stop of the current run
  bool stopped_ = false;
};

Simulator::Simulator(const CraneModel& model, const Criteria& criteria)
    : model_(&model),
      system_(model.MakeSystem()),
      criteria_(criteria, model.Outputs()),
      observer_(std::make_unique<Observer>(system_.get(), model.StateSize(),
                                           model.Outputs().size(), &criteria_)),
      x_(model.StateSize()) {}

Simulator::~Simulator() = default;

void Simulator::SetParts(int bins) {
  criteria_.SetParts(bins, model_->StartTime(), criteria_.criteria().t_end);
}

SimulationResult Simulator::Run(std::span<const optim::DriveFunction> drives,
                                const SimulationOptions& options, TrajectorySink* sink) {
  SimulationResult result;
  Run(drives, options, sink, &result);
  return result;
}

void Simulator::Run(std::span<const optim::DriveFunction> drives, const SimulationOptions& options,
                    TrajectorySink* sink, SimulationResult* result) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SimulationOptions: " + error);
  if (static_cast<int>(drives.size()) != model_->Drives().size()) {
    throw std::logic_error("Simulator::Run: " + std::to_string(drives.size()) +
                                " drive functions for the " +
                                std::to_string(model_->Drives().size()) + " drive channels of " +
                                std::string(model_->Kind()));
  }
  const auto start = std::chrono::steady_clock::now();
  const double t0 = model_->StartTime();
  const double t_end = std::isnan(options.t_end) ? criteria_.criteria().t_end : options.t_end;
  if (!(t_end > t0)) {
    throw std::invalid_argument("SimulationOptions: t_end must be > the start time " + Num(t0) +
                                " s, got " + Num(t_end));
  }
  const double dt = options.dt > 0.0 ? options.dt : model_->DefaultStep();
  const double output_dt =
      options.output_dt > 0.0 ? options.output_dt : model_->DefaultOutputStep();
  IntegratorKind kind = options.integrator;
  if (kind == IntegratorKind::kDefault) {
    kind = model_->Form() == BoomForm::kFull ? IntegratorKind::kCvode : IntegratorKind::kRk4;
  }

  SimulationResult& r = *result;
  r.ok = false;
  r.objective = r.objective_time = std::numeric_limits<double>::quiet_NaN();
  // The constraint, metric and check lists keep their elements (and their names' storage) from
  // run to run: filled at the end, emptied only when the run fails.
  r.feasible = r.valid = r.stopped = false;
  r.warnings.clear();
  r.dof = model_->Dof();
  r.objective_name = criteria_.criteria().objective_name;
  r.integration = rfe::IntegrationSummary();

  system_->SetDrives(drives);
  system_->StartState(x_);
  observer_->Reset(t0, t_end, output_dt, sink, options.stop);

  rfe::Integrator* integrator = nullptr;
  if (kind == IntegratorKind::kRk4) {
    if (!rk4_) rk4_ = std::make_unique<rfe::Rk4Integrator>();
    auto* rk4 = static_cast<rfe::Rk4Integrator*>(rk4_.get());
    rk4->SetStep(dt);
    integrator = rk4;
    const double omega = model_->HighestFrequency();
    if (omega * dt > kRk4StabilityLimit) {
      r.warnings.push_back("RK4 step " + Num(dt) + " s is above the stability limit " +
                           Num(kRk4StabilityLimit / omega) + " s of the model's highest frequency " +
                           Num(omega) + " rad/s (" + std::string(ToString(model_->Form())) +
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
    const bool krylov =
        options.cvode_solver == CvodeSolverKind::kKrylov ||
        (options.cvode_solver == CvodeSolverKind::kDefault && system_->HasPreconditioner());
    o.linear_solver = krylov ? rfe::CvodeLinearSolver::kKrylov : rfe::CvodeLinearSolver::kDense;
    auto* cvode = static_cast<rfe::CvodeIntegrator*>(cvode_.get());
    if (cvode == nullptr || cvode->Options().rtol != o.rtol || cvode->Options().atol != o.atol ||
        cvode->Options().max_step != o.max_step ||
        cvode->Options().linear_solver != o.linear_solver) {
      cvode_ = std::make_unique<rfe::CvodeIntegrator>(o);
    }
    integrator = cvode_.get();
  }

  r.integration = integrator->Integrate(*system_, t0, t_end, x_, observer_.get());
  r.integrator = r.integration.integrator;
  r.steps = r.integration.steps;
  r.rhs_evaluations = r.integration.rhs_evaluations;
  r.stopped = observer_->Stopped();
  if (r.stopped) r.integration.message = "stopped";
  r.ok = r.integration.termination == rfe::IntegrationTermination::kSuccess &&
         !observer_->DomainError() && !r.stopped;
  if (observer_->DomainError()) r.integration.message += "; " + system_->DomainMessage();
  if (r.ok) {
    r.objective = criteria_.Objective();
    r.objective_time = criteria_.ObjectiveTime();
    criteria_.Constraints(&r.constraints);
    criteria_.Metrics(&r.metrics);
    r.objective_parts.resize(criteria_.ObjectiveParts());
    criteria_.ObjectivePartValues(r.objective_parts);
    r.constraint_parts.resize(r.constraints.size());
    for (size_t i = 0; i < r.constraints.size(); ++i) {
      const int k = criteria_.ConstraintParts(static_cast<int>(i));
      r.constraint_parts[i].resize(k);
      criteria_.ConstraintPartValues(static_cast<int>(i), r.constraint_parts[i]);
    }
    criteria_.Checks(&r.checks);
    const auto all = [](const std::vector<ConstraintValue>& v) {
      return std::all_of(v.begin(), v.end(), [](const ConstraintValue& c) { return c.satisfied; });
    };
    r.feasible = all(r.constraints);
    r.valid = all(r.checks);
  } else {
    r.constraints.clear();
    r.metrics.clear();
    r.checks.clear();
  }
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace rfekit::crane
