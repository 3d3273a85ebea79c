#include "tools/io/drive_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <limits>
#include <utility>

#include "tools/io/output.h"

#include "tools/io/input_error.h"

namespace rfekit::io {
namespace {

// Times in a CSV are printed with finite precision: 1e-9 relative (about 7 digits of margin
// over double round-off, far below any meaningful step) decides "covers".
constexpr double kCoverRelativeTolerance = 1e-9;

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

// "# kind: x" / "# variant: y" (the text after '#') into the drive's kind / variant.
void ReadMetadata(std::string_view comment_text, int line_number, DriveCsv* drive) {
  const std::string comment(comment_text);
  const auto colon = comment.find(':');
  if (colon == std::string::npos) return;
  const auto trim = [](std::string v) {
    const auto a = v.find_first_not_of(" \t");
    const auto b = v.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
  };
  const std::string key = trim(comment.substr(0, colon));
  const std::string value = trim(comment.substr(colon + 1));
  if (key == "kind") {
    drive->kind = value;
    drive->kind_line = line_number;
  } else if (key == "variant") {
    drive->variant = value;
    drive->variant_line = line_number;
  }
}

}  // namespace

DriveCsv ReadDriveCsvMetadata(const std::filesystem::path& path) {
  DriveCsv drive;
  drive.source = path.string();
  std::istringstream in(ReadInputFile(path));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (line[first] != '#') break;  // the header: the metadata ends
    ReadMetadata(std::string_view(line).substr(first + 1), number, &drive);
  }
  return drive;
}

DriveCsv ReadDriveCsvFromString(std::string_view text, std::string_view source_name,
                                const std::vector<std::string>& channels, std::string_view kind,
                                std::string_view variant) {
  DriveCsv drive;
  drive.source = std::string(source_name);
  const std::string& src = drive.source;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // BOM
  const int n_channels = static_cast<int>(channels.size());
  std::string names = "'t' (s)";  // "'t' (s) and 'value'", for messages
  std::string tuple = "t";          // "t, value"
  std::string header = "t";         // "t,value"
  for (int k = 0; k < n_channels; ++k) {
    names += (k + 1 == n_channels ? " and '" : ", '") + channels[static_cast<size_t>(k)] + "'";
    tuple += ", " + channels[static_cast<size_t>(k)];
    header += "," + channels[static_cast<size_t>(k)];
  }
  const std::string expected_header = "a header with exactly the columns " + names;
  std::vector<std::string> known = {"t"};
  for (const auto& c : channels) known.push_back(c);
  // A single channel may be called `value` (the files of earlier versions).
  const bool value_alias = n_channels == 1 && channels.front() != "value";

  int t_index = -1;
  std::vector<int> index(static_cast<size_t>(n_channels), -1);  // cell of each channel
  for (int k = 0; k < n_channels; ++k) {
    drive.columns.push_back(DriveCsvColumn{channels[static_cast<size_t>(k)], 1, {}});
  }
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
    if (first == std::string_view::npos) continue;  // blank
    if (line[first] == '#') {  // comment; "# kind: x" / "# variant: x" before the header
      if (drive.header_line == 0) ReadMetadata(line.substr(first + 1), line_number, &drive);
      continue;
    }

    const std::vector<Cell> cells = SplitCells(line);
    if (drive.header_line == 0) {
      // A drive made for another crane kind or variant is refused before its columns are read.
      CheckDriveMatches(drive, kind, variant);
      drive.header_line = line_number;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const Cell& c = cells[i];
        int* slot = nullptr;
        if (c.text == "t") {
          slot = &t_index;
        } else {
          for (int k = 0; k < n_channels; ++k) {
            if (c.text == channels[static_cast<size_t>(k)] || (value_alias && c.text == "value")) {
              slot = &index[static_cast<size_t>(k)];
            }
          }
        }
        if (slot == nullptr) {
          throw InputError(src, line_number, c.column, {}, expected_header,
                           c.text.empty() ? "an empty column name" : "column '" + c.text + "'",
                           NearestNameHint(c.text, known, "columns"));
        }
        if (*slot >= 0) {
          throw InputError(src, line_number, c.column, {}, expected_header,
                           "column '" + c.text + "' twice");
        }
        *slot = static_cast<int>(i);
        for (int k = 0; k < n_channels; ++k) {
          if (slot == &index[static_cast<size_t>(k)]) drive.columns[static_cast<size_t>(k)].header_column = c.column;
        }
      }
      std::string missing;
      int n_missing = 0;
      if (t_index < 0) {
        missing = "'t'";
        ++n_missing;
      }
      for (int k = 0; k < n_channels; ++k) {
        if (index[static_cast<size_t>(k)] >= 0) continue;
        missing += (missing.empty() ? "'" : " and '") + channels[static_cast<size_t>(k)] + "'";
        ++n_missing;
      }
      if (n_missing > 0) {
        throw InputError(src, line_number, 1, {}, expected_header, "no column " + missing,
                         "the first line that is not blank or a # comment is the header, e.g. '" +
                             header + "'");
      }
      continue;
    }

    const std::size_t n_cells = static_cast<std::size_t>(n_channels) + 1;
    if (cells.size() != n_cells) {
      const int column = cells.size() > n_cells ? cells[n_cells].column - 1
                                                : static_cast<int>(line.size()) + 1;
      throw InputError(src, line_number, column, {},
                       std::to_string(n_cells) + " cells (" + tuple + ") per row",
                       std::to_string(cells.size()) + (cells.size() == 1 ? " cell" : " cells"));
    }
    const auto number = [&](int cell, const std::string& column_name, bool may_be_empty) {
      const Cell& c = cells[static_cast<std::size_t>(cell)];
      if (may_be_empty && c.text.empty()) return std::numeric_limits<double>::quiet_NaN();
      std::string problem;
      const auto v = ParseNumber(c.text, &problem);
      if (!v) {
        throw InputError(src, line_number, c.column, {}, "a finite number in column " + column_name,
                         problem);
      }
      return *v;
    };
    const double t = number(t_index, "t (s)", false);
    if (!drive.t.empty() && !(t > drive.t.back())) {
      throw InputError(src, line_number, cells[static_cast<std::size_t>(t_index)].column, {},
                       "t strictly increasing, > " + FormatNumber(drive.t.back()) +
                           " s (the previous row, line " + std::to_string(drive.line.back()) +
                           ")",
                       FormatNumber(t));
    }
    for (int k = 0; k < n_channels; ++k) {
      drive.columns[static_cast<size_t>(k)].value.push_back(
          number(index[static_cast<size_t>(k)], channels[static_cast<size_t>(k)], n_channels > 1));
    }
    drive.t.push_back(t);
    drive.line.push_back(line_number);
  }

  if (drive.header_line == 0) {
    throw InputError(src, 1, 1, {}, "a header '" + header + "' and at least 2 rows",
                     "no header (the file is empty or holds only comments)");
  }
  if (drive.t.size() < 2) {
    const int at = drive.line.empty() ? drive.header_line : drive.line.back();
    throw InputError(src, at, 1, {}, "at least 2 rows (" + tuple + ")",
                     std::to_string(drive.t.size()) + (drive.t.size() == 1 ? " row" : " rows"));
  }
  for (int k = 0; k < n_channels; ++k) {
    std::vector<double> nt, nv;
    std::vector<int> nl;
    drive.Nodes(k, &nt, &nv, &nl);
    if (nt.size() < 2) {
      throw InputError(src, nl.empty() ? drive.header_line : nl.back(),
                       drive.columns[static_cast<size_t>(k)].header_column, {},
                       "at least 2 nodes of column " + channels[static_cast<size_t>(k)],
                       std::to_string(nt.size()) + (nt.size() == 1 ? " node" : " nodes"));
    }
  }
  return drive;
}

void DriveCsv::Nodes(int k, std::vector<double>* nt, std::vector<double>* nv,
                     std::vector<int>* lines) const {
  nt->clear();
  nv->clear();
  if (lines != nullptr) lines->clear();
  const DriveCsvColumn& c = columns.at(static_cast<size_t>(k));
  for (size_t r = 0; r < t.size(); ++r) {
    if (std::isnan(c.value[r])) continue;
    nt->push_back(t[r]);
    nv->push_back(c.value[r]);
    if (lines != nullptr) lines->push_back(line[r]);
  }
}

DriveCsv ReadDriveCsv(const std::filesystem::path& path, const std::vector<std::string>& channels,
                      std::string_view kind, std::string_view variant) {
  return ReadDriveCsvFromString(ReadInputFile(path), path.string(), channels, kind, variant);
}

void CheckDriveMatches(const DriveCsv& csv, std::string_view kind, std::string_view variant) {
  if (!kind.empty() && !csv.kind.empty() && csv.kind != kind) {
    throw InputError(csv.source, csv.kind_line, 1, "kind",
                     "a drive of the " + std::string(kind) + " crane",
                     "a drive of the " + csv.kind + " crane");
  }
  if (!variant.empty() && !csv.variant.empty() && csv.variant != variant) {
    throw InputError(csv.source, csv.variant_line, 1, "variant",
                     "a drive of the " + std::string(variant) + " variant (the one asked for)",
                     "a drive of the " + csv.variant + " variant",
                     "run with --variant " + csv.variant + ", or give a drive of the " +
                         std::string(variant) + " variant");
  }
}

void CheckCovers(const DriveCsv& drive, double t_begin, double t_end, std::string_view path,
                 int column) {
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
  std::vector<double> t, v;
  std::vector<int> lines;
  for (int k = 0; k < static_cast<int>(drive.columns.size()); ++k) {
    if (column >= 0 && k != column) continue;
    drive.Nodes(k, &t, &v, &lines);
    const std::string of = drive.columns.size() > 1 ? " of column " + drive.columns[static_cast<size_t>(k)].name : "";
    if (t.empty()) continue;
    if (t.front() > t_begin + tol) {
      throw InputError(src, lines.front(), 1, {},
                       "a first time t <= " + FormatNumber(t_begin) + " s" + of +
                           " (the drive must cover the run " + range + ")",
                       "t = " + FormatNumber(t.front()) + " s");
    }
    if (t.back() < t_end - tol) {
      throw InputError(src, lines.back(), 1, {},
                       "a last time t >= " + FormatNumber(t_end) + " s" + of +
                           " (the drive must cover the run " + range + ")",
                       "t = " + FormatNumber(t.back()) + " s");
    }
  }
}

std::string DriveCsvText(std::string_view kind, std::string_view variant,
                         const std::vector<DriveCsvChannel>& channels) {
  std::string text = "# rfekit drive file: nodal values of the drive functions\n";
  text += "# kind: " + std::string(kind) + "\n";
  text += "# variant: " + std::string(variant) + "\n";
  for (const DriveCsvChannel& c : channels) text += "# " + c.name + " in " + c.unit + "\n";
  text += "t";
  for (const DriveCsvChannel& c : channels) text += "," + c.name;
  text += "\n";
  std::vector<double> times;
  for (const DriveCsvChannel& c : channels) times.insert(times.end(), c.t.begin(), c.t.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::vector<size_t> next(channels.size(), 0);
  for (const double t : times) {
    text += FormatDouble(t);
    for (size_t k = 0; k < channels.size(); ++k) {
      text += ",";
      const DriveCsvChannel& c = channels[k];
      if (next[k] < c.t.size() && c.t[next[k]] == t) text += FormatDouble(c.value[next[k]++]);
    }
    text += "\n";
  }
  return text;
}

}  // namespace rfekit::io
