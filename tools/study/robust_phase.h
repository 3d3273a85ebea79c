#pragma once
// A drive robust to the wave's phase at the start of the lift (docs/map.md "Robust
// drives"): the operator does not choose the phase, so minimise the worst case of Omega over K
// evenly spaced start phases, every constraint imposed at every one of them, and compare the
// robust drive with the nominal optimum (the model's own phase) over a fine phase grid.
//
// The phase reaches the crane as a model-file value: the caller's factory makes the crane of a
// phase (in degrees), as a map's factory makes the crane of a grid node.

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "optim/multi_start.h"
#include "optim/problem.h"
#include "tools/study/crane_problem.h"
#include "tools/study/solve.h"

namespace rfekit::study {

// The worst case over scenarios of one drive problem (the same parameterisation, other models):
// Omega = max_k Omega_k as a minimax (one term per scenario, or every scenario's terms when the
// problems are minimax themselves), the constraints of every scenario (named "NAME @ LABEL"), the
// eliminated values' bounds once. Constant; one evaluator per worker holds one evaluator per
// scenario.
class WorstCaseProblem {
 public:
  // `scenarios` (>= 1, outliving this) must share their decision layout; labels name them.
  // Throws std::invalid_argument otherwise.
  WorstCaseProblem(std::vector<const CraneProblem*> scenarios, std::vector<std::string> labels);
  const optim::Problem& Problem() const { return problem_; }

 private:
  class Evaluator;
  std::vector<const CraneProblem*> scenarios_;
  int criteria_constraints_ = 0;  // of each scenario
  optim::Problem problem_;
};

using PhaseCraneFactory =
    std::function<std::shared_ptr<const crane::CraneDefinition>(double phase_degrees)>;

struct RobustPhaseOptions {
  int phases = 4;                // K design phases 0, 360/K, ... degrees, >= 2
  int distribution_phases = 36;  // the fine grid the drives are compared on, >= 2
  bool IsValid(std::string* error) const;
};

struct PhaseRun {
  double phase = 0.0;  // degrees
  double objective = 0.0;
  bool feasible = false;  // on the reduced model at that phase
  bool ok = false;        // simulated without divergence
};

struct RobustPhaseResult {
  bool ok = false;
  std::string message = "SolveRobustPhase was not called";
  std::string variant;
  optim::DriveParameterisation parameterisation;
  crane::Criteria criteria;
  CaseResult nominal;               // RunCase of the nominal crane (verification off)
  Eigen::VectorXd robust_decision;  // full nodal decision of the worst-case optimum
  optim::MultiStartSummary optimisation;
  double robust_worst = 0.0;        // max of Omega over the design phases
  bool robust_feasible = false;     // every constraint at every design phase
  std::vector<PhaseRun> robust_design;    // the robust drive at the design phases
  std::vector<PhaseRun> robust_grid, nominal_grid;  // both drives on the fine grid
  double wall_seconds = 0.0;
};

// The nominal optimum (RunCase of `nominal` from the kind's initial drive), the worst-case optimum
// over the design phases (from the same initial drive), and both on the fine grid. Throws
// std::invalid_argument for invalid options.
RobustPhaseResult SolveRobustPhase(const crane::CraneDefinition& nominal,
                                   const PhaseCraneFactory& factory, const StudyOptions& options,
                                   const RobustPhaseOptions& robust);

}  // namespace rfekit::study
