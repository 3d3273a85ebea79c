#pragma once
// Implicit, stiff-capable integrator: SUNDIALS 6.4 CVODE (Hindmarsh et al., ACM TOMS 31 (2005)
// 363-396) with variable-order variable-step BDF (orders 1..5), Newton iteration and the dense
// direct linear solver (SUNDenseMatrix + SUNLinSol_Dense). The Jacobian is CVODE's difference-
// quotient approximation by default, or OdeSystem::Jacobian() (CvodeOptions::jacobian = kSystem).
// Or (CvodeOptions::linear_solver = kKrylov) matrix-free Newton-Krylov: GMRES (SUNLinSol_SPGMR)
// with CVODE's difference-quotient Jacobian-vector products (one right-hand side per iteration)
// and the system's preconditioner (OdeSystem::PreconditionerSetup/Solve, left preconditioning;
// none when the system has none). With an O(n) preconditioner that captures the stiff part of
// the Newton matrix (the full RFE chain's, docs/rfe-model.md sec. 11) a step costs O(n), where
// the dense solver's DQ Jacobian and LU cost O(n^2) and O(n^3).
//
// Observer protocol: CVODE runs in CV_ONE_STEP mode with CVodeSetStopTime(t_end), so the observer
// is called after EVERY internal step (as for the explicit integrators) and the last step ends
// exactly on t_end. The dense output is CVODE's own Nordsieck interpolant (CVodeGetDky) over the
// last step. Every CVODE return flag is mapped to an IntegrationTermination and a message
// (CvodeFlagTermination / CvodeFlagMessage); CVODE's own error text is appended (never printed).
//
// Right-hand-side failures (Derivative() false, or a non-finite derivative) are reported to CVODE
// as recoverable, so it retries with a smaller step. One CvodeIntegrator owns a SUNContext and the
// CVODE memory and reuses them across Integrate() calls of the same state size (CVodeReInit);
// build one per thread. Not copyable; movable. Nothing is allocated per step with
// jacobian = kSystem; SUNDIALS 6.4's DQ Jacobian allocates 3 small blocks per Jacobian evaluation.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "rfe/integrator.h"

namespace rfekit::rfe {

enum class CvodeJacobian {
  kDifferenceQuotient,  // CVODE's internal DQ approximation (n extra RHS evaluations per setup)
  kSystem,              // OdeSystem::Jacobian(); Integrate() throws if !system.HasJacobian()
};

enum class CvodeLinearSolver {
  kDense,   // SUNLinSol_Dense on a dense Jacobian (the reference)
  kKrylov,  // SUNLinSol_SPGMR, matrix-free, with OdeSystem's preconditioner when it has one
};

struct CvodeOptions {
  double rtol = 1e-6;           // relative tolerance; > 0
  double atol = 1e-9;           // absolute tolerance (state units); > 0
  Eigen::VectorXd atol_vector;  // per-component atol (size StateSize(), entries > 0); empty = atol
  std::int64_t max_steps = 1'000'000;  // internal steps per Integrate(); >= 1
  int max_order = 5;                   // BDF order bound, in [1, 5]
  double initial_step = 0.0;           // s; 0 = CVODE's estimate; >= 0
  double max_step = 0.0;               // s; 0 = unbounded; >= 0
  double min_step = 0.0;               // s; >= 0 (CVODE fails with kStepSizeTooSmall below it)
  int max_nonlinear_iterations = 3;    // Newton iterations per step (CVODE default 3); >= 1
  int max_error_test_failures = 7;     // per step (CVODE default 7); >= 1
  int max_convergence_failures = 10;   // per step (CVODE default 10); >= 1
  CvodeJacobian jacobian = CvodeJacobian::kDifferenceQuotient;  // kDense only
  CvodeLinearSolver linear_solver = CvodeLinearSolver::kDense;
  int krylov_dimension = 10;  // kKrylov: largest Krylov subspace (GMRES iterations), in [1, 500]
  // kKrylov: CVODE calls the preconditioner setup at least every this many steps (CVODE's
  // msbp; also on a gamma change > 30 % or a convergence failure); >= 1. For the full crane 10..20
  // measured ~13 % cheaper than 1 (a setup every step) with no more GMRES iterations.
  int preconditioner_setup_frequency = 20;
  // kKrylov: the linear solves' tolerance factor (CVodeSetEpsLin, CVODE default 0.05); > 0.
  double linear_tolerance_factor = 0.05;
  // BDF stability limit detection (CVodeSetStabLimDet): lowers the order when BDF 3-5 would be
  // unstable for lightly damped oscillatory modes (eigenvalues near the imaginary axis).
  bool stability_limit_detection = false;

  bool IsValid(std::string* error) const;
};

// The termination and the message for a CVODE return flag (CV_SUCCESS, CV_TOO_MUCH_WORK, ...).
IntegrationTermination CvodeFlagTermination(int flag);
std::string CvodeFlagMessage(int flag);

class CvodeIntegrator final : public Integrator {
 public:
  // Throws std::invalid_argument if !options.IsValid(); std::runtime_error if SUNContext_Create
  // fails.
  explicit CvodeIntegrator(const CvodeOptions& options = CvodeOptions());
  ~CvodeIntegrator() override;
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  const CvodeOptions& Options() const { return options_; }

  // Throws std::invalid_argument for a wrong atol_vector size or kSystem without a Jacobian;
  // std::runtime_error if CVODE cannot be set up (memory).
  IntegrationSummary Integrate(OdeSystem& system, double t0, double t_end,
                               Eigen::Ref<Eigen::VectorXd> x,
                               IntegrationObserver* observer = nullptr) override;

 private:
  struct Impl;
  CvodeOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rfekit::rfe
