#pragma once
// Outputs of simulations and studies of any crane kind (docs/architecture.md): trajectory CSV
// files, summary.json, drive.csv, plots (gnuplot) and report.html, all written atomically. Columns,
// units, constraints and metrics come from the kind's channel tables and criteria.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "crane/crane_definition.h"
#include "crane/simulator.h"
#include "crane/trajectory.h"
#include "optim/drive_parameterisation.h"
#include "tools/study/solve.h"

namespace rfekit::io {

// trajectory CSV text: t and the kind's trajectory channels, one row per output step.
std::string TrajectoryCsv(const crane::Trajectory& trajectory);
// [{name, unit, description}] of those columns (t first).
nlohmann::json TrajectoryColumnsJson(const crane::ChannelTable& outputs);

// [{name, value, limit, kind, satisfied, unit}] for each constraint (or check).
nlohmann::json ConstraintsJson(const std::vector<crane::ConstraintValue>& constraints);
// {name: value} of the metrics.
nlohmann::json MetricsJson(const std::vector<crane::MetricValue>& metrics);
// One run: model, ok, objective, feasible, constraints, checks, the metrics by name, dof,
// steps, integrator, decision (and failure when it failed).
nlohmann::json RunJson(const study::StudyRun& run);

// drive.csv of a full nodal decision: kind, variant, every channel's nodes and unit.
std::string DriveCsvOf(const optim::DriveParameterisation& p, const Eigen::VectorXd& decision,
                       std::string_view kind, std::string_view variant);

// Where a run or study was run from: shown in summary.json and the report.
struct RunProvenance {
  std::string model;       // file path or "built-in"
  std::string model_text;  // the model file's text (for the report)
  nlohmann::json options;  // the effective options
};

// summary.json's result_checks: {passed, failed: [{check, message, cause}], verify_tolerance}, the
// checks a user relies on (tools/study/checks.h; not the runs' `checks`, the plausibility checks
// of the motion such as a rope that never pushes); verify_tolerance left out when NaN.
nlohmann::json FailedChecksJson(const std::vector<study::FailedCheck>& failed,
                                double verify_tolerance);

// The options that decide an optimisation's numbers (variant, boom, modes, method, starts, seed,
// max_evaluations, initial_step, penalty_weight, elements): the common part of the records below
// and of a map's options (io::MapOptionsJson).
nlohmann::json OptimisationOptionsJson(const study::StudyOptions& options);

// The options of a study as its provenance records them (variant, boom, modes, method, starts,
// seed, threads, max_evaluations, initial_step, penalty_weight, elements, drive, optimise_rigid_too):
// `rfekit optimize` and the Python API's optimize write the same record.
nlohmann::json StudyOptionsJson(const study::StudyOptions& options, const std::string& start_drive);

// summary.json of the study (the contract fields listed in docs/optimisation.md, and more).
nlohmann::json StudySummaryJson(const study::StudySummary& summary, const RunProvenance& provenance);

// Writes summary.json, drive.csv, initial.csv, optimal.csv, rigid_optimal.csv (when run),
// verification.csv, the plots and report.html into `out`; summary.json last. Returns the
// warnings (e.g. a plot that could not be drawn); throws std::runtime_error when a file cannot
// be written.
std::vector<std::string> WriteStudyOutputs(const study::StudySummary& summary,
                                           const crane::CraneDefinition& crane,
                                           const RunProvenance& provenance,
                                           const std::filesystem::path& out);

// summary.json of one simulation (`rfekit simulate`, `rfekit verify`): the run's objective,
// constraints, metrics (by name), dof, steps, integrator, columns, provenance.
nlohmann::json SimulationSummaryJson(const study::StudyRun& run, const crane::CraneModel& model,
                                     const std::string& command, const std::string& drive_source,
                                     const RunProvenance& provenance, double wall_seconds);

// The outputs of one simulation (`rfekit simulate`, `rfekit verify`) into `out`: trajectory.csv,
// the figures of the drives and of the kind (constraint limits drawn), report.html (the result,
// the constraints with units, the failed checks in a box at the top, provenance) and `summary`
// as summary.json, last. Returns the warnings (a figure not drawn); throws std::runtime_error
// when a file cannot be written.
std::vector<std::string> WriteSimulationOutputs(const study::StudyRun& run,
                                                const crane::CraneDefinition& crane,
                                                const crane::DriveProblem& problem,
                                                const nlohmann::json& summary,
                                                const RunProvenance& provenance,
                                                const std::vector<study::FailedCheck>& failed,
                                                const std::filesystem::path& out);

}  // namespace rfekit::io
