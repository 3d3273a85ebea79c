#pragma once
// The drive-optimisation problem of the onshore crane (DESIGN.md 1, 5.1; MODELS.md 7.2) as an
// optim::Problem: glue between crane/ (which knows nothing of optimisation) and optim/ (which
// knows nothing of cranes).
//
// Decision vector (n1 + n2 + 1 nodal values of the three-phase drive, DESIGN.md 1):
//  - torque variant: drum torques in units of the static holding torque M_st = m_N g r_b, boxed
//    by [torque_drive.min, torque_drive.max] (20); (18) and (19) are inequality constraints;
//  - acceleration variant: drum accelerations alpha'' in rad/s^2, boxed by
//    [acceleration_drive.min, .max]; the drum stop (19) alpha'(t_B) = 0 is linear in the decision
//    and is imposed exactly by eliminating the steady-phase value alpha''(t_R..t_H) (the
//    optimiser sees n1 + n2 variables). The steady node has the largest weight in the integral
//    (t_H - t_R plus half a sub-interval each side), so a move of another node changes it least:
//    eliminating the last braking node instead (weight half a sub-interval) made every move of
//    the pattern search swing that node across its bounds and stalled the search. The eliminated
//    node's bounds, the needed-torque bounds (20) and (18) are inequality constraints.
// Every constraint of the crane's SimulationResult becomes g = +-(value - limit) <= 0, tightened
// by a verification margin (see OnshoreProblemOptions) so that the reduced model's optimum stays
// feasible when it is replayed on the full RFE model. Diverged simulations are failed evaluations.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/onshore_crane.h"
#include "crane/onshore_simulator.h"
#include "optim/drive_function.h"
#include "optim/linear_elimination.h"
#include "optim/problem.h"
#include "optim/three_phase_layout.h"

namespace rfekit::tools {

struct OnshoreProblemOptions {
  // Penalty scales s of MODELS.md 7.2 (violations are measured in these units).
  double height_scale = 0.1;          // m, (18)
  double rope_speed_scale = 0.05;     // m/s, (19)
  double torque_scale = 0.05;         // fraction of M_st, (20)
  double acceleration_scale = 0.05;   // fraction of (max - min) of alpha'' nodes
  double penalty_weight = 100.0;      // w of every constraint
  // Verification margins: each constraint is tightened by this much on the reduced model.
  double height_margin = 0.02;        // m
  double rope_speed_margin = 0.2;     // fraction of lift.rope_speed_tolerance
  double torque_margin = 0.01;        // fraction of M_st
  int workers = 1;                    // simulators kept for concurrent evaluation, >= 1
  crane::SimulationOptions simulation;  // integrator settings of every candidate
};

// Maps the crane's drive-interpolation setting onto optim's.
optim::DriveInterpolation ToOptim(crane::DriveInterpolation interpolation);

// The three-phase layout of the model's lift for its variant's interpolation.
optim::ThreePhaseLayout LiftLayout(const crane::OnshoreCraneParams& params,
                                   crane::DriveVariant variant);

// The model's initial drive as the full nodal decision (n1 + n2 + 1 values, decision units):
// torque_drive.initial, acceleration_drive.initial, or the naive trapezoid of DESIGN.md 5.1.
// No simulation. Throws std::invalid_argument when the model's list has the wrong length.
Eigen::VectorXd InitialDecision(const crane::OnshoreCraneParams& params,
                                crane::DriveVariant variant);

// The drive a crane sees for an optim::DriveFunction in decision units (x `scale`).
class FunctionDrive final : public crane::Drive {
 public:
  FunctionDrive(const optim::DriveFunction* function, double scale)
      : function_(function), scale_(scale) {}
  double Value(double t) const override { return scale_ * function_->Value(t, &cursor_); }

 private:
  const optim::DriveFunction* function_;
  double scale_;
  mutable int cursor_ = 0;  // interval search hint; one FunctionDrive per thread
};

class OnshoreDriveProblem {
 public:
  // `crane` must outlive the problem. Simulates the initial drive once to size the constraints.
  OnshoreDriveProblem(const crane::OnshoreCrane& crane, const OnshoreProblemOptions& options);
  ~OnshoreDriveProblem();

  const optim::Problem& Problem() const { return problem_; }
  const crane::OnshoreCrane& Crane() const { return *crane_; }
  const optim::ThreePhaseLayout& Layout() const { return layout_; }
  crane::DriveVariant Variant() const;

  // Unit of the decision values ("M_st" = m_N g r_b for torques, "rad/s^2"), and the factor
  // from decision units to the drive's SI unit (M_st in N m, or 1).
  std::string DecisionUnit() const;
  double DriveScale() const { return scale_; }

  // The model's initial drive as an optimiser vector (reduced in the acceleration variant).
  Eigen::VectorXd InitialPoint() const;
  // Optimiser vector -> the full n1 + n2 + 1 nodal decision (solving the eliminated node).
  Eigen::VectorXd FullDecision(const Eigen::VectorXd& x) const;
  // Full nodal decision -> optimiser vector.
  Eigen::VectorXd OptimiserPoint(const Eigen::VectorXd& decision) const;
  // The drive function (decision units) of a full nodal decision.
  optim::DriveFunction DriveOf(const Eigen::VectorXd& decision) const;

 private:
  struct Worker;
  optim::EvaluationStatus Evaluate(const Eigen::VectorXd& x, int worker, optim::Evaluation* out);

  const crane::OnshoreCrane* crane_;
  OnshoreProblemOptions options_;
  optim::ThreePhaseLayout layout_;
  double scale_ = 1.0;
  std::unique_ptr<optim::LinearElimination> elimination_;  // acceleration variant only
  std::vector<double> margins_;                            // per crane constraint, in its unit
  optim::Problem problem_;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace rfekit::tools
