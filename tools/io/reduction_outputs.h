#pragma once
// Outputs of the model-reduction study (`rfekit reduction`): reduction.json, reduction.csv,
// plots and report.html, written atomically, and the table printed on stdout.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/study/reduction.h"

namespace rfekit::io {

// The study as JSON (models, errors, frequencies, recommendation).
nlohmann::json ReductionJson(const study::ReductionResult& r);
// One row per m: errors, frequency errors, cost.
std::string ReductionCsv(const study::ReductionResult& r);
// The table for stdout.
std::string ReductionTable(const study::ReductionResult& r);

// Writes the plots, reduction.csv, report.html and reduction.json (last) into `out`. `summary`
// is merged into reduction.json (command, model, drive, options, provenance). Returns the
// warnings of the plots.
std::vector<std::string> WriteReductionOutputs(const study::ReductionResult& r,
                                               const std::string& model, const std::string& drive,
                                               nlohmann::json summary,
                                               const std::filesystem::path& out);

}  // namespace rfekit::io
