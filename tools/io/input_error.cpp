#include "tools/io/input_error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

namespace rfekit::io {

InputError::InputError(std::string file, int line, int column, std::string key,
                       std::string expected, std::string found, std::string hint)
    : InputError(std::move(file), line, column, std::move(key), std::move(expected),
                 std::move(found), std::move(hint), /*syntax=*/false) {}

InputError::InputError(std::string file, int line, int column, std::string key,
                       std::string expected, std::string found, std::string hint, bool syntax)
    : std::runtime_error(Format(file, line, column, key, expected, found, hint, syntax)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      expected_(std::move(expected)),
      found_(std::move(found)),
      hint_(std::move(hint)),
      syntax_(syntax) {}

InputError InputError::Syntax(std::string file, int line, int column, std::string description,
                              std::string hint) {
  return InputError(std::move(file), line, column, {}, {}, std::move(description),
                    std::move(hint), /*syntax=*/true);
}

std::string PrintableText(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

std::string InputError::Format(const std::string& raw_file, int line, int column,
                               const std::string& raw_key, const std::string& raw_expected,
                               const std::string& raw_found, const std::string& raw_hint,
                               bool syntax) {
  const std::string file = PrintableText(raw_file), key = PrintableText(raw_key),
                    expected = PrintableText(raw_expected), found = PrintableText(raw_found),
                    hint = PrintableText(raw_hint);
  std::string s = file;
  if (line > 0) {
    s += ':' + std::to_string(line);
    if (column > 0) s += ':' + std::to_string(column);
  }
  s += ": error: ";
  if (!key.empty()) s += "key '" + key + "': ";
  if (syntax || expected.empty()) {
    s += found;
  } else {
    s += "expected " + expected;
    if (!found.empty()) s += ", found " + found;
  }
  if (!hint.empty()) s += "\n  hint: " + hint;
  return s;
}

std::string ReadInputFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string(), 0, 0, {}, "a file", "a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path.string(), 0, 0, {}, "a readable file",
                     std::filesystem::exists(path, ec) ? "a file that cannot be opened"
                                                       : "no such file");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

int EditDistance(std::string_view a, std::string_view b) {
  // Classic two-row dynamic programme (Levenshtein 1966), case-insensitive.
  std::vector<int> previous(b.size() + 1);
  std::vector<int> current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    const int ca = std::tolower(static_cast<unsigned char>(a[i - 1]));
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int cb = std::tolower(static_cast<unsigned char>(b[j - 1]));
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1,
                             previous[j - 1] + (ca == cb ? 0 : 1)});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string NearestNameHint(std::string_view name, const std::vector<std::string>& candidates,
                            std::string_view what) {
  if (candidates.empty()) return {};
  const std::string* best = nullptr;
  int best_distance = std::numeric_limits<int>::max();
  for (const auto& c : candidates) {
    const int d = EditDistance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  const int close = std::max(2, static_cast<int>(name.size()) / 2);
  if (best_distance <= close) return "did you mean '" + *best + "'?";
  const auto lower = [](std::string_view v) {
    std::string out(v);
    for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return out;
  };
  const std::string n = lower(name);
  for (const auto& c : candidates) {
    const std::string k = lower(c);
    if (k.size() < 2 || n.size() < 2) continue;
    const bool related = n.starts_with(k) || n.ends_with(k) || k.starts_with(n);
    if (related) return "did you mean '" + c + "'?";
  }
  std::string list = "known " + std::string(what) + ": ";
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i > 0) list += ", ";
    list += candidates[i];
  }
  return list;
}

}  // namespace rfekit::io
