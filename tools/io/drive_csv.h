#pragma once
// Drive CSV files (`rfekit simulate --drive`, `verify --drive`, `optimize --drive`): drive
// functions given as nodes, e.g. drive.csv written by `rfekit optimize`. Format:
//
//   # rfekit drive file                <- comment lines and blank lines anywhere
//   # kind: onshore                    <- optional, before the header: the crane kind and drive
//   # variant: torque                     variant it was made for; a command refuses a drive of
//                                         another kind or variant instead of misreading it
//   t,torque                           <- header: t and one column per drive channel, any order
//   0.0,0.05                           <- t in s, values in the channel's unit (summary.json and
//   1.5,0.3                               docs/model-files.md list the units)
//
// With a single drive channel its column may also be called `value`. With several channels a
// cell may be empty: that channel has no node at that time. Cells are numbers read with strtod,
// fully consumed (surrounding spaces allowed); NaN and inf are rejected; t strictly increasing;
// at least two nodes per channel. Every problem throws io::InputError naming file:line:column.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rfekit::io {

struct DriveCsvColumn {
  std::string name;            // the channel (as expected by the reader)
  int header_column = 1;       // 1-based column of its header cell
  std::vector<double> value;   // one per row; NaN where the cell is empty (several channels)
};

struct DriveCsv {
  std::string source;               // file name, or the source name given to ...FromString
  std::vector<double> t;            // s, strictly increasing
  std::vector<int> line;            // 1-based line of each row (for later messages)
  std::vector<DriveCsvColumn> columns;  // in the order of the reader's `channels`
  int header_line = 0;
  // "# key: value" lines before the header, for kind and variant (empty when absent).
  std::string kind, variant;
  int kind_line = 0, variant_line = 0;

  // The nodes (t, value) of column k: the rows where it has a value.
  void Nodes(int k, std::vector<double>* t, std::vector<double>* value,
             std::vector<int>* lines = nullptr) const;
};

// Reads a drive with one column per name in `channels` (the drive channels of a model; with a
// single channel, a column `value` stands for it). The default reads the single-channel file
// "t,value". With `kind` / `variant` given, a file that records another kind or variant is
// refused (CheckDriveMatches) before its columns are read.
DriveCsv ReadDriveCsv(const std::filesystem::path& path,
                      const std::vector<std::string>& channels = {"value"},
                      std::string_view kind = {}, std::string_view variant = {});
DriveCsv ReadDriveCsvFromString(std::string_view text, std::string_view source_name = "<string>",
                                const std::vector<std::string>& channels = {"value"},
                                std::string_view kind = {}, std::string_view variant = {});

// Only the `# kind:` / `# variant:` lines of a drive file (no columns read): e.g. to take the
// variant of a drive the user did not name. Throws InputError when the file cannot be read.
DriveCsv ReadDriveCsvMetadata(const std::filesystem::path& path);

// Throws InputError at the file's `# kind:` / `# variant:` line when it records a crane kind or
// drive variant other than the given ones (empty: not checked); a drive of another unit would
// otherwise be misread.
void CheckDriveMatches(const DriveCsv& csv, std::string_view kind, std::string_view variant);

// Throws InputError unless every channel's nodes cover [t_begin, t_end] (s), within a relative
// tolerance of 1e-9 for times printed with finite precision. `path` names the file in the
// message; empty: drive.source.
// `column` >= 0: that column only.
void CheckCovers(const DriveCsv& drive, double t_begin, double t_end, std::string_view path = {},
                 int column = -1);

// The text of a drive file: the kind and variant lines, a header line of the channels' units,
// then one row per node time of any channel (empty cells where a channel has no node).
struct DriveCsvChannel {
  std::string name, unit;
  std::vector<double> t, value;  // its nodes
};
std::string DriveCsvText(std::string_view kind, std::string_view variant,
                         const std::vector<DriveCsvChannel>& channels);

}  // namespace rfekit::io
