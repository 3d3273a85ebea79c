#include "tools/onshore_problem.h"

#include <cmath>
#include <stdexcept>
#include <string_view>

namespace rfekit::tools {

optim::DriveInterpolation ToOptim(crane::DriveInterpolation interpolation) {
  return interpolation == crane::DriveInterpolation::kCubicSpline
             ? optim::DriveInterpolation::kCubicSpline
             : optim::DriveInterpolation::kPiecewiseLinear;
}

optim::ThreePhaseLayout LiftLayout(const crane::OnshoreCraneParams& params,
                                   crane::DriveVariant variant) {
  optim::ThreePhaseLayout layout;
  layout.t_a = params.lift.t_A;
  layout.t_r = params.lift.t_R;
  layout.t_h = params.lift.t_H;
  layout.t_b = params.lift.t_B;
  layout.n1 = params.lift.n1;
  layout.n2 = params.lift.n2;
  layout.interpolation = ToOptim(variant == crane::DriveVariant::kTorque
                                     ? params.torque_drive.interpolation
                                     : params.acceleration_drive.interpolation);
  // The drive starts from and returns to rest smoothly: zero slope at both outer ends.
  layout.start_condition = optim::EndCondition::kClamped;
  layout.end_condition = optim::EndCondition::kClamped;
  layout.Validate();
  return layout;
}

// Per-worker scratch: a simulator (owns the right-hand side and integrators), the drive
// function and its adapter, the result buffers. No locks: one worker per thread.
struct OnshoreDriveProblem::Worker {
  explicit Worker(const crane::OnshoreCrane& crane, double scale)
      : simulator(crane), drive(&function, scale) {}
  crane::OnshoreSimulator simulator;
  optim::DriveFunction function;
  optim::ThreePhaseWorkspace workspace;
  FunctionDrive drive;
  crane::SimulationResult result;
  Eigen::VectorXd decision;
};

OnshoreDriveProblem::OnshoreDriveProblem(const crane::OnshoreCrane& crane,
                                         const OnshoreProblemOptions& options)
    : crane_(&crane), options_(options) {
  if (options.workers < 1) throw std::invalid_argument("OnshoreProblemOptions.workers must be >= 1");
  const auto& params = crane.Params();
  const bool torque = Variant() == crane::DriveVariant::kTorque;
  layout_ = LiftLayout(params, Variant());
  const double m_st = params.load.mass * params.gravity * params.winch.radius;
  scale_ = torque ? m_st : 1.0;
  const int n = layout_.DecisionSize();

  if (!torque) {
    // (19) with alpha'' piecewise linear: alpha'(t_B) = alpha'(t_A) + c . decision = 0.
    const double alpha_dot_0 = crane.InitialState()[crane.CoordinateCount() + 1];
    elimination_ = std::make_unique<optim::LinearElimination>(layout_.IntegralCoefficients(),
                                                              -alpha_dot_0, layout_.n1);
  }

  for (int i = 0; i < options.workers; ++i) {
    workers_.push_back(std::make_unique<Worker>(crane, scale_));
  }

  // Variables.
  const double lower = torque ? params.torque_drive.min : params.acceleration_drive.min;
  const double upper = torque ? params.torque_drive.max : params.acceleration_drive.max;
  const auto times = layout_.NodeTimes();
  for (int i = 0; i < n; ++i) {
    if (elimination_ && i == elimination_->index()) continue;
    const int node = i <= layout_.n1 ? i : i + 1;
    optim::Variable v;
    v.name = (torque ? "M_" : "alpha_ddot_") + std::to_string(node) + "(t=" +
             std::to_string(times[node]).substr(0, 5) + ")";
    v.lower = lower;
    v.upper = upper;
    problem_.variables.push_back(v);
  }

  // Constraints: sized from one simulation of the initial drive.
  Worker& w = *workers_.front();
  w.decision = FullDecision(InitialPoint());
  layout_.Build(w.decision, &w.workspace, &w.function);
  w.simulator.Run(w.drive, options_.simulation, nullptr, &w.result);
  if (w.result.constraints.empty()) {
    throw std::runtime_error("the initial drive could not be simulated: " +
                             w.result.integration.message);
  }
  const double tolerance = params.lift.rope_speed_tolerance;
  for (const auto& c : w.result.constraints) {
    const std::string_view name = c.name;
    optim::Constraint g;
    g.name = c.name;
    g.weight = options.penalty_weight;
    double margin = 0.0;
    if (name == "final_height") {
      g.scale = options.height_scale;
      margin = options.height_margin;
    } else if (name == "final_rope_speed") {
      g.scale = options.rope_speed_scale;
      margin = torque ? options.rope_speed_margin * tolerance : 0.0;
    } else if (name == "max_torque" || name == "min_torque") {
      g.scale = options.torque_scale * m_st;
      // The torque drive is the same function on every model: no margin needed.
      margin = torque ? 0.0 : options.torque_margin * m_st;
    } else {
      g.scale = 1.0;
    }
    problem_.inequalities.push_back(g);
    margins_.push_back(margin);
  }
  if (elimination_) {
    for (const char* name : {"eliminated_node_max", "eliminated_node_min"}) {
      optim::Constraint g;
      g.name = name;
      g.scale = options.acceleration_scale * (upper - lower);
      g.weight = options.penalty_weight;
      problem_.inequalities.push_back(g);
    }
  }
  problem_.objective = [this](const Eigen::VectorXd& x, int worker, optim::Evaluation* out) {
    return Evaluate(x, worker, out);
  };
  problem_.Validate();
}

OnshoreDriveProblem::~OnshoreDriveProblem() = default;

crane::DriveVariant OnshoreDriveProblem::Variant() const { return crane_->Options().variant; }

std::string OnshoreDriveProblem::DecisionUnit() const {
  return Variant() == crane::DriveVariant::kTorque ? "M_st" : "rad/s^2";
}

Eigen::VectorXd InitialDecision(const crane::OnshoreCraneParams& params,
                                crane::DriveVariant variant) {
  const optim::ThreePhaseLayout layout = LiftLayout(params, variant);
  Eigen::VectorXd decision;
  if (variant == crane::DriveVariant::kTorque) {
    decision = Eigen::Map<const Eigen::VectorXd>(params.torque_drive.initial.data(),
                                                 params.torque_drive.initial.size());
  } else if (!params.acceleration_drive.initial.empty()) {
    decision = Eigen::Map<const Eigen::VectorXd>(params.acceleration_drive.initial.data(),
                                                 params.acceleration_drive.initial.size());
  } else {
    const auto nodes = crane::InitialAccelerationDrive(params).Values();
    decision = layout.NodesToDecision(Eigen::Map<const Eigen::VectorXd>(nodes.data(), nodes.size()));
  }
  if (decision.size() != layout.DecisionSize()) {
    throw std::invalid_argument("initial drive has " + std::to_string(decision.size()) +
                                " values, the lift needs n1 + n2 + 1 = " +
                                std::to_string(layout.DecisionSize()));
  }
  return decision;
}

Eigen::VectorXd OnshoreDriveProblem::InitialPoint() const {
  return OptimiserPoint(InitialDecision(crane_->Params(), Variant()));
}

Eigen::VectorXd OnshoreDriveProblem::FullDecision(const Eigen::VectorXd& x) const {
  return elimination_ ? elimination_->Expand(x) : x;
}

Eigen::VectorXd OnshoreDriveProblem::OptimiserPoint(const Eigen::VectorXd& decision) const {
  return elimination_ ? elimination_->Reduce(decision) : decision;
}

optim::DriveFunction OnshoreDriveProblem::DriveOf(const Eigen::VectorXd& decision) const {
  return layout_.Build(decision);
}

optim::EvaluationStatus OnshoreDriveProblem::Evaluate(const Eigen::VectorXd& x, int worker,
                                                      optim::Evaluation* out) {
  Worker& w = *workers_.at(worker);
  if (elimination_) {
    w.decision.resize(layout_.DecisionSize());
    elimination_->Expand(x, w.decision);
  } else {
    w.decision = x;
  }
  layout_.Build(w.decision, &w.workspace, &w.function);
  w.simulator.Run(w.drive, options_.simulation, nullptr, &w.result);
  // A diverged or non-physical run is a failed candidate, never the best.
  if (!w.result.ok || !w.result.rope_never_pushed || !w.result.deck_never_pulled) {
    return optim::EvaluationStatus::kFailure;
  }
  out->value = w.result.objective;
  const auto& constraints = w.result.constraints;
  for (size_t i = 0; i < constraints.size(); ++i) {
    const auto& c = constraints[i];
    const double g = c.upper ? c.value - c.limit : c.limit - c.value;
    out->inequality[static_cast<Eigen::Index>(i)] = g + margins_[i];
  }
  if (elimination_) {
    const double eliminated = w.decision[elimination_->index()];
    const Eigen::Index k = static_cast<Eigen::Index>(constraints.size());
    out->inequality[k] = eliminated - problem_.variables.front().upper;
    out->inequality[k + 1] = problem_.variables.front().lower - eliminated;
  }
  return optim::EvaluationStatus::kSuccess;
}

}  // namespace rfekit::tools
