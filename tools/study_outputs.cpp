#include "tools/study_outputs.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "tools/output.h"
#include "tools/plot.h"
#include "tools/report.h"

namespace rfekit::tools {
namespace {

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

std::string Fixed(double v, int digits = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

bool AllSatisfied(const crane::SimulationResult& r) {
  if (!r.ok) return false;
  for (const auto& c : r.constraints) {
    if (!c.satisfied) return false;
  }
  return true;
}

PlotSeries SeriesOf(const StudyRun& run, const std::string& title,
                    double (*field)(const crane::CraneOutputs&), const std::string& style) {
  PlotSeries s;
  s.title = title;
  s.style = style;
  for (const auto& row : run.rows) {
    s.x.push_back(row.t);
    s.y.push_back(field(row));
  }
  return s;
}

nlohmann::json RunJson(const StudyRun& run) {
  nlohmann::json j;
  j["model"] = run.model;
  j["ok"] = run.result.ok;
  j["objective"] = NumberOrNull(run.result.objective);
  j["objective_time"] = NumberOrNull(run.result.objective_time);
  j["feasible"] = run.result.feasible;
  j["constraints"] = ConstraintsJson(run.result.constraints);
  j["lift_off_time"] = NumberOrNull(run.result.lift_off_time);
  j["max_rope_force"] = run.result.max_rope_force;
  j["final_height"] = NumberOrNull(run.result.final_height);
  j["final_rope_speed"] = NumberOrNull(run.result.final_rope_speed);
  j["max_torque"] = run.result.max_torque;
  j["min_torque"] = run.result.min_torque;
  j["dof"] = run.result.dof;
  j["steps"] = run.result.steps;
  j["integrator"] = run.result.integrator;
  j["decision"] = std::vector<double>(run.decision.data(), run.decision.data() + run.decision.size());
  if (!run.result.ok) j["failure"] = run.result.integration.message;
  return j;
}

nlohmann::json OptimisationJson(const optim::MultiStartSummary& s) {
  nlohmann::json j;
  j["method"] = s.best.method;
  j["termination"] = optim::TerminationTypeName(s.best.termination);
  j["message"] = s.best.message;
  j["evaluations"] = s.total_evaluations;
  j["failed_evaluations"] = s.best.failed_evaluations;
  j["best_start"] = s.best_start;
  j["best_merit"] = NumberOrNull(s.best.best_merit);
  j["max_violation"] = s.best.max_violation;
  j["wall_seconds"] = s.wall_time;
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& run : s.runs) {
    starts.push_back({{"objective", NumberOrNull(run.best_value)},
                      {"merit", NumberOrNull(run.best_merit)},
                      {"feasible", run.feasible},
                      {"evaluations", run.evaluations},
                      {"termination", optim::TerminationTypeName(run.termination)}});
  }
  j["starts"] = starts;
  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : s.best.history) {
    history.push_back({{"iteration", h.iteration},
                       {"evaluations", h.evaluations},
                       {"best_merit", NumberOrNull(h.best_merit)},
                       {"best_value", NumberOrNull(h.best_value)},
                       {"step", NumberOrNull(h.step)}});
  }
  j["history"] = history;
  return j;
}

}  // namespace

std::string TrajectoryCsv(const std::vector<crane::CraneOutputs>& rows) {
  std::string text;
  const auto& columns = crane::TrajectoryColumns();
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i) text += ',';
    text += columns[i];
  }
  text += '\n';
  for (const auto& row : rows) {
    const auto values = crane::TrajectoryValues(row);
    for (size_t i = 0; i < values.size(); ++i) {
      if (i) text += ',';
      text += FormatDouble(values[i]);
    }
    text += '\n';
  }
  return text;
}

nlohmann::json ConstraintsJson(const std::vector<crane::ConstraintValue>& constraints) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : constraints) {
    list.push_back({{"name", c.name},
                    {"value", NumberOrNull(c.value)},
                    {"limit", c.limit},
                    {"kind", c.upper ? "upper" : "lower"},
                    {"satisfied", c.satisfied}});
  }
  return list;
}

std::string DriveCsvText(const Eigen::VectorXd& node_times, const Eigen::VectorXd& node_values) {
  std::string text = "t,value\n";
  for (Eigen::Index i = 0; i < node_times.size(); ++i) {
    text += FormatDouble(node_times[i]) + "," + FormatDouble(node_values[i]) + "\n";
  }
  return text;
}

nlohmann::json StudySummaryJson(const StudyResult& r, const StudyProvenance& provenance) {
  nlohmann::json j;
  j["rfekit_version"] = Provenance()["rfekit_version"];
  j["model"] = provenance.model;
  j["options"] = provenance.options;
  j["variant"] = crane::ToString(r.options.variant);
  j["boom"] = crane::ToString(r.options.boom);
  j["modes"] = r.options.boom == crane::BoomForm::kModal ? r.options.modes : 0;
  j["method"] = r.options.method;
  j["objective_initial"] = NumberOrNull(r.initial.result.objective);
  j["objective_optimal"] = NumberOrNull(r.optimal.result.objective);
  j["evaluations"] = r.optimisation.total_evaluations + r.rigid_optimisation.total_evaluations;
  j["wall_seconds"] = r.wall_seconds;
  j["decision"] =
      std::vector<double>(r.optimal.decision.data(), r.optimal.decision.data() + r.optimal.decision.size());
  j["decision_unit"] = r.decision_unit;
  j["decision_node_times"] =
      std::vector<double>(r.node_times.data(), r.node_times.data() + r.node_times.size());
  j["constraints"] = ConstraintsJson(r.optimal.result.constraints);
  j["feasible"] = AllSatisfied(r.optimal.result);
  j["verification"] = {{"elements", r.full_elements},
                       {"dof", r.full_dof},
                       {"objective", NumberOrNull(r.verification.result.objective)},
                       {"relative_difference", NumberOrNull(r.relative_difference)},
                       {"constraints_satisfied", AllSatisfied(r.verification.result)},
                       {"constraints", ConstraintsJson(r.verification.result.constraints)},
                       {"integrator", r.verification.result.integrator},
                       {"steps", r.verification.result.steps},
                       {"wall_seconds", r.verify_seconds}};
  j["reduced_model"] = {{"name", r.optimal.model},
                        {"dof", r.reduced_dof},
                        {"frequencies_hz", r.reduced_frequencies_hz}};
  j["optimisation"] = OptimisationJson(r.optimisation);
  j["runs"] = {{"initial", RunJson(r.initial)},
               {"optimal", RunJson(r.optimal)},
               {"verification", RunJson(r.verification)}};
  if (!r.rigid_optimal.name.empty()) {
    j["runs"]["rigid_optimal"] = RunJson(r.rigid_optimal);
    j["rigid_optimisation"] = OptimisationJson(r.rigid_optimisation);
  }
  j["timings"] = {{"optimise_seconds", r.optimise_seconds},
                  {"verify_seconds", r.verify_seconds},
                  {"wall_seconds", r.wall_seconds}};
  j["provenance"] = Provenance();
  return j;
}

std::vector<std::string> WriteStudyOutputs(const StudyResult& r,
                                           const crane::OnshoreCraneParams& params,
                                           const StudyProvenance& provenance,
                                           const std::filesystem::path& out) {
  std::vector<std::string> warnings;
  EnsureDirectory(out);
  WriteFileAtomically(out / "initial.csv", TrajectoryCsv(r.initial.rows));
  WriteFileAtomically(out / "optimal.csv", TrajectoryCsv(r.optimal.rows));
  if (!r.rigid_optimal.name.empty()) {
    WriteFileAtomically(out / "rigid_optimal.csv", TrajectoryCsv(r.rigid_optimal.rows));
  }
  WriteFileAtomically(out / "verification.csv", TrajectoryCsv(r.verification.rows));
  // drive.csv: the optimal nodes (node n1+1 at t_H repeats the steady value).
  Eigen::VectorXd nodes(r.node_times.size());
  {
    const int n1 = params.lift.n1;
    for (Eigen::Index i = 0, k = 0; i < nodes.size(); ++i) {
      nodes[i] = r.optimal.decision[k];
      if (i != n1) ++k;
    }
  }
  WriteFileAtomically(out / "drive.csv", DriveCsvText(r.node_times, nodes));

  // Figures as in the paper (Fig. 4/7 drive, Fig. 5/8 relative rope elongation).
  const bool torque = r.options.variant == crane::DriveVariant::kTorque;
  const double m_st = params.load.mass * params.gravity * params.winch.radius;
  auto drive_field = torque ? +[](const crane::CraneOutputs& o) { return o.torque; }
                            : +[](const crane::CraneOutputs& o) { return o.alpha_ddot; };
  struct Figure {
    std::string file, caption;
    PlotSpec spec;
  };
  std::vector<Figure> figures;
  {
    PlotSpec s;
    s.title = torque ? "Drum torque M(t) / M_{st}" : "Drum angular acceleration";
    s.x_label = "t [s]";
    s.y_label = torque ? "M / (m_N g r_b) [-]" : "alpha'' [rad/s^2]";
    for (const StudyRun* run : {&r.initial, &r.rigid_optimal, &r.optimal}) {
      if (run->name.empty()) continue;
      auto series = SeriesOf(*run, run->name + " (" + run->model + ")", drive_field, "lines lw 2");
      if (torque) {
        for (auto& y : series.y) y /= m_st;
      }
      s.series.push_back(series);
    }
    figures.push_back({"drive.png", "Drive function: initial and optimised", s});
  }
  {
    PlotSpec s;
    s.title = "Relative rope elongation {/Symbol D}l / {/Symbol D}l_{stat} (paper Fig. 5/8)";
    s.x_label = "t [s]";
    s.y_label = "{/Symbol D}l / {/Symbol D}l_{stat} [-]";
    auto ratio = +[](const crane::CraneOutputs& o) { return o.elongation_ratio; };
    s.series.push_back(SeriesOf(r.initial, "I initial (" + r.initial.model + ")", ratio, "lines lw 2"));
    if (!r.rigid_optimal.name.empty()) {
      s.series.push_back(SeriesOf(r.rigid_optimal, "II optimised, m = 0", ratio, "lines lw 2"));
    }
    s.series.push_back(SeriesOf(r.optimal, "III optimised, " + r.optimal.model, ratio, "lines lw 2"));
    s.series.push_back(
        SeriesOf(r.verification, "replay on " + r.verification.model, ratio, "lines lw 1 dt 2"));
    figures.push_back({"elongation.png",
                       "Relative rope elongation: I initial, II optimised on the rigid boom, III "
                       "optimised on the reduced model, and the replay of III on the full RFE model",
                       s});
  }
  {
    PlotSpec s;
    s.title = "Load height and deck height";
    s.x_label = "t [s]";
    s.y_label = "y [m]";
    auto y_n = +[](const crane::CraneOutputs& o) { return o.y_N; };
    auto y_d = +[](const crane::CraneOutputs& o) { return o.y_d; };
    s.series.push_back(SeriesOf(r.initial, "y_N initial", y_n, "lines lw 2"));
    s.series.push_back(SeriesOf(r.optimal, "y_N optimised (" + r.optimal.model + ")", y_n, "lines lw 2"));
    s.series.push_back(SeriesOf(r.verification, "y_N replay (" + r.verification.model + ")", y_n,
                                "lines lw 1 dt 2"));
    s.series.push_back(SeriesOf(r.optimal, "y_d deck", y_d, "lines lw 1 lc rgb 'gray'"));
    figures.push_back({"height.png", "Load height y_N with the deck height y_d", s});
  }
  {
    PlotSpec s;
    s.title = "Drum speed";
    s.x_label = "t [s]";
    s.y_label = "alpha' [rad/s]";
    auto speed = +[](const crane::CraneOutputs& o) { return o.alpha_dot; };
    s.series.push_back(SeriesOf(r.initial, "initial", speed, "lines lw 2"));
    s.series.push_back(SeriesOf(r.optimal, "optimised (" + r.optimal.model + ")", speed, "lines lw 2"));
    s.series.push_back(SeriesOf(r.verification, "replay (" + r.verification.model + ")", speed,
                                "lines lw 1 dt 2"));
    figures.push_back({"drum_speed.png", "Drum angular speed", s});
  }
  for (const auto& f : figures) {
    std::string error;
    if (!RenderPlot(f.spec, out / f.file, &error)) warnings.push_back(f.file + ": " + error);
  }

  const nlohmann::json summary = StudySummaryJson(r, provenance);

  // report.html
  Report report;
  report.title = "rfekit onshore-crane study";
  report.subtitle = "model: " + provenance.model + "; variant " + std::string(crane::ToString(r.options.variant)) +
                    "; optimised on " + r.optimal.model + " with " + r.options.method +
                    ", verified on " + r.verification.model;
  {
    ReportSection s;
    s.title = "Result";
    s.text =
        "The drive was optimised on the reduced model and replayed on the full RFE model (the "
        "two-model approach). Omega is the rope's dynamic overload factor, the maximum of "
        "dl / dl_stat over the lift (paper eq. 17).";
    ReportTable t;
    t.header = {"run", "model", "Omega", "feasible", "y_N(t_B) [m]", "rope speed at t_B [m/s]",
                "max rope force [kN]", "lift-off [s]"};
    for (const StudyRun* run : {&r.initial, &r.rigid_optimal, &r.optimal, &r.verification}) {
      if (run->name.empty()) continue;
      t.rows.push_back({run->name, run->model, Fixed(run->result.objective),
                        AllSatisfied(run->result) ? "yes" : "no", Fixed(run->result.final_height, 3),
                        Fixed(run->result.final_rope_speed, 3),
                        Fixed(run->result.max_rope_force / 1000.0, 1),
                        Fixed(run->result.lift_off_time, 3)});
    }
    s.tables.push_back(t);
    ReportTable v;
    v.caption = "Verification on the full model";
    v.header = {"quantity", "value"};
    v.rows = {{"Omega reduced / full", Fixed(r.optimal.result.objective) + " / " +
                                           Fixed(r.verification.result.objective)},
              {"relative difference", Fixed(100.0 * r.relative_difference, 3) + " %"},
              {"constraints satisfied on the full model",
               AllSatisfied(r.verification.result) ? "yes" : "no"},
              {"Omega optimal / initial",
               Fixed(r.optimal.result.objective / r.initial.result.objective)}};
    s.tables.push_back(v);
    ReportTable c;
    c.caption = "Constraints at the optimum (reduced model)";
    c.header = {"constraint", "value", "limit", "kind", "satisfied"};
    for (const auto& k : r.optimal.result.constraints) {
      c.rows.push_back({k.name, Fixed(k.value, 4), Fixed(k.limit, 4), k.upper ? "<=" : ">=",
                        k.satisfied ? "yes" : "no"});
    }
    s.tables.push_back(c);
    ReportTable d;
    d.caption = "Optimal nodal values (" + r.decision_unit + ")";
    d.header = {"node time [s]", "initial", "optimal"};
    for (Eigen::Index i = 0, k = 0; i < r.node_times.size(); ++i) {
      d.rows.push_back({Fixed(r.node_times[i], 3), Fixed(r.initial.decision[k]), Fixed(r.optimal.decision[k])});
      if (i != params.lift.n1) ++k;
    }
    s.tables.push_back(d);
    report.sections.push_back(s);
  }
  {
    ReportSection s;
    s.title = "Figures";
    for (const auto& f : figures) s.figures.push_back({f.caption, out / f.file});
    report.sections.push_back(s);
  }
  {
    ReportSection s;
    s.title = "Optimisation";
    ReportTable t;
    t.header = {"quantity", "reduced model", "rigid boom (m = 0)"};
    auto row = [&](const std::string& name, auto get) {
      t.rows.push_back({name, get(r.optimisation),
                        r.rigid_optimal.name.empty() ? "-" : get(r.rigid_optimisation)});
    };
    row("method", [](const optim::MultiStartSummary& m) { return m.best.method; });
    row("termination", [](const optim::MultiStartSummary& m) {
      return std::string(optim::TerminationTypeName(m.best.termination)) + ": " + m.best.message;
    });
    row("evaluations", [](const optim::MultiStartSummary& m) { return std::to_string(m.total_evaluations); });
    row("wall time [s]", [](const optim::MultiStartSummary& m) { return Fixed(m.wall_time, 2); });
    s.tables.push_back(t);
    report.sections.push_back(s);
  }
  {
    ReportSection s;
    s.title = "Provenance";
    ReportTable t;
    t.header = {"item", "value"};
    const auto p = summary["provenance"];
    t.rows = {{"rfekit version", p["rfekit_version"].get<std::string>()},
              {"model", provenance.model},
              {"options", provenance.options.dump()},
              {"machine", p["machine"].dump()},
              {"started (UTC)", p["started_utc"].get<std::string>()},
              {"wall time [s]", Fixed(r.wall_seconds, 2)},
              {"optimisation [s]", Fixed(r.optimise_seconds, 2)},
              {"verification [s]", Fixed(r.verify_seconds, 2)}};
    s.tables.push_back(t);
    s.preformatted = provenance.model_text;
    report.sections.push_back(s);
  }
  WriteFileAtomically(out / "report.html", RenderReportHtml(report));
  // summary.json last: its presence means the study's outputs are complete.
  WriteJsonAtomically(out / "summary.json", summary);
  return warnings;
}

}  // namespace rfekit::tools
