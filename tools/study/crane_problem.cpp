#include "tools/study/crane_problem.h"

#include <stdexcept>
#include <string>

namespace rfekit::study {

// One worker's evaluation state: a simulator (right-hand side and integrators), the drive
// functions and the buffers of a candidate.
class CraneProblem::Evaluator final : public optim::Evaluator {
 public:
  explicit Evaluator(const CraneProblem& problem)
      : problem_(&problem),
        simulator_(*problem.model_, problem.drive_.criteria),
        workspace_(problem.drive_.parameterisation.MakeWorkspace()),
        drives_(static_cast<size_t>(problem.drive_.parameterisation.ChannelCount())),
        decision_(problem.drive_.parameterisation.FullSize()) {
    Eigen::Index start = 0;
    for (const optim::Constraint& g : problem.problem_.inequalities) {
      term_start_.push_back(start);
      start += g.terms;
    }
    simulator_.SetParts(problem.drive_.parts);
  }

  optim::EvaluationStatus Evaluate(const Eigen::VectorXd& x, optim::Evaluation* out) override {
    const optim::DriveParameterisation& p = problem_->drive_.parameterisation;
    p.Expand(x, decision_);
    p.Build(decision_, &workspace_, drives_);
    simulator_.Run(drives_, problem_->options_.simulation, nullptr, &result_);
    if (result_.stopped) throw StoppedError();
    if (!result_.ok || !result_.valid) return optim::EvaluationStatus::kFailure;
    out->value = result_.objective;
    if (out->terms.size() > 0) out->terms = result_.objective_parts;
    const auto& specs = problem_->drive_.criteria.constraints;
    for (size_t i = 0; i < result_.constraints.size(); ++i) {
      const crane::ConstraintValue& c = result_.constraints[i];
      const double g = c.upper ? c.value - c.limit : c.limit - c.value;
      out->inequality[static_cast<Eigen::Index>(i)] = g + specs[i].margin;
      // The parts' terms: the same g over each part of the window.
      const Eigen::VectorXd& parts = result_.constraint_parts[i];
      auto terms = out->inequality_terms.segment(term_start_[i], parts.size());
      if (c.upper) {
        terms = (parts.array() - c.limit + specs[i].margin).matrix();
      } else {
        terms = (c.limit - parts.array() + specs[i].margin).matrix();
      }
    }
    const auto n = static_cast<Eigen::Index>(result_.constraints.size());
    p.EliminatedBoundValues(decision_, out->inequality.segment(n, 2 * p.ConditionCount()));
    return optim::EvaluationStatus::kSuccess;
  }

 private:
  const CraneProblem* problem_;
  crane::Simulator simulator_;
  optim::DriveParameterisation::Workspace workspace_;
  std::vector<optim::DriveFunction> drives_;
  Eigen::VectorXd decision_;
  crane::SimulationResult result_;
  std::vector<Eigen::Index> term_start_;  // of each inequality in Evaluation::inequality_terms
};

CraneProblem::CraneProblem(const crane::CraneModel& model, crane::DriveProblem drive_problem,
                           const ProblemOptions& options)
    : model_(&model), drive_(std::move(drive_problem)), options_(options) {
  if (!(options.penalty_weight > 0.0)) {
    throw std::invalid_argument("penalty_weight must be > 0, got " +
                                std::to_string(options.penalty_weight));
  }
  const optim::DriveParameterisation& p = drive_.parameterisation;
  if (p.ChannelCount() != model.Drives().size()) {
    throw std::invalid_argument("the drive problem has " + std::to_string(p.ChannelCount()) +
                                " channels, the model " + std::to_string(model.Drives().size()));
  }
  for (int k = 0; k < p.ChannelCount(); ++k) {
    if (p.channel(k).name != model.Drives()[k].name) {
      throw std::invalid_argument("drive channel " + std::to_string(k) + " of the problem is '" +
                                  p.channel(k).name + "', the model's is '" +
                                  model.Drives()[k].name + "'");
    }
  }
  if (drive_.initial_decision.size() != p.FullSize()) {
    throw std::invalid_argument("the initial drive has " +
                                std::to_string(drive_.initial_decision.size()) +
                                " nodal values, the parameterisation " +
                                std::to_string(p.FullSize()));
  }
  drive_.criteria.Validate(model.Outputs());
  problem_.variables = p.FreeVariables();
  // The max/min functionals' parts (DriveProblem::parts): how many each one has.
  crane::CriteriaEvaluator parts(drive_.criteria, model.Outputs());
  parts.SetParts(drive_.parts, model.StartTime(), drive_.criteria.t_end);
  problem_.objective_terms = parts.ObjectiveParts();
  for (const crane::ConstraintSpec& c : drive_.criteria.constraints) {
    optim::Constraint g;
    g.name = c.name;
    g.scale = c.scale;
    g.tolerance = c.tolerance;
    g.weight = options.penalty_weight;
    g.terms = parts.ConstraintParts(static_cast<int>(problem_.inequalities.size()));
    problem_.inequalities.push_back(g);
  }
  for (optim::Constraint& g :
       p.EliminatedBoundConstraints(options.eliminated_bound_scale, options.penalty_weight)) {
    problem_.inequalities.push_back(std::move(g));
  }
  problem_.make_evaluator = [this]() -> std::unique_ptr<optim::Evaluator> {
    return std::make_unique<Evaluator>(*this);
  };
  problem_.Validate();
}

CraneProblem::~CraneProblem() = default;

Eigen::VectorXd CraneProblem::InitialPoint() const { return OptimiserPoint(drive_.initial_decision); }

Eigen::VectorXd CraneProblem::FullDecision(const Eigen::VectorXd& x) const {
  return drive_.parameterisation.Expand(x);
}

Eigen::VectorXd CraneProblem::OptimiserPoint(const Eigen::VectorXd& decision) const {
  return drive_.parameterisation.Reduce(decision);
}

std::vector<optim::DriveFunction> CraneProblem::DrivesOf(const Eigen::VectorXd& decision) const {
  return drive_.parameterisation.Build(decision);
}

}  // namespace rfekit::study
