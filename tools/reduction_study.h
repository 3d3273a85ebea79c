#pragma once
// The model-reduction study (`rfekit reduction`, issue 6): how many modes m the reduced onshore
// crane needs, measured against the full RFE model built from the same discretisation.
//
// Three kinds of comparison, for m = 0..K:
//  1. Frequencies.
//     - Clamped boom: the reduced model's m frequencies ARE the full clamped model's first m (the
//       basis is made of those modes), so their relative error is zero by construction; they are
//       reported for reference only.
//     - Free-foot coupled [phi, p] system (MODELS.md 3.2): the boom pinned at its foot with no
//       luffing rope and no gravity, linear in the deformation. Its reduced mass and stiffness
//       are a Rayleigh-Ritz projection of the full linear RFE chain's on nested subspaces
//       span(V_m), so every frequency decreases monotonically with m and equals the full model's
//       when m = n (Courant-Fischer). This is the clean convergence measure of the basis.
//     - Crane level: the whole crane (luffing rope, hoist rope, hanging load) linearised about
//       its static equilibrium with the load hanging clear of the deck and the drum held (drum
//       angle prescribed), by a finite-difference Jacobian of OnshoreSystem::Derivative and the
//       eigenvalues of it (Eigen::EigenSolver). The full model is exact in large rotations and
//       carries the geometric (P-delta) softening of the compressed boom that the modal model
//       neglects (MODELS.md 3.4), so even with all modes the crane-level frequencies differ by
//       that effect: this is what the truncation costs in the real model.
//  2. Time response to one drive (rope force, load height y_N, boom tip deflection): max and RMS
//     of the difference to the full model over the common output times (the full model's rows
//     interpolated linearly onto the reduced model's output times).
//  3. Cost: ns per right-hand-side evaluation, wall time of the lift, steps, rhs evaluations.
// The recommended m is the smallest m whose max rope-force error is within force_tolerance of
// the full model's rope-force range AND whose max load-height error is within height_tolerance.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/drive.h"
#include "crane/onshore_crane.h"
#include "crane/onshore_params.h"
#include "crane/onshore_simulator.h"
#include "modal/modal_basis.h"
#include "rfe/dynamic_system.h"
#include "rfe/rfe_model.h"

namespace rfekit::tools {

// Central-difference Jacobian d xdot / d x of system.Derivative at (t, x), step
// 1e-7 (1 + |x_j|) per component (error O(h^2) + O(eps / h)). Throws std::runtime_error when the
// right-hand side fails.
Eigen::MatrixXd FiniteDifferenceJacobian(rfe::OdeSystem& system, double t,
                                         const Eigen::VectorXd& x);

// Spectral radius (1/s) of that Jacobian: max |lambda|, the stiffness an explicit step must resolve.
double JacobianSpectralRadius(rfe::OdeSystem& system, double t, const Eigen::VectorXd& x);

// Non-zero natural frequencies (rad/s, ascending) of the free-foot coupled [phi, p] system of
// MODELS.md 3.2: mass [[J_O, h^T], [h, I]], stiffness diag(0, Omega^2). The pinned foot's rigid
// rotation (omega = 0) is condensed out: (I - h h^T / J_O) p'' + Omega^2 p = 0. m values
// (none for m = 0).
Eigen::VectorXd FreeFootFrequencies(const modal::ModalBasis& basis);
// The same for the full linear RFE chain in joint coordinates [phi, phi_1..phi_n]: mass
// [[J_O, M0^T], [M0, M]], stiffness diag(0, K): (M - M0 M0^T / J_O) v'' + K v = 0. n values.
Eigen::VectorXd FreeFootFrequencies(const rfe::RfeModel& model);

struct HangingLoadOptions {
  double wound_in = 1.0;   // m of rope wound in from the initial (just taut) length: the load
                           // hangs about this high above its resting place on the deck
  int max_iterations = 50; // Newton iterations, >= 1
  double tolerance = 1e-9; // relative: max |acceleration| / (g) at the equilibrium
};

// The crane linearised about its static equilibrium with the load hanging.
struct CraneLinearisation {
  bool ok = false;
  std::string message = "LineariseHangingLoad was not called";
  Eigen::VectorXd state;             // x = [q, q'] at the equilibrium (q' = 0)
  Eigen::VectorXd frequencies;       // rad/s, ascending: |lambda| of the oscillatory eigenvalues
  Eigen::VectorXd damping_ratios;    // -, -Re(lambda) / |lambda| of the same
  int newton_iterations = 0;
  double residual = 0.0;             // m/s^2 or rad/s^2, max |q''| at the equilibrium
  double rope_force = 0.0;           // N, hoist-rope tension at the equilibrium
};

// Static equilibrium of `form` (any BoomForm; the variant is forced to kAcceleration so that the
// drum angle is prescribed) with the drum `options.wound_in / r_b` rad in, found by Newton on
// the accelerations with a finite-difference Jacobian, then the eigenvalues of the
// finite-difference Jacobian of Derivative with the drum's (alpha, alpha') removed.
CraneLinearisation LineariseHangingLoad(const crane::OnshoreCraneParams& params,
                                        crane::OnshoreCraneOptions form,
                                        const HangingLoadOptions& options = {});

struct ReductionOptions {
  int modes_max = 6;             // K: m = 0..K (capped at the element count), >= 0
  int elements = 0;              // > 0 overrides the model's boom elements
  crane::DriveVariant variant = crane::DriveVariant::kTorque;
  double force_tolerance = 0.01; // -, fraction of the full model's rope-force range (max - min)
  double height_tolerance = 1e-3;  // m, load height y_N
  int compared_frequencies = 5;  // lowest crane-level / free-foot frequencies compared, >= 1
  int timing_repeats = 3;        // lifts per model for the wall time (median), >= 1
  int rhs_loops = 5;             // timing loops for rhs_ns (median), >= 1
  HangingLoadOptions hanging;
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
  double objective = std::numeric_limits<double>::quiet_NaN();  // -, Omega (17)
  double max_rope_force = 0.0;     // N
  double lift_seconds = 0.0;       // s, median CPU time of one lift (no trajectory recorded)
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  double rhs_ns = 0.0;             // ns per right-hand-side evaluation (median, CPU time)
  double rhs_per_second = 0.0;     // rhs evaluations per second of the lift: rhs_evaluations / lift_seconds
};

struct ReductionRow {
  int modes = 0;                      // m
  ModelRun run;
  Eigen::VectorXd clamped_hz;         // Hz, the m clamped frequencies of the basis
  Eigen::VectorXd free_foot_hz;       // Hz, the min(m, compared) lowest free-foot frequencies
  Eigen::VectorXd free_foot_error;    // -, relative to the full model's
  CraneLinearisation crane;           // crane-level linearisation of this model
  Eigen::VectorXd crane_hz;           // Hz, its min(count, compared) lowest frequencies
  Eigen::VectorXd crane_error;        // -, relative to the full model's
  ResponseError rope_force;           // N
  ResponseError load_height;          // m
  ResponseError tip_deflection;       // m
  double objective_error = std::numeric_limits<double>::quiet_NaN();  // -, relative
  bool within_tolerance = false;
};

struct ReductionResult {
  int elements = 0;
  crane::DriveVariant variant = crane::DriveVariant::kTorque;
  ReductionOptions options;
  ModelRun full;
  Eigen::VectorXd full_clamped_hz;    // Hz, the lowest modes_max clamped frequencies
  Eigen::VectorXd full_free_foot_hz;  // Hz, the lowest `compared` free-foot frequencies
  CraneLinearisation full_crane;
  Eigen::VectorXd full_crane_hz;      // Hz, the lowest `compared` crane-level frequencies
  double rope_force_range = 0.0;      // N, max - min of the full model's rope force
  std::vector<ReductionRow> rows;     // m = 0..K
  int recommended_modes = -1;         // smallest m within both tolerances; -1 when none
  std::vector<std::string> warnings;
  double wall_seconds = 0.0;
};

// Runs the study on `drive` (in the crane's SI unit for `options.variant`). Throws
// std::invalid_argument for invalid options; a diverging run is reported in its ModelRun.
ReductionResult RunReductionStudy(const crane::OnshoreCraneParams& params,
                                  const crane::Drive& drive, const ReductionOptions& options);

}  // namespace rfekit::tools
