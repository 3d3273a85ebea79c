#pragma once
// The figures and the report page of a map of base functions (docs/map.md): Omega* over each
// pair of axes with the infeasible nodes crossed out (over the one axis of a one-axis map), and
// report.html-style page with the nodes' table and the provenance. Written beside the map file:
// MAP.h5 -> MAP_figures/*.png and MAP.html.

#include <filesystem>
#include <string>
#include <vector>

#include "tools/io/map_file.h"

namespace rfekit::io {

// The folder of the figures and the report page of the map file `map_path`.
std::filesystem::path MapFiguresFolder(const std::filesystem::path& map_path);
std::filesystem::path MapReportPath(const std::filesystem::path& map_path);

// Draws the figures and writes the page. Returns warnings (a figure gnuplot could not draw);
// throws std::runtime_error when the page cannot be written.
std::vector<std::string> WriteMapReport(const MapContents& map, const std::filesystem::path& map_path);

}  // namespace rfekit::io
