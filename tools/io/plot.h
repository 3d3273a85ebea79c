#pragma once
// Figures of the studies, drawn by gnuplot (Debian's gnuplot-nox, pngcairo terminal) run as a
// process; the data go inline as gnuplot datablocks, the PNG is written atomically.

#include <filesystem>
#include <string>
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

// True when a gnuplot executable is on PATH.
bool GnuplotAvailable();

// Renders `spec` to `png`. Returns false and sets `error` when gnuplot is missing or fails; the
// destination is then left as it was.
bool RenderPlot(const PlotSpec& spec, const std::filesystem::path& png, std::string* error);

// The gnuplot script RenderPlot feeds to gnuplot (exposed for tests).
std::string GnuplotScript(const PlotSpec& spec, const std::filesystem::path& png);

}  // namespace rfekit::io
