#pragma once
// The one exception type for bad user input (model files, drive CSV files): it names the file,
// the line and column of the offending text, the key, what was expected (with its unit), what was
// found, and optionally a hint. The CLI maps it to exit code 2 (docs/reliability.md); library code
// never prints it. Message format (one line, plus an optional hint line):
//
//   FILE:LINE:COL: error: key 'boom.section[1].EI': expected a positive number (N m^2), found -3.0e8
//     hint: did you mean 'mass_per_length'?
//
// LINE and COL are 1-based; when the position is unknown (0) they are left out ("FILE: error: ...").

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "crane/parameter_table.h"

namespace rfekit::io {

class InputError : public std::runtime_error {
 public:
  // A value error: `key` is the full key path ("boom.section[1].EI", may be empty for errors that
  // concern no key), `expected` says what a valid value is, with its unit, `found` what the input
  // holds. `hint` (optional) is a suggestion such as "did you mean 'mass_per_length'?".
  InputError(std::string file, int line, int column, std::string key, std::string expected,
             std::string found, std::string hint = {});

  // A syntax error reported by a parser (TOML or CSV): formats as
  // "FILE:LINE:COL: error: <description>".
  static InputError Syntax(std::string file, int line, int column, std::string description,
                           std::string hint = {});

  const std::string& file() const { return file_; }  // path, or "built-in" / "<string>"
  int line() const { return line_; }                 // 1-based, 0 when unknown
  int column() const { return column_; }             // 1-based, 0 when unknown
  const std::string& key() const { return key_; }    // key path, empty for syntax errors
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }  // for syntax errors: the description
  const std::string& hint() const { return hint_; }
  bool is_syntax_error() const { return syntax_; }

 private:
  InputError(std::string file, int line, int column, std::string key, std::string expected,
             std::string found, std::string hint, bool syntax);
  static std::string Format(const std::string& file, int line, int column, const std::string& key,
                            const std::string& expected, const std::string& found,
                            const std::string& hint, bool syntax);

  std::string file_;
  int line_ = 0;
  int column_ = 0;
  std::string key_;
  std::string expected_;
  std::string found_;
  std::string hint_;
  bool syntax_ = false;
};

// `text` with its control characters written as escapes (\n, \r, \t, \xHH; also DEL), so that
// a message quoting a user's text (a key "a\nb", a CSV header, a command-line argument) stays one
// line and cannot drive the terminal. Every InputError part and every cli::UsageError goes
// through it. Found by the model-file fuzzer (tests/fuzz/regressions/model_file/).
std::string PrintableText(std::string_view text);

// Reads a whole text file; throws InputError ("FILE: error: cannot open ...") when it cannot.
std::string ReadInputFile(const std::filesystem::path& path);

// Levenshtein distance between a and b, ignoring ASCII case (used for "did you mean" hints).
int EditDistance(std::string_view a, std::string_view b);

// The hint for an unknown name: "did you mean 'x'?" for the nearest candidate when it is close
// (distance <= max(2, |name| / 2)), else for a candidate that begins or ends the name or is
// begun by it ("max" for "maximum"), otherwise "known keys: a, b, c". Empty without candidates.
std::string NearestNameHint(std::string_view name, const std::vector<std::string>& candidates,
                            std::string_view what = "keys");

// Numbers in messages (crane/parameter_table.h): "0.05", "3e8"; "60.0" as a float literal.
using crane::FormatFloatLiteral;
using crane::FormatNumber;

}  // namespace rfekit::io
