#pragma once
// Changing one value of a model file's text (docs/model-files.md, "Changing a value from outside"):
// what `rfekit map build --axis KEY=...`, the Python API's `model.set(KEY, value)` and every sweep
// use. The text is edited in place — comments, layout and every other line stay as written, so a
// later error still points at the line the user knows — and the result is read again with
// LoadModelFromString, so an edited value is checked by exactly the rules and messages of a model
// file.
//
//   std::string text = io::WithModelValue(model.text, model.source, "load.mass", 7000.0);
//   io::LoadedModel edited = io::LoadModelFromString(text, model.source + " [load.mass = 7000]");
//
// A key is a path as the error messages name it: "load.mass", "boom.section[1].EI" (arrays of
// tables indexed from 0). A key the file does not give is added to its table (after the table's
// header line; at the top for a top-level key; a new [table] at the end when the file has none).

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace rfekit::io {

// A value to write: a real (written so that it reads back to the same double), an integer, a
// boolean or a string.
using ModelValue = std::variant<double, std::int64_t, bool, std::string>;

// The TOML literal of `value` ("7000.0", "3", "true", "\"acceleration\"").
std::string ModelValueLiteral(const ModelValue& value);

// `text` with `key` set to `value`. Throws io::InputError (source `source_name`, the key, what was
// expected) when `text` is not valid TOML, the key path is malformed, an index is out of range, a
// part of the path names a value where a table is needed, the key names a table or an array, or
// the key would go into an inline table (which cannot take a new line). Does not validate the
// value itself: load the result for that.
std::string WithModelValue(std::string_view text, std::string_view source_name,
                           std::string_view key, const ModelValue& value);

// Where `key` is written in `text`: the 1-based line and column of its value, or of its table's
// header when the file leaves the key out (1:1 for a top-level key or a table the file lacks).
// {0, 0} when the text is not valid TOML or the path is malformed.
std::pair<int, int> KeyPosition(std::string_view text, std::string_view key);

}  // namespace rfekit::io
