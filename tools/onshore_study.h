#pragma once
// The onshore-crane study (DESIGN.md 1, 3, 7; the paper's two-model approach): simulate the
// initial drive, optimise the drive on the reduced model (m modes; and on the rigid boom, m = 0,
// for the paper's curve II), then replay the optimum on the full RFE model and report both.
// Library glue over crane/ and optim/; `rfekit optimize` only parses options and writes outputs.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/onshore_crane.h"
#include "crane/onshore_simulator.h"
#include "optim/multi_start.h"
#include "tools/onshore_problem.h"

namespace rfekit::tools {

struct StudyOptions {
  crane::DriveVariant variant = crane::DriveVariant::kTorque;
  crane::BoomForm boom = crane::BoomForm::kModal;  // the reduced model: kRigid or kModal
  int modes = 3;                 // m for kModal, >= 1
  // optim::MinimizerNames(); COBYLA is the default: on the default study and its variants it
  // reaches lower feasible Omega than Hooke-Jeeves in fewer evaluations (docs/optimisation.md).
  std::string method = "cobyla";
  int starts = 1;                // multi-start runs, >= 1 (start 0 is the model's initial drive)
  std::uint64_t seed = 1;        // of the multi-start points
  int threads = 1;               // worker threads, >= 1 (results do not depend on it)
  int max_evaluations = 600;     // per start, >= 1
  double step_tolerance = 1e-3;  // relative step at which a pattern search stops, (0, 1)
  double initial_step = 0.1;     // initial step as a fraction of each variable's range, (0, 1]
  int full_elements = 0;         // sdes of the full model; 0 = the model file's
  bool optimise_rigid_too = true;  // also optimise on m = 0 (curve II of the paper's Fig. 5/8)
  OnshoreProblemOptions problem;   // penalty scales and verification margins
  // Progress (called serialised): stage name, evaluations so far, best penalised value.
  std::function<void(const std::string& stage, int evaluations, double best)> progress;

  // False (with a message naming the option) when unusable.
  bool IsValid(std::string* error) const;
};

// One simulated drive with its trajectory rows.
struct StudyRun {
  std::string name;        // "initial", "optimal", "rigid_optimal", "verification"
  std::string model;       // "modal-3", "rigid", "full-20", ...
  Eigen::VectorXd decision;  // nodal values (decision units)
  crane::SimulationResult result;
  std::vector<crane::CraneOutputs> rows;  // one per output step
};

struct StudyResult {
  StudyOptions options;
  std::string decision_unit;       // "M_st" or "rad/s^2"
  double drive_scale = 1.0;        // decision unit in SI (M_st in N m, or 1)
  Eigen::VectorXd node_times;      // s, n1 + n2 + 2 nodes
  std::vector<std::string> variable_names;
  StudyRun initial;                // initial drive on the reduced model
  StudyRun optimal;                // optimum on the reduced model
  StudyRun rigid_optimal;          // optimum on the rigid boom (when optimise_rigid_too)
  StudyRun verification;           // the optimum replayed on the full RFE model
  optim::MultiStartSummary optimisation;        // on the reduced model
  optim::MultiStartSummary rigid_optimisation;  // on m = 0 (when run)
  int reduced_dof = 0, full_dof = 0, full_elements = 0;
  std::vector<double> reduced_frequencies_hz;   // retained clamped boom modes
  double relative_difference = 0.0;  // |Omega_full - Omega_reduced| / Omega_reduced
  double optimise_seconds = 0.0, verify_seconds = 0.0, wall_seconds = 0.0;
};

// Runs the whole study. Throws std::invalid_argument for invalid options, std::runtime_error
// when a model cannot be built or the initial drive cannot be simulated.
StudyResult RunOnshoreStudy(const crane::OnshoreCraneParams& params, const StudyOptions& options);

// Simulates `decision` (nodal values, decision units) on `crane`, recording trajectory rows.
StudyRun SimulateDecision(const OnshoreDriveProblem& problem, const crane::OnshoreCrane& crane,
                          const Eigen::VectorXd& decision, const crane::SimulationOptions& options,
                          const std::string& name, const std::string& model_name);

// "rigid", "modal-3", "full-20".
std::string ModelName(const crane::OnshoreCrane& crane);

}  // namespace rfekit::tools
