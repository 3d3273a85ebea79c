#include "tools/io/map_query.h"

#include <cstdint>
#include <limits>
#include <stdexcept>

#include "crane/crane_definition.h"
#include "tools/io/input_error.h"
#include "tools/io/model_edit.h"
#include "tools/io/output.h"
#include "tools/io/study_outputs.h"
#include "tools/study/crane_problem.h"

namespace rfekit::io {

std::string MapPointLabel(const study::MapGrid& grid, const std::vector<double>& point) {
  std::string s;
  for (size_t i = 0; i < grid.axes.size(); ++i) {
    s += (i == 0 ? "" : ", ") + grid.axes[i].key + " = " + FormatDouble(point[i]);
  }
  return s;
}

LoadedModel LoadMapModelAt(const std::string& text, const std::string& source,
                           const study::MapGrid& grid, const std::vector<double>& point) {
  std::string t = text;
  for (size_t i = 0; i < grid.axes.size(); ++i) {
    t = WithModelValue(t, source, grid.axes[i].key, point[i]);
  }
  return LoadModelFromString(t, source + " [" + MapPointLabel(grid, point) + "]");
}

nlohmann::json MapOptionsJson(const study::StudyOptions& o) {
  nlohmann::json j = OptimisationOptionsJson(o);
  j["step_tolerance"] = o.step_tolerance;
  j["verify"] = o.verify;
  return j;
}

study::StudyOptions MapOptionsFromJson(const nlohmann::json& j, const std::string& source) {
  try {
    study::StudyOptions o;
    o.variant = j.at("variant").get<std::string>();
    const std::string boom = j.at("boom").get<std::string>();
    if (boom != "rigid" && boom != "modal") {
      throw std::runtime_error("boom must be 'rigid' or 'modal', got '" + boom + "'");
    }
    o.boom = boom == "rigid" ? crane::BoomForm::kRigid : crane::BoomForm::kModal;
    o.modes = j.at("modes").get<int>();
    o.method = j.at("method").get<std::string>();
    o.starts = j.at("starts").get<int>();
    o.seed = j.at("seed").get<std::uint64_t>();
    o.max_evaluations = j.at("max_evaluations").get<int>();
    o.step_tolerance = j.at("step_tolerance").get<double>();
    o.initial_step = j.at("initial_step").get<double>();
    o.problem.penalty_weight = j.at("penalty_weight").get<double>();
    o.full_elements = j.at("elements").get<int>();
    o.verify = j.at("verify").get<bool>();
    std::string error;
    if (!o.IsValid(&error)) throw std::runtime_error(error);
    return o;
  } catch (const std::exception& e) {
    throw InputError(source, 0, 0, "options", "the study options of rfekit map build", e.what());
  }
}

std::vector<double> MapPointOf(const study::MapGrid& grid, const std::map<std::string, double>& at) {
  std::string names;
  for (const auto& a : grid.axes) names += (names.empty() ? "" : ", ") + a.key;
  std::vector<double> point;
  for (const auto& a : grid.axes) {
    const auto it = at.find(a.key);
    if (it == at.end()) {
      throw std::invalid_argument(a.key + "=V is missing (the map's axes: " + names + ")");
    }
    point.push_back(it->second);
  }
  for (const auto& [key, value] : at) {
    bool axis = false;
    for (const auto& a : grid.axes) axis = axis || a.key == key;
    if (!axis) throw std::invalid_argument(key + ": not an axis of the map (its axes: " + names + ")");
  }
  return point;
}

MapQueryResult QueryMap(const MapContents& map, const std::string& map_source,
                        const std::vector<double>& point, const MapQueryOptions& options) {
  const study::MapGrid& grid = map.grid;
  MapQueryResult q;
  q.point = point;
  q.stencil = study::Stencil(grid, point);  // std::out_of_range names the axis
  for (const std::int64_t n : q.stencil.nodes) {
    if (!map.nodes[static_cast<size_t>(n)].ok) {
      throw std::runtime_error("node " + std::to_string(n) + " (" +
                               MapPointLabel(grid, grid.Point(n)) +
                               ") around the point has no optimum: " +
                               map.nodes[static_cast<size_t>(n)].message);
    }
  }
  Eigen::MatrixXd rows(grid.NodeCount(), static_cast<Eigen::Index>(map.layout.time.size()));
  for (const auto& n : map.nodes) rows.row(n.node) = n.decision.transpose();
  q.decision = study::Interpolate(q.stencil, rows);

  // The query's crane: the map's model with the query's values (the unreduced ones: the model
  // file keeps the phase as given).
  q.model = LoadMapModelAt(map.model_text, "map " + map_source, grid, point);
  const crane::CraneDefinition& crane = *q.model.crane;
  q.options = MapOptionsFromJson(map.options, map_source);
  const study::StudyOptions& study = q.options;
  const auto reduced = crane.Build({study.boom, study.boom == crane::BoomForm::kModal ? study.modes : 0,
                                    study.full_elements, study.variant});
  const study::CraneProblem problem(*reduced, crane.Problem(*reduced), study.problem);
  const study::MapDecisionLayout layout = study::DecisionLayoutOf(
      crane.Kind(), study.variant, problem.Parameterisation(), problem.Criteria());
  std::string difference;
  if (!map.layout.SameNodes(layout, &difference)) {
    throw InputError(map_source, 0, 0, "decision",
                     "a map whose drive has the nodes of its model at the query point", difference);
  }
  q.parameterisation = problem.Parameterisation();
  q.drive_channels = reduced->Drives();
  crane::SimulationOptions simulation = study.problem.simulation;
  simulation.stop = options.stop;
  q.interpolated = study::SimulateDrives(*reduced, problem.Criteria(), problem.DrivesOf(q.decision),
                                         simulation, "interpolated", true);
  q.interpolated.decision = q.decision;
  if (q.interpolated.result.stopped) throw std::runtime_error("stopped");
  if (!q.interpolated.result.ok) {
    throw std::runtime_error("the interpolated drive diverged on the " + reduced->Name() +
                             " model: " + q.interpolated.result.integration.message);
  }

  const auto check = [&](const std::string& check_name, const std::string& what,
                         const crane::SimulationResult& result, const std::string& cause) {
    if (result.feasible) return;
    std::string violated;
    for (const auto& v : study::ViolatedConstraints(result.constraints)) {
      violated += (violated.empty() ? "" : "; ") + v;
    }
    q.failed.push_back({check_name, what + " violates a constraint: " + violated, cause});
  };
  if (!options.refine) {
    check("interpolated_feasible", "the interpolated drive", q.interpolated.result,
          "the drive is interpolated between the optima around the point, which does not keep "
          "state constraints (docs/map.md); a refinement optimises from it, a finer grid helps");
    return q;
  }
  study::StudyOptions refine = study;
  refine.verify = false;
  refine.threads = options.threads;
  refine.progress = options.progress;
  refine.stop = options.stop;
  q.refined = study::RunCase(study::Study{&crane, q.decision}, refine);
  if (q.refined->stopped) throw std::runtime_error("stopped");
  if (q.refined->optimal.name.empty()) throw std::runtime_error("the refinement failed: " + q.refined->message);
  check("refined_feasible", "the refined drive", q.refined->optimal.result,
        "more evaluations (the map's --max-evaluations) or another --method may reach a "
        "feasible drive");
  return q;
}

nlohmann::json MapQuerySummaryJson(const MapContents& map, const std::string& map_source,
                                   const MapQueryResult& q) {
  const study::MapGrid& grid = map.grid;
  nlohmann::json summary;
  summary["rfekit_version"] = Provenance()["rfekit_version"];
  summary["provenance"] = Provenance();
  summary["map"] = map_source;
  summary["map_model_hash"] = map.model_hash;
  summary["options"] = map.options;
  nlohmann::json p = nlohmann::json::object();
  for (size_t i = 0; i < grid.axes.size(); ++i) p[grid.axes[i].key] = q.point[i];
  summary["point"] = p;
  nlohmann::json around = nlohmann::json::array();
  for (size_t k = 0; k < q.stencil.nodes.size(); ++k) {
    const study::MapNodeResult& n = map.nodes[static_cast<size_t>(q.stencil.nodes[k])];
    nlohmann::json np = nlohmann::json::object();
    const std::vector<double> at = grid.Point(n.node);
    for (size_t i = 0; i < grid.axes.size(); ++i) np[grid.axes[i].key] = at[i];
    around.push_back({{"node", n.node},
                      {"point", np},
                      {"weight", q.stencil.weights[k]},
                      {"objective", n.objective_optimal},
                      {"feasible", n.feasible}});
  }
  summary["nodes"] = around;
  summary["objective_name"] = map.layout.objective_name;
  summary["interpolated"] = RunJson(q.interpolated);
  if (q.refined) {
    const study::CaseResult& c = *q.refined;
    const double difference = q.interpolated.result.objective - c.optimal.result.objective;
    summary["refined"] = RunJson(c.optimal);
    summary["refined"]["evaluations"] = c.optimisation.total_evaluations;
    summary["refined"]["objective_difference"] = difference;
    summary["refined"]["relative_difference"] = difference / c.optimal.result.objective;
  }
  // As `rfekit optimize`: {passed, failed: [{check, message, cause}]}.
  summary["result_checks"] = FailedChecksJson(q.failed, std::numeric_limits<double>::quiet_NaN());
  return summary;
}

}  // namespace rfekit::io
