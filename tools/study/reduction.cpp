#include "tools/study/reduction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "crane/boom.h"
#include "crane/simulator.h"
#include "crane/trajectory.h"
#include "modal/modal_analysis.h"
#include "tools/study/bench.h"

namespace rfekit::study {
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

// Linear interpolation of one channel of `rows` (ascending in t) at time t.
double Interpolate(const crane::Trajectory& rows, int channel, double t, int* cursor) {
  int& i = *cursor;
  while (i + 2 < rows.rows() && rows.time(i + 1) <= t) ++i;
  const int j = std::min(i + 1, rows.rows() - 1);
  const double ta = rows.time(i), tb = rows.time(j);
  if (tb <= ta) return rows.value(i, channel);
  const double s = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
  return (1.0 - s) * rows.value(i, channel) + s * rows.value(j, channel);
}

ResponseError CompareResponse(const crane::Trajectory& reduced, const crane::Trajectory& full,
                              int channel) {
  ResponseError e;
  if (reduced.empty() || full.empty()) {
    e.max = e.rms = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  int cursor = 0;
  double sum = 0.0;
  int count = 0;
  const double t0 = full.time(0), t1 = full.time(full.rows() - 1);
  for (int r = 0; r < reduced.rows(); ++r) {
    const double t = reduced.time(r);
    if (t < t0 - 1e-12 || t > t1 + 1e-12) continue;  // common output times only
    const double d = reduced.value(r, channel) - Interpolate(full, channel, t, &cursor);
    e.max = std::max(e.max, std::abs(d));
    sum += d * d;
    ++count;
  }
  e.rms = count > 0 ? std::sqrt(sum / count) : std::numeric_limits<double>::quiet_NaN();
  return e;
}

ModelRun RunModel(const crane::CraneModel& model, const crane::Criteria& criteria,
                  const std::vector<optim::DriveFunction>& drives, const ReductionOptions& options,
                  crane::Trajectory* rows) {
  ModelRun run;
  crane::Simulator simulator(model, criteria);
  *rows = crane::Trajectory(model.Outputs());
  crane::TrajectoryRecorder sink(rows);
  crane::SimulationOptions simulation;  // kDefault: the integrator the model needs
  const bool reduced = model.Form() != crane::BoomForm::kFull;
  // A reduced model whose fastest rate is beyond RK4's stability limit at the model's step would
  // run "unstable but finite" (a wrong answer without a NaN): run it at its stability-limited step
  // from the start.
  if (reduced && model.HighestFrequency() * model.DefaultStep() > crane::kRk4StabilityLimit) {
    simulation.integrator = crane::IntegratorKind::kRk4;
    simulation.dt = StabilityLimitedRk4Step(model, drives);
    run.warnings.push_back("RK4 at the model's step " + std::to_string(model.DefaultStep()) +
                           " s is beyond the stability limit of its fastest rate " +
                           std::to_string(model.HighestFrequency()) + " 1/s; run at the " +
                           "stability-limited step " + std::to_string(simulation.dt) + " s");
  }
  crane::SimulationResult recorded = simulator.Run(drives, simulation, &sink);
  if (!recorded.ok && reduced && simulation.dt == 0.0) {
    simulation.integrator = crane::IntegratorKind::kRk4;
    simulation.dt = StabilityLimitedRk4Step(model, drives);
    run.warnings.push_back("RK4 at the model's step " + std::to_string(model.DefaultStep()) +
                           " s diverged (" + recorded.integration.message + "); rerun with RK4 at its " +
                           "stability-limited step " + std::to_string(simulation.dt) + " s");
    rows->Clear();
    recorded = simulator.Run(drives, simulation, &sink);
  }
  run.dt = recorded.integrator == "rk4"
               ? (simulation.dt > 0.0 ? simulation.dt : model.DefaultStep())
               : 0.0;
  run.ok = recorded.ok;
  run.message = recorded.ok ? "" : recorded.integration.message;
  run.integrator = recorded.integrator;
  run.dof = recorded.dof;
  run.objective = recorded.objective;
  for (const auto& w : recorded.warnings) run.warnings.push_back(w);
  if (!run.ok) return run;
  crane::SimulationResult timed;
  run.run_seconds = MedianRunSeconds(model, criteria, drives, simulation, options.timing_repeats, &timed);
  run.steps = timed.steps;
  run.rhs_evaluations = timed.rhs_evaluations;
  run.rhs_ns = MedianRhsNanoseconds(model, drives, options.rhs_loops);
  run.rhs_per_second =
      run.run_seconds > 0.0 ? static_cast<double>(run.rhs_evaluations) / run.run_seconds : 0.0;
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

// The crane-level linearisation of a form, when the kind offers an operating point.
Linearisation LineariseForm(const crane::CraneDefinition& crane, crane::ModelOptions form,
                            const LinearisationOptions& options, std::string* description) {
  form.variant = crane.LinearisationVariant();
  const auto model = crane.Build(form);
  const std::optional<crane::OperatingPoint> point = crane.LinearisationPoint(*model);
  if (!point) {
    Linearisation none;
    none.message = "the " + std::string(crane.Kind()) + " crane offers no operating point";
    return none;
  }
  if (description != nullptr) *description = point->description;
  return Linearise(*model, *point, options);
}

}  // namespace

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

bool ReductionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (modes_max < 0) return fail("modes_max must be >= 0, got " + std::to_string(modes_max));
  if (elements < 0) return fail("elements must be >= 0 (0 = the model's), got " + std::to_string(elements));
  for (const crane::ComparedOutput& t : tolerances) {
    if (!(std::isnan(t.tolerance) || t.tolerance > 0.0) ||
        !(std::isnan(t.range_fraction) || t.range_fraction > 0.0)) {
      return fail("the tolerance of '" + t.channel + "' must be > 0");
    }
  }
  if (compared_frequencies < 1) return fail("compared_frequencies must be >= 1, got " + std::to_string(compared_frequencies));
  if (timing_repeats < 1) return fail("timing_repeats must be >= 1, got " + std::to_string(timing_repeats));
  if (rhs_loops < 1) return fail("rhs_loops must be >= 1, got " + std::to_string(rhs_loops));
  return true;
}

ReductionResult RunReductionStudy(const crane::CraneDefinition& crane,
                                  const ReductionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("ReductionOptions: " + error);
  if (crane.Boom() == nullptr) {
    throw std::invalid_argument("the " + std::string(crane.Kind()) +
                                " crane has no RFE boom to reduce");
  }
  const auto start = std::chrono::steady_clock::now();
  auto say = [&](const std::string& text) {
    if (options.progress) options.progress(text);
  };
  ReductionResult result;
  result.options = options;
  result.kind = std::string(crane.Kind());
  result.variant = crane.ResolveVariant(options.variant);
  result.elements = options.elements > 0 ? options.elements : crane.Boom()->elements;
  const int n = result.elements;
  const int k_max = std::min(options.modes_max, n);
  const int compared = options.compared_frequencies;
  if (k_max < options.modes_max) {
    result.warnings.push_back("modes_max " + std::to_string(options.modes_max) +
                              " capped at the " + std::to_string(n) + " sdes of the boom");
  }
  const crane::ChannelTable& outputs = crane.Outputs();
  result.compared = crane.ComparedOutputs();
  for (const crane::ComparedOutput& t : options.tolerances) {
    if (!outputs.Find(t.channel)) {
      throw std::invalid_argument("no output channel '" + t.channel + "' to compare");
    }
    bool replaced = false;
    for (crane::ComparedOutput& c : result.compared) {
      if (c.channel == t.channel) {
        c = t;
        replaced = true;
      }
    }
    if (!replaced) result.compared.push_back(t);
  }
  std::vector<int> channels;
  for (const crane::ComparedOutput& c : result.compared) {
    channels.push_back(outputs.Index(c.channel));
    result.compared_units.push_back(outputs[channels.back()].unit);
  }

  // The full RFE model: the reference.
  say("reduction: full model (" + std::to_string(n) + " elements)");
  crane::ModelOptions full_options;
  full_options.form = crane::BoomForm::kFull;
  full_options.variant = result.variant;
  full_options.elements = n;
  const auto full = crane.Build(full_options);
  const crane::DriveProblem problem = crane.Problem(*full);
  const std::vector<optim::DriveFunction> drives =
      options.drives.empty() ? problem.parameterisation.Build(problem.initial_decision)
                             : options.drives;
  crane::Trajectory full_rows;
  result.full = RunModel(*full, problem.criteria, drives, options, &full_rows);
  if (!result.full.ok) {
    throw std::runtime_error("the full model's run failed: " + result.full.message);
  }
  for (const int c : channels) {
    const std::vector<double> column = full_rows.Column(c);
    const auto [lo, hi] = std::minmax_element(column.begin(), column.end());
    result.ranges.push_back(column.empty() ? 0.0 : *hi - *lo);
  }
  const crane::BoomModel& full_boom = *full->BoomData();
  const modal::ModalResult clamped = modal::ModalAnalysis(full_boom.rfe, std::max(1, k_max));
  if (!clamped.Ok()) throw std::runtime_error("modal analysis failed: " + clamped.message);
  result.full_clamped_hz = HeadHz(clamped.omega, k_max);
  const VectorXd full_free_foot = FreeFootFrequencies(full_boom.rfe);
  result.full_free_foot_hz = HeadHz(full_free_foot, compared);
  say("reduction: linearising the full model");
  result.full_crane = LineariseForm(crane, full_options, options.linearisation, &result.operating_point);
  if (!result.full_crane.ok) {
    result.warnings.push_back("full model, crane-level frequencies: " + result.full_crane.message);
  }
  result.full_crane_hz = HeadHz(result.full_crane.frequencies, compared);

  for (int m = 0; m <= k_max; ++m) {
    say("reduction: m = " + std::to_string(m) + " of " + std::to_string(k_max));
    crane::ModelOptions form;
    form.form = m == 0 ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    form.modes = m == 0 ? 1 : m;
    form.variant = result.variant;
    form.elements = n;
    const auto reduced = crane.Build(form);
    ReductionRow row;
    row.modes = m;
    crane::Trajectory rows;
    row.run = RunModel(*reduced, problem.criteria, drives, options, &rows);
    if (!row.run.ok) {
      result.warnings.push_back("m = " + std::to_string(m) + ": the run failed: " + row.run.message);
    }
    for (const auto& w : row.run.warnings) {
      result.warnings.push_back("m = " + std::to_string(m) + ": " + w);
    }
    const modal::ModalBasis& basis = reduced->BoomData()->basis;
    row.clamped_hz = basis.omega / kTwoPi;
    const VectorXd free_foot = FreeFootFrequencies(basis);
    row.free_foot_hz = HeadHz(free_foot, compared);
    row.free_foot_error = RelativeErrors(free_foot, full_free_foot, compared);
    row.crane = LineariseForm(crane, form, options.linearisation, nullptr);
    if (row.crane.ok && result.full_crane.ok) {
      row.crane_hz = HeadHz(row.crane.frequencies, compared);
      row.crane_error = RelativeErrors(row.crane.frequencies, result.full_crane.frequencies, compared);
    } else if (!row.crane.ok) {
      result.warnings.push_back("m = " + std::to_string(m) + ", crane-level frequencies: " +
                                row.crane.message);
    }
    if (row.run.ok) {
      row.within_tolerance = true;
      for (size_t i = 0; i < channels.size(); ++i) {
        row.errors.push_back(CompareResponse(rows, full_rows, channels[i]));
        const crane::ComparedOutput& c = result.compared[i];
        if (!std::isnan(c.tolerance) && !(row.errors.back().max <= c.tolerance)) {
          row.within_tolerance = false;
        }
        if (!std::isnan(c.range_fraction) &&
            !(row.errors.back().max <= c.range_fraction * result.ranges[i])) {
          row.within_tolerance = false;
        }
      }
      row.objective_error = (row.run.objective - result.full.objective) / result.full.objective;
    } else {
      row.errors.assign(channels.size(), ResponseError{std::numeric_limits<double>::quiet_NaN(),
                                                       std::numeric_limits<double>::quiet_NaN()});
    }
    if (row.within_tolerance && result.recommended_modes < 0) result.recommended_modes = m;
    result.rows.push_back(std::move(row));
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace rfekit::study
