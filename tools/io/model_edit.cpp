#include "tools/io/model_edit.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "crane/parameter_table.h"
#include "tools/io/input_error.h"

namespace rfekit::io {
namespace {

// One step of a key path: a table key, optionally indexed ("section[1]").
struct Step {
  std::string name;
  long index = -1;  // >= 0: an element of the array of tables `name`
};

[[noreturn]] void Fail(std::string_view source, std::string_view key, std::string expected,
                       std::string found, int line = 0, int column = 0) {
  throw InputError(std::string(source), line, column, std::string(key), std::move(expected),
                   std::move(found));
}

std::vector<Step> ParsePath(std::string_view source, std::string_view key) {
  const std::string expected = "a key path such as 'load.mass' or 'boom.section[1].EI'";
  std::vector<Step> steps;
  std::size_t i = 0;
  while (true) {
    Step step;
    while (i < key.size() && key[i] != '.' && key[i] != '[') {
      const char c = key[i];
      const bool bare = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '-';
      if (!bare) Fail(source, key, expected, std::string("the character '") + c + "'");
      step.name += c;
      ++i;
    }
    if (step.name.empty()) Fail(source, key, expected, "an empty part");
    if (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string_view::npos || close == i + 1) Fail(source, key, expected, "'['");
      long index = 0;
      for (std::size_t j = i + 1; j < close; ++j) {
        if (key[j] < '0' || key[j] > '9') Fail(source, key, expected, "a non-numeric index");
        index = index * 10 + (key[j] - '0');
        if (index > 1000000) Fail(source, key, expected, "an index out of range");
      }
      step.index = index;
      i = close + 1;
    }
    steps.push_back(step);
    if (i == key.size()) break;
    if (key[i] != '.') Fail(source, key, expected, std::string("'") + key[i] + "' after ']'");
    ++i;
  }
  return steps;
}

// Byte offset of a 1-based (line, column) of toml++ (columns count code points).
std::size_t Offset(std::string_view text, std::size_t line, std::size_t column) {
  std::size_t pos = 0;
  for (std::size_t l = 1; l < line && pos < text.size(); ++l) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) return text.size();
    pos = nl + 1;
  }
  for (std::size_t c = 1; c < column && pos < text.size(); ++c) {
    ++pos;
    while (pos < text.size() && (static_cast<unsigned char>(text[pos]) & 0xC0) == 0x80) ++pos;
  }
  return pos;
}

// The offset just after the end of the line holding `pos`.
std::size_t AfterLine(std::string_view text, std::size_t pos) {
  const std::size_t nl = text.find('\n', pos);
  return nl == std::string_view::npos ? text.size() : nl + 1;
}

std::string Describe(const toml::node& node) {
  if (node.is_array_of_tables()) return "an array of tables";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a value";
}

std::string HeaderOf(const std::vector<Step>& steps, std::size_t count) {
  std::string header;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) header += '.';
    header += steps[i].name;
  }
  return header;
}

// The same path as messages name it ("boom.section[1].q").
std::string DisplayOf(const std::vector<Step>& steps, std::size_t count) {
  std::string path;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) path += '.';
    path += steps[i].name;
    if (steps[i].index >= 0) {
      path += '[';
      path += std::to_string(steps[i].index);
      path += ']';
    }
  }
  return path;
}

}  // namespace

std::string ModelValueLiteral(const ModelValue& value) {
  if (const auto* d = std::get_if<double>(&value)) {
    if (!std::isfinite(*d)) {
      return std::isnan(*d) ? "nan" : (*d > 0 ? "inf" : "-inf");
    }
    return crane::FormatFloatLiteral(*d);
  }
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  const std::string& s = std::get<std::string>(value);
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      static const char kHex[] = "0123456789ABCDEF";
      out += "\\u00";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

namespace {

std::string Edit(std::string_view text, std::string_view source_name, std::string_view key,
                 const std::vector<Step>& steps, const ModelValue& value) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError::Syntax(std::string(source_name), static_cast<int>(b.line),
                             static_cast<int>(b.column),
                             "invalid TOML: " + std::string(e.description()));
  }
  const std::string literal = ModelValueLiteral(value);

  // Walk to the table that holds the last step.
  const toml::table* table = &root;
  for (std::size_t s = 0; s + 1 < steps.size(); ++s) {
    const Step& step = steps[s];
    const std::string part = DisplayOf(steps, s + 1);
    const toml::node* node = table->get(step.name);
    if (node == nullptr) {
      if (step.index >= 0) {
        Fail(source_name, key, "an array of tables '" + part + "' in the file", "none");
      }
      // A table the file does not have: a new [table] at the end, if nothing deeper is asked.
      const bool indexed =
          std::any_of(steps.begin(), steps.end(), [](const Step& x) { return x.index >= 0; });
      if (s + 2 != steps.size() || indexed) {
        Fail(source_name, key, "a table '" + part + "' in the file", "none");
      }
      std::string out(text);
      if (!out.empty() && out.back() != '\n') out += '\n';
      out += "\n[" + HeaderOf(steps, steps.size() - 1) + "]\n" + steps.back().name + " = " +
             literal + "\n";
      return out;
    }
    if (step.index >= 0) {
      const toml::array* array = node->as_array();
      if (array == nullptr || !node->is_array_of_tables()) {
        Fail(source_name, key, "an array of tables at '" + step.name + "'", Describe(*node),
             static_cast<int>(node->source().begin.line),
             static_cast<int>(node->source().begin.column));
      }
      if (static_cast<std::size_t>(step.index) >= array->size()) {
        Fail(source_name, key,
             "an index below " + std::to_string(array->size()) + " ('" + step.name + "' has " +
                 std::to_string(array->size()) + " entries, indexed from 0)",
             std::to_string(step.index), static_cast<int>(node->source().begin.line),
             static_cast<int>(node->source().begin.column));
      }
      table = array->get(static_cast<std::size_t>(step.index))->as_table();
    } else {
      table = node->as_table();
      if (table == nullptr) {
        Fail(source_name, key, "a table at '" + part + "'", Describe(*node),
             static_cast<int>(node->source().begin.line),
             static_cast<int>(node->source().begin.column));
      }
    }
  }

  const Step& last = steps.back();
  if (last.index >= 0) {
    Fail(source_name, key, "a key that names a value (no index on its last part)",
         "'" + last.name + "[" + std::to_string(last.index) + "]'");
  }
  if (const toml::node* node = table->get(last.name)) {
    if (node->is_table() || node->is_array()) {
      Fail(source_name, key, "a key that names a value", Describe(*node),
           static_cast<int>(node->source().begin.line),
           static_cast<int>(node->source().begin.column));
    }
    const auto& region = node->source();
    const std::size_t begin = Offset(text, region.begin.line, region.begin.column);
    const std::size_t end = Offset(text, region.end.line, region.end.column);
    std::string out(text.substr(0, begin));
    out += literal;
    out += text.substr(end);
    return out;
  }

  // Not in the file: a new line in its table.
  std::string out(text);
  const std::string line = last.name + " = " + literal + "\n";
  if (table == &root) return line + out;
  if (table->is_inline()) {
    Fail(source_name, key, "a key of a table written with a [header] (an inline table {...} "
                           "takes no new key; write the key in the file)",
         "an inline table", static_cast<int>(table->source().begin.line),
         static_cast<int>(table->source().begin.column));
  }
  const std::size_t header = Offset(text, table->source().begin.line, table->source().begin.column);
  // A table made implicitly (by a deeper header or a dotted key) has no header line of its own:
  // toml++ places it at the first line that created it. Only a real "[name]" / "[[name]]" line
  // takes the key.
  const std::string name = HeaderOf(steps, steps.size() - 1);
  const std::string_view at = std::string_view(text).substr(header);
  auto starts = [&](const std::string& h) {
    if (at.substr(0, h.size()) != h) return false;
    const std::string_view rest = at.substr(h.size());
    const std::size_t end = rest.find('\n');
    const std::string_view tail = rest.substr(0, end);
    for (const char c : tail) {
      if (c == '#') return true;
      if (c != ' ' && c != '\t' && c != '\r') return false;
    }
    return true;
  };
  if (starts("[" + name + "]") || starts("[[" + name + "]]")) {
    const std::size_t after = AfterLine(text, header);
    if (after == text.size() && !out.empty() && out.back() != '\n') out += '\n';
    out.insert(std::min(after, out.size()), line);
    return out;
  }
  if (steps.back().index < 0 && std::all_of(steps.begin(), steps.end() - 1,
                                            [](const Step& s) { return s.index < 0; })) {
    // An implicit table: TOML lets a later [header] define it.
    if (!out.empty() && out.back() != '\n') out += '\n';
    out += "\n[" + name + "]\n" + line;
    return out;
  }
  Fail(source_name, key, "a table with its own [header] line to add the key to", "none",
       static_cast<int>(table->source().begin.line),
       static_cast<int>(table->source().begin.column));
}

}  // namespace

std::string WithModelValue(std::string_view text, std::string_view source_name,
                           std::string_view key, const ModelValue& value) {
  const std::vector<Step> steps = ParsePath(source_name, key);
  std::string edited = Edit(text, source_name, key, steps, value);
  // The edit must read back as the value at the key, and leave valid TOML (a table the file
  // defines by dotted keys cannot take a [header] of its own, for instance).
  toml::table check;
  try {
    check = toml::parse(edited, source_name);
  } catch (const toml::parse_error& e) {
    Fail(source_name, key, "a key the file's layout lets be set from outside",
         "a table written with dotted keys (" + std::string(e.description()) +
             "); write the key in the file");
  }
  const toml::node* node = &check;
  for (const Step& step : steps) {
    const toml::table* t = node != nullptr ? node->as_table() : nullptr;
    node = t != nullptr ? t->get(step.name) : nullptr;
    if (node != nullptr && step.index >= 0) {
      const toml::array* a = node->as_array();
      node = a != nullptr ? a->get(static_cast<std::size_t>(step.index)) : nullptr;
    }
  }
  if (node == nullptr || node->is_table() || node->is_array()) {
    Fail(source_name, key, "a key the file's layout lets be set from outside",
         "a layout the edit could not follow; write the key in the file");
  }
  return edited;
}

std::pair<int, int> KeyPosition(std::string_view text, std::string_view key) {
  std::vector<Step> steps;
  toml::table root;
  try {
    steps = ParsePath("", key);
    root = toml::parse(text);
  } catch (const std::exception&) {
    return {0, 0};
  }
  const toml::node* node = &root;
  std::pair<int, int> where{1, 1};
  for (const Step& step : steps) {
    const toml::table* t = node->as_table();
    const toml::node* next = t != nullptr ? t->get(step.name) : nullptr;
    if (next != nullptr && step.index >= 0) {
      const toml::array* a = next->as_array();
      next = a != nullptr ? a->get(static_cast<std::size_t>(step.index)) : nullptr;
    }
    if (next == nullptr) break;
    node = next;
    where = {static_cast<int>(node->source().begin.line),
             static_cast<int>(node->source().begin.column)};
  }
  return where;
}

}  // namespace rfekit::io
