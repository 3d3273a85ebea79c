#include "tools/io/plausibility.h"

#include "crane/parameter_table.h"
#include "tools/io/input_error.h"
#include "tools/io/model_edit.h"

namespace rfekit::io {
namespace {

std::string Location(const LoadedModel& model, const std::string& key) {
  const auto [line, column] = KeyPosition(model.text, key);
  std::string where = model.source;
  if (line > 0) {
    where += ':';
    where += std::to_string(line);
    where += ':';
    where += std::to_string(column);
  }
  return where;
}

}  // namespace

std::vector<std::string> PlausibilityWarnings(const LoadedModel& model) {
  std::vector<std::string> lines;
  for (const auto& note : model.crane->Plausibility()) {
    lines.push_back(Location(model, note.key) + ": warning: key '" + note.key + "': " +
                    note.Message());
  }
  return lines;
}

void RequirePlausible(const LoadedModel& model) {
  const auto notes = model.crane->Plausibility();
  if (notes.empty()) return;
  const auto& note = notes.front();
  const auto [line, column] = KeyPosition(model.text, note.key);
  const std::string unit = note.unit == "-" ? "" : " " + note.unit;
  throw InputError(model.source, line, column, note.key,
                   note.quantity + " within the usual " + crane::FormatNumber(note.low, 3) +
                       " ... " + crane::FormatNumber(note.high, 3) + unit +
                       " (--strict: plausibility warnings are errors)",
                   crane::FormatNumber(note.value, 3) + unit, note.hint);
}

}  // namespace rfekit::io
