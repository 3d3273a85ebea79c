#include "tools/study/robust_phase.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace rfekit::study {

class WorstCaseProblem::Evaluator final : public optim::Evaluator {
 public:
  explicit Evaluator(const WorstCaseProblem& w) : owner_(&w) {
    for (const CraneProblem* s : w.scenarios_) {
      evaluators_.push_back(s->Problem().make_evaluator());
      evaluations_.push_back(s->Problem().MakeEvaluation());
    }
  }

  optim::EvaluationStatus Evaluate(const Eigen::VectorXd& x, optim::Evaluation* out) override {
    const int terms = owner_->scenarios_.front()->Problem().objective_terms;
    const int n = owner_->criteria_constraints_;
    Eigen::Index inequality = 0, inequality_term = 0;
    out->value = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < evaluators_.size(); ++k) {
      optim::Evaluation& e = evaluations_[k];
      if (evaluators_[k]->Evaluate(x, &e) != optim::EvaluationStatus::kSuccess) {
        return optim::EvaluationStatus::kFailure;
      }
      out->value = std::max(out->value, e.value);
      const auto K = static_cast<Eigen::Index>(k);
      if (terms == 0) {
        out->terms[K] = e.value;
      } else {
        out->terms.segment(K * terms, terms) = e.terms;
      }
      // Scenario 0: every inequality (its criteria's, then the eliminated bounds); the others:
      // their criteria's only (the bounds do not depend on the scenario).
      const Eigen::Index count = k == 0 ? e.inequality.size() : n;
      out->inequality.segment(inequality, count) = e.inequality.head(count);
      inequality += count;
      out->inequality_terms.segment(inequality_term, e.inequality_terms.size()) = e.inequality_terms;
      inequality_term += e.inequality_terms.size();
    }
    return optim::EvaluationStatus::kSuccess;
  }

 private:
  const WorstCaseProblem* owner_;
  std::vector<std::unique_ptr<optim::Evaluator>> evaluators_;
  std::vector<optim::Evaluation> evaluations_;
};

WorstCaseProblem::WorstCaseProblem(std::vector<const CraneProblem*> scenarios,
                                   std::vector<std::string> labels)
    : scenarios_(std::move(scenarios)) {
  if (scenarios_.empty() || labels.size() != scenarios_.size()) {
    throw std::invalid_argument("WorstCaseProblem: one label per scenario, at least one scenario");
  }
  const optim::Problem& first = scenarios_.front()->Problem();
  criteria_constraints_ = static_cast<int>(scenarios_.front()->Criteria().constraints.size());
  for (const CraneProblem* s : scenarios_) {
    const optim::Problem& p = s->Problem();
    if (p.NumVariables() != first.NumVariables() || p.objective_terms != first.objective_terms ||
        p.inequalities.size() != first.inequalities.size() || !p.equalities.empty()) {
      throw std::invalid_argument("WorstCaseProblem: the scenarios' problems differ in layout");
    }
  }
  problem_.variables = first.variables;
  const auto K = static_cast<int>(scenarios_.size());
  problem_.objective_terms = first.objective_terms == 0 ? K : K * first.objective_terms;
  for (int k = 0; k < K; ++k) {
    const optim::Problem& p = scenarios_[k]->Problem();
    const int count = k == 0 ? static_cast<int>(p.inequalities.size()) : criteria_constraints_;
    for (int i = 0; i < count; ++i) {
      optim::Constraint g = p.inequalities[i];
      if (i < criteria_constraints_) g.name += " @ " + labels[k];
      problem_.inequalities.push_back(std::move(g));
    }
  }
  problem_.make_evaluator = [this]() -> std::unique_ptr<optim::Evaluator> {
    return std::make_unique<Evaluator>(*this);
  };
  problem_.Validate();
}

bool RobustPhaseOptions::IsValid(std::string* error) const {
  std::string e;
  if (phases < 2) e = "phases must be >= 2, got " + std::to_string(phases);
  if (distribution_phases < 2) {
    e = "distribution_phases must be >= 2, got " + std::to_string(distribution_phases);
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

namespace {

crane::ModelOptions Reduced(const StudyOptions& o, const std::string& variant) {
  crane::ModelOptions m;
  m.form = o.boom;
  m.modes = o.boom == crane::BoomForm::kModal ? o.modes : 0;
  m.elements = o.full_elements;
  m.variant = variant;
  return m;
}

// A crane at one phase: its reduced model and problem (the problem refers to the model).
struct PhaseScenario {
  std::shared_ptr<const crane::CraneDefinition> crane;
  std::unique_ptr<crane::CraneModel> model;
  std::unique_ptr<CraneProblem> problem;
};

PhaseScenario MakeScenario(std::shared_ptr<const crane::CraneDefinition> crane,
                           const StudyOptions& o, const std::string& variant) {
  PhaseScenario s;
  s.crane = std::move(crane);
  s.model = s.crane->Build(Reduced(o, variant));
  s.problem = std::make_unique<CraneProblem>(*s.model, s.crane->Problem(*s.model), o.problem);
  return s;
}

PhaseRun RunAt(const PhaseScenario& s, const StudyOptions& o, double phase,
               const Eigen::VectorXd& decision) {
  const StudyRun run = SimulateDrives(*s.model, s.problem->Criteria(), s.problem->DrivesOf(decision),
                                      o.problem.simulation, "phase", false);
  return PhaseRun{phase, run.result.objective, run.result.ok && run.result.feasible, run.result.ok};
}

}  // namespace

RobustPhaseResult SolveRobustPhase(const crane::CraneDefinition& nominal,
                                   const PhaseCraneFactory& factory,
                                   const StudyOptions& requested,
                                   const RobustPhaseOptions& robust) {
  std::string error;
  if (!robust.IsValid(&error)) throw std::invalid_argument(error);
  const StudyOptions options = ResolveStudyOptions(Study{&nominal, std::nullopt}, requested);
  const auto start = std::chrono::steady_clock::now();
  RobustPhaseResult r;
  StudyOptions nominal_options = options;
  nominal_options.verify = false;
  r.nominal = RunCase(Study{&nominal, std::nullopt}, nominal_options);
  r.variant = r.nominal.variant;
  r.parameterisation = r.nominal.parameterisation;
  r.criteria = r.nominal.criteria;
  if (r.nominal.optimal.name.empty()) {
    r.message = "the nominal optimisation failed: " + r.nominal.message;
    return r;
  }

  std::vector<PhaseScenario> design;
  std::vector<const CraneProblem*> problems;
  std::vector<std::string> labels;
  for (int k = 0; k < robust.phases; ++k) {
    const double phase = 360.0 * k / robust.phases;
    design.push_back(MakeScenario(factory(phase), options, r.variant));
    problems.push_back(design.back().problem.get());
    char label[32];
    std::snprintf(label, sizeof(label), "phase %g deg", phase);
    labels.push_back(label);
  }
  const WorstCaseProblem worst(problems, labels);
  const Eigen::VectorXd x0 = design.front().problem->InitialPoint();
  r.optimisation = Optimise(worst.Problem(), x0, options,
                            "worst case over " + std::to_string(robust.phases) + " phases");
  if (!r.optimisation.best.has_solution) {
    r.message = "the worst-case optimisation found no simulable drive: " + r.optimisation.best.message;
    return r;
  }
  r.robust_decision = design.front().problem->FullDecision(r.optimisation.best.best_x);
  r.robust_worst = -std::numeric_limits<double>::infinity();
  r.robust_feasible = true;
  for (int k = 0; k < robust.phases; ++k) {
    r.robust_design.push_back(RunAt(design[k], options, 360.0 * k / robust.phases, r.robust_decision));
    r.robust_worst = std::max(r.robust_worst, r.robust_design.back().objective);
    r.robust_feasible = r.robust_feasible && r.robust_design.back().feasible;
  }
  for (int k = 0; k < robust.distribution_phases; ++k) {
    const double phase = 360.0 * k / robust.distribution_phases;
    const PhaseScenario s = MakeScenario(factory(phase), options, r.variant);
    r.robust_grid.push_back(RunAt(s, options, phase, r.robust_decision));
    r.nominal_grid.push_back(RunAt(s, options, phase, r.nominal.optimal.decision));
  }
  r.ok = true;
  r.message = "ok";
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace rfekit::study
