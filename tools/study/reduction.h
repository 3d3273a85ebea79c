#pragma once
// The model-reduction study (`rfekit reduction`): how many modes m the reduced model of a crane
// kind needs, measured against the full RFE model built from the same discretisation.
//
// Three kinds of comparison, for m = 0..K:
//  1. Frequencies.
//     - Clamped boom: the reduced model's m frequencies ARE the full clamped model's first m (the
//       basis is made of those modes), so their relative error is zero by construction; they are
//       reported for reference only.
//     - Free-foot coupled [theta, p] system: the boom pinned at its foot with no rope and no
//       gravity, linear in the deformation. Its reduced mass and stiffness are a Rayleigh-Ritz
//       projection of the full linear RFE chain's on nested subspaces span(V_m), so every
//       frequency decreases monotonically with m and equals the full model's when m = n
//       (Courant-Fischer). This is the clean convergence measure of the basis.
//     - Crane level: the whole crane linearised about the static operating point its kind
//       proposes (onshore: the load hanging clear of the deck, the drum held), by a
//       finite-difference Jacobian and its eigenvalues. The full model is exact in large
//       rotations and carries the geometric (P-delta) softening of a compressed boom that the
//       modal model neglects, so even with all modes the crane-level frequencies differ by that
//       effect: this is what the truncation costs in the real model.
//  2. Time response to one drive: max and RMS of the difference to the full model of every
//     output the kind compares (onshore: rope force, load height, tip deflection) over the common
//     output times (the full model's rows interpolated linearly onto the reduced model's times).
//  3. Cost: ns per right-hand-side evaluation, CPU time of the run, steps, rhs evaluations.
// The recommended m is the smallest m whose every compared output with a tolerance is within it
// (an absolute tolerance, or a fraction of the full model's range of that output).

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "modal/modal_basis.h"
#include "optim/drive_function.h"
#include "rfe/rfe_model.h"
#include "tools/study/linearisation.h"

namespace rfekit::study {

// Non-zero natural frequencies (rad/s, ascending) of the free-foot coupled [theta, p] system:
// mass [[J_O, h^T], [h, I]], stiffness diag(0, Omega^2). The pinned foot's rigid rotation
// (omega = 0) is condensed out: (I - h h^T / J_O) p'' + Omega^2 p = 0. m values (none for m = 0).
Eigen::VectorXd FreeFootFrequencies(const modal::ModalBasis& basis);
// The same for the full linear RFE chain in joint coordinates [theta, phi_1..phi_n]: mass
// [[J_O, M0^T], [M0, M]], stiffness diag(0, K): (M - M0 M0^T / J_O) v'' + K v = 0. n values.
Eigen::VectorXd FreeFootFrequencies(const rfe::RfeModel& model);

struct ReductionOptions {
  std::string variant;           // drive variant of the time responses ("" = the kind's default)
  int modes_max = 6;             // K: m = 0..K (capped at the element count), >= 0
  int elements = 0;              // > 0 overrides the model's boom elements
  // Tolerances replacing the kind's for these channels (ComparedOutputs() by channel name).
  std::vector<crane::ComparedOutput> tolerances;
  int compared_frequencies = 5;  // lowest crane-level / free-foot frequencies compared, >= 1
  int timing_repeats = 3;        // runs per model for the CPU time (median), >= 1
  int rhs_loops = 5;             // timing loops for rhs_ns (median), >= 1
  LinearisationOptions linearisation;
  // The drive of the time responses, one function per drive channel; empty: the kind's initial
  // drive.
  std::vector<optim::DriveFunction> drives;
  std::function<void(const std::string&)> progress;  // status lines (may be empty)

  bool IsValid(std::string* error) const;
};

struct ResponseError {
  double max = 0.0;  // max |reduced - full| over the common output times
  double rms = 0.0;  // RMS of the same
};

// The cost and the time response of one model on the drive.
struct ModelRun {
  bool ok = false;
  std::string message;             // failure message when !ok
  std::string integrator;
  double dt = 0.0;                 // s, RK4 step used (0 for adaptive integrators)
  std::vector<std::string> warnings;  // of the simulator (e.g. RK4 step above stability)
  int dof = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();
  double run_seconds = 0.0;        // s, median CPU time of one run (no trajectory recorded)
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  double rhs_ns = 0.0;             // ns per right-hand-side evaluation (median, CPU time)
  double rhs_per_second = 0.0;     // rhs evaluations per second of the run
};

struct ReductionRow {
  int modes = 0;                      // m
  ModelRun run;
  Eigen::VectorXd clamped_hz;         // Hz, the m clamped frequencies of the basis
  Eigen::VectorXd free_foot_hz;       // Hz, the min(m, compared) lowest free-foot frequencies
  Eigen::VectorXd free_foot_error;    // -, relative to the full model's
  Linearisation crane;                // crane-level linearisation of this model
  Eigen::VectorXd crane_hz;           // Hz, its min(count, compared) lowest frequencies
  Eigen::VectorXd crane_error;        // -, relative to the full model's
  std::vector<ResponseError> errors;  // per compared output (ReductionResult::compared)
  double objective_error = std::numeric_limits<double>::quiet_NaN();  // -, relative
  bool within_tolerance = false;
};

struct ReductionResult {
  std::string kind, variant;
  int elements = 0;
  ReductionOptions options;
  std::vector<crane::ComparedOutput> compared;  // the outputs compared and their tolerances
  std::vector<std::string> compared_units;      // unit of each
  std::vector<double> ranges;                   // the full model's max - min of each
  ModelRun full;
  Eigen::VectorXd full_clamped_hz;    // Hz, the lowest modes_max clamped frequencies
  Eigen::VectorXd full_free_foot_hz;  // Hz, the lowest `compared` free-foot frequencies
  std::string operating_point;        // what the crane-level linearisation is about
  Linearisation full_crane;
  Eigen::VectorXd full_crane_hz;      // Hz, the lowest `compared` crane-level frequencies
  std::vector<ReductionRow> rows;     // m = 0..K
  int recommended_modes = -1;         // smallest m within every tolerance; -1 when none
  std::vector<std::string> warnings;
  double wall_seconds = 0.0;
};

// Runs the study. Throws std::invalid_argument for invalid options (or a kind without an RFE
// boom) and std::runtime_error when the full model's run fails; a diverging reduced run is
// reported in its ModelRun.
ReductionResult RunReductionStudy(const crane::CraneDefinition& crane,
                                  const ReductionOptions& options);

}  // namespace rfekit::study
