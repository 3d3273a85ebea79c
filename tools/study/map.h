#pragma once
// Maps of base functions (docs/map.md): optimal drives computed in advance over a
// full tensor grid of operating conditions, each axis a numeric model-file key with its values.
// Every grid node is one RunCase on the node's crane (a pure function of the crane and the
// options), started from the kind's initial drive, so a node's numbers never depend on which
// thread, process or machine computed it, nor on the order. At run time a query interpolates the
// decision multilinearly between the nodes around a point.
//
// No I/O here: the crane of a node comes from a factory the caller provides (the model files live
// in tools/io), persistence and HDF5 in tools/io/map_file.h, MPI in tools/cli.
//
//   study::MapGrid grid{{{"load.mass", {5e3, 1e4}}, {"deck.heave_phase", {0, 90, 180, 270}}}};
//   study::ComputeMapNodes(grid, factory, options, {.threads = 2}, todo, on_done);
//   const study::MapStencil s = study::Stencil(grid, {7500.0, 300.0});  // weights of the nodes

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "crane/crane_definition.h"
#include "tools/study/solve.h"

namespace rfekit::study {

// The period of an axis whose key ends in "phase" (deck.heave_phase, vessel.pitch_phase, ...):
// phases are written in degrees in model files (docs/model-files.md).
inline constexpr double kPhasePeriodDegrees = 360.0;

struct MapAxis {
  std::string key;             // model-file key path, e.g. "load.mass"
  std::vector<double> values;  // strictly increasing, finite, >= 1 value [the key's unit]
  // True for a key ending in "phase": the axis wraps with `period` (its values must span less
  // than one period).
  bool periodic = false;
  double period = 0.0;  // [the key's unit]; 0 when not periodic
};

// An axis for `key` with periodicity set from its name (kPhasePeriodDegrees for "...phase").
MapAxis MakeMapAxis(std::string key, std::vector<double> values);

// A full tensor grid. Nodes are numbered row-major: the last axis varies fastest, so a dataset
// of one value per node reshapes to the grid's shape in C order (numpy's default).
struct MapGrid {
  std::vector<MapAxis> axes;

  // False (with a message naming the axis, its value and the rule) when unusable: no axis, a
  // repeated key, an empty axis, values not finite or not strictly increasing, a periodic axis
  // spanning a period or more.
  bool IsValid(std::string* error) const;
  std::int64_t NodeCount() const;
  std::vector<int> Shape() const;
  std::vector<int> Index(std::int64_t node) const;            // per axis
  std::vector<double> Point(std::int64_t node) const;         // the axis values of a node
  std::int64_t NodeOf(const std::vector<int>& index) const;   // inverse of Index
};

// The nodes rank `rank` of `ranks` computes: node % ranks == rank (a static, deterministic
// partition that interleaves the grid, so neighbouring nodes of similar cost spread over ranks).
std::vector<std::int64_t> NodesOfRank(std::int64_t node_count, int rank, int ranks);

// What a map keeps of one node's RunCase.
struct MapNodeResult {
  std::int64_t node = -1;
  bool ok = false;            // RunCase succeeded (an optimum exists; verified when asked)
  std::string message;        // RunCase's message ("ok" or why not)
  Eigen::VectorXd decision;   // the optimum's full nodal decision (NaN entries when !ok)
  double objective_initial = 0.0, objective_optimal = 0.0;  // on the reduced model
  bool feasible = false;      // the optimum satisfies every constraint on the reduced model
  Eigen::VectorXd constraint_values, constraint_limits;     // of the optimum, criteria order
  std::vector<char> constraint_satisfied;
  int evaluations = 0;        // objective evaluations of the optimisation (all starts)
  bool verified = false;      // replayed on the full model
  double verification_objective = 0.0, relative_difference = 0.0;
  bool verification_feasible = false;
  double wall_seconds = 0.0;  // s; the only field that depends on the machine and its load
};

// The layout of a map's decision: enough to rebuild drive functions and to check that a query's
// model has the same nodes.
struct MapDecisionLayout {
  std::string kind, variant;
  std::vector<std::string> channel_names, channel_units;
  std::vector<int> channel_of;        // per decision entry
  std::vector<double> time;           // s, the node time of each decision entry
  std::vector<std::string> constraint_names, constraint_units;
  std::string objective_name;

  bool SameNodes(const MapDecisionLayout& other, std::string* difference) const;
};
MapDecisionLayout DecisionLayoutOf(std::string_view kind, const std::string& variant,
                                   const optim::DriveParameterisation& p,
                                   const crane::Criteria& criteria);

// One node: RunCase of `crane` with `options` (threads forced to 1: nodes run in parallel
// instead), reduced to what the map keeps. `layout` (optional) receives the decision layout.
MapNodeResult ComputeMapNode(const crane::CraneDefinition& crane, const StudyOptions& options,
                             std::int64_t node, MapDecisionLayout* layout = nullptr);

// The crane of a node's point (the axis values applied to the model). May throw (then the
// build stops with that exception): the caller checks every axis value before building.
using MapCraneFactory =
    std::function<std::shared_ptr<const crane::CraneDefinition>(const std::vector<double>& point)>;

struct MapBuildOptions {
  int threads = 1;  // nodes computed at once, >= 1 (each RunCase single-threaded)
  // Stop taking new nodes once this many have finished in this call (< 0: no limit); the
  // nodes in progress are finished. For builds split over several sessions (--max-nodes).
  std::int64_t max_nodes = -1;
};

// Computes `nodes` of `grid`, calling `on_done` for each finished node (serialised, in
// completion order; it may persist the node). Returns the number of nodes computed. Rethrows
// the first exception of a worker or of `on_done` after the other workers stopped.
std::int64_t ComputeMapNodes(const MapGrid& grid, const MapCraneFactory& factory,
                             const StudyOptions& options, const MapBuildOptions& build,
                             const std::vector<std::int64_t>& nodes,
                             const std::function<void(const MapNodeResult&,
                                                      const MapDecisionLayout&)>& on_done);

// The nodes around a point with their multilinear weights (weights sum to 1; nodes with zero
// weight left out, so a point on a node gives that node alone with weight 1).
struct MapStencil {
  std::vector<std::int64_t> nodes;
  std::vector<double> weights;
  std::vector<double> point;  // the query point with periodic values reduced into their axis
};

// Throws std::out_of_range naming the axis, the value and the axis' range when a value lies
// outside a non-periodic axis (or in a periodic axis' gap when it has a single value), and
// std::invalid_argument when the point has the wrong number of values. Periodic axes: the value
// is reduced modulo the period into [first, first + period); between the last value and
// first + period it interpolates between the last and the first node.
MapStencil Stencil(const MapGrid& grid, const std::vector<double>& point);

// sum_k weights[k] * rows.row(nodes[k]) (rows: node x decision).
Eigen::VectorXd Interpolate(const MapStencil& stencil, const Eigen::MatrixXd& rows);

// A 64-bit FNV-1a hash of `text`, 16 hexadecimal digits (provenance, resume checks).
std::string HashText(std::string_view text);

}  // namespace rfekit::study
