#pragma once
// The study of any crane kind (docs/architecture.md; the paper's two-model approach): optimise the
// drive on the reduced model (m modes, or the rigid boom), then replay the optimum on the full
// RFE model and compare. A library with no I/O of its own: `rfekit optimize` parses options,
// calls Solve and writes what it returns; maps of base functions call RunCase per grid node.
//
//   study::StudySummary summary;
//   study::Solve(options, study::Study{&crane}, &summary);   // Ceres' Solve(options, problem, &summary)
//   if (!summary.ok) ... summary.message
//
// RunCase is a pure function of its inputs (the crane definition and the options): a sweep gives
// the same numbers however its cases are split over threads, processes or machines.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "crane/simulator.h"
#include "crane/trajectory.h"
#include "optim/drive_function.h"
#include "optim/multi_start.h"
#include "tools/study/checks.h"
#include "tools/study/crane_problem.h"

namespace rfekit::study {

struct StudyOptions {
  std::string variant;                             // drive variant; "" = the kind's default
  crane::BoomForm boom = crane::BoomForm::kModal;  // the reduced model: kRigid or kModal
  int modes = 3;                 // m for kModal, >= 1
  // optim::MinimizerNames(); "" = the crane's suggestion (crane::DriveProblem::method), else
  // COBYLA: on the onshore study and its variants it reaches lower feasible objectives than
  // Hooke-Jeeves in fewer evaluations; the A-frame's minimax suggests SLSQP
  // (docs/optimisation.md).
  std::string method;
  int starts = 1;                // multi-start runs, >= 1 (start 0 is the initial drive)
  std::uint64_t seed = 1;        // of the multi-start points
  // worker threads, >= 1 (results do not depend on it). Solve with >= 2 runs its independent
  // stages (the main case, the rigid-boom optimisation) at once, each on half of them.
  int threads = 1;
  int max_evaluations = 0;       // per start, >= 1; 0 = the crane's suggestion, else 600
  double step_tolerance = 1e-3;  // relative step at which a pattern search stops, (0, 1)
  double initial_step = 0.1;     // initial step as a fraction of each variable's range, (0, 1]
  int full_elements = 0;         // sdes of the RFE boom of every form; 0 = the model file's
  bool verify = true;            // replay the optimum on the full model
  // The replay's objective must lie within this relative difference of the reduced model's
  // (check verification_agreement, tools/study/checks.h), > 0.
  double verify_tolerance = kDefaultVerifyTolerance;
  bool optimise_rigid_too = true;  // Solve: also optimise on m = 0 (the paper's curve II)
  ProblemOptions problem;          // penalty weight, integrator of the candidates
  // Progress (called serialised, also when Solve runs stages at once: then the calls of the
  // stages interleave, each naming its stage): stage name, evaluations so far, best penalised value; a stage
  // without evaluations (the replay on the full model) is announced once with evaluations -1.
  std::function<void(const std::string& stage, int evaluations, double best)> progress;
  // Cancellation (Ctrl-C in the Python API): when it reads true, the simulation in flight ends
  // at its next step, the optimisers return after the candidates in flight, and the result says
  // ok = false, stopped, "stopped". Null = never stopped. Must outlive the call; another thread
  // may set it at any time. Overrides problem.simulation.stop.
  const std::atomic<bool>* stop = nullptr;

  // False (with a message naming the field, its value and the rule) when unusable.
  bool IsValid(std::string* error) const;
};

// What to solve: a crane definition (its kind, parameters and criteria), and optionally a start
// drive other than the definition's initial one (a full nodal decision, e.g. from drive.csv).
struct Study {
  const crane::CraneDefinition* crane = nullptr;
  std::optional<Eigen::VectorXd> start;
};

// One simulated drive, with its trajectory when recorded.
struct StudyRun {
  std::string name;          // "initial", "optimal", "rigid_optimal", "verification"
  std::string model;         // "modal-3", "rigid", "full-20", ...
  Eigen::VectorXd decision;  // full nodal decision
  std::vector<optim::DriveFunction> drives;  // one per drive channel
  crane::SimulationResult result;
  crane::Trajectory trajectory;  // empty unless recorded
};

// The outcome of one case: the optimisation on the reduced model and its verification.
struct CaseResult {
  bool ok = false;
  bool stopped = false;  // ended by StudyOptions::stop (then !ok, message "stopped")
  std::string message = "RunCase was not called";  // why not ok
  std::string variant;
  optim::DriveParameterisation parameterisation;  // the drives' nodes, units and end conditions
  crane::Criteria criteria;                       // what was optimised and checked
  StudyRun initial;       // the start drive on the reduced model
  StudyRun optimal;       // the optimum on the reduced model
  StudyRun verification;  // the optimum replayed on the full model (options.verify)
  // Why there is no replay (empty when there is one): the options asked for none, or the kind
  // has no full model (crane::CraneDefinition::Forms).
  std::string verification_skipped;
  optim::MultiStartSummary optimisation;
  std::vector<std::string> variable_names;
  int reduced_dof = 0, full_dof = 0, full_elements = 0;
  std::vector<double> reduced_frequencies_hz;  // the retained clamped boom modes
  double relative_difference = 0.0;  // |objective full - reduced| / reduced (NaN when not run)
  // The check verification_agreement (tools/study/checks.h): |objective full - reduced| /
  // agreement_scale, the scale the larger of |reduced| and the reduction the optimisation made,
  // |initial - reduced| (both on the reduced model); NaN when not run.
  double agreement = 0.0, agreement_scale = 0.0;
  double optimise_seconds = 0.0, verify_seconds = 0.0, wall_seconds = 0.0;
};

// `options` with the crane's suggestions filled in where it leaves them open: the method ("")
// and the evaluation budget (0) from the reduced model's crane::DriveProblem, else cobyla and
// 600; verify off for a kind without the full form. Throws std::invalid_argument as RunCase.
StudyOptions ResolveStudyOptions(const Study& study, const StudyOptions& options);

// Runs one case (with ResolveStudyOptions). Throws std::invalid_argument for invalid options or a start drive of the wrong
// size; a failure (a model that cannot be built, a start drive that diverges, an optimisation
// with no simulable candidate, a replay that diverges) is reported in the result. Trajectories
// are recorded only when `record_trajectories`.
CaseResult RunCase(const Study& study, const StudyOptions& options, bool record_trajectories = false);

struct StudySummary {
  bool ok = false;
  bool stopped = false;  // ended by StudyOptions::stop (then !ok, message "stopped")
  std::string message = "Solve was not called";
  StudyOptions options;  // resolved (ResolveStudyOptions)
  std::string kind, variant;
  crane::ChannelTable drive_channels;  // of the variant
  CaseResult main;            // the reduced model's optimisation and the verification
  StudyRun rigid_optimal;     // the optimum on the rigid boom (empty name when not run)
  optim::MultiStartSummary rigid_optimisation;
  // The checks of the main case that failed (CheckCase with options.verify_tolerance): a
  // finished study whose result must not be read as a good one (exit code 3 of the CLI).
  std::vector<FailedCheck> failed_checks;
  double wall_seconds = 0.0;
};

// The whole study, trajectories recorded. Throws std::invalid_argument for invalid options.
void Solve(const StudyOptions& options, const Study& study, StudySummary* summary);

// Simulates `drives` on `model` under `criteria`, recording the trajectory when asked.
StudyRun SimulateDrives(const crane::CraneModel& model, const crane::Criteria& criteria,
                        std::vector<optim::DriveFunction> drives,
                        const crane::SimulationOptions& options, std::string name, bool record);

// Optimises `problem` from `x0` with the options' method, budget, starts, seed and threads
// (options resolved: ResolveStudyOptions); progress through options.progress under `stage`.
optim::MultiStartSummary Optimise(const optim::Problem& problem, const Eigen::VectorXd& x0,
                                  const StudyOptions& options, const std::string& stage);

// The simulation options of a replay on the full model: the integrator it needs.
crane::SimulationOptions FullModelSimulation(const crane::SimulationOptions& reduced);

}  // namespace rfekit::study
