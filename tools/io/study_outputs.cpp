#include "tools/io/study_outputs.h"

#include <cmath>
#include <sstream>

#include "tools/io/animation.h"
#include "tools/io/drive_csv.h"
#include "tools/io/input_error.h"
#include "tools/io/output.h"
#include "tools/io/plot.h"
#include "tools/io/report.h"

namespace rfekit::io {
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

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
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

// The drives' nodes: per channel its name, unit, node times and the nodal values of each run.
nlohmann::json DrivesJson(const optim::DriveParameterisation& p,
                          const std::vector<const study::StudyRun*>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (int k = 0; k < p.ChannelCount(); ++k) {
    const auto& c = p.channel(k);
    nlohmann::json j = {{"name", c.name},
                        {"unit", c.unit},
                        {"lower", c.lower},
                        {"upper", c.upper},
                        {"node_times", ToVector(c.layout->NodeTimes())}};
    for (const study::StudyRun* run : runs) {
      if (run->name.empty() || run->decision.size() != p.FullSize()) continue;
      j["nodes"][run->name] = ToVector(c.layout->DecisionToNodes(p.ChannelDecision(k, run->decision)));
    }
    list.push_back(j);
  }
  return list;
}

// A series of one channel of a run's trajectory, against time (x_channel < 0) or another channel.
PlotSeries SeriesOf(const study::StudyRun& run, int channel, const std::string& title,
                    const std::string& style, int x_channel = -1) {
  PlotSeries s;
  s.title = title;
  s.style = style;
  s.x = x_channel < 0 ? run.trajectory.times() : run.trajectory.Column(x_channel);
  s.y = run.trajectory.Column(channel);
  return s;
}

// A horizontal line at a constraint's limit over its window (clipped to the run).
PlotSeries LimitLine(const crane::ConstraintSpec& c, double t0, double t1) {
  PlotSeries s;
  s.title = c.name + (c.bound == crane::Bound::kUpper ? " <= " : " >= ") + FormatNumber(c.limit, 6) +
            " " + c.unit;
  s.style = "lines lw 1 dt 3 lc rgb 'red'";
  const double a = std::isfinite(c.functional.window.begin) ? std::max(t0, c.functional.window.begin) : t0;
  const double b = std::isfinite(c.functional.window.end) ? std::min(t1, c.functional.window.end) : t1;
  if (c.functional.statistic == crane::Statistic::kValueAt ||
      c.functional.statistic == crane::Statistic::kAbsValueAt) {
    const double at = c.functional.window.end;  // a short tick at the time it applies
    s.x = {at - 0.02 * (t1 - t0), at + 0.02 * (t1 - t0)};
  } else {
    s.x = {a, b};
  }
  s.y = {c.limit, c.limit};
  return s;
}

// The provenance as a readable table: one row per option and per machine property (a raw JSON
// dump ran wider than the page).
ReportTable ProvenanceTable(const RunProvenance& provenance, const nlohmann::json& prov,
                            const std::vector<std::vector<std::string>>& timings) {
  ReportTable t;
  t.header = {"item", "value"};
  t.rows.push_back({"rfekit version", prov["rfekit_version"].get<std::string>()});
  t.rows.push_back({"model", provenance.model});
  for (const auto& [key, value] : provenance.options.items()) {
    t.rows.push_back({"option " + key, value.is_string() ? value.get<std::string>() : value.dump()});
  }
  const auto& machine = prov["machine"];
  t.rows.push_back({"machine", machine.value("host", std::string("?")) + ", " +
                                   machine.value("cpu", std::string("?")) + ", " +
                                   std::to_string(machine.value("cores", 0)) + " cores"});
  t.rows.push_back({"started (UTC)", prov["started_utc"].get<std::string>()});
  for (const auto& row : timings) t.rows.push_back(row);
  return t;
}

// A figure of a run set: its file name, caption and plot.
struct Figure {
  std::string file, caption;
  PlotSpec spec;
};

// Draws the figures (gnuplot processes on the cores at once) and appends a warning for each one
// that was not drawn, in the figures' order.
void AppendFigureWarnings(const std::vector<Figure>& figures, const std::filesystem::path& out,
                          std::vector<std::string>* warnings) {
  std::vector<std::pair<const PlotSpec*, std::filesystem::path>> jobs;
  jobs.reserve(figures.size());
  for (const Figure& f : figures) jobs.emplace_back(&f.spec, out / f.file);
  const std::vector<std::string> errors = RenderPlots(jobs);
  for (size_t i = 0; i < figures.size(); ++i) {
    if (!errors[i].empty()) warnings->push_back(figures[i].file + ": " + errors[i]);
  }
}

std::string RunLabel(const study::StudyRun& run) {
  if (run.name == "initial") return "initial, " + run.model;
  if (run.name == "rigid_optimal") return std::string("optimised on the rigid boom");
  if (run.name == "optimal") return "optimised on " + run.model;
  if (run.name == "verification") return "replayed on " + run.model;
  return run.model;  // a single simulation (simulate, verify)
}

std::string RunStyle(const study::StudyRun& run) {
  // The replay often lies exactly on curve III: dashed with open circles so both stay visible.
  return run.name == "verification" ? std::string("linespoints lw 2 dt 2 pt 6 ps 0.8 pi -40")
                                    : std::string("lines lw 2");
}

// The figures of `runs` (those with a name and a trajectory): one per drive channel (the drives
// of `drive_runs`), the kind's own (crane.Figures(), else the objective's channel) with the
// constraints' limits; the extra channels of a figure are drawn from `main`.
std::vector<Figure> FiguresOf(const crane::CraneDefinition& crane, const crane::Criteria& criteria,
                              const optim::DriveParameterisation& p,
                              const std::vector<const study::StudyRun*>& runs,
                              const std::vector<const study::StudyRun*>& drive_runs,
                              const study::StudyRun& main, const std::string& drive_caption) {
  std::vector<Figure> figures;
  const double t0 = main.trajectory.empty() ? 0.0 : main.trajectory.time(0);
  const double t1 = main.trajectory.empty() ? criteria.t_end
                                            : main.trajectory.time(main.trajectory.rows() - 1);
  const crane::ChannelTable& outputs = crane.Outputs();
  for (int k = 0; k < p.ChannelCount(); ++k) {
    PlotSpec spec;
    spec.title = "Drive " + p.channel(k).name + " (" + p.channel(k).unit + ")";
    spec.x_label = "t [s]";
    spec.y_label = p.channel(k).name + " [" + p.channel(k).unit + "]";
    for (const study::StudyRun* run : drive_runs) {
      if (run->name.empty() || run->drives.size() != static_cast<size_t>(p.ChannelCount())) continue;
      PlotSeries series;
      series.title = RunLabel(*run);
      for (const double t : run->trajectory.times()) {
        series.x.push_back(t);
        series.y.push_back(run->drives[static_cast<size_t>(k)].Value(t));
      }
      spec.series.push_back(std::move(series));
    }
    const std::string file = p.ChannelCount() == 1 ? "drive.png" : "drive_" + p.channel(k).name + ".png";
    figures.push_back({file, "Drive function " + p.channel(k).name + drive_caption, spec});
  }
  std::vector<crane::FigureSpec> specs = crane.Figures();
  if (specs.empty() && criteria.objective.statistic != crane::Statistic::kCustom) {
    specs.push_back({"objective.png", criteria.objective_description, {criteria.objective.channel},
                     criteria.objective.channel});
  }
  for (const crane::FigureSpec& f : specs) {
    PlotSpec spec;
    spec.title = f.title;
    spec.x_label = f.x_channel.empty() ? "t [s]" : f.x_label;
    spec.y_label = f.y_label;
    const int abscissa = f.x_channel.empty() ? -1 : outputs.Index(f.x_channel);
    const int first = outputs.Index(f.channels.front());
    for (const study::StudyRun* run : runs) {
      if (run->name.empty() || run->trajectory.empty()) continue;
      spec.series.push_back(SeriesOf(*run, first, RunLabel(*run), RunStyle(*run), abscissa));
    }
    for (size_t c = 1; c < f.channels.size(); ++c) {
      if (main.trajectory.empty()) break;
      const int ch = outputs.Index(f.channels[c]);
      spec.series.push_back(
          SeriesOf(main, ch, f.channels[c] + " (" + outputs[ch].description + ")",
                   "lines lw 1 lc rgb 'gray'", abscissa));
    }
    for (const crane::ConstraintSpec& c : criteria.constraints) {
      if (abscissa >= 0) break;  // limit lines are drawn against time
      if (c.functional.statistic != crane::Statistic::kCustom &&
          c.functional.channel == f.channels.front() && c.functional.statistic != crane::Statistic::kAbsValueAt &&
          c.functional.statistic != crane::Statistic::kMaxAbs) {
        spec.series.push_back(LimitLine(c, t0, t1));
      }
    }
    figures.push_back({f.file, f.title, spec});
  }
  return figures;
}

// The constraints of a run with units and bounds.
ReportTable ConstraintTable(const std::string& caption,
                            const std::vector<crane::ConstraintValue>& constraints) {
  ReportTable c;
  c.caption = caption;
  c.header = {"constraint", "value", "limit", "unit", "kind", "satisfied"};
  for (const auto& k : constraints) {
    c.rows.push_back({k.name, Fixed(k.value, 4), Fixed(k.limit, 4), k.unit, k.upper ? "<=" : ">=",
                      k.satisfied ? "yes" : "NO"});
  }
  return c;
}

ReportSection FiguresSection(const std::vector<Figure>& figures, const std::filesystem::path& out) {
  ReportSection section;
  section.title = "Figures";
  for (const auto& f : figures) section.figures.push_back({f.caption, out / f.file});
  return section;
}

// The problem as the kind states it (empty table: the kind states none).
ReportSection ProblemSection(const crane::CraneDefinition& crane) {
  ReportSection section;
  section.title = "Problem";
  section.text = "The " + crane.Title() + ". The whole model file is at the end of this page.";
  ReportTable t;
  t.header = {"", "value", "model-file keys"};
  for (const auto& row : crane.ProblemStatement()) t.rows.push_back({row.quantity, row.value, row.key});
  if (!t.rows.empty()) section.tables.push_back(t);
  return section;
}

// The animation of the runs' motion (empty html when the kind draws nothing).
ReportSection MotionSection(const crane::CraneDefinition& crane, const std::vector<AnimatedRun>& runs) {
  ReportSection section;
  section.title = "Motion";
  const Animation a = AnimateRuns(crane, runs);
  if (a.html.empty()) return section;
  section.text = "The crane's motion, " + std::to_string(a.frames) +
                 " frames on one clock" + (runs.size() > 1 ? " for every run" : "") +
                 (a.magnify > 1.0 ? "; the boom's elastic deflection magnified " +
                                        FormatNumber(a.magnify) + " times"
                                  : std::string()) +
                 ". Play, pause or drag the slider.";
  section.html = a.html;
  return section;
}

// The report's warning box: one line per failed check.
std::vector<std::string> CheckWarnings(const std::vector<study::FailedCheck>& failed) {
  std::vector<std::string> lines;
  for (const auto& f : failed) {
    lines.push_back("Check " + f.check + " failed: " + f.message +
                    (f.cause.empty() ? "." : ". Likely cause: " + f.cause + "."));
  }
  return lines;
}

}  // namespace

std::string TrajectoryCsv(const crane::Trajectory& trajectory) {
  const std::vector<int> columns = trajectory.channels().TrajectoryIndices();
  std::string text = "t";
  for (const int c : columns) text += "," + trajectory.channels()[c].name;
  text += '\n';
  for (int r = 0; r < trajectory.rows(); ++r) {
    text += FormatDouble(trajectory.time(r));
    for (const int c : columns) {
      text += ',';
      text += FormatDouble(trajectory.value(r, c));
    }
    text += '\n';
  }
  return text;
}

nlohmann::json TrajectoryColumnsJson(const crane::ChannelTable& outputs) {
  nlohmann::json list = nlohmann::json::array();
  list.push_back({{"name", "t"}, {"unit", "s"}, {"description", "time"}});
  for (const int c : outputs.TrajectoryIndices()) {
    list.push_back({{"name", outputs[c].name},
                    {"unit", outputs[c].unit},
                    {"description", outputs[c].description}});
  }
  return list;
}

nlohmann::json ConstraintsJson(const std::vector<crane::ConstraintValue>& constraints) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : constraints) {
    list.push_back({{"name", c.name},
                    {"value", NumberOrNull(c.value)},
                    {"limit", c.limit},
                    {"kind", c.upper ? "upper" : "lower"},
                    {"satisfied", c.satisfied},
                    {"unit", c.unit}});
  }
  return list;
}

nlohmann::json MetricsJson(const std::vector<crane::MetricValue>& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& m : metrics) j[m.name] = NumberOrNull(m.value);
  return j;
}

nlohmann::json RunJson(const study::StudyRun& run) {
  const crane::SimulationResult& r = run.result;
  nlohmann::json j;
  j["model"] = run.model;
  j["ok"] = r.ok;
  j["objective"] = NumberOrNull(r.objective);
  j["objective_time"] = NumberOrNull(r.objective_time);
  j["feasible"] = r.feasible;
  j["constraints"] = ConstraintsJson(r.constraints);
  j["checks"] = ConstraintsJson(r.checks);
  for (const auto& m : r.metrics) j[m.name] = NumberOrNull(m.value);
  j["dof"] = r.dof;
  j["steps"] = r.steps;
  j["integrator"] = r.integrator;
  j["decision"] = ToVector(run.decision);
  if (!r.ok) j["failure"] = r.integration.message;
  return j;
}

std::string DriveCsvOf(const optim::DriveParameterisation& p, const Eigen::VectorXd& decision,
                       std::string_view kind, std::string_view variant) {
  std::vector<DriveCsvChannel> channels;
  for (int k = 0; k < p.ChannelCount(); ++k) {
    const auto& c = p.channel(k);
    DriveCsvChannel out;
    out.name = c.name;
    out.unit = c.unit;
    out.t = ToVector(c.layout->NodeTimes());
    out.value = ToVector(c.layout->DecisionToNodes(p.ChannelDecision(k, decision)));
    channels.push_back(std::move(out));
  }
  return DriveCsvText(kind, variant, channels);
}

nlohmann::json FailedChecksJson(const std::vector<study::FailedCheck>& failed,
                                double verify_tolerance) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : failed) {
    list.push_back({{"check", f.check}, {"message", f.message}, {"cause", f.cause}});
  }
  nlohmann::json j = {{"passed", failed.empty()}, {"failed", list}};
  if (std::isfinite(verify_tolerance)) j["verify_tolerance"] = verify_tolerance;
  return j;
}

nlohmann::json OptimisationOptionsJson(const study::StudyOptions& o) {
  return {{"variant", o.variant},
          {"boom", crane::ToString(o.boom)},
          {"modes", o.boom == crane::BoomForm::kModal ? o.modes : 0},
          {"method", o.method},
          {"starts", o.starts},
          {"seed", o.seed},
          {"max_evaluations", o.max_evaluations},
          {"initial_step", o.initial_step},
          {"penalty_weight", o.problem.penalty_weight},
          {"elements", o.full_elements}};
}

nlohmann::json StudyOptionsJson(const study::StudyOptions& o, const std::string& start_drive) {
  nlohmann::json j = OptimisationOptionsJson(o);
  j["threads"] = o.threads;
  j["drive"] = start_drive;
  j["optimise_rigid_too"] = o.optimise_rigid_too;
  return j;
}

nlohmann::json StudySummaryJson(const study::StudySummary& s, const RunProvenance& provenance) {
  const study::CaseResult& m = s.main;
  const auto all_satisfied = [](const crane::SimulationResult& r) { return r.ok && r.feasible; };
  nlohmann::json j;
  j["rfekit_version"] = Provenance()["rfekit_version"];
  j["model"] = provenance.model;
  j["options"] = provenance.options;
  j["kind"] = s.kind;
  j["variant"] = s.variant;
  j["boom"] = crane::ToString(s.options.boom);
  j["modes"] = s.options.boom == crane::BoomForm::kModal ? s.options.modes : 0;
  j["method"] = s.options.method;
  j["objective_name"] = m.criteria.objective_name;
  j["objective_description"] = m.criteria.objective_description;
  j["objective_initial"] = NumberOrNull(m.initial.result.objective);
  j["objective_optimal"] = NumberOrNull(m.optimal.result.objective);
  // On the rigid boom the curve-II optimisation is the main one: counted once.
  j["evaluations"] = m.optimisation.total_evaluations +
                     (s.options.boom == crane::BoomForm::kRigid ? 0 : s.rigid_optimisation.total_evaluations);
  j["wall_seconds"] = s.wall_seconds;
  j["decision"] = ToVector(m.optimal.decision);
  const optim::DriveParameterisation& p = m.parameterisation;
  if (p.ChannelCount() > 0) {
    j["decision_unit"] = p.channel(0).unit;
    j["decision_node_times"] = ToVector(p.channel(0).layout->NodeTimes());
  }
  j["drives"] = DrivesJson(p, {&m.initial, &m.optimal});
  j["constraints"] = ConstraintsJson(m.optimal.result.constraints);
  j["feasible"] = all_satisfied(m.optimal.result);
  j["verification"] = {{"elements", m.full_elements},
                       {"dof", m.full_dof},
                       {"objective", NumberOrNull(m.verification.result.objective)},
                       {"relative_difference", NumberOrNull(m.relative_difference)},
                       {"agreement", NumberOrNull(m.agreement)},
                       {"agreement_scale", NumberOrNull(m.agreement_scale)},
                       {"constraints_satisfied", all_satisfied(m.verification.result)},
                       {"constraints", ConstraintsJson(m.verification.result.constraints)},
                       {"integrator", m.verification.result.integrator},
                       {"steps", m.verification.result.steps},
                       {"wall_seconds", m.verify_seconds}};
  if (!m.verification_skipped.empty()) {
    j["verification"]["skipped"] = m.verification_skipped;
    j["verification"]["constraints_satisfied"] = nullptr;  // nothing was replayed
  }
  j["reduced_model"] = {{"name", m.optimal.model},
                        {"dof", m.reduced_dof},
                        {"frequencies_hz", m.reduced_frequencies_hz}};
  j["optimisation"] = OptimisationJson(m.optimisation);
  j["runs"] = {{"initial", RunJson(m.initial)},
               {"optimal", RunJson(m.optimal)},
               {"verification", RunJson(m.verification)}};
  if (!s.rigid_optimal.name.empty()) {
    j["runs"]["rigid_optimal"] = RunJson(s.rigid_optimal);
    j["rigid_optimisation"] = OptimisationJson(s.rigid_optimisation);
  }
  if (!m.optimal.trajectory.channels().empty()) {
    j["trajectory_columns"] = TrajectoryColumnsJson(m.optimal.trajectory.channels());
  }
  j["result_checks"] = FailedChecksJson(s.failed_checks, s.options.verify_tolerance);
  j["timings"] = {{"optimise_seconds", m.optimise_seconds},
                  {"verify_seconds", m.verify_seconds},
                  {"wall_seconds", s.wall_seconds}};
  j["provenance"] = Provenance();
  return j;
}

std::vector<std::string> WriteStudyOutputs(const study::StudySummary& s,
                                           const crane::CraneDefinition& crane,
                                           const RunProvenance& provenance,
                                           const std::filesystem::path& out) {
  const study::CaseResult& m = s.main;
  const crane::Criteria& criteria = m.criteria;
  std::vector<std::string> warnings;
  EnsureDirectory(out);
  WriteFileAtomically(out / "initial.csv", TrajectoryCsv(m.initial.trajectory));
  WriteFileAtomically(out / "optimal.csv", TrajectoryCsv(m.optimal.trajectory));
  if (!s.rigid_optimal.name.empty()) {
    WriteFileAtomically(out / "rigid_optimal.csv", TrajectoryCsv(s.rigid_optimal.trajectory));
  }
  const bool verified = m.verification_skipped.empty();
  if (verified) {
    WriteFileAtomically(out / "verification.csv", TrajectoryCsv(m.verification.trajectory));
  }
  WriteFileAtomically(out / "drive.csv",
                      DriveCsvOf(m.parameterisation, m.optimal.decision, s.kind, s.variant));

  // Figures: the drives, the objective's channel, and the kind's own (paper Fig. 4/7 and 5/8
  // for the onshore crane). The replay on the full model is drawn dashed over curve III.
  // A study on the rigid boom has its optimum as curve II too: drawn and listed once.
  const study::StudyRun none;
  const study::StudyRun* rigid =
      s.options.boom == crane::BoomForm::kRigid ? &none : &s.rigid_optimal;
  const std::vector<const study::StudyRun*> runs = {&m.initial, rigid, &m.optimal, &m.verification};
  const optim::DriveParameterisation& p = m.parameterisation;
  const std::vector<Figure> figures =
      FiguresOf(crane, criteria, p, runs, {&m.initial, rigid, &m.optimal}, m.optimal,
                /*drive_caption=*/": initial and optimised");
  AppendFigureWarnings(figures, out, &warnings);

  const nlohmann::json summary = StudySummaryJson(s, provenance);

  // report.html
  Report report;
  report.title = "rfekit study: " + crane.Title();
  report.subtitle = "model: " + provenance.model + "; " + s.kind + " crane, " + s.variant +
                    " variant; optimised on " + m.optimal.model + " with " + s.options.method +
                    (verified ? ", verified on " + m.verification.model
                              : "; not replayed on a full model (" + m.verification_skipped + ")");
  report.warnings = CheckWarnings(s.failed_checks);
  report.sections.push_back(ProblemSection(crane));
  {
    ReportSection section;
    section.title = "Result";
    section.text = std::string(!s.failed_checks.empty()
                                   ? "The best drive the optimiser found FAILS the checks listed "
                                     "at the top of this page: do not use it as an optimum. "
                               : verified ? "The drive was optimised on the reduced model and "
                                            "replayed on the full RFE model (the two-model "
                                            "approach); every check passed. "
                                          : "The drive was optimised on " + m.optimal.model +
                                                " and NOT replayed on a full RFE model: " +
                                                m.verification_skipped + ". ") +
                   criteria.objective_name + ": " + criteria.objective_description + ".";
    ReportTable t;
    t.header = {"run", "model", criteria.objective_name, "feasible"};
    for (const auto& metric : criteria.metrics) t.header.push_back(metric.name + " [" + metric.unit + "]");
    for (const study::StudyRun* run : runs) {
      if (run->name.empty()) continue;
      std::vector<std::string> row = {run->name, run->model, Fixed(run->result.objective),
                                      run->result.ok && run->result.feasible ? "yes" : "no"};
      for (const auto& metric : criteria.metrics) {
        row.push_back(Fixed(run->result.MetricOr(metric.name), 4));
      }
      t.rows.push_back(row);
    }
    section.tables.push_back(t);
    ReportTable v;
    v.caption = "Verification on the full model";
    v.header = {"quantity", "value"};
    v.rows = {{criteria.objective_name + " reduced / full",
               Fixed(m.optimal.result.objective) + " / " + Fixed(m.verification.result.objective)},
              {"relative difference", Fixed(100.0 * m.relative_difference, 3) + " %"},
              {"difference / agreement scale (the check, docs/optimisation.md)",
               Fixed(100.0 * m.agreement, 3) + " % of " + FormatNumber(m.agreement_scale, 7)},
              {"constraints satisfied on the full model",
               m.verification.result.ok && m.verification.result.feasible ? "yes" : "no"},
              {criteria.objective_name + " optimal / initial",
               Fixed(m.optimal.result.objective / m.initial.result.objective)}};
    if (!verified) {
      v.rows = {{"replay on the full model", "none: " + m.verification_skipped},
                {criteria.objective_name + " optimal / initial",
                 Fixed(m.optimal.result.objective / m.initial.result.objective)}};
    }
    section.tables.push_back(v);
    section.tables.push_back(
        ConstraintTable("Constraints at the optimum (reduced model)", m.optimal.result.constraints));
    if (verified) {
      section.tables.push_back(ConstraintTable("Constraints replayed on the full model",
                                               m.verification.result.constraints));
    }
    for (int k = 0; k < p.ChannelCount(); ++k) {
      ReportTable d;
      d.caption = "Nodal values of " + p.channel(k).name + " (" + p.channel(k).unit + ")";
      d.header = {"node time [s]", "initial", "optimal"};
      const Eigen::VectorXd times = p.channel(k).layout->NodeTimes();
      const auto nodes = [&](const study::StudyRun& run) {
        return run.decision.size() == p.FullSize()
                   ? p.channel(k).layout->DecisionToNodes(p.ChannelDecision(k, run.decision))
                   : Eigen::VectorXd::Constant(times.size(), std::nan(""));
      };
      const Eigen::VectorXd a = nodes(m.initial), b = nodes(m.optimal);
      for (Eigen::Index i = 0; i < times.size(); ++i) {
        d.rows.push_back({Fixed(times[i], 3), Fixed(a[i]), Fixed(b[i])});
      }
      section.tables.push_back(d);
    }
    report.sections.push_back(section);
  }
  report.sections.push_back(FiguresSection(figures, out));
  if (ReportSection motion = MotionSection(crane, {{"initial drive (" + m.initial.model + ")",
                                                    &m.initial.trajectory},
                                                   {"optimal drive (" + m.optimal.model + ")",
                                                    &m.optimal.trajectory}});
      !motion.html.empty()) {
    report.sections.push_back(std::move(motion));
  }
  {
    ReportSection section;
    section.title = "Optimisation";
    ReportTable t;
    t.header = {"quantity", "reduced model", "rigid boom (m = 0)"};
    auto row = [&](const std::string& name, auto get) {
      t.rows.push_back({name, get(m.optimisation),
                        s.rigid_optimal.name.empty() ? "-" : get(s.rigid_optimisation)});
    };
    row("method", [](const optim::MultiStartSummary& o) { return o.best.method; });
    row("termination", [](const optim::MultiStartSummary& o) {
      return std::string(optim::TerminationTypeName(o.best.termination)) + ": " + o.best.message;
    });
    row("evaluations", [](const optim::MultiStartSummary& o) { return std::to_string(o.total_evaluations); });
    row("wall time [s]", [](const optim::MultiStartSummary& o) { return Fixed(o.wall_time, 2); });
    section.tables.push_back(t);
    report.sections.push_back(section);
  }
  {
    ReportSection section;
    section.title = "Provenance";
    section.tables.push_back(ProvenanceTable(provenance, summary["provenance"],
                                             {{"wall time [s]", Fixed(s.wall_seconds, 2)},
                                              {"optimisation [s]", Fixed(m.optimise_seconds, 2)},
                                              {"verification [s]", Fixed(m.verify_seconds, 2)}}));
    section.preformatted = provenance.model_text;
    report.sections.push_back(section);
  }
  WriteFileAtomically(out / "report.html", RenderReportHtml(report));
  // summary.json last: its presence means the study's outputs are complete.
  WriteJsonAtomically(out / "summary.json", summary);
  return warnings;
}

nlohmann::json SimulationSummaryJson(const study::StudyRun& run, const crane::CraneModel& model,
                                     const std::string& command, const std::string& drive_source,
                                     const RunProvenance& provenance, double wall_seconds) {
  const crane::SimulationResult& r = run.result;
  nlohmann::json summary;
  summary["rfekit_version"] = Provenance()["rfekit_version"];
  summary["command"] = command;
  summary["model"] = provenance.model;
  summary["kind"] = std::string(model.Kind());
  summary["variant"] = model.Variant();
  summary["drive"] = drive_source;
  summary["options"] = provenance.options;
  summary["model_name"] = model.Name();
  summary["ok"] = r.ok;
  summary["objective"] = NumberOrNull(r.objective);
  summary["objective_time"] = NumberOrNull(r.objective_time);
  summary["constraints"] = ConstraintsJson(r.constraints);
  summary["feasible"] = r.feasible;
  summary["checks"] = ConstraintsJson(r.checks);
  for (const auto& m : r.metrics) summary[m.name] = NumberOrNull(m.value);
  summary["dof"] = r.dof;
  summary["steps"] = r.steps;
  summary["rhs_evaluations"] = r.rhs_evaluations;
  summary["integrator"] = r.integrator;
  summary["wall_seconds"] = wall_seconds;
  summary["warnings"] = r.warnings;
  summary["trajectory_columns"] = TrajectoryColumnsJson(model.Outputs());
  summary["provenance"] = Provenance();
  return summary;
}

std::vector<std::string> WriteSimulationOutputs(const study::StudyRun& run,
                                                const crane::CraneDefinition& crane,
                                                const crane::DriveProblem& problem,
                                                const nlohmann::json& summary,
                                                const RunProvenance& provenance,
                                                const std::vector<study::FailedCheck>& failed,
                                                const std::filesystem::path& out) {
  std::vector<std::string> warnings;
  EnsureDirectory(out);
  WriteFileAtomically(out / "trajectory.csv", TrajectoryCsv(run.trajectory));
  const std::vector<Figure> figures =
      FiguresOf(crane, problem.criteria, problem.parameterisation, {&run}, {&run}, run, "");
  AppendFigureWarnings(figures, out, &warnings);
  const crane::Criteria& criteria = problem.criteria;
  const std::string command = summary.value("command", std::string("simulate"));
  Report report;
  report.title = "rfekit " + command + ": " + crane.Title();
  report.subtitle = "model: " + provenance.model + "; " + std::string(crane.Kind()) + " crane, " +
                    summary.value("variant", std::string()) + " variant, on " + run.model +
                    "; drive: " + summary.value("drive", std::string());
  report.warnings = CheckWarnings(failed);
  report.sections.push_back(ProblemSection(crane));
  {
    ReportSection section;
    section.title = "Result";
    section.text = criteria.objective_name + ": " + criteria.objective_description + ".";
    ReportTable t;
    t.header = {"quantity", "value"};
    t.rows.push_back({criteria.objective_name, Fixed(run.result.objective)});
    for (const auto& metric : run.result.metrics) {
      t.rows.push_back({metric.name + (metric.unit.empty() ? "" : " [" + metric.unit + "]"),
                        Fixed(metric.value, 4)});
    }
    t.rows.push_back({"model", run.model + " (" + std::to_string(run.result.dof) + " dof, " +
                                   run.result.integrator + ", " +
                                   std::to_string(run.result.steps) + " steps)"});
    section.tables.push_back(t);
    section.tables.push_back(ConstraintTable("Constraints", run.result.constraints));
    report.sections.push_back(section);
  }
  report.sections.push_back(FiguresSection(figures, out));
  if (ReportSection motion = MotionSection(crane, {{run.model, &run.trajectory}});
      !motion.html.empty()) {
    report.sections.push_back(std::move(motion));
  }
  {
    ReportSection section;
    section.title = "Provenance";
    section.tables.push_back(ProvenanceTable(
        provenance, summary["provenance"],
        {{"wall time [s]", Fixed(summary.value("wall_seconds", 0.0), 3)}}));
    section.preformatted = provenance.model_text;
    report.sections.push_back(section);
  }
  WriteFileAtomically(out / "report.html", RenderReportHtml(report));
  // summary.json last: its presence means the outputs are complete.
  WriteJsonAtomically(out / "summary.json", summary);
  return warnings;
}

}  // namespace rfekit::io
