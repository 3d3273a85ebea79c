#pragma once
// The drive optimisation of any crane model as an optim::Problem (docs/optimisation.md): glue
// between crane/ (models, criteria) and optim/ (parameterisations, optimisers), written once for
// every kind.
//
// Decision: the free nodal values of the problem's DriveParameterisation (linear end conditions
// eliminated exactly). Objective: the criteria's objective of the simulated motion. Constraints,
// in this order: every constraint of the criteria as g = +-(value - limit) + margin <= 0 (the
// margin tightens it on the reduced model so that the optimum stays feasible when replayed on
// the full one), then the bounds of the eliminated nodal values. A diverged or implausible run
// (a failed check: a rope that pushes) is a failed evaluation, never the best.
//
// Model/Data: a CraneProblem is constant once built; optim makes one Evaluator per worker through
// the problem's factory (its own simulator, drive functions and buffers), so workers share
// nothing mutable.

#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "crane/crane_model.h"
#include "crane/simulator.h"
#include "optim/drive_function.h"
#include "optim/problem.h"

namespace rfekit::study {

struct ProblemOptions {
  double penalty_weight = 100.0;  // w of every constraint's exterior quadratic penalty, > 0
  // Scale of the eliminated values' bound constraints: this fraction of their channel's range.
  double eliminated_bound_scale = 0.05;
  crane::SimulationOptions simulation;  // integrator settings of every candidate; a candidate
                                        // ended by simulation.stop throws StoppedError
};

// Thrown by an evaluation whose simulation was ended by SimulationOptions::stop: it leaves every
// optimiser (they pass an evaluator's exception on, optim/problem.h) so that a cancelled study
// returns after the candidate in flight instead of finishing its budget. RunCase catches it.
class StoppedError : public std::runtime_error {
 public:
  StoppedError() : std::runtime_error("stopped") {}
};

class CraneProblem {
 public:
  // `model` must outlive the problem. Throws std::invalid_argument when the criteria refer to
  // channels the model lacks or the drive problem does not fit the model's drive channels.
  CraneProblem(const crane::CraneModel& model, crane::DriveProblem drive_problem,
               const ProblemOptions& options);
  ~CraneProblem();
  CraneProblem(const CraneProblem&) = delete;
  CraneProblem& operator=(const CraneProblem&) = delete;

  const optim::Problem& Problem() const { return problem_; }
  const crane::CraneModel& Model() const { return *model_; }
  const crane::DriveProblem& Drive() const { return drive_; }
  const optim::DriveParameterisation& Parameterisation() const { return drive_.parameterisation; }
  const crane::Criteria& Criteria() const { return drive_.criteria; }
  const ProblemOptions& Options() const { return options_; }

  // The initial drive as an optimiser vector.
  Eigen::VectorXd InitialPoint() const;
  // Optimiser vector -> full nodal decision (eliminated values solved), and back.
  Eigen::VectorXd FullDecision(const Eigen::VectorXd& x) const;
  Eigen::VectorXd OptimiserPoint(const Eigen::VectorXd& decision) const;
  // The drive functions of a full nodal decision, one per drive channel.
  std::vector<optim::DriveFunction> DrivesOf(const Eigen::VectorXd& decision) const;

 private:
  class Evaluator;
  const crane::CraneModel* model_;
  crane::DriveProblem drive_;
  ProblemOptions options_;
  optim::Problem problem_;
};

}  // namespace rfekit::study
