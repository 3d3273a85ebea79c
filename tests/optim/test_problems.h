#pragma once
// Problems with known optima for the optimiser tests (closed forms stated at each).

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "optim/problem.h"

namespace rfekit::optim::testing {

inline Variable Var(const char* name, double lower, double upper) { return Variable{name, lower, upper, 0.0}; }

// Rosenbrock f = 100 (y - x^2)^2 + (1 - x)^2 on [-2, 2]^2; minimum f = 0 at (1, 1).
inline Problem Rosenbrock() {
  Problem p;
  p.variables = {Var("x", -2.0, 2.0), Var("y", -2.0, 2.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
    return EvaluationStatus::kSuccess;
  });
  return p;
}

// f = (x - 3)^2 + (y + 1)^2 on [0, 2]^2: minimum on the bounds at (2, 0), f = 2.
inline Problem BoundOptimum() {
  Problem p;
  p.variables = {Var("x", 0.0, 2.0), Var("y", 0.0, 2.0)};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = std::pow(x[0] - 3.0, 2) + std::pow(x[1] + 1.0, 2);
    return EvaluationStatus::kSuccess;
  });
  return p;
}

// f = (x - 2)^2 + (y - 1)^2, g = x + y - 1 <= 0 on [-3, 3]^2.
// KKT: x* = (1, 0), multiplier 2, f* = 2. With the exterior penalty w max(0, g)^2 (s = 1):
// stationarity 2(x - 2) + 2 w g = 0 = 2(y - 1) + 2 w g gives x = y + 1, g = 2y, y = 1/(1 + 2w).
inline Problem ConstrainedQuadratic(double weight = 100.0) {
  Problem p;
  p.variables = {Var("x", -3.0, 3.0), Var("y", -3.0, 3.0)};
  p.inequalities = {Constraint{"x + y <= 1", 1.0, 0.0, weight}};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = std::pow(x[0] - 2.0, 2) + std::pow(x[1] - 1.0, 2);
    out->inequality[0] = x[0] + x[1] - 1.0;
    return EvaluationStatus::kSuccess;
  });
  return p;
}
inline Eigen::Vector2d PenalisedQuadraticOptimum(double weight = 100.0) {
  const double y = 1.0 / (1.0 + 2.0 * weight);
  return {y + 1.0, y};
}

// f = x^2 + y^2, h = x + 2 y - 2 = 0 on [-3, 3]^2: x* = (2/5, 4/5), f* = 4/5.
inline Problem EqualityQuadratic(double tolerance = 1e-6) {
  Problem p;
  p.variables = {Var("x", -3.0, 3.0), Var("y", -3.0, 3.0)};
  p.equalities = {Constraint{"x + 2y = 2", 1.0, tolerance, 100.0}};
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    out->value = x[0] * x[0] + x[1] * x[1];
    out->equality[0] = x[0] + 2.0 * x[1] - 2.0;
    return EvaluationStatus::kSuccess;
  });
  return p;
}

// Separable quadratic in n dimensions with optimum c_i = 0.1 (i + 1) - 0.35 (inside [-1, 1]).
inline Problem SeparableQuadratic(int n) {
  Problem p;
  for (int i = 0; i < n; ++i) p.variables.push_back(Var("x", -1.0, 1.0));
  p.SetObjective([](const Eigen::VectorXd& x, Evaluation* out) {
    double f = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) f += (i + 1.0) * std::pow(x[i] - (0.1 * (i + 1) - 0.35), 2);
    // A coupling term so that the exploration order matters.
    f += 0.3 * x[0] * x[x.size() - 1];
    out->value = f;
    return EvaluationStatus::kSuccess;
  });
  return p;
}

// Wraps p->make_evaluator so that every evaluation increments *calls (single-threaded use).
inline void CountCalls(Problem* p, int* calls) {
  class Counting final : public Evaluator {
   public:
    Counting(std::unique_ptr<Evaluator> inner, int* calls) : inner_(std::move(inner)), calls_(calls) {}
    EvaluationStatus Evaluate(const Eigen::VectorXd& x, Evaluation* out) override {
      ++*calls_;
      return inner_->Evaluate(x, out);
    }

   private:
    std::unique_ptr<Evaluator> inner_;
    int* calls_;
  };
  const EvaluatorFactory inner = p->make_evaluator;
  p->make_evaluator = [inner, calls]() -> std::unique_ptr<Evaluator> {
    return std::make_unique<Counting>(inner(), calls);
  };
}

// What the evaluators of an AuditedProblem observed (shared by all of them, hence atomic).
struct EvaluatorAudit {
  std::atomic<int> made{0};            // evaluators made by the factory
  std::atomic<int> evaluations{0};     // Evaluate calls over all evaluators
  std::atomic<int> in_progress{0};     // Evaluate calls running right now
  std::atomic<int> max_concurrent{0};  // most Evaluate calls seen running at once
  std::atomic<bool> shared_use{false};  // an evaluator was entered while another thread used it
};

// An evaluator that detects being used by two threads at once: its in_use_ flag is deliberately a
// plain bool, as any per-evaluator scratch would be, and an Evaluate that finds it set reports the
// overlap. Until two evaluations have been seen running at once, each waits (up to 20 ms) for a
// second one to start, so that a run with two threads really overlaps and a shared evaluator would
// be caught inside the wait. Values: the SeparableQuadratic objective.
class AuditedEvaluator final : public Evaluator {
 public:
  explicit AuditedEvaluator(EvaluatorAudit* audit) : audit_(audit) { ++audit_->made; }
  EvaluationStatus Evaluate(const Eigen::VectorXd& x, Evaluation* out) override {
    if (in_use_) audit_->shared_use = true;
    in_use_ = true;
    ++audit_->evaluations;
    const int running = ++audit_->in_progress;
    RaiseMax(running);
    if (audit_->max_concurrent.load() < 2) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
      while (audit_->in_progress.load() < 2 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::yield();
      }
      RaiseMax(audit_->in_progress.load());
    }
    double f = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) f += (i + 1.0) * std::pow(x[i] - (0.1 * (i + 1) - 0.35), 2);
    f += 0.3 * x[0] * x[x.size() - 1];
    out->value = f;
    --audit_->in_progress;
    in_use_ = false;
    return EvaluationStatus::kSuccess;
  }

 private:
  void RaiseMax(int running) {
    int seen = audit_->max_concurrent.load();
    while (running > seen && !audit_->max_concurrent.compare_exchange_weak(seen, running)) {
    }
  }

  EvaluatorAudit* audit_;
  bool in_use_ = false;
};

// SeparableQuadratic(n) evaluated by AuditedEvaluators reporting to *audit.
inline Problem AuditedProblem(int n, EvaluatorAudit* audit) {
  Problem p = SeparableQuadratic(n);
  p.make_evaluator = [audit]() -> std::unique_ptr<Evaluator> { return std::make_unique<AuditedEvaluator>(audit); };
  return p;
}

// SeparableQuadratic(n) with the same arithmetic, computed through per-evaluator mutable scratch: the
// shifted point is cached in a vector member, the thread sleeps for 20 us (so that a second thread
// on the same evaluator would overwrite the cache in between), then the value is summed from the
// cache. Shared between threads, the cache would be overwritten mid-evaluation and the results
// would change; used correctly, they equal SeparableQuadratic's bit for bit.
class ScratchEvaluator final : public Evaluator {
 public:
  EvaluationStatus Evaluate(const Eigen::VectorXd& x, Evaluation* out) override {
    if (shifted_.size() != static_cast<std::size_t>(x.size())) shifted_.resize(static_cast<std::size_t>(x.size()));
    for (Eigen::Index i = 0; i < x.size(); ++i) shifted_[static_cast<std::size_t>(i)] = x[i] - (0.1 * (i + 1) - 0.35);
    std::this_thread::sleep_for(std::chrono::microseconds(20));
    double f = 0.0;
    for (std::size_t i = 0; i < shifted_.size(); ++i) f += (i + 1.0) * std::pow(shifted_[i], 2);
    f += 0.3 * x[0] * x[x.size() - 1];
    out->value = f;
    return EvaluationStatus::kSuccess;
  }

 private:
  std::vector<double> shifted_;  // x_i - c_i
};

inline Problem ScratchProblem(int n) {
  Problem p = SeparableQuadratic(n);
  p.make_evaluator = []() -> std::unique_ptr<Evaluator> { return std::make_unique<ScratchEvaluator>(); };
  return p;
}

}  // namespace rfekit::optim::testing
