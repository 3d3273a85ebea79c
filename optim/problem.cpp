#include "optim/problem.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rfekit::optim {
namespace {

bool CheckConstraint(const Constraint& c, const char* kind, std::size_t index, std::ostringstream* msg) {
  if (!(std::isfinite(c.scale) && c.scale > 0.0)) {
    *msg << "Problem: " << kind << " constraint " << index << " '" << c.name << "': scale = " << c.scale
         << ", must be finite and > 0";
  } else if (!(std::isfinite(c.tolerance) && c.tolerance >= 0.0)) {
    *msg << "Problem: " << kind << " constraint " << index << " '" << c.name << "': tolerance = " << c.tolerance
         << ", must be finite and >= 0";
  } else if (!(std::isfinite(c.weight) && c.weight >= 0.0)) {
    *msg << "Problem: " << kind << " constraint " << index << " '" << c.name << "': weight = " << c.weight
         << ", must be finite and >= 0";
  } else {
    return true;
  }
  return false;
}

// The evaluator of Problem::SetObjective: forwards to a function shared by all its evaluators.
class FunctionEvaluator final : public Evaluator {
 public:
  explicit FunctionEvaluator(std::shared_ptr<const ObjectiveFunction> function) : function_(std::move(function)) {}
  EvaluationStatus Evaluate(const Eigen::VectorXd& x, Evaluation* out) override { return (*function_)(x, out); }

 private:
  std::shared_ptr<const ObjectiveFunction> function_;
};

}  // namespace

void Problem::SetObjective(ObjectiveFunction function) {
  if (!function) {
    make_evaluator = nullptr;
    return;
  }
  auto shared = std::make_shared<const ObjectiveFunction>(std::move(function));
  make_evaluator = [shared]() -> std::unique_ptr<Evaluator> { return std::make_unique<FunctionEvaluator>(shared); };
}

bool Problem::IsValid(std::string* error) const {
  std::ostringstream msg;
  bool ok = true;
  if (variables.empty()) {
    msg << "Problem: no decision variables";
    ok = false;
  }
  for (std::size_t i = 0; ok && i < variables.size(); ++i) {
    const Variable& v = variables[i];
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower < v.upper)) {
      msg << "Problem: variable " << i << " '" << v.name << "': bounds [" << v.lower << ", " << v.upper
          << "] must be finite with lower < upper";
      ok = false;
    } else if (!(std::isfinite(v.scale) && v.scale >= 0.0)) {
      msg << "Problem: variable " << i << " '" << v.name << "': scale = " << v.scale
          << ", must be finite and >= 0 (0 = use upper - lower)";
      ok = false;
    }
  }
  if (ok && objective_terms < 0) {
    msg << "Problem: objective_terms = " << objective_terms << ", must be >= 0";
    ok = false;
  }
  for (std::size_t i = 0; ok && i < inequalities.size(); ++i) ok = CheckConstraint(inequalities[i], "inequality", i, &msg);
  for (std::size_t i = 0; ok && i < inequalities.size(); ++i) {
    if (inequalities[i].terms < 0) {
      msg << "Problem: inequality " << i << " '" << inequalities[i].name << "': terms = "
          << inequalities[i].terms << ", must be >= 0";
      ok = false;
    }
  }
  for (std::size_t j = 0; ok && j < equalities.size(); ++j) {
    if (equalities[j].terms != 0) {
      msg << "Problem: equality " << j << " '" << equalities[j].name << "': terms = "
          << equalities[j].terms << ", must be 0 (terms are for inequalities)";
      ok = false;
    }
  }
  for (std::size_t i = 0; ok && i < equalities.size(); ++i) ok = CheckConstraint(equalities[i], "equality", i, &msg);
  if (ok && !make_evaluator) {
    msg << "Problem: no evaluator factory set (set make_evaluator, or call SetObjective)";
    ok = false;
  }
  if (!ok && error != nullptr) *error = msg.str();
  return ok;
}

void Problem::Validate() const {
  std::string error;
  if (!IsValid(&error)) throw std::invalid_argument(error);
}

Eigen::VectorXd Problem::Lower() const {
  Eigen::VectorXd v(NumVariables());
  for (int i = 0; i < NumVariables(); ++i) v[i] = variables[i].lower;
  return v;
}

Eigen::VectorXd Problem::Upper() const {
  Eigen::VectorXd v(NumVariables());
  for (int i = 0; i < NumVariables(); ++i) v[i] = variables[i].upper;
  return v;
}

Eigen::VectorXd Problem::StepRanges() const {
  Eigen::VectorXd v(NumVariables());
  for (int i = 0; i < NumVariables(); ++i) v[i] = variables[i].StepRange();
  return v;
}

Evaluation Problem::MakeEvaluation() const {
  Evaluation e;
  e.inequality = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(inequalities.size()));
  e.equality = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(equalities.size()));
  e.terms = Eigen::VectorXd::Zero(objective_terms);
  e.inequality_terms = Eigen::VectorXd::Zero(InequalityTermCount());
  return e;
}

int Problem::InequalityTermCount() const {
  int k = 0;
  for (const Constraint& c : inequalities) k += c.terms;
  return k;
}

Eigen::VectorXd Problem::Project(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = x;
  for (int i = 0; i < NumVariables(); ++i) y[i] = std::clamp(y[i], variables[i].lower, variables[i].upper);
  return y;
}

double PenalisedValue(const Problem& problem, const Evaluation& e) {
  double merit = e.value;
  for (std::size_t i = 0; i < problem.inequalities.size(); ++i) {
    const Constraint& c = problem.inequalities[i];
    const double v = std::max(0.0, e.inequality[static_cast<Eigen::Index>(i)]) / c.scale;
    merit += c.weight * v * v;
  }
  for (std::size_t j = 0; j < problem.equalities.size(); ++j) {
    const Constraint& c = problem.equalities[j];
    const double v = std::max(0.0, std::abs(e.equality[static_cast<Eigen::Index>(j)]) - c.tolerance) / c.scale;
    merit += c.weight * v * v;
  }
  return merit;
}

double MaxScaledViolation(const Problem& problem, const Evaluation& e) {
  double worst = 0.0;
  for (std::size_t i = 0; i < problem.inequalities.size(); ++i) {
    const Constraint& c = problem.inequalities[i];
    worst = std::max(worst, (e.inequality[static_cast<Eigen::Index>(i)] - c.tolerance) / c.scale);
  }
  for (std::size_t j = 0; j < problem.equalities.size(); ++j) {
    const Constraint& c = problem.equalities[j];
    worst = std::max(worst, (std::abs(e.equality[static_cast<Eigen::Index>(j)]) - c.tolerance) / c.scale);
  }
  return worst;
}

bool IsFeasible(const Problem& problem, const Evaluation& e) { return MaxScaledViolation(problem, e) <= 0.0; }

EvaluatorPool::EvaluatorPool(const Problem& problem, int workers) {
  if (workers < 1) {
    throw std::invalid_argument("EvaluatorPool: workers = " + std::to_string(workers) + ", must be >= 1");
  }
  if (!problem.make_evaluator) {
    throw std::invalid_argument(
        "EvaluatorPool: the problem has no evaluator factory (set Problem::make_evaluator, or call SetObjective)");
  }
  evaluators_.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) {
    std::unique_ptr<Evaluator> evaluator = problem.make_evaluator();
    if (!evaluator) {
      throw std::invalid_argument("EvaluatorPool: Problem::make_evaluator returned null (for worker " +
                                  std::to_string(w) + "); it must return a new evaluator on every call");
    }
    evaluators_.push_back(std::move(evaluator));
  }
}

Evaluator& EvaluatorPool::operator[](int worker) {
  assert(worker >= 0 && worker < size() && "EvaluatorPool: worker index out of range");
  return *evaluators_[static_cast<std::size_t>(worker)];
}

bool EvaluateObjective(const Problem& problem, Evaluator& evaluator, const Eigen::VectorXd& x, Evaluation* out) {
  const auto n_g = static_cast<Eigen::Index>(problem.inequalities.size());
  const auto n_h = static_cast<Eigen::Index>(problem.equalities.size());
  if (out->inequality.size() != n_g) out->inequality.resize(n_g);
  if (out->equality.size() != n_h) out->equality.resize(n_h);
  if (out->terms.size() != problem.objective_terms) out->terms.resize(problem.objective_terms);
  const int n_t = problem.InequalityTermCount();
  if (out->inequality_terms.size() != n_t) out->inequality_terms.resize(n_t);
  const EvaluationStatus status = evaluator.Evaluate(x, out);
  if (out->inequality.size() != n_g || out->equality.size() != n_h ||
      out->terms.size() != problem.objective_terms || out->inequality_terms.size() != n_t) {
    throw std::logic_error("Evaluator::Evaluate resized the constraint or term vectors of its Evaluation");
  }
  const bool ok = status == EvaluationStatus::kSuccess && std::isfinite(out->value) &&
                  out->inequality.allFinite() && out->equality.allFinite() &&
                  out->terms.allFinite() && out->inequality_terms.allFinite();
  if (!ok) out->value = std::numeric_limits<double>::infinity();
  return ok;
}

}  // namespace rfekit::optim
