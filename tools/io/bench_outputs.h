#pragma once
// Outputs of `rfekit bench`: the JSON (fields of docs/architecture.md: models {name, dof, rhs_ns,
// lift_seconds, steps, integrator}, ratios), the table for stdout and the sweep's plot.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/study/bench.h"

namespace rfekit::io {

nlohmann::json BenchEntryJson(const study::BenchEntry& entry);
// {"full/modal-3": {rhs_ns, lift_seconds, integrators}, ...}
nlohmann::json BenchRatiosJson(const std::vector<study::BenchEntry>& models);
// models, ratios, same_integrator (+ ratios), sweep (+ log-log slopes) and notes.
nlohmann::json BenchJson(const study::BenchResult& result);
std::string BenchTable(const study::BenchResult& result);
// Log-log PNG of the sweep's cost against the element count; false (and `error`) on failure.
bool RenderSweepPlot(const study::BenchResult& result, const std::filesystem::path& png,
                     std::string* error);

}  // namespace rfekit::io
