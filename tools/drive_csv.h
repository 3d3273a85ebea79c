#pragma once
// Drive CSV files (`rfekit simulate --drive`, `rfekit verify --drive`): a drive function given as
// nodes (t, value), e.g. drive.csv written by `rfekit optimize`. Format:
//
//   # optional comment lines and blank lines anywhere
//   t,value          <- header: exactly the columns t and value, in either order
//   0.0,0.05         <- t in s, value in the drive's unit (torque: m_N g r_b; acceleration: rad/s^2)
//   1.5,0.3
//
// Cells are numbers read with strtod, fully consumed (surrounding spaces allowed); NaN and inf are
// rejected; t strictly increasing; at least two rows. Every problem throws tools::InputError
// naming file:line:column.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rfekit::tools {

struct DriveCsv {
  std::string source;         // file name, or the source name given to ReadDriveCsvFromString
  std::vector<double> t;      // s, strictly increasing, size >= 2
  std::vector<double> value;  // drive unit, same size as t
  std::vector<int> line;      // 1-based line of each row in the source (for later messages)
};

DriveCsv ReadDriveCsv(const std::filesystem::path& path);
DriveCsv ReadDriveCsvFromString(std::string_view text, std::string_view source_name = "<string>");

// Throws InputError unless the drive's nodes cover [t_begin, t_end] (s), within a relative
// tolerance of 1e-9 for times printed with finite precision. `path` names the file in the
// message; empty: drive.source.
void CheckCovers(const DriveCsv& drive, double t_begin, double t_end,
                 std::string_view path = {});

}  // namespace rfekit::tools
