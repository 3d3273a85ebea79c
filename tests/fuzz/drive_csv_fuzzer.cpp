// libFuzzer target: the drive-CSV reader (tools/io/drive_csv.cpp). Any input, read as a drive of
// one channel (the default `value`; `torque` for the onshore torque variant, with the kind and
// variant check a command makes) or of two channels, must either read into at least two rows of
// finite, strictly increasing times, with at least two finite nodes per channel (and NaN only in
// the empty cells of several channels), or throw io::InputError with a one-line message (plus an
// optional hint line) naming the source and a line; anything else (a crash, a sanitizer report,
// another exception) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "tools/io/drive_csv.h"
#include "tools/io/input_error.h"

namespace {

void Check(bool condition) {
  if (!condition) std::abort();
}

void CheckMessage(const rfekit::io::InputError& e) {
  const std::string what = e.what();
  Check(what.rfind("<fuzz>:", 0) == 0);
  Check(e.line() >= 1);
  const std::string first = what.substr(0, what.find("\n  hint: "));
  Check(first.find('\n') == std::string::npos);
  Check(e.hint().find('\n') == std::string::npos);
}

void CheckDrive(const rfekit::io::DriveCsv& csv, const std::vector<std::string>& channels) {
  Check(csv.t.size() >= 2 && csv.t.size() == csv.line.size());
  Check(csv.columns.size() == channels.size());
  Check(csv.header_line >= 1 && csv.line.front() > csv.header_line);
  Check(csv.kind_line < csv.header_line && csv.variant_line < csv.header_line);
  Check(csv.kind.empty() || csv.kind_line > 0);
  Check(csv.variant.empty() || csv.variant_line > 0);
  for (std::size_t i = 0; i < csv.t.size(); ++i) {
    Check(std::isfinite(csv.t[i]));
    if (i > 0) Check(csv.t[i] > csv.t[i - 1] && csv.line[i] > csv.line[i - 1]);
  }
  std::vector<double> t, v;
  std::vector<int> lines;
  for (std::size_t k = 0; k < csv.columns.size(); ++k) {
    const auto& column = csv.columns[k];
    Check(column.name == channels[k]);
    Check(column.value.size() == csv.t.size());
    for (const double value : column.value) {
      Check(std::isfinite(value) || (channels.size() > 1 && std::isnan(value)));
    }
    csv.Nodes(static_cast<int>(k), &t, &v, &lines);
    Check(t.size() >= 2 && t.size() == v.size() && t.size() == lines.size());
  }
  // The coverage check on the lift interval of the built-in model.
  try {
    rfekit::io::CheckCovers(csv, 0.0, 9.0);
  } catch (const rfekit::io::InputError& e) {
    CheckMessage(e);
  }
}

void Read(std::string_view text, const std::vector<std::string>& channels, std::string_view kind,
          std::string_view variant) {
  try {
    const auto csv = rfekit::io::ReadDriveCsvFromString(text, "<fuzz>", channels, kind, variant);
    CheckDrive(csv, channels);
    // A drive that was read for a kind and variant records no other.
    if (!kind.empty()) Check(csv.kind.empty() || csv.kind == kind);
    if (!variant.empty()) Check(csv.variant.empty() || csv.variant == variant);
  } catch (const rfekit::io::InputError& e) {
    CheckMessage(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Read(text, {"value"}, {}, {});
  Read(text, {"torque"}, "onshore", "torque");  // what `rfekit simulate --drive` reads
  Read(text, {"a", "b"}, {}, {});
  return 0;
}
