#pragma once
// A query of a map of base functions (docs/map.md): the drive interpolated multilinearly between
// the optima around a point of the grid, simulated on the map's reduced model with the point's
// values written into the map's model, and optionally refined (optimised afresh from it). One
// implementation for `rfekit map query` (tools/cli/map_command.cpp) and Python's
// rfekit.map_query (tools/python), so both give the same numbers and the same errors.
//
//   const io::MapContents map = io::ReadMapFile("map.h5");
//   const io::MapQueryResult q =
//       io::QueryMap(map, "map.h5", io::MapPointOf(map.grid, {{"load.mass", 7500.0}}), {});
//   q.interpolated.result.objective;  // Omega of the interpolated drive
//   q.failed;                         // interpolated_feasible (or refined_feasible) when violated

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/io/map_file.h"
#include "tools/io/model_file.h"
#include "tools/study/checks.h"
#include "tools/study/map.h"
#include "tools/study/solve.h"

namespace rfekit::io {

// "load.mass = 7500, deck.heave_phase = 90": a point of the grid for messages and labels.
std::string MapPointLabel(const study::MapGrid& grid, const std::vector<double>& point);

// The map's model at a point: the model text with every axis value written in
// (io::WithModelValue), loaded under the source name "SOURCE [POINT LABEL]" so that an error of
// the edited model names the point. Throws io::InputError as LoadModelFromString.
LoadedModel LoadMapModelAt(const std::string& text, const std::string& source,
                           const study::MapGrid& grid, const std::vector<double>& point);

// The study options a map was built with, as its file keeps them ("options"), and back. The JSON
// feeds the map's settings hash (a resumed build must use the same options): keep its fields.
// MapOptionsFromJson throws io::InputError naming `source` for missing or invalid fields.
nlohmann::json MapOptionsJson(const study::StudyOptions& options);
study::StudyOptions MapOptionsFromJson(const nlohmann::json& json, const std::string& source);

// The point of `at` (axis key -> value) in the grid's axis order. Throws std::invalid_argument
// naming an axis without a value ("load.mass=V is missing (the map's axes: ...)") or a key that
// is not an axis.
std::vector<double> MapPointOf(const study::MapGrid& grid, const std::map<std::string, double>& at);

struct MapQueryOptions {
  bool refine = false;  // also optimise afresh from the interpolated drive
  int threads = 1;      // worker threads of the refinement (results do not depend on them)
  // Progress of the refinement: (stage, evaluations, best merit), as StudyOptions::progress.
  std::function<void(const std::string&, int, double)> progress;
  const std::atomic<bool>* stop = nullptr;  // ends the simulation / refinement early when set
};

struct MapQueryResult {
  std::vector<double> point;           // the query point, axis order, as asked
  study::MapStencil stencil;           // the nodes around it and their weights
  LoadedModel model;                   // the map's model at the point
  study::StudyOptions options;         // the map's study options
  optim::DriveParameterisation parameterisation;  // the drive's nodes at the point
  crane::ChannelTable drive_channels;  // the drive channels of the map's variant
  Eigen::VectorXd decision;            // the interpolated full nodal decision
  study::StudyRun interpolated;        // its run on the map's reduced model (trajectory recorded)
  std::optional<study::CaseResult> refined;  // with MapQueryOptions::refine
  // The check a user relies on (the CLI's exit code 3): the drive to use — the refined one with
  // refine, else the interpolated one — satisfies every constraint ("interpolated_feasible" /
  // "refined_feasible"). Empty when it passed.
  std::vector<study::FailedCheck> failed;
};

// Interpolates `map` at `point` (MapPointOf) and simulates the drive. `map_source` names the map
// file in messages. Throws std::out_of_range naming the axis when the point lies outside the grid
// (study::Stencil), std::runtime_error when a node around the point has no optimum, the
// interpolated drive diverges, the run was stopped or the refinement fails, and io::InputError
// when the model at the point has other drive nodes than the map.
MapQueryResult QueryMap(const MapContents& map, const std::string& map_source,
                        const std::vector<double>& point, const MapQueryOptions& options);

// The query's summary.json (docs/map.md): map, point, the surrounding nodes with their weights and
// optima, the interpolated run, the refined one, and result_checks. Without wall_seconds.
nlohmann::json MapQuerySummaryJson(const MapContents& map, const std::string& map_source,
                                   const MapQueryResult& query);

}  // namespace rfekit::io
