#include "tools/io/map_outputs.h"

#include <cctype>
#include <cstdio>

#include "tools/io/output.h"
#include "tools/io/plot.h"
#include "tools/io/report.h"

namespace rfekit::io {
namespace {

// Beyond this many nodes the page lists only the first ones (the HDF5 file has them all).
constexpr size_t kTableRows = 400;

std::string Cell(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.6g", v);
  return s;
}

std::string FileSafe(const std::string& key) {
  std::string s;
  for (const char c : key) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '.') ? c : '_';
  return s;
}

}  // namespace

std::filesystem::path MapFiguresFolder(const std::filesystem::path& map_path) {
  return map_path.parent_path() / (map_path.stem().string() + "_figures");
}

std::filesystem::path MapReportPath(const std::filesystem::path& map_path) {
  return map_path.parent_path() / (map_path.stem().string() + ".html");
}

std::vector<std::string> WriteMapReport(const MapContents& map, const std::filesystem::path& map_path) {
  std::vector<std::string> warnings;
  const study::MapGrid& grid = map.grid;
  const std::string& name = map.layout.objective_name;
  const std::filesystem::path folder = MapFiguresFolder(map_path);
  Report report;
  report.title = "Map of base functions: " + map_path.filename().string();
  report.subtitle = map.layout.kind + " crane, variant " + map.layout.variant + ", " +
                    std::to_string(grid.NodeCount()) + " nodes; model " + map.model_source +
                    " (hash " + map.model_hash + "); rfekit " + map.rfekit_version + ", " + map.created;

  ReportSection figures;
  figures.title = name + "* over the grid";
  figures.text = "Each node is one optimisation on the reduced model from the kind's initial drive "
                 "(docs/map.md). Crossed nodes are infeasible on the reduced model.";
  const auto draw = [&](const std::string& file, const std::string& caption, auto&& render) {
    std::string error;
    const std::filesystem::path png = folder / file;
    if (!render(png, &error)) warnings.push_back(png.string() + ": " + error);
    figures.figures.push_back({caption, png});
  };
  if (grid.axes.size() == 1) {
    PlotSpec spec;
    spec.title = name + "* over " + grid.axes[0].key;
    spec.x_label = grid.axes[0].key;
    spec.y_label = name + "*";
    PlotSeries all{"optimum", {}, {}, "linespoints lw 2 pt 7"}, infeasible{"infeasible", {}, {}, "points pt 2 ps 2 lw 2"};
    for (const auto& n : map.nodes) {
      if (!n.ok) continue;
      all.x.push_back(grid.Point(n.node)[0]);
      all.y.push_back(n.objective_optimal);
      if (!n.feasible) {
        infeasible.x.push_back(all.x.back());
        infeasible.y.push_back(n.objective_optimal);
      }
    }
    spec.series = {all};
    if (!infeasible.x.empty()) spec.series.push_back(infeasible);
    draw("omega_" + FileSafe(grid.axes[0].key) + ".png", spec.title,
         [&](const std::filesystem::path& png, std::string* error) { return RenderPlot(spec, png, error); });
  }
  for (size_t i = 0; i < grid.axes.size(); ++i) {
    for (size_t j = i + 1; j < grid.axes.size(); ++j) {
      GridPlotSpec spec;
      std::string fixed;
      for (size_t k = 0; k < grid.axes.size(); ++k) {
        if (k != i && k != j) {
          fixed += (fixed.empty() ? " at " : ", ") + grid.axes[k].key + " = " +
                   FormatDouble(grid.axes[k].values.front());
        }
      }
      spec.title = name + "* over " + grid.axes[i].key + " and " + grid.axes[j].key + fixed;
      spec.x_label = grid.axes[i].key;
      spec.y_label = grid.axes[j].key;
      spec.value_label = name + "*";
      for (const auto& n : map.nodes) {
        const std::vector<int> index = grid.Index(n.node);
        bool in_slice = true;
        for (size_t k = 0; k < grid.axes.size(); ++k) in_slice = in_slice && (k == i || k == j || index[k] == 0);
        if (!in_slice || !n.ok) continue;
        const std::vector<double> p = grid.Point(n.node);
        spec.x.push_back(p[i]);
        spec.y.push_back(p[j]);
        spec.value.push_back(n.objective_optimal);
        spec.marked.push_back(n.feasible ? 0 : 1);
      }
      draw("omega_" + FileSafe(grid.axes[i].key) + "_" + FileSafe(grid.axes[j].key) + ".png", spec.title,
           [&](const std::filesystem::path& png, std::string* error) { return RenderGridPlot(spec, png, error); });
    }
  }
  report.sections.push_back(figures);

  ReportSection nodes;
  nodes.title = "Nodes";
  ReportTable table;
  table.caption = grid.NodeCount() > static_cast<std::int64_t>(kTableRows)
                      ? "the first " + std::to_string(kTableRows) + " nodes (all in the HDF5 file)"
                      : "every node";
  table.header = {"node"};
  for (const auto& a : grid.axes) table.header.push_back(a.key);
  for (const char* h : {"initial", "optimal", "feasible", "evaluations"}) {
    table.header.push_back(h == std::string("initial") || h == std::string("optimal") ? name + " " + h : h);
  }
  if (map.verified) {
    table.header.push_back(name + " full model");
    table.header.push_back("relative difference");
    table.header.push_back("full model feasible");
  }
  int feasible = 0;
  for (const auto& n : map.nodes) {
    feasible += n.feasible;
    if (table.rows.size() >= kTableRows) continue;
    std::vector<std::string> row = {std::to_string(n.node)};
    for (const double v : grid.Point(n.node)) row.push_back(FormatDouble(v));
    row.push_back(Cell(n.objective_initial));
    row.push_back(n.ok ? Cell(n.objective_optimal) : "failed: " + n.message);
    row.push_back(n.feasible ? "yes" : "no");
    row.push_back(std::to_string(n.evaluations));
    if (map.verified) {
      row.push_back(Cell(n.verification_objective));
      row.push_back(Cell(n.relative_difference));
      row.push_back(n.verification_feasible ? "yes" : "no");
    }
    table.rows.push_back(std::move(row));
  }
  nodes.text = std::to_string(feasible) + " of " + std::to_string(grid.NodeCount()) +
               " nodes feasible on the reduced model.";
  nodes.tables.push_back(std::move(table));
  report.sections.push_back(std::move(nodes));

  ReportSection provenance;
  provenance.title = "Provenance";
  provenance.text = "Options: " + map.options.dump() + "\n\nSettings hash " + map.settings_hash +
                    "; the model file's text (before any axis value) follows.";
  provenance.preformatted = map.model_text;
  report.sections.push_back(std::move(provenance));
  WriteFileAtomically(MapReportPath(map_path), RenderReportHtml(report));
  return warnings;
}

}  // namespace rfekit::io
