// libFuzzer target: the drive-CSV reader (tools/drive_csv.cpp). Any input must either read into
// at least two rows of finite, strictly increasing times and finite values, or throw
// tools::InputError with a one-line message (plus an optional hint line) naming the source and a
// line; anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tools/drive_csv.h"
#include "tools/input_error.h"

namespace {

void Check(bool condition) {
  if (!condition) std::abort();
}

void CheckMessage(const rfekit::tools::InputError& e) {
  const std::string what = e.what();
  Check(what.rfind("<fuzz>:", 0) == 0);
  Check(e.line() >= 1);
  const std::string first = what.substr(0, what.find("\n  hint: "));
  Check(first.find('\n') == std::string::npos);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto csv = rfekit::tools::ReadDriveCsvFromString(text, "<fuzz>");
    Check(csv.t.size() >= 2 && csv.t.size() == csv.value.size() && csv.t.size() == csv.line.size());
    for (std::size_t i = 0; i < csv.t.size(); ++i) {
      Check(std::isfinite(csv.t[i]) && std::isfinite(csv.value[i]));
      if (i > 0) Check(csv.t[i] > csv.t[i - 1] && csv.line[i] > csv.line[i - 1]);
    }
    // The coverage check on the lift interval of the built-in model.
    try {
      rfekit::tools::CheckCovers(csv, 0.0, 9.0);
    } catch (const rfekit::tools::InputError& e) {
      CheckMessage(e);
    }
  } catch (const rfekit::tools::InputError& e) {
    CheckMessage(e);
  }
  return 0;
}
