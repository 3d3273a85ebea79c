#include "rfe/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rfekit::rfe {

bool CvodeOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(rtol > 0.0) || !std::isfinite(rtol)) {
    out << "CvodeOptions::rtol = " << rtol << "; expected finite > 0";
  } else if (!(atol > 0.0) || !std::isfinite(atol)) {
    out << "CvodeOptions::atol = " << atol << "; expected finite > 0";
  } else if (atol_vector.size() > 0 && !(atol_vector.array() > 0.0).all()) {
    out << "CvodeOptions::atol_vector has an entry <= 0 or NaN; expected all > 0";
  } else if (max_steps < 1) {
    out << "CvodeOptions::max_steps = " << max_steps << "; expected >= 1";
  } else if (max_order < 1 || max_order > 5) {
    out << "CvodeOptions::max_order = " << max_order << "; expected in [1, 5] (BDF)";
  } else if (!(initial_step >= 0.0) || !std::isfinite(initial_step)) {
    out << "CvodeOptions::initial_step = " << initial_step << " s; expected finite >= 0";
  } else if (!(max_step >= 0.0)) {
    out << "CvodeOptions::max_step = " << max_step << " s; expected >= 0 (0 = unbounded)";
  } else if (!(min_step >= 0.0) || !std::isfinite(min_step) ||
             (max_step > 0.0 && min_step > max_step)) {
    out << "CvodeOptions::min_step = " << min_step << " s; expected finite >= 0 and <= max_step";
  } else if (max_nonlinear_iterations < 1) {
    out << "CvodeOptions::max_nonlinear_iterations = " << max_nonlinear_iterations
        << "; expected >= 1";
  } else if (max_error_test_failures < 1) {
    out << "CvodeOptions::max_error_test_failures = " << max_error_test_failures
        << "; expected >= 1";
  } else if (max_convergence_failures < 1) {
    out << "CvodeOptions::max_convergence_failures = " << max_convergence_failures
        << "; expected >= 1";
  } else if (krylov_dimension < 1 || krylov_dimension > 500) {
    out << "CvodeOptions::krylov_dimension = " << krylov_dimension << "; expected in [1, 500]";
  } else if (preconditioner_setup_frequency < 1) {
    out << "CvodeOptions::preconditioner_setup_frequency = " << preconditioner_setup_frequency
        << "; expected >= 1";
  } else if (!(linear_tolerance_factor > 0.0) || !std::isfinite(linear_tolerance_factor)) {
    out << "CvodeOptions::linear_tolerance_factor = " << linear_tolerance_factor
        << "; expected finite > 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

IntegrationTermination CvodeFlagTermination(int flag) {
  switch (flag) {
    case CV_SUCCESS:
    case CV_TSTOP_RETURN:
    case CV_ROOT_RETURN:
    case CV_WARNING:
      return IntegrationTermination::kSuccess;
    case CV_TOO_MUCH_WORK:
      return IntegrationTermination::kMaxStepsExceeded;
    case CV_ERR_FAILURE:
    case CV_TOO_CLOSE:
      return IntegrationTermination::kStepSizeTooSmall;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return IntegrationTermination::kRhsFailure;
    default:
      return IntegrationTermination::kSolverFailure;
  }
}

std::string CvodeFlagMessage(int flag) {
  switch (flag) {
    case CV_SUCCESS:
      return "CV_SUCCESS: step taken";
    case CV_TSTOP_RETURN:
      return "CV_TSTOP_RETURN: reached the stop time";
    case CV_ROOT_RETURN:
      return "CV_ROOT_RETURN: a root was found";
    case CV_WARNING:
      return "CV_WARNING: succeeded with a warning";
    case CV_TOO_MUCH_WORK:
      return "CV_TOO_MUCH_WORK: too many internal steps before the output time "
             "(raise CvodeOptions::max_steps)";
    case CV_TOO_MUCH_ACC:
      return "CV_TOO_MUCH_ACC: the requested accuracy cannot be reached in double precision "
             "(raise rtol/atol)";
    case CV_ERR_FAILURE:
      return "CV_ERR_FAILURE: error test failed repeatedly or with |h| = hmin "
             "(divergence, a discontinuity, or tolerances too tight)";
    case CV_CONV_FAILURE:
      return "CV_CONV_FAILURE: the Newton iteration failed to converge repeatedly or with "
             "|h| = hmin (a poor Jacobian or a non-smooth right-hand side)";
    case CV_LINIT_FAIL:
      return "CV_LINIT_FAIL: the linear solver's initialisation failed";
    case CV_LSETUP_FAIL:
      return "CV_LSETUP_FAIL: the linear solver's setup failed unrecoverably (singular "
             "iteration matrix, or the Jacobian callback failed)";
    case CV_LSOLVE_FAIL:
      return "CV_LSOLVE_FAIL: the linear solve failed unrecoverably";
    case CV_RHSFUNC_FAIL:
      return "CV_RHSFUNC_FAIL: the right-hand side failed unrecoverably";
    case CV_FIRST_RHSFUNC_ERR:
      return "CV_FIRST_RHSFUNC_ERR: the right-hand side failed at the initial state";
    case CV_REPTD_RHSFUNC_ERR:
      return "CV_REPTD_RHSFUNC_ERR: repeated recoverable right-hand-side failures in one step";
    case CV_UNREC_RHSFUNC_ERR:
      return "CV_UNREC_RHSFUNC_ERR: the right-hand side failed recoverably but CVODE could not "
             "recover";
    case CV_RTFUNC_FAIL:
      return "CV_RTFUNC_FAIL: the root function failed";
    case CV_NLS_INIT_FAIL:
      return "CV_NLS_INIT_FAIL: the nonlinear solver's initialisation failed";
    case CV_NLS_SETUP_FAIL:
      return "CV_NLS_SETUP_FAIL: the nonlinear solver's setup failed";
    case CV_CONSTR_FAIL:
      return "CV_CONSTR_FAIL: the inequality constraints could not be met";
    case CV_NLS_FAIL:
      return "CV_NLS_FAIL: the nonlinear solver failed unrecoverably";
    case CV_MEM_FAIL:
      return "CV_MEM_FAIL: a memory allocation failed";
    case CV_MEM_NULL:
      return "CV_MEM_NULL: the CVODE memory is NULL";
    case CV_ILL_INPUT:
      return "CV_ILL_INPUT: an input to CVODE is illegal";
    case CV_NO_MALLOC:
      return "CV_NO_MALLOC: CVODE memory was not allocated by CVodeInit";
    case CV_BAD_K:
      return "CV_BAD_K: illegal derivative order k in CVodeGetDky";
    case CV_BAD_T:
      return "CV_BAD_T: t is outside the last step in CVodeGetDky";
    case CV_BAD_DKY:
      return "CV_BAD_DKY: the output vector of CVodeGetDky is NULL";
    case CV_TOO_CLOSE:
      return "CV_TOO_CLOSE: the output time is too close to the initial time";
    case CV_VECTOROP_ERR:
      return "CV_VECTOROP_ERR: a vector operation failed";
    case CV_PROJ_MEM_NULL:
      return "CV_PROJ_MEM_NULL: the projection memory is NULL";
    case CV_PROJFUNC_FAIL:
      return "CV_PROJFUNC_FAIL: the projection function failed";
    case CV_REPTD_PROJFUNC_ERR:
      return "CV_REPTD_PROJFUNC_ERR: repeated projection-function failures";
    case CV_CONTEXT_ERR:
      return "CV_CONTEXT_ERR: the SUNContext is missing or wrong";
    case CV_UNRECOGNIZED_ERR:
      return "CV_UNRECOGNIZED_ERR: an unknown CVODE error";
    default:
      return "CVODE flag " + std::to_string(flag) + ": not a CVODE return flag";
  }
}

// All SUNDIALS objects of one integrator, freed in reverse order of creation (RAII).
struct CvodeIntegrator::Impl {
  SUNContext context = nullptr;
  N_Vector y = nullptr;         // the state CVODE advances
  N_Vector scratch = nullptr;   // dense output, error weights
  N_Vector scratch2 = nullptr;  // local error estimates
  N_Vector atol = nullptr;      // per-component atol (or nullptr)
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* cvode = nullptr;
  int n = 0;
  bool preconditioned = false;  // the Krylov solver calls the system's preconditioner

  // Bound during Integrate().
  OdeSystem* system = nullptr;
  std::int64_t rhs_calls = 0;
  std::int64_t jacobian_calls = 0;
  std::int64_t preconditioner_setups = 0;
  std::int64_t rhs_failures = 0;  // recoverable failures reported to CVODE
  std::string last_error;         // CVODE's message from the error handler

  Impl() {
    if (SUNContext_Create(nullptr, &context) != 0) {
      throw std::runtime_error("CvodeIntegrator: SUNContext_Create failed");
    }
  }
  ~Impl() {
    FreeSolver();
    SUNContext_Free(&context);
  }
  void FreeSolver() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    for (N_Vector* v : {&y, &scratch, &scratch2, &atol}) {
      if (*v != nullptr) N_VDestroy(*v);
      *v = nullptr;
    }
    solver = nullptr;
    matrix = nullptr;
    n = 0;
  }
  Eigen::Map<Eigen::VectorXd> Vec(N_Vector v) const {
    return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), n);
  }

  static int Rhs(realtype t, N_Vector y_in, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    ++self->rhs_calls;
    Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y_in), self->n);
    Eigen::Map<Eigen::VectorXd> xdot(N_VGetArrayPointer(ydot), self->n);
    if (self->system->Derivative(t, x, xdot) && xdot.allFinite()) return 0;
    ++self->rhs_failures;
    return 1;  // recoverable: CVODE retries with a smaller step
  }
  static int Jac(realtype t, N_Vector y_in, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                 N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user_data);
    ++self->jacobian_calls;
    Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y_in), self->n);
    // SUNDenseMatrix is column-major with leading dimension = rows = n.
    Eigen::Map<Eigen::MatrixXd> j(SUNDenseMatrix_Data(jac), self->n, self->n);
    if (!self->system->Jacobian(t, x, j)) return 1;
    return j.allFinite() ? 0 : 1;
  }
  // CVLsPrecSetupFn: P ~ I - gamma J at (t, y) by the system; always recomputed (*jcur = true:
  // the systems this serves set P up in about one right-hand side, so "reuse" saves nothing).
  static int PrecSetup(realtype t, N_Vector y_in, N_Vector /*fy*/, booleantype /*jok*/,
                       booleantype* jcur, realtype gamma, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    ++self->preconditioner_setups;
    *jcur = SUNTRUE;
    Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y_in), self->n);
    return self->system->PreconditionerSetup(t, x, gamma) ? 0 : 1;  // 1: recoverable
  }
  // CVLsPrecSolveFn: z = P^-1 r (left preconditioning: lr = 1 always).
  static int PrecSolve(realtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, N_Vector r_in,
                       N_Vector z_out, realtype /*gamma*/, realtype /*delta*/, int /*lr*/,
                       void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    Eigen::Map<const Eigen::VectorXd> r(N_VGetArrayPointer(r_in), self->n);
    Eigen::Map<Eigen::VectorXd> z(N_VGetArrayPointer(z_out), self->n);
    if (!self->system->PreconditionerSolve(r, z)) return 1;
    return z.allFinite() ? 0 : 1;
  }
  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* msg,
                           void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    self->last_error = std::string(module) + "::" + function + ": " + msg;
  }
};

CvodeIntegrator::CvodeIntegrator(const CvodeOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

namespace {

// A step below this multiple of eps |t| makes no progress in double precision.
constexpr double kCollapsedStep = 16.0 * std::numeric_limits<double>::epsilon();
// A right-hand-side failure within this many steps of a collapse is taken as its cause.
constexpr std::int64_t kRecentSteps = 10;

void Check(int flag, const char* call) {
  if (flag != 0) {
    throw std::runtime_error(std::string("CvodeIntegrator: ") + call +
                             " failed: " + CvodeFlagMessage(flag));
  }
}

// Dense output over the last internal step through CVodeGetDky (CVODE's Nordsieck array).
class CvodeDense final : public DenseOutput {
 public:
  CvodeDense(void* cvode, N_Vector scratch, int n) : cvode_(cvode), scratch_(scratch), n_(n) {}
  void Update() {
    realtype h = 0.0, t = 0.0;
    CVodeGetLastStep(cvode_, &h);
    CVodeGetCurrentTime(cvode_, &t);
    CVodeGetLastOrder(cvode_, &order_);
    end_ = t;
    begin_ = t - h;
  }
  double StepBegin() const override { return begin_; }
  double StepEnd() const override { return end_; }
  int Order() const override { return order_; }
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> x) const override {
    CVodeGetDky(cvode_, std::clamp(t, begin_, end_), 0, scratch_);
    x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(scratch_), n_);
  }

 private:
  void* cvode_;
  N_Vector scratch_;
  int n_;
  double begin_ = 0.0, end_ = 0.0;
  int order_ = 1;
};

}  // namespace

IntegrationSummary CvodeIntegrator::Integrate(OdeSystem& system, double t0, double t_end,
                                              Eigen::Ref<Eigen::VectorXd> x,
                                              IntegrationObserver* observer) {
  internal::CheckIntegrateArguments("CvodeIntegrator", system, t0, t_end, x);
  const int n = static_cast<int>(x.size());
  if (options_.atol_vector.size() != 0 && options_.atol_vector.size() != n) {
    throw std::logic_error("CvodeIntegrator::Integrate: CvodeOptions::atol_vector has size " +
                                std::to_string(options_.atol_vector.size()) +
                                " but the state has size " + std::to_string(n));
  }
  const bool krylov = options_.linear_solver == CvodeLinearSolver::kKrylov;
  if (!krylov && options_.jacobian == CvodeJacobian::kSystem && !system.HasJacobian()) {
    throw std::invalid_argument(
        "CvodeIntegrator::Integrate: CvodeOptions::jacobian = kSystem but the system does not "
        "provide a Jacobian (HasJacobian() is false); use kDifferenceQuotient");
  }
  Impl& m = *impl_;
  m.system = &system;
  m.rhs_calls = 0;
  m.jacobian_calls = 0;
  m.preconditioner_setups = 0;
  m.rhs_failures = 0;
  m.last_error.clear();

  // The preconditioner is the system's: a different system of the same size needs new
  // callbacks (or none).
  const bool preconditioned = krylov && system.HasPreconditioner();
  if (m.cvode == nullptr || m.n != n || m.preconditioned != preconditioned) {
    // (re)build everything for this state size
    m.FreeSolver();
    m.n = n;
    m.y = N_VNew_Serial(n, m.context);
    m.scratch = N_VNew_Serial(n, m.context);
    m.scratch2 = N_VNew_Serial(n, m.context);
    if (m.y == nullptr || m.scratch == nullptr || m.scratch2 == nullptr) {
      throw std::runtime_error("CvodeIntegrator: N_VNew_Serial failed");
    }
    m.Vec(m.y) = x;
    m.cvode = CVodeCreate(CV_BDF, m.context);
    if (m.cvode == nullptr) throw std::runtime_error("CvodeIntegrator: CVodeCreate failed");
    Check(CVodeSetErrHandlerFn(m.cvode, &Impl::ErrorHandler, &m), "CVodeSetErrHandlerFn");
    Check(CVodeInit(m.cvode, &Impl::Rhs, t0, m.y), "CVodeInit");
    Check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
    if (options_.atol_vector.size() == n) {
      m.atol = N_VNew_Serial(n, m.context);
      m.Vec(m.atol) = options_.atol_vector;
      Check(CVodeSVtolerances(m.cvode, options_.rtol, m.atol), "CVodeSVtolerances");
    } else {
      Check(CVodeSStolerances(m.cvode, options_.rtol, options_.atol), "CVodeSStolerances");
    }
    m.preconditioned = preconditioned;
    if (krylov) {
      m.solver = SUNLinSol_SPGMR(m.y, preconditioned ? SUN_PREC_LEFT : SUN_PREC_NONE,
                                 options_.krylov_dimension, m.context);
      if (m.solver == nullptr) throw std::runtime_error("CvodeIntegrator: SUNLinSol_SPGMR failed");
      Check(CVodeSetLinearSolver(m.cvode, m.solver, nullptr), "CVodeSetLinearSolver");
      if (preconditioned) {
        Check(CVodeSetPreconditioner(m.cvode, &Impl::PrecSetup, &Impl::PrecSolve),
              "CVodeSetPreconditioner");
      }
      Check(CVodeSetEpsLin(m.cvode, options_.linear_tolerance_factor), "CVodeSetEpsLin");
      Check(CVodeSetLSetupFrequency(m.cvode, options_.preconditioner_setup_frequency),
            "CVodeSetLSetupFrequency");
    } else {
      m.matrix = SUNDenseMatrix(n, n, m.context);
      m.solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
      if (m.matrix == nullptr || m.solver == nullptr) {
        throw std::runtime_error("CvodeIntegrator: SUNDenseMatrix/SUNLinSol_Dense failed");
      }
      Check(CVodeSetLinearSolver(m.cvode, m.solver, m.matrix), "CVodeSetLinearSolver");
      if (options_.jacobian == CvodeJacobian::kSystem) {
        Check(CVodeSetJacFn(m.cvode, &Impl::Jac), "CVodeSetJacFn");
      }
    }
    Check(CVodeSetMaxOrd(m.cvode, options_.max_order), "CVodeSetMaxOrd");
    Check(CVodeSetMaxNonlinIters(m.cvode, options_.max_nonlinear_iterations),
          "CVodeSetMaxNonlinIters");
    Check(CVodeSetMaxErrTestFails(m.cvode, options_.max_error_test_failures),
          "CVodeSetMaxErrTestFails");
    Check(CVodeSetMaxConvFails(m.cvode, options_.max_convergence_failures), "CVodeSetMaxConvFails");
    if (options_.stability_limit_detection) {
      Check(CVodeSetStabLimDet(m.cvode, SUNTRUE), "CVodeSetStabLimDet");
    }
    Check(CVodeSetMaxHnilWarns(m.cvode, -1), "CVodeSetMaxHnilWarns");  // no t + h == t warnings
    if (options_.min_step > 0.0)
      Check(CVodeSetMinStep(m.cvode, options_.min_step), "CVodeSetMinStep");
    if (options_.max_step > 0.0)
      Check(CVodeSetMaxStep(m.cvode, options_.max_step), "CVodeSetMaxStep");
  } else {
    m.Vec(m.y) = x;
    Check(CVodeReInit(m.cvode, t0, m.y), "CVodeReInit");
  }
  // One internal step per CVode() call; the observer sees them all. mxstep bounds the internal
  // steps of one CVode() call, so 1 would be enough; keep a generous value.
  Check(CVodeSetMaxNumSteps(m.cvode, 500), "CVodeSetMaxNumSteps");
  Check(CVodeSetInitStep(m.cvode, options_.initial_step), "CVodeSetInitStep");

  IntegrationSummary summary;
  summary.integrator = "cvode_bdf";
  summary.t_start = t0;
  summary.t_end = t_end;
  summary.t_final = t0;
  auto y = m.Vec(m.y);
  auto finish = [&](IntegrationTermination termination, const std::string& message) {
    long int nst = 0, netf = 0, ncfn = 0, nje = 0, nli = 0;
    CVodeGetNumSteps(m.cvode, &nst);
    CVodeGetNumErrTestFails(m.cvode, &netf);
    CVodeGetNumNonlinSolvConvFails(m.cvode, &ncfn);
    summary.rejected_steps = netf + ncfn;
    summary.rhs_evaluations = m.rhs_calls;
    if (krylov) {
      CVodeGetNumLinIters(m.cvode, &nli);
      summary.jacobian_evaluations = m.preconditioner_setups;
      summary.linear_iterations = nli;
    } else {
      CVodeGetNumJacEvals(m.cvode, &nje);
      summary.jacobian_evaluations = nje;
    }
    summary.termination = termination;
    summary.message = message;
    m.system = nullptr;
    return summary;
  };

  if (observer != nullptr && !observer->OnStep(t0, x, 0, nullptr)) {
    return finish(IntegrationTermination::kStoppedByObserver, "stopped by the observer at t0");
  }
  if (t_end == t0) return finish(IntegrationTermination::kSuccess, "reached t_end (= t0)");
  Check(CVodeSetStopTime(m.cvode, t_end), "CVodeSetStopTime");

  CvodeDense dense(m.cvode, m.scratch, n);
  std::int64_t last_rhs_failure_step = -1000;
  for (;;) {
    if (summary.steps >= options_.max_steps) {
      std::ostringstream out;
      out << "CvodeOptions::max_steps = " << options_.max_steps
          << " internal steps done at t = " << summary.t_final
          << " s before reaching t_end = " << t_end << " s";
      return finish(IntegrationTermination::kMaxStepsExceeded, out.str());
    }
    realtype t_ret = summary.t_final;
    const std::int64_t failures_before = m.rhs_failures;
    const int flag = CVode(m.cvode, t_end, m.y, &t_ret, CV_ONE_STEP);
    if (m.rhs_failures > failures_before) last_rhs_failure_step = summary.steps + 1;
    if (flag < 0) {
      const IntegrationTermination termination = CvodeFlagTermination(flag);
      realtype t_cur = t_ret;
      CVodeGetCurrentTime(m.cvode, &t_cur);
      // The component with the largest weighted local error (CVODE user guide, "optional
      // outputs": ele .* ewt), when CVODE has an estimate.
      int worst = -1;
      if (CVodeGetErrWeights(m.cvode, m.scratch) == CV_SUCCESS &&
          CVodeGetEstLocalErrors(m.cvode, m.scratch2) == CV_SUCCESS) {
        Eigen::Index i = 0;
        const double largest =
            (m.Vec(m.scratch).array() * m.Vec(m.scratch2).array()).abs().maxCoeff(&i);
        if (largest > 0.0) worst = static_cast<int>(i);
      }
      internal::SetFailedComponent(system, x, worst, t_cur, summary.steps + 1, &summary);
      std::ostringstream out;
      out << CvodeFlagMessage(flag) << " at t = " << t_cur << " s, step " << summary.steps + 1;
      if (worst >= 0) {
        out << "; largest local error in " << summary.failed_component_name << " (x[" << worst
            << "]) = " << summary.failed_value;
      }
      if (!m.last_error.empty()) out << " [" << m.last_error << "]";
      return finish(termination, out.str());
    }
    ++summary.steps;
    if (!y.allFinite()) {
      internal::ReportNonFinite(system, y, t_ret, summary.steps, &summary);
      --summary.steps;
      return finish(IntegrationTermination::kNonFiniteState, summary.message);
    }
    x = y;
    summary.t_final = t_ret;
    realtype h_last = 0.0;
    CVodeGetLastStep(m.cvode, &h_last);
    summary.last_step_size = h_last;
    // CVODE keeps stepping when its steps collapse to round-off (hmin = 0), e.g. when the
    // right-hand side fails for every state beyond some time: stop instead.
    if (flag != CV_TSTOP_RETURN && t_ret < t_end &&
        std::abs(h_last) <= kCollapsedStep * std::max(std::abs(t_ret), 1e-300)) {
      const bool rhs = summary.steps - last_rhs_failure_step <= kRecentSteps;
      std::ostringstream out;
      out << "the step size collapsed to " << h_last << " s at t = " << t_ret << " s, step "
          << summary.steps
          << (rhs ? ": the right-hand side keeps failing beyond this time"
                  : ": the solution diverges or is non-smooth here");
      summary.failure_time = t_ret;
      summary.failure_step = summary.steps;
      return finish(
          rhs ? IntegrationTermination::kRhsFailure : IntegrationTermination::kStepSizeTooSmall,
          out.str());
    }
    if (observer != nullptr) {
      dense.Update();
      if (!observer->OnStep(t_ret, x, summary.steps, &dense)) {
        std::ostringstream out;
        out << "stopped by the observer at t = " << t_ret << " s, step " << summary.steps;
        return finish(IntegrationTermination::kStoppedByObserver, out.str());
      }
    }
    if (flag == CV_TSTOP_RETURN || t_ret >= t_end) break;
  }
  return finish(IntegrationTermination::kSuccess, "reached t_end");
}

}  // namespace rfekit::rfe
