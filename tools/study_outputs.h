#pragma once
// Outputs of the simulations and of the study (DESIGN.md 7): trajectory CSV files,
// summary.json, drive.csv, plots (gnuplot) and report.html, all written atomically.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "crane/onshore_params.h"
#include "crane/onshore_simulator.h"
#include "tools/onshore_study.h"

namespace rfekit::tools {

// trajectory.csv text: the DESIGN.md 7 columns, one row per output step.
std::string TrajectoryCsv(const std::vector<crane::CraneOutputs>& rows);

// {name, value, limit, satisfied, kind} for each constraint.
nlohmann::json ConstraintsJson(const std::vector<crane::ConstraintValue>& constraints);

// The drive's nodes as drive.csv (t, value in decision units), readable by --drive.
std::string DriveCsvText(const Eigen::VectorXd& node_times, const Eigen::VectorXd& node_values);

// Where the study was run from: shown in summary.json and the report.
struct StudyProvenance {
  std::string model;          // file path or "built-in"
  std::string model_text;     // the model file's text (for the report)
  nlohmann::json options;     // the effective options
};

// summary.json of the study (the contract fields of DESIGN.md 7 and more).
nlohmann::json StudySummaryJson(const StudyResult& result, const StudyProvenance& provenance);

// Writes summary.json, drive.csv, initial.csv, optimal.csv, rigid_optimal.csv (when run),
// verification.csv, the plots and report.html into `out`. Returns the warnings (e.g. a plot that
// could not be drawn); throws std::runtime_error when a file cannot be written.
std::vector<std::string> WriteStudyOutputs(const StudyResult& result,
                                           const crane::OnshoreCraneParams& params,
                                           const StudyProvenance& provenance,
                                           const std::filesystem::path& out);

}  // namespace rfekit::tools
