#include "tools/io/reduction_outputs.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tools/io/input_error.h"
#include "tools/io/output.h"
#include "tools/io/plot.h"
#include "tools/io/report.h"

namespace rfekit::io {
namespace {

// Why no m met the tolerances, and what to try: the row that came closest (the largest ratio of
// error to tolerance over the compared outputs, smallest over the rows), its worst output, and
// the rows that failed to run.
std::string NoRecommendationAdvice(const study::ReductionResult& r) {
  int best = -1;
  double best_ratio = std::numeric_limits<double>::infinity();
  std::string best_channel;
  double best_error = 0.0, best_tolerance = 0.0;
  std::vector<int> failed;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const auto& row = r.rows[k];
    if (!row.run.ok) {
      failed.push_back(row.modes);
      continue;
    }
    double worst = 0.0;
    std::string channel;
    double error = 0.0, tolerance = 0.0;
    for (std::size_t i = 0; i < row.errors.size() && i < r.compared.size(); ++i) {
      const auto& c = r.compared[i];
      double tol = std::numeric_limits<double>::infinity();
      if (!std::isnan(c.tolerance)) tol = std::min(tol, c.tolerance);
      if (!std::isnan(c.range_fraction)) tol = std::min(tol, c.range_fraction * r.ranges[i]);
      if (!std::isfinite(tol) || !(tol > 0.0)) continue;
      const double ratio = row.errors[i].max / tol;
      if (ratio > worst) {
        worst = ratio;
        channel = c.channel;
        error = row.errors[i].max;
        tolerance = tol;
      }
    }
    if (!channel.empty() && worst < best_ratio) {
      best_ratio = worst;
      best = row.modes;
      best_channel = channel;
      best_error = error;
      best_tolerance = tolerance;
    }
  }
  std::string advice;
  if (best >= 0) {
    advice = "The closest is m = " + std::to_string(best) + ": " + best_channel + " is off by " +
             FormatNumber(best_error, 3) + " against a tolerance of " +
             FormatNumber(best_tolerance, 3) + " (" + FormatNumber(best_ratio, 3) +
             " times it).";
  }
  if (!failed.empty()) {
    std::string list;
    for (const int m : failed) list += (list.empty() ? "" : ", ") + std::to_string(m);
    advice += std::string(advice.empty() ? "" : " ") + "m = " + list +
              " did not run to the end (see the warnings: often RK4 above its stability "
              "limit for the higher modes).";
  }
  advice += std::string(advice.empty() ? "" : " ") +
            "Try a larger --modes-max, more --elements for the full model, or looser "
            "--tolerance CHANNEL=VALUE if that accuracy is enough for the study.";
  return advice;
}

using nlohmann::json;
using study::ReductionResult;
using study::ReductionRow;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Number(v[i]));
  return a;
}

double MaxAbs(const Eigen::VectorXd& v) {
  return v.size() == 0 ? std::numeric_limits<double>::quiet_NaN() : v.cwiseAbs().maxCoeff();
}

std::string Fixed(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

json RunJson(const study::ModelRun& r) {
  return {{"ok", r.ok},
          {"integrator", r.integrator},
          {"dof", r.dof},
          {"objective", Number(r.objective)},
          {"lift_seconds", r.run_seconds},
          {"steps", r.steps},
          {"rhs_evaluations", r.rhs_evaluations},
          {"rhs_ns", r.rhs_ns},
          {"rhs_per_second", r.rhs_per_second}};
}

json LinearisationJson(const study::Linearisation& l, const Eigen::VectorXd& hz) {
  return {{"ok", l.ok},
          {"message", l.message},
          {"frequencies_hz", Vector(hz)},
          {"damping_ratios", Vector(l.damping_ratios.head(std::min<Eigen::Index>(hz.size(), l.damping_ratios.size())))},
          {"newton_iterations", l.newton_iterations},
          {"residual", l.residual}};
}

// The tolerance of compared output i (absolute, in its unit; NaN when it has none).
double Tolerance(const ReductionResult& r, size_t i) {
  const crane::ComparedOutput& c = r.compared[i];
  if (!std::isnan(c.tolerance)) return c.tolerance;
  if (!std::isnan(c.range_fraction)) return c.range_fraction * r.ranges[i];
  return std::numeric_limits<double>::quiet_NaN();
}

// Points (m, y) with y > 0 and finite (log axes).
template <class Get>
PlotSeries Series(const std::string& title, const ReductionResult& r, Get get, double scale = 1.0,
                  const char* style = "linespoints lw 2 pt 7") {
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
  PlotSpec errors;
  errors.title = "Time-response errors against the full model (max over the run), / tolerance";
  errors.x_label = "retained modes m";
  errors.y_label = "max error / tolerance";
  errors.log_y = true;
  // Outputs without a tolerance of their own are scaled by the first absolute tolerance.
  double reference = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < r.compared.size() && std::isnan(reference); ++i) reference = Tolerance(r, i);
  for (size_t i = 0; i < r.compared.size(); ++i) {
    const double tol = std::isnan(Tolerance(r, i)) ? reference : Tolerance(r, i);
    if (!(tol > 0.0)) continue;
    errors.series.push_back(Series(r.compared[i].channel, r,
                                   [i](const ReductionRow& w) { return w.errors.size() > i ? w.errors[i].max : std::nan(""); },
                                   1.0 / tol));
  }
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
  freq.series.push_back(Series("crane level", r, [](const ReductionRow& w) { return MaxAbs(w.crane_error); }));
  freq.series.push_back(Series("free-foot coupled [theta, p]", r,
                               [](const ReductionRow& w) { return MaxAbs(w.free_foot_error); }));
  if (!RenderPlot(freq, out / "frequencies.png", &error)) warnings.push_back("frequencies.png: " + error);

  PlotSpec cost;
  cost.title = "Cost against the number of modes (full model as dashed lines)";
  cost.x_label = "retained modes m";
  cost.y_label = "CPU time";
  cost.log_y = true;
  cost.series.push_back(Series("rhs evaluation [us]", r, [](const ReductionRow& w) { return w.run.rhs_ns; }, 1e-3));
  cost.series.push_back(Series("run [ms]", r, [](const ReductionRow& w) { return w.run.run_seconds; }, 1e3));
  if (!r.rows.empty()) {
    const double m_max = r.rows.back().modes;
    cost.series.push_back({"full model rhs [us]", {0.0, m_max}, {1e-3 * r.full.rhs_ns, 1e-3 * r.full.rhs_ns},
                           "lines dt 2 lw 2"});
    cost.series.push_back({"full model run [ms]", {0.0, m_max},
                           {1e3 * r.full.run_seconds, 1e3 * r.full.run_seconds}, "lines dt 2 lw 2"});
  }
  if (!RenderPlot(cost, out / "cost.png", &error)) warnings.push_back("cost.png: " + error);
  return warnings;
}

std::string ToleranceText(const ReductionResult& r) {
  std::string text;
  for (size_t i = 0; i < r.compared.size(); ++i) {
    const crane::ComparedOutput& c = r.compared[i];
    std::string t;
    if (!std::isnan(c.tolerance)) {
      t = c.channel + " within " + Fixed(c.tolerance, "%.4g") + " " + r.compared_units[i];
    } else if (!std::isnan(c.range_fraction)) {
      t = c.channel + " within " + Fixed(100.0 * c.range_fraction, "%.3g") +
          " % of the full model's range (" + Fixed(Tolerance(r, i), "%.4g") + " " +
          r.compared_units[i] + ")";
    }
    if (t.empty()) continue;
    text += (text.empty() ? "" : ", ") + t;
  }
  return text;
}

Report MakeReport(const ReductionResult& r, const std::string& model, const std::string& drive,
                  const std::filesystem::path& out) {
  Report report;
  report.title = "rfekit reduction: how many modes the reduced " + r.kind + " crane needs";
  report.subtitle = "model " + model + ", " + std::to_string(r.elements) + " elements, " + r.variant +
                    " variant, drive: " + drive;
  ReportSection summary;
  summary.title = "Recommendation";
  summary.text =
      (r.recommended_modes >= 0
           ? "Recommended m = " + std::to_string(r.recommended_modes) +
                 ": the smallest m with every compared output within its tolerance: " +
                 ToleranceText(r) + "."
           : std::string("No m up to ") + std::to_string(r.rows.empty() ? 0 : r.rows.back().modes) +
                 " meets the tolerances (" + ToleranceText(r) + "). " + NoRecommendationAdvice(r)) +
      "\n\nThe reference is the full RFE model (" + std::to_string(r.full.dof) + " dof, " +
      r.full.integrator + "): objective " + Fixed(r.full.objective, "%.5f") + ", run " +
      Fixed(1e3 * r.full.run_seconds, "%.1f") + " ms, " + Fixed(r.full.rhs_ns, "%.0f") +
      " ns per rhs evaluation.";
  ReportTable table{"Per m: errors against the full model (max / rms) and cost", {"m", "dof", "objective"}, {}};
  for (size_t i = 0; i < r.compared.size(); ++i) {
    table.header.push_back(r.compared[i].channel + " [" + r.compared_units[i] + "]");
  }
  for (const char* h : {"crane freq. max rel. err.", "free-foot max rel. err.", "rhs [ns]", "run [ms]", "steps", "ok"}) {
    table.header.push_back(h);
  }
  for (const auto& w : r.rows) {
    std::vector<std::string> row = {std::to_string(w.modes), std::to_string(w.run.dof),
                                    Fixed(w.run.objective, "%.5f")};
    for (size_t i = 0; i < r.compared.size(); ++i) {
      row.push_back(i < w.errors.size() ? Fixed(w.errors[i].max, "%.4g") + " / " + Fixed(w.errors[i].rms, "%.4g")
                                        : "-");
    }
    row.push_back(Fixed(MaxAbs(w.crane_error), "%.2e"));
    row.push_back(Fixed(MaxAbs(w.free_foot_error), "%.2e"));
    row.push_back(Fixed(w.run.rhs_ns, "%.0f"));
    row.push_back(Fixed(1e3 * w.run.run_seconds, "%.2f"));
    row.push_back(std::to_string(w.run.steps));
    row.push_back(w.within_tolerance ? "within tolerance" : "-");
    table.rows.push_back(row);
  }
  summary.tables.push_back(table);
  summary.figures.push_back({"Time-response errors (max over the run) divided by their tolerance", out / "errors.png"});
  summary.figures.push_back({"Cost against m", out / "cost.png"});
  report.sections.push_back(summary);

  ReportSection freq;
  freq.title = "Frequencies";
  freq.text =
      "Clamped boom: the reduced model's m frequencies are exactly the full clamped model's first m "
      "(the basis is made of those modes), so they carry no information on the truncation.\n\n"
      "Free-foot coupled [theta, p] system (boom pinned at the foot, no rope, no gravity): a "
      "Rayleigh-Ritz projection of the full chain on nested subspaces, so its frequencies fall "
      "monotonically with m to the full model's.\n\n"
      "Crane level: the whole crane linearised about a static operating point (" +
      r.operating_point +
      ") by a finite-difference Jacobian of the right-hand side. The full model also carries the "
      "geometric softening of a compressed boom that the modal model neglects, so a residual "
      "difference remains with all modes.";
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

json ReductionJson(const ReductionResult& r) {
  json j;
  j["kind"] = r.kind;
  j["elements"] = r.elements;
  j["variant"] = r.variant;
  j["compared"] = json::array();
  for (size_t i = 0; i < r.compared.size(); ++i) {
    j["compared"].push_back({{"channel", r.compared[i].channel},
                             {"unit", r.compared_units[i]},
                             {"tolerance", Number(Tolerance(r, i))},
                             {"range_fraction", Number(r.compared[i].range_fraction)},
                             {"full_range", r.ranges[i]}});
  }
  j["operating_point"] = r.operating_point;
  j["full"] = RunJson(r.full);
  j["full"]["clamped_frequencies_hz"] = Vector(r.full_clamped_hz);
  j["full"]["free_foot_frequencies_hz"] = Vector(r.full_free_foot_hz);
  j["full"]["crane"] = LinearisationJson(r.full_crane, r.full_crane_hz);
  j["models"] = json::array();
  for (const auto& row : r.rows) {
    json m = RunJson(row.run);
    m["modes"] = row.modes;
    m["clamped_frequencies_hz"] = Vector(row.clamped_hz);
    m["free_foot_frequencies_hz"] = Vector(row.free_foot_hz);
    m["free_foot_relative_errors"] = Vector(row.free_foot_error);
    m["crane"] = LinearisationJson(row.crane, row.crane_hz);
    m["crane"]["relative_errors"] = Vector(row.crane_error);
    json errors = json::object();
    for (size_t i = 0; i < r.compared.size() && i < row.errors.size(); ++i) {
      errors[r.compared[i].channel] = {{"max", Number(row.errors[i].max)}, {"rms", Number(row.errors[i].rms)}};
    }
    errors["objective_relative"] = Number(row.objective_error);
    m["errors"] = errors;
    m["within_tolerance"] = row.within_tolerance;
    j["models"].push_back(m);
  }
  j["recommended_modes"] = r.recommended_modes >= 0 ? json(r.recommended_modes) : json(nullptr);
  j["warnings"] = r.warnings;
  j["study_seconds"] = r.wall_seconds;
  return j;
}

std::string ReductionCsv(const ReductionResult& r) {
  std::ostringstream s;
  s << "modes,dof,ok,objective,objective_relative_error";
  for (const auto& c : r.compared) s << ',' << c.channel << "_max_error," << c.channel << "_rms_error";
  s << ",free_foot_max_relative_error,crane_max_relative_error,rhs_ns,rhs_per_second,lift_seconds,"
       "steps,rhs_evaluations,within_tolerance\n";
  auto f = [](double v) { return FormatDouble(v); };
  for (const auto& row : r.rows) {
    s << row.modes << ',' << row.run.dof << ',' << (row.run.ok ? 1 : 0) << ',' << f(row.run.objective)
      << ',' << f(row.objective_error);
    for (size_t i = 0; i < r.compared.size(); ++i) {
      const double mx = i < row.errors.size() ? row.errors[i].max : std::nan("");
      const double rms = i < row.errors.size() ? row.errors[i].rms : std::nan("");
      s << ',' << f(mx) << ',' << f(rms);
    }
    s << ',' << f(MaxAbs(row.free_foot_error)) << ',' << f(MaxAbs(row.crane_error)) << ','
      << f(row.run.rhs_ns) << ',' << f(row.run.rhs_per_second) << ',' << f(row.run.run_seconds) << ','
      << row.run.steps << ',' << row.run.rhs_evaluations << ',' << (row.within_tolerance ? 1 : 0) << '\n';
  }
  return s.str();
}

std::string ReductionTable(const ReductionResult& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%4s %4s %10s", "m", "dof", "objective");
  out += line;
  for (const auto& c : r.compared) {
    std::snprintf(line, sizeof line, " %16s", (c.channel + " max").c_str());
    out += line;
  }
  std::snprintf(line, sizeof line, " %12s %10s %10s\n", "crane f err", "rhs [ns]", "run [ms]");
  out += line;
  for (const auto& w : r.rows) {
    std::snprintf(line, sizeof line, "%4d %4d %10.5f", w.modes, w.run.dof, w.run.objective);
    out += line;
    for (size_t i = 0; i < r.compared.size(); ++i) {
      std::snprintf(line, sizeof line, " %16.5g", i < w.errors.size() ? w.errors[i].max : std::nan(""));
      out += line;
    }
    std::snprintf(line, sizeof line, " %12.2e %10.0f %10.2f%s\n", MaxAbs(w.crane_error), w.run.rhs_ns,
                  1e3 * w.run.run_seconds, w.within_tolerance ? "  ok" : "");
    out += line;
  }
  std::snprintf(line, sizeof line, "%4s %4d %10.5f  (%s, rhs %.0f ns, run %.2f ms)\n", "full",
                r.full.dof, r.full.objective, r.full.integrator.c_str(), r.full.rhs_ns,
                1e3 * r.full.run_seconds);
  out += line;
  if (r.recommended_modes >= 0) {
    out += "recommended m = " + std::to_string(r.recommended_modes) + "\n";
  } else {
    out += "no m up to " + std::to_string(r.rows.empty() ? 0 : r.rows.back().modes) +
           " meets the tolerances. " + NoRecommendationAdvice(r) + "\n";
  }
  return out;
}

std::vector<std::string> WriteReductionOutputs(const ReductionResult& r, const std::string& model,
                                               const std::string& drive, json summary,
                                               const std::filesystem::path& out) {
  EnsureDirectory(out);
  std::vector<std::string> warnings = WritePlots(r, out);
  json j = ReductionJson(r);
  for (auto& [key, value] : summary.items()) j[key] = value;
  for (const auto& w : warnings) j["warnings"].push_back(w);
  WriteFileAtomically(out / "reduction.csv", ReductionCsv(r));
  WriteFileAtomically(out / "report.html", RenderReportHtml(MakeReport(r, model, drive, out)));
  WriteJsonAtomically(out / "reduction.json", j);
  return warnings;
}

}  // namespace rfekit::io
