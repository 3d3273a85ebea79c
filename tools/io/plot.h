#pragma once
// Figures of the studies, drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal) run as a
// process on a script file; the data go inline as gnuplot datablocks, the PNG is written
// atomically.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rfekit::io {

struct PlotSeries {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines lw 2";  // gnuplot "with" clause
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  bool log_x = false;
  bool log_y = false;
  int width = 900;   // px
  int height = 520;  // px
};

// Values at the nodes of a grid in a plane (a map's Omega* over two axes): one coloured square
// per node (colour scale of `value`), the value printed on it, and `marked` nodes crossed out
// (e.g. infeasible). The grid may be non-uniform.
struct GridPlotSpec {
  std::string title;
  std::string x_label, y_label, value_label;
  std::vector<double> x, y, value;  // one per node; NaN values are left out
  std::vector<char> marked;         // one per node (or empty)
  std::string marked_title = "infeasible";
  int width = 900;   // px
  int height = 620;  // px
};

// True when a gnuplot executable is on PATH.
bool GnuplotAvailable();

// Renders `spec` to `png`. Returns false and sets `error` when gnuplot is missing or fails; the
// destination is then left as it was.
bool RenderPlot(const PlotSpec& spec, const std::filesystem::path& png, std::string* error);

// Renders figures[i].first to figures[i].second for every i, up to `concurrency` gnuplot
// processes at once (0: one per core), started and awaited by the calling thread. Returns one
// message per figure, in order: empty when it was drawn, else RenderPlot's error.
std::vector<std::string> RenderPlots(
    const std::vector<std::pair<const PlotSpec*, std::filesystem::path>>& figures,
    int concurrency = 0);

// The gnuplot script RenderPlot feeds to gnuplot (exposed for tests).
std::string GnuplotScript(const PlotSpec& spec, const std::filesystem::path& png);

// As RenderPlot, for a grid plot.
bool RenderGridPlot(const GridPlotSpec& spec, const std::filesystem::path& png, std::string* error);
std::string GnuplotGridScript(const GridPlotSpec& spec, const std::filesystem::path& png);

}  // namespace rfekit::io
