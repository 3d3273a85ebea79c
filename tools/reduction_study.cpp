#include "tools/reduction_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "modal/modal_analysis.h"
#include "tools/bench_study.h"

namespace rfekit::tools {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Generalized symmetric-definite eigenproblem K v = omega^2 M v; omega ascending (rad/s).
VectorXd SymmetricFrequencies(const MatrixXd& K, const MatrixXd& M) {
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(K, M, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("FreeFootFrequencies: the eigen-solver failed (mass not SPD?)");
  }
  return solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

// Central finite difference step for a state component of magnitude |v| (units of v): about
// the cube root of the machine epsilon relative to the scale (central differences, error
// O(h^2) + O(eps / h)), with an absolute floor for components that are zero.
double DifferenceStep(double v) { return 1e-7 * (1.0 + std::abs(v)); }

struct RecordingSink final : crane::TrajectorySink {
  std::vector<crane::CraneOutputs> rows;
  void OnRow(const crane::CraneOutputs& row) override { rows.push_back(row); }
};

// Linear interpolation of `rows` (ascending in t) at time t, one output quantity.
template <typename Get>
double Interpolate(const std::vector<crane::CraneOutputs>& rows, double t, size_t* cursor,
                   Get get) {
  size_t& i = *cursor;
  while (i + 2 < rows.size() && rows[i + 1].t <= t) ++i;
  const auto& a = rows[i];
  const auto& b = rows[std::min(i + 1, rows.size() - 1)];
  if (b.t <= a.t) return get(a);
  const double s = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  return (1.0 - s) * get(a) + s * get(b);
}

template <typename Get>
ResponseError CompareResponse(const std::vector<crane::CraneOutputs>& reduced,
                              const std::vector<crane::CraneOutputs>& full, Get get) {
  ResponseError e;
  if (reduced.empty() || full.empty()) {
    e.max = e.rms = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  size_t cursor = 0;
  double sum = 0.0;
  int count = 0;
  const double t0 = full.front().t, t1 = full.back().t;
  for (const auto& row : reduced) {
    if (row.t < t0 - 1e-12 || row.t > t1 + 1e-12) continue;  // common output times only
    const double d = get(row) - Interpolate(full, row.t, &cursor, get);
    e.max = std::max(e.max, std::abs(d));
    sum += d * d;
    ++count;
  }
  e.rms = count > 0 ? std::sqrt(sum / count) : std::numeric_limits<double>::quiet_NaN();
  return e;
}

ModelRun RunModel(const crane::OnshoreCrane& crane, const crane::Drive& drive,
                  const ReductionOptions& options, std::vector<crane::CraneOutputs>* rows) {
  ModelRun run;
  crane::OnshoreSimulator simulator(crane);
  RecordingSink sink;
  crane::SimulationOptions simulation;  // kDefault: the integrator the model needs
  crane::SimulationResult recorded = simulator.Run(drive, simulation, &sink);
  if (!recorded.ok && crane.Options().form != crane::BoomForm::kFull) {
    simulation.integrator = crane::IntegratorKind::kRk4;
    simulation.dt = StabilityLimitedRk4Step(crane, drive);
    run.warnings.push_back("RK4 at the model's step " + std::to_string(crane.Params().integration.dt) +
                           " s diverged (" + recorded.integration.message + "); rerun with RK4 at its " +
                           "stability-limited step " + std::to_string(simulation.dt) + " s");
    sink.rows.clear();
    recorded = simulator.Run(drive, simulation, &sink);
  }
  *rows = std::move(sink.rows);
  run.dt = recorded.integrator == "rk4"
               ? (simulation.dt > 0.0 ? simulation.dt : crane.Params().integration.dt)
               : 0.0;
  run.ok = recorded.ok;
  run.message = recorded.ok ? "" : recorded.integration.message;
  run.integrator = recorded.integrator;
  run.dof = recorded.dof;
  run.objective = recorded.objective;
  run.max_rope_force = recorded.max_rope_force;
  for (const auto& w : recorded.warnings) run.warnings.push_back(w);
  if (!run.ok) return run;
  crane::SimulationResult timed;
  run.lift_seconds = MedianLiftSeconds(crane, drive, simulation, options.timing_repeats, &timed);  // CPU time
  run.steps = timed.steps;
  run.rhs_evaluations = timed.rhs_evaluations;
  run.rhs_ns = MedianRhsNanoseconds(crane, drive, options.rhs_loops);
  run.rhs_per_second =
      run.lift_seconds > 0.0 ? static_cast<double>(run.rhs_evaluations) / run.lift_seconds : 0.0;
  return run;
}

VectorXd RelativeErrors(const VectorXd& reduced, const VectorXd& full, int count) {
  const int k = std::min<int>({static_cast<int>(reduced.size()), static_cast<int>(full.size()), count});
  VectorXd e(k);
  for (int i = 0; i < k; ++i) e[i] = (reduced[i] - full[i]) / full[i];
  return e;
}

VectorXd HeadHz(const VectorXd& omega, int count) {
  return omega.head(std::min<Eigen::Index>(omega.size(), count)) / kTwoPi;
}

}  // namespace

MatrixXd FiniteDifferenceJacobian(rfe::OdeSystem& system, double t, const VectorXd& x) {
  const Eigen::Index nx = x.size();
  MatrixXd A(nx, nx);
  VectorXd xp(nx), xm(nx), fp(nx), fm(nx);
  for (Eigen::Index j = 0; j < nx; ++j) {
    const double h = DifferenceStep(x[j]);
    xp = x;
    xm = x;
    xp[j] += h;
    xm[j] -= h;
    if (!system.Derivative(t, xp, fp) || !system.Derivative(t, xm, fm)) {
      throw std::runtime_error("FiniteDifferenceJacobian: the right-hand side failed at t = " +
                               std::to_string(t) + " s, component " + std::to_string(j));
    }
    A.col(j) = (fp - fm) / (2.0 * h);
  }
  return A;
}

double JacobianSpectralRadius(rfe::OdeSystem& system, double t, const VectorXd& x) {
  const MatrixXd A = FiniteDifferenceJacobian(system, t, x);
  Eigen::EigenSolver<MatrixXd> eig(A, false);
  if (eig.info() != Eigen::Success) {
    throw std::runtime_error("JacobianSpectralRadius: the eigen-solver failed");
  }
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

VectorXd FreeFootFrequencies(const modal::ModalBasis& basis) {
  const int m = basis.modes;
  if (m == 0) return VectorXd();
  const MatrixXd M = MatrixXd::Identity(m, m) - basis.h * basis.h.transpose() / basis.J_O;
  const MatrixXd K = basis.omega.array().square().matrix().asDiagonal();
  return SymmetricFrequencies(K, M);
}

VectorXd FreeFootFrequencies(const rfe::RfeModel& model) {
  const VectorXd M0 = model.RotationCoupling();
  const MatrixXd M = model.MassMatrix() - M0 * M0.transpose() / model.FootInertia();
  return SymmetricFrequencies(model.StiffnessMatrix(), M);
}

CraneLinearisation LineariseHangingLoad(const crane::OnshoreCraneParams& params,
                                        crane::OnshoreCraneOptions form,
                                        const HangingLoadOptions& options) {
  CraneLinearisation lin;
  form.variant = crane::DriveVariant::kAcceleration;  // the drum angle is prescribed
  const crane::OnshoreCrane crane(params, form);
  const crane::ConstantDrive held(0.0);  // alpha'' = 0: the drum stays where it is put
  auto system = crane.MakeSystem(held);
  const int nq = crane.CoordinateCount();
  const int nx = 2 * nq;
  constexpr int kAlpha = 1;  // q = [phi, alpha, x_N, y_N, ...]
  const double t = params.lift.t_A;
  const double g = params.gravity;

  VectorXd x = crane.InitialState();
  x.tail(nq).setZero();
  x[kAlpha] += options.wound_in / params.winch.radius;
  // The load rises by the rope wound in less the rope's static stretch under its weight.
  const double stretch = params.load.mass * g / crane.Equilibrium().rope_stiffness;
  x[3] += options.wound_in - stretch;

  std::vector<int> free;  // coordinates solved for: every q but alpha
  for (int i = 0; i < nq; ++i) {
    if (i != kAlpha) free.push_back(i);
  }
  const int nf = static_cast<int>(free.size());
  VectorXd xdot(nx), xp(nx), xm(nx), r(nf);
  auto residual = [&](const VectorXd& state, VectorXd* out) {
    if (!system->Derivative(t, state, xdot)) return false;
    for (int i = 0; i < nf; ++i) (*out)[i] = xdot[nq + free[i]];
    return out->allFinite();
  };
  if (!residual(x, &r)) {
    lin.message = "the right-hand side failed at the initial guess";
    return lin;
  }
  MatrixXd J(nf, nf);
  VectorXd rp(nf), rm(nf), trial(nx), r_trial(nf);
  const double target = options.tolerance * g;
  int it = 0;
  for (; it < options.max_iterations && r.cwiseAbs().maxCoeff() > target; ++it) {
    for (int j = 0; j < nf; ++j) {
      const double h = DifferenceStep(x[free[j]]);
      xp = x;
      xm = x;
      xp[free[j]] += h;
      xm[free[j]] -= h;
      if (!residual(xp, &rp) || !residual(xm, &rm)) {
        lin.message = "the right-hand side failed while differencing";
        return lin;
      }
      J.col(j) = (rp - rm) / (2.0 * h);
    }
    const VectorXd step = J.colPivHouseholderQr().solve(-r);
    // Backtracking: halve the step until the residual decreases.
    double lambda = 1.0;
    bool improved = false;
    for (int k = 0; k < 30; ++k, lambda *= 0.5) {
      trial = x;
      for (int i = 0; i < nf; ++i) trial[free[i]] += lambda * step[i];
      if (residual(trial, &r_trial) &&
          r_trial.cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff()) {
        improved = true;
        break;
      }
    }
    if (!improved) break;  // round-off floor reached
    x = trial;
    r = r_trial;
  }
  lin.newton_iterations = it;
  lin.residual = r.cwiseAbs().maxCoeff();
  lin.state = x;
  // Accept a round-off floor up to 1e3 times the target (the O(n) recursions of the full model
  // accumulate round-off over the chain).
  if (lin.residual > 1e3 * target) {
    lin.message = "no static equilibrium with the load hanging: max |q''| = " +
                  std::to_string(lin.residual) + " after " + std::to_string(it) + " iterations";
    return lin;
  }
  crane::CraneOutputs out;
  system->Outputs(t, x, &out);
  lin.rope_force = out.rope_force;
  if (out.contact_force > 0.0 || out.rope_force <= 0.0) {
    lin.message = "at the equilibrium the load is not hanging on a taut rope (contact force " +
                  std::to_string(out.contact_force) + " N, rope force " +
                  std::to_string(out.rope_force) + " N): increase wound_in";
    return lin;
  }

  // Jacobian of the whole right-hand side, then (alpha, alpha') removed: alpha is prescribed.
  MatrixXd A;
  try {
    A = FiniteDifferenceJacobian(*system, t, x);
  } catch (const std::runtime_error& e) {
    lin.message = e.what();
    return lin;
  }
  std::vector<int> keep;
  for (int i = 0; i < nx; ++i) {
    if (i != kAlpha && i != nq + kAlpha) keep.push_back(i);
  }
  const int nk = static_cast<int>(keep.size());
  MatrixXd Ar(nk, nk);
  for (int i = 0; i < nk; ++i) {
    for (int j = 0; j < nk; ++j) Ar(i, j) = A(keep[i], keep[j]);
  }
  Eigen::EigenSolver<MatrixXd> eig(Ar, false);
  if (eig.info() != Eigen::Success) {
    lin.message = "the eigen-solver failed on the linearised crane";
    return lin;
  }
  std::vector<std::pair<double, double>> modes;  // (|lambda|, zeta)
  for (const auto& lambda : eig.eigenvalues()) {
    const double magnitude = std::abs(lambda);
    // Oscillatory eigenvalues come in conjugate pairs: keep the one with Im > 0.
    if (lambda.imag() > 1e-9 * magnitude && magnitude > 0.0) {
      modes.emplace_back(magnitude, -lambda.real() / magnitude);
    }
  }
  std::sort(modes.begin(), modes.end());
  lin.frequencies.resize(static_cast<Eigen::Index>(modes.size()));
  lin.damping_ratios.resize(static_cast<Eigen::Index>(modes.size()));
  for (size_t i = 0; i < modes.size(); ++i) {
    lin.frequencies[static_cast<Eigen::Index>(i)] = modes[i].first;
    lin.damping_ratios[static_cast<Eigen::Index>(i)] = modes[i].second;
  }
  lin.ok = true;
  lin.message = "ok";
  return lin;
}

bool ReductionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (modes_max < 0) return fail("modes_max must be >= 0, got " + std::to_string(modes_max));
  if (elements < 0) return fail("elements must be >= 0 (0 = the model's), got " + std::to_string(elements));
  if (!(force_tolerance > 0.0)) return fail("force_tolerance must be > 0, got " + std::to_string(force_tolerance));
  if (!(height_tolerance > 0.0)) return fail("height_tolerance must be > 0 m, got " + std::to_string(height_tolerance));
  if (compared_frequencies < 1) return fail("compared_frequencies must be >= 1, got " + std::to_string(compared_frequencies));
  if (timing_repeats < 1) return fail("timing_repeats must be >= 1, got " + std::to_string(timing_repeats));
  if (rhs_loops < 1) return fail("rhs_loops must be >= 1, got " + std::to_string(rhs_loops));
  if (!(hanging.wound_in > 0.0)) return fail("hanging.wound_in must be > 0 m, got " + std::to_string(hanging.wound_in));
  return true;
}

ReductionResult RunReductionStudy(const crane::OnshoreCraneParams& params,
                                  const crane::Drive& drive, const ReductionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("ReductionOptions: " + error);
  const auto start = std::chrono::steady_clock::now();
  auto say = [&](const std::string& text) {
    if (options.progress) options.progress(text);
  };
  ReductionResult result;
  result.options = options;
  result.variant = options.variant;
  result.elements = options.elements > 0 ? options.elements : params.boom.elements;
  const int n = result.elements;
  const int k_max = std::min(options.modes_max, n);
  const int compared = options.compared_frequencies;
  if (k_max < options.modes_max) {
    result.warnings.push_back("modes_max " + std::to_string(options.modes_max) +
                              " capped at the " + std::to_string(n) + " sdes of the boom");
  }

  // The full RFE model: the reference.
  say("reduction: full model (" + std::to_string(n) + " elements)");
  crane::OnshoreCraneOptions full_options;
  full_options.form = crane::BoomForm::kFull;
  full_options.variant = options.variant;
  full_options.elements = n;
  const crane::OnshoreCrane full(params, full_options);
  std::vector<crane::CraneOutputs> full_rows;
  result.full = RunModel(full, drive, options, &full_rows);
  if (!result.full.ok) {
    throw std::runtime_error("the full model's run failed: " + result.full.message);
  }
  double f_min = std::numeric_limits<double>::infinity(), f_max = 0.0;
  for (const auto& row : full_rows) {
    f_min = std::min(f_min, row.rope_force);
    f_max = std::max(f_max, row.rope_force);
  }
  result.rope_force_range = f_max - f_min;
  const modal::ModalResult clamped = modal::ModalAnalysis(full.BoomModel(), std::max(1, k_max));
  if (!clamped.Ok()) throw std::runtime_error("modal analysis failed: " + clamped.message);
  result.full_clamped_hz = HeadHz(clamped.omega, k_max);
  const VectorXd full_free_foot = FreeFootFrequencies(full.BoomModel());
  result.full_free_foot_hz = HeadHz(full_free_foot, compared);
  say("reduction: linearising the full model about the hanging load");
  result.full_crane = LineariseHangingLoad(params, full_options, options.hanging);
  if (!result.full_crane.ok) {
    result.warnings.push_back("full model, crane-level frequencies: " + result.full_crane.message);
  }
  result.full_crane_hz = HeadHz(result.full_crane.frequencies, compared);

  for (int m = 0; m <= k_max; ++m) {
    say("reduction: m = " + std::to_string(m) + " of " + std::to_string(k_max));
    crane::OnshoreCraneOptions form;
    form.form = m == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    form.modes = m == 0 ? 1 : m;
    form.variant = options.variant;
    form.elements = n;
    const crane::OnshoreCrane reduced(params, form);
    ReductionRow row;
    row.modes = m;
    std::vector<crane::CraneOutputs> rows;
    row.run = RunModel(reduced, drive, options, &rows);
    if (!row.run.ok) {
      result.warnings.push_back("m = " + std::to_string(m) + ": the run failed: " + row.run.message);
    }
    for (const auto& w : row.run.warnings) {
      result.warnings.push_back("m = " + std::to_string(m) + ": " + w);
    }
    row.clamped_hz = reduced.Basis().omega / kTwoPi;
    const VectorXd free_foot = FreeFootFrequencies(reduced.Basis());
    row.free_foot_hz = HeadHz(free_foot, compared);
    row.free_foot_error = RelativeErrors(free_foot, full_free_foot, compared);
    row.crane = LineariseHangingLoad(params, form, options.hanging);
    if (row.crane.ok && result.full_crane.ok) {
      row.crane_hz = HeadHz(row.crane.frequencies, compared);
      row.crane_error = RelativeErrors(row.crane.frequencies, result.full_crane.frequencies, compared);
    } else if (!row.crane.ok) {
      result.warnings.push_back("m = " + std::to_string(m) + ", crane-level frequencies: " +
                                row.crane.message);
    }
    if (row.run.ok) {
      row.rope_force = CompareResponse(rows, full_rows, [](const auto& o) { return o.rope_force; });
      row.load_height = CompareResponse(rows, full_rows, [](const auto& o) { return o.y_N; });
      row.tip_deflection =
          CompareResponse(rows, full_rows, [](const auto& o) { return o.tip_deflection; });
      row.objective_error = (row.run.objective - result.full.objective) / result.full.objective;
      row.within_tolerance =
          row.rope_force.max <= options.force_tolerance * result.rope_force_range &&
          row.load_height.max <= options.height_tolerance;
    }
    if (row.within_tolerance && result.recommended_modes < 0) result.recommended_modes = m;
    result.rows.push_back(std::move(row));
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace rfekit::tools
