#pragma once
// Outputs of `rfekit bench`: the JSON (fields of docs/architecture.md: models {name, dof, rhs_ns,
// lift_seconds, steps, integrator}, ratios), the table for stdout and the sweep's plot.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "crane/crane_definition.h"
#include "tools/study/bench.h"

namespace rfekit::io {

nlohmann::json BenchEntryJson(const study::BenchEntry& entry);
// {"full/modal-3": {rhs_ns, lift_seconds, integrators}, ...}
nlohmann::json BenchRatiosJson(const std::vector<study::BenchEntry>& models);
// models, ratios, same_integrator (+ ratios), sweep (+ log-log slopes) and notes.
nlohmann::json BenchJson(const study::BenchResult& result);
std::string BenchTable(const study::BenchResult& result);
// The constants of the m = 3 onshore model (the modal basis, the rope, drum, load and deck data,
// the initial state of its static equilibrium, the initial drive's knots, the step and the lift)
// for an independent code to integrate the same equations (`rfekit bench --reference`,
// benchmarks/python_reference_lift.py). Throws std::invalid_argument for another crane kind.
nlohmann::json OnshoreReferenceJson(const crane::CraneDefinition& crane, const std::string& variant);
// Log-log PNG of the sweep's cost against the element count; false (and `error`) on failure.
bool RenderSweepPlot(const study::BenchResult& result, const std::filesystem::path& png,
                     std::string* error);

}  // namespace rfekit::io
