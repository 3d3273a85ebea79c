// rfekit reduction [MODEL] [options]: the model-reduction study (tools/reduction_study.h) —
// frequencies, time-domain errors against the full RFE model and cost for m = 0..K, and the
// recommended m. Writes reduction.json, reduction.csv, plots and report.html into --out.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tools/cli.h"
#include "tools/command_line.h"
#include "tools/drive_csv.h"
#include "tools/drive_input.h"
#include "tools/model_file.h"
#include "tools/onshore_problem.h"
#include "tools/output.h"
#include "tools/plot.h"
#include "tools/progress.h"
#include "tools/reduction_study.h"
#include "tools/report.h"

namespace rfekit::tools {


namespace {

using nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Number(v[i]));
  return a;
}

double MaxAbs(const Eigen::VectorXd& v) {
  return v.size() == 0 ? std::numeric_limits<double>::quiet_NaN() : v.cwiseAbs().maxCoeff();
}

json RunJson(const ModelRun& r) {
  return {{"ok", r.ok},
          {"integrator", r.integrator},
          {"dof", r.dof},
          {"objective", Number(r.objective)},
          {"max_rope_force", r.max_rope_force},
          {"lift_seconds", r.lift_seconds},
          {"steps", r.steps},
          {"rhs_evaluations", r.rhs_evaluations},
          {"rhs_ns", r.rhs_ns},
          {"rhs_per_second", r.rhs_per_second}};
}

json LinearisationJson(const CraneLinearisation& l, const Eigen::VectorXd& hz) {
  return {{"ok", l.ok},
          {"message", l.message},
          {"frequencies_hz", Vector(hz)},
          {"damping_ratios", Vector(l.damping_ratios.head(hz.size()))},
          {"newton_iterations", l.newton_iterations},
          {"residual", l.residual},
          {"rope_force", l.rope_force}};
}

json ErrorJson(const ResponseError& e) { return {{"max", Number(e.max)}, {"rms", Number(e.rms)}}; }

json ResultJson(const ReductionResult& r) {
  json j;
  j["elements"] = r.elements;
  j["variant"] = crane::ToString(r.variant);
  j["tolerances"] = {{"rope_force_fraction_of_range", r.options.force_tolerance},
                     {"rope_force", r.options.force_tolerance * r.rope_force_range},
                     {"load_height", r.options.height_tolerance}};
  j["full"] = RunJson(r.full);
  j["full"]["clamped_frequencies_hz"] = Vector(r.full_clamped_hz);
  j["full"]["free_foot_frequencies_hz"] = Vector(r.full_free_foot_hz);
  j["full"]["crane"] = LinearisationJson(r.full_crane, r.full_crane_hz);
  j["full"]["rope_force_range"] = r.rope_force_range;
  j["models"] = json::array();
  for (const auto& row : r.rows) {
    json m = RunJson(row.run);
    m["modes"] = row.modes;
    m["clamped_frequencies_hz"] = Vector(row.clamped_hz);
    m["free_foot_frequencies_hz"] = Vector(row.free_foot_hz);
    m["free_foot_relative_errors"] = Vector(row.free_foot_error);
    m["crane"] = LinearisationJson(row.crane, row.crane_hz);
    m["crane"]["relative_errors"] = Vector(row.crane_error);
    m["errors"] = {{"rope_force", ErrorJson(row.rope_force)},
                   {"load_height", ErrorJson(row.load_height)},
                   {"tip_deflection", ErrorJson(row.tip_deflection)},
                   {"objective_relative", Number(row.objective_error)}};
    m["within_tolerance"] = row.within_tolerance;
    j["models"].push_back(m);
  }
  j["recommended_modes"] = r.recommended_modes >= 0 ? json(r.recommended_modes) : json(nullptr);
  j["warnings"] = r.warnings;
  j["study_seconds"] = r.wall_seconds;
  return j;
}

std::string Csv(const ReductionResult& r) {
  std::ostringstream s;
  s << "modes,dof,ok,objective,objective_relative_error,rope_force_max_error,rope_force_rms_error,"
       "load_height_max_error,load_height_rms_error,tip_deflection_max_error,"
       "tip_deflection_rms_error,free_foot_max_relative_error,crane_max_relative_error,"
       "rhs_ns,rhs_per_second,lift_seconds,steps,rhs_evaluations,within_tolerance\n";
  auto f = [](double v) { return FormatDouble(v); };
  for (const auto& row : r.rows) {
    s << row.modes << ',' << row.run.dof << ',' << (row.run.ok ? 1 : 0) << ','
      << f(row.run.objective) << ',' << f(row.objective_error) << ',' << f(row.rope_force.max)
      << ',' << f(row.rope_force.rms) << ',' << f(row.load_height.max) << ','
      << f(row.load_height.rms) << ',' << f(row.tip_deflection.max) << ','
      << f(row.tip_deflection.rms) << ',' << f(MaxAbs(row.free_foot_error)) << ','
      << f(MaxAbs(row.crane_error)) << ',' << f(row.run.rhs_ns) << ',' << f(row.run.rhs_per_second)
      << ',' << f(row.run.lift_seconds) << ',' << row.run.steps << ',' << row.run.rhs_evaluations
      << ',' << (row.within_tolerance ? 1 : 0) << '\n';
  }
  return s.str();
}

std::string Fixed(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// Points (m, y) with y > 0 and finite (log axes).
PlotSeries Series(const std::string& title, const ReductionResult& r, double (*get)(const ReductionRow&),
                  double scale = 1.0, const char* style = "linespoints lw 2 pt 7") {
  PlotSeries s{title, {}, {}, style};
  for (const auto& row : r.rows) {
    const double y = get(row) * scale;
    if (std::isfinite(y) && y > 0.0) {
      s.x.push_back(row.modes);
      s.y.push_back(y);
    }
  }
  return s;
}

std::vector<std::string> WritePlots(const ReductionResult& r, const std::filesystem::path& out) {
  std::vector<std::string> warnings;
  std::string error;
  const double force_tol = r.options.force_tolerance * r.rope_force_range;
  const double height_tol = r.options.height_tolerance;
  PlotSpec errors;
  errors.title = "Time-response errors against the full model (max over the lift), / tolerance";
  errors.x_label = "retained modes m";
  errors.y_label = "max error / tolerance";
  errors.log_y = true;
  errors.series.push_back(Series("rope force", r, [](const ReductionRow& w) { return w.rope_force.max; },
                                 1.0 / force_tol));
  errors.series.push_back(Series("load height y_N", r,
                                 [](const ReductionRow& w) { return w.load_height.max; }, 1.0 / height_tol));
  errors.series.push_back(Series("tip deflection (/ height tolerance)", r,
                                 [](const ReductionRow& w) { return w.tip_deflection.max; },
                                 1.0 / height_tol));
  if (!r.rows.empty()) {
    errors.series.push_back({"tolerance", {0.0, static_cast<double>(r.rows.back().modes)}, {1.0, 1.0},
                             "lines dt 2 lw 1 lc rgb 'black'"});
  }
  if (!RenderPlot(errors, out / "errors.png", &error)) warnings.push_back("errors.png: " + error);

  PlotSpec freq;
  freq.title = "Frequency errors against the full model (max |relative error| of the lowest)";
  freq.x_label = "retained modes m";
  freq.y_label = "max |relative error|";
  freq.log_y = true;
  freq.series.push_back(Series("crane level (hanging load)", r,
                               [](const ReductionRow& w) { return MaxAbs(w.crane_error); }));
  freq.series.push_back(Series("free-foot coupled [phi, p]", r,
                               [](const ReductionRow& w) { return MaxAbs(w.free_foot_error); }));
  if (!RenderPlot(freq, out / "frequencies.png", &error)) warnings.push_back("frequencies.png: " + error);

  PlotSpec cost;
  cost.title = "Cost against the number of modes (full model as dashed lines)";
  cost.x_label = "retained modes m";
  cost.y_label = "time";
  cost.log_y = true;
  cost.series.push_back(Series("rhs evaluation [us]", r, [](const ReductionRow& w) { return w.run.rhs_ns; }, 1e-3));
  cost.series.push_back(Series("lift [ms]", r, [](const ReductionRow& w) { return w.run.lift_seconds; }, 1e3));
  if (!r.rows.empty()) {
    const double m_max = r.rows.back().modes;
    cost.series.push_back({"full model rhs [us]", {0.0, m_max}, {1e-3 * r.full.rhs_ns, 1e-3 * r.full.rhs_ns},
                           "lines dt 2 lw 2"});
    cost.series.push_back({"full model lift [ms]", {0.0, m_max},
                           {1e3 * r.full.lift_seconds, 1e3 * r.full.lift_seconds}, "lines dt 2 lw 2"});
  }
  if (!RenderPlot(cost, out / "cost.png", &error)) warnings.push_back("cost.png: " + error);
  return warnings;
}

Report MakeReport(const ReductionResult& r, const std::string& model, const std::string& drive,
                  const std::filesystem::path& out) {
  Report report;
  report.title = "rfekit reduction: how many modes the reduced onshore crane needs";
  report.subtitle = "model " + model + ", " + std::to_string(r.elements) + " elements, " +
                    crane::ToString(r.variant) + " variant, drive: " + drive;
  ReportSection summary;
  summary.title = "Recommendation";
  const double force_tol = r.options.force_tolerance * r.rope_force_range;
  summary.text =
      (r.recommended_modes >= 0
           ? "Recommended m = " + std::to_string(r.recommended_modes) +
                 ": the smallest m whose max rope-force error is within " +
                 Fixed(100.0 * r.options.force_tolerance, "%.3g") + " % of the full model's rope-force range (" +
                 Fixed(force_tol, "%.4g") + " N) and whose max load-height error is within " +
                 Fixed(1e3 * r.options.height_tolerance, "%.3g") + " mm."
           : std::string("No m up to ") + std::to_string(r.rows.empty() ? 0 : r.rows.back().modes) +
                 " meets the tolerances (rope force within " + Fixed(force_tol, "%.4g") +
                 " N, load height within " + Fixed(1e3 * r.options.height_tolerance, "%.3g") + " mm).") +
      "\n\nThe reference is the full RFE model (" + std::to_string(r.full.dof) + " dof, " + r.full.integrator +
      "): Omega = " + Fixed(r.full.objective, "%.5f") + ", lift " + Fixed(1e3 * r.full.lift_seconds, "%.1f") +
      " ms, " + Fixed(r.full.rhs_ns, "%.0f") + " ns per rhs evaluation.";
  ReportTable table{"Per m: errors against the full model and cost", {"m", "dof", "Omega", "rope force max / rms [N]",
                    "y_N max / rms [mm]", "tip max [mm]", "crane freq. max rel. err.", "free-foot max rel. err.",
                    "rhs [ns]", "lift [ms]", "steps", "ok"}, {}};
  for (const auto& w : r.rows) {
    table.rows.push_back({std::to_string(w.modes), std::to_string(w.run.dof), Fixed(w.run.objective, "%.5f"),
                          Fixed(w.rope_force.max, "%.1f") + " / " + Fixed(w.rope_force.rms, "%.1f"),
                          Fixed(1e3 * w.load_height.max, "%.3f") + " / " + Fixed(1e3 * w.load_height.rms, "%.3f"),
                          Fixed(1e3 * w.tip_deflection.max, "%.3f"), Fixed(MaxAbs(w.crane_error), "%.2e"),
                          Fixed(MaxAbs(w.free_foot_error), "%.2e"), Fixed(w.run.rhs_ns, "%.0f"),
                          Fixed(1e3 * w.run.lift_seconds, "%.2f"), std::to_string(w.run.steps),
                          w.within_tolerance ? "within tolerance" : "-"});
  }
  summary.tables.push_back(table);
  summary.figures.push_back({"Time-response errors (max over the lift) divided by their tolerance", out / "errors.png"});
  summary.figures.push_back({"Cost against m", out / "cost.png"});
  report.sections.push_back(summary);

  ReportSection freq;
  freq.title = "Frequencies";
  freq.text =
      "Clamped boom: the reduced model's m frequencies are exactly the full clamped model's first m "
      "(the basis is made of those modes), so they carry no information on the truncation.\n\n"
      "Free-foot coupled [phi, p] system (MODELS.md 3.2, boom pinned at the foot, no luffing rope, no "
      "gravity): a Rayleigh-Ritz projection of the full chain on nested subspaces, so its frequencies fall "
      "monotonically with m to the full model's.\n\n"
      "Crane level: the whole crane linearised about its static equilibrium with the load hanging " +
      Fixed(r.options.hanging.wound_in, "%.2g") +
      " m above the deck and the drum held, by a finite-difference Jacobian of the right-hand side. "
      "The full model also carries the geometric softening of the compressed boom that the modal model "
      "neglects (MODELS.md 3.4), so a residual difference remains with all modes.";
  auto join = [](const Eigen::VectorXd& v) {
    std::string s;
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Fixed(v[i], "%.5g");
    return s.empty() ? std::string("-") : s;
  };
  ReportTable ft{"Frequencies [Hz] (lowest first)", {"model", "clamped boom", "free-foot coupled", "crane level"}, {}};
  ft.rows.push_back({"full RFE", join(r.full_clamped_hz), join(r.full_free_foot_hz), join(r.full_crane_hz)});
  for (const auto& w : r.rows) {
    ft.rows.push_back({"m = " + std::to_string(w.modes), join(w.clamped_hz), join(w.free_foot_hz), join(w.crane_hz)});
  }
  freq.tables.push_back(ft);
  freq.figures.push_back({"Frequency errors against m", out / "frequencies.png"});
  report.sections.push_back(freq);
  if (!r.warnings.empty()) {
    ReportSection w;
    w.title = "Warnings";
    for (const auto& s : r.warnings) w.text += s + "\n\n";
    report.sections.push_back(w);
  }
  return report;
}

}  // namespace

int RunReductionCommand(const std::vector<std::string>& args) {
  po::options_description options;
  options.add_options()
      ("modes-max", po::value<int>()->default_value(6), "largest m studied (m = 0..K)")
      ("elements", po::value<int>(), "sdes of the RFE boom (overrides the model's)")
      ("drive", po::value<std::string>(),
       "drive CSV (t, value; torque in units of m_N g r_b, acceleration in rad/s^2); "
       "default: the model's initial drive")
      ("variant", po::value<std::string>()->default_value("torque"), "drive variant: torque or acceleration")
      ("force-tolerance", po::value<double>()->default_value(0.01),
       "rope-force tolerance, fraction of the full model's rope-force range")
      ("height-tolerance", po::value<double>()->default_value(1e-3), "load-height tolerance [m]")
      ("out", po::value<std::string>()->default_value("out/reduction"), "output folder")
      ("quiet", po::bool_switch(), "no progress on stderr, no summary on stdout");
  const auto parsed = ParseCommandLine("reduction", "[MODEL] [options]", options, args);
  if (parsed.help_printed) return kExitSuccess;
  const auto& vm = parsed.options;

  ReductionOptions study;
  study.modes_max = vm["modes-max"].as<int>();
  RequireRange("modes-max", study.modes_max, 0, 1000);
  if (vm.count("elements")) {
    study.elements = vm["elements"].as<int>();
    RequireRange("elements", study.elements, 1, 5000);
  }
  study.variant = ParseVariant(vm["variant"].as<std::string>());
  study.force_tolerance = vm["force-tolerance"].as<double>();
  RequireRange("force-tolerance", study.force_tolerance, 1e-9, 1.0);
  study.height_tolerance = vm["height-tolerance"].as<double>();
  RequireRange("height-tolerance", study.height_tolerance, 1e-12, 10.0);
  const bool quiet = vm["quiet"].as<bool>();

  const std::string model_name = parsed.model ? *parsed.model : std::string(kBuiltinSourceName);
  const crane::OnshoreCraneParams params =
      parsed.model ? LoadOnshoreModel(*parsed.model) : LoadBuiltinOnshoreModel();
  optim::DriveFunction function;
  std::string drive_source = "initial drive of the model";
  if (vm.count("drive")) {
    const DriveCsv csv = ReadDriveCsv(vm["drive"].as<std::string>());
    CheckCovers(csv, params.lift.t_A, params.lift.t_B);
    function = DriveFromCsv(csv, LiftLayout(params, study.variant));
    drive_source = vm["drive"].as<std::string>();
  } else {
    function = InitialDriveFunction(params, study.variant);
  }
  const FunctionDrive drive(&function, DriveUnitScale(params, study.variant));

  ProgressLine progress(quiet);
  study.progress = [&](const std::string& text) { progress.Update(text, true); };
  const auto start = std::chrono::steady_clock::now();
  ReductionResult result;
  try {
    result = RunReductionStudy(params, drive, study);
  } catch (const std::runtime_error& e) {
    progress.Finish();
    throw RunError(e.what());
  }
  progress.Finish();
  const std::filesystem::path out = vm["out"].as<std::string>();
  EnsureDirectory(out);
  std::vector<std::string> warnings = WritePlots(result, out);

  json j = ResultJson(result);
  j["rfekit_version"] = Provenance()["rfekit_version"];
  j["command"] = "reduction";
  j["model"] = model_name;
  j["drive"] = drive_source;
  j["options"] = {{"modes_max", study.modes_max},
                  {"elements", result.elements},
                  {"variant", crane::ToString(study.variant)},
                  {"force_tolerance", study.force_tolerance},
                  {"height_tolerance", study.height_tolerance},
                  {"compared_frequencies", study.compared_frequencies},
                  {"timing_repeats", study.timing_repeats},
                  {"hanging_wound_in", study.hanging.wound_in}};
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& w : warnings) j["warnings"].push_back(w);
  j["provenance"] = Provenance();
  WriteFileAtomically(out / "reduction.csv", Csv(result));
  WriteFileAtomically(out / "report.html", RenderReportHtml(MakeReport(result, model_name, drive_source, out)));
  WriteJsonAtomically(out / "reduction.json", j);
  if (!quiet) {
    for (const auto& w : j["warnings"]) std::fprintf(stderr, "warning: %s\n", w.get<std::string>().c_str());
    std::printf("%3s %4s %9s %12s %12s %12s %10s %10s\n", "m", "dof", "Omega", "rope max [N]",
                "y_N max [mm]", "crane f err", "rhs [ns]", "lift [ms]");
    for (const auto& w : result.rows) {
      std::printf("%3d %4d %9.5f %12.1f %12.3f %12.2e %10.0f %10.2f%s\n", w.modes, w.run.dof,
                  w.run.objective, w.rope_force.max, 1e3 * w.load_height.max, MaxAbs(w.crane_error),
                  w.run.rhs_ns, 1e3 * w.run.lift_seconds, w.within_tolerance ? "  ok" : "");
    }
    std::printf("%3s %4d %9.5f %12s %12s %12s %10.0f %10.2f  (%s)\n", "full", result.full.dof,
                result.full.objective, "-", "-", "-", result.full.rhs_ns, 1e3 * result.full.lift_seconds,
                result.full.integrator.c_str());
    if (result.recommended_modes >= 0) {
      std::printf("recommended m = %d\n", result.recommended_modes);
    } else {
      std::printf("no m up to %d meets the tolerances\n", result.rows.empty() ? 0 : result.rows.back().modes);
    }
    std::printf("wrote %s\n", (out / "reduction.json").string().c_str());
  }
  return kExitSuccess;
}

}  // namespace rfekit::tools
