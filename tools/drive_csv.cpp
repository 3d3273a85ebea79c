#include "tools/drive_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include "tools/input_error.h"

namespace rfekit::tools {
namespace {

// Times in a CSV are printed with finite precision: 1e-9 relative (about 7 digits of margin
// over double round-off, far below any meaningful step) decides "covers".
constexpr double kCoverRelativeTolerance = 1e-9;

const std::vector<std::string> kColumns = {"t", "value"};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// One cell of a line: its text without surrounding spaces and its 1-based column.
struct Cell {
  std::string text;
  int column = 1;
};

std::vector<Cell> SplitCells(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    std::size_t b = start;
    std::size_t e = end;
    while (b < e && IsSpace(line[b])) ++b;
    while (e > b && IsSpace(line[e - 1])) --e;
    // An empty cell is reported at its start.
    cells.push_back(Cell{std::string(line.substr(b, e - b)), static_cast<int>(b) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

// Parses a cell as a finite number, fully consumed; nullopt with a description otherwise.
std::optional<double> ParseNumber(const std::string& text, std::string* problem) {
  if (text.empty()) {
    *problem = "an empty cell";
    return std::nullopt;
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') {
    *problem = "'" + text + "'";
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    *problem = "'" + text + "' (not a finite number)";
    return std::nullopt;
  }
  if (errno == ERANGE && std::fabs(v) > 1.0) {  // overflow (underflow to ~0 is harmless)
    *problem = "'" + text + "' (out of the range of a double)";
    return std::nullopt;
  }
  return v;
}

}  // namespace

DriveCsv ReadDriveCsvFromString(std::string_view text, std::string_view source_name) {
  DriveCsv drive;
  drive.source = std::string(source_name);
  const std::string& src = drive.source;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // BOM

  int t_index = -1;
  int value_index = -1;
  int header_line = 0;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t newline = text.find('\n', pos);
    std::string_view line = text.substr(
        pos, newline == std::string_view::npos ? std::string_view::npos : newline - pos);
    pos = newline == std::string_view::npos ? text.size() + 1 : newline + 1;
    ++line_number;
    while (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;  // blank or comment

    const std::vector<Cell> cells = SplitCells(line);
    if (header_line == 0) {
      header_line = line_number;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const Cell& c = cells[i];
        int* slot = c.text == "t" ? &t_index : c.text == "value" ? &value_index : nullptr;
        if (slot == nullptr) {
          throw InputError(src, line_number, c.column, {},
                           "a header with exactly the columns 't' (s) and 'value'",
                           c.text.empty() ? "an empty column name" : "column '" + c.text + "'",
                           NearestNameHint(c.text, kColumns, "columns"));
        }
        if (*slot >= 0) {
          throw InputError(src, line_number, c.column, {},
                           "a header with exactly the columns 't' (s) and 'value'",
                           "column '" + c.text + "' twice");
        }
        *slot = static_cast<int>(i);
      }
      if (t_index < 0 || value_index < 0) {
        const std::string missing = t_index < 0 && value_index < 0 ? "'t' and 'value'"
                                    : t_index < 0                  ? "'t'"
                                                                   : "'value'";
        throw InputError(src, line_number, 1, {},
                         "a header with exactly the columns 't' (s) and 'value'",
                         "no column " + missing, "the first line that is not blank or a "
                                                 "# comment is the header, e.g. 't,value'");
      }
      continue;
    }

    if (cells.size() != 2) {
      const int column = cells.size() > 2 ? cells[2].column - 1 : static_cast<int>(line.size()) + 1;
      throw InputError(src, line_number, column, {}, "2 cells (t, value) per row",
                       std::to_string(cells.size()) + (cells.size() == 1 ? " cell" : " cells"));
    }
    double row[2] = {0.0, 0.0};
    const int indices[2] = {t_index, value_index};
    const char* names[2] = {"t (s)", "value"};
    for (int k = 0; k < 2; ++k) {
      const Cell& c = cells[static_cast<std::size_t>(indices[k])];
      std::string problem;
      const auto v = ParseNumber(c.text, &problem);
      if (!v) {
        throw InputError(src, line_number, c.column, {},
                         std::string("a finite number in column ") + names[k], problem);
      }
      row[k] = *v;
    }
    if (!drive.t.empty() && !(row[0] > drive.t.back())) {
      throw InputError(src, line_number, cells[static_cast<std::size_t>(t_index)].column, {},
                       "t strictly increasing, > " + FormatNumber(drive.t.back()) +
                           " s (the previous row, line " + std::to_string(drive.line.back()) +
                           ")",
                       FormatNumber(row[0]));
    }
    drive.t.push_back(row[0]);
    drive.value.push_back(row[1]);
    drive.line.push_back(line_number);
  }

  if (header_line == 0) {
    throw InputError(src, 1, 1, {}, "a header 't,value' and at least 2 rows",
                     "no header (the file is empty or holds only comments)");
  }
  if (drive.t.size() < 2) {
    const int at = drive.line.empty() ? header_line : drive.line.back();
    throw InputError(src, at, 1, {}, "at least 2 rows (t, value)",
                     std::to_string(drive.t.size()) + (drive.t.size() == 1 ? " row" : " rows"));
  }
  return drive;
}

DriveCsv ReadDriveCsv(const std::filesystem::path& path) {
  return ReadDriveCsvFromString(ReadInputFile(path), path.string());
}

void CheckCovers(const DriveCsv& drive, double t_begin, double t_end, std::string_view path) {
  const std::string src = path.empty() ? drive.source : std::string(path);
  if (drive.t.empty()) {
    throw InputError(src, 0, 0, {}, "a drive with rows", "no rows");
  }
  const double scale = std::max({1.0, std::fabs(t_begin), std::fabs(t_end)});
  const double tol = kCoverRelativeTolerance * scale;
  std::string range = "[";  // built piecewise: GCC 12 warns (-Wrestrict) on a long operator+ chain
  range += FormatNumber(t_begin);
  range += ", ";
  range += FormatNumber(t_end);
  range += "] s";
  if (drive.t.front() > t_begin + tol) {
    throw InputError(src, drive.line.empty() ? 0 : drive.line.front(), 1, {},
                     "a first time t <= " + FormatNumber(t_begin) + " s (the drive must cover the "
                     "lift " + range + ")",
                     "t = " + FormatNumber(drive.t.front()) + " s");
  }
  if (drive.t.back() < t_end - tol) {
    throw InputError(src, drive.line.empty() ? 0 : drive.line.back(), 1, {},
                     "a last time t >= " + FormatNumber(t_end) + " s (the drive must cover the "
                     "lift " + range + ")",
                     "t = " + FormatNumber(drive.t.back()) + " s");
  }
}

}  // namespace rfekit::tools
