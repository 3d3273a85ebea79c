#pragma once
// The registry of crane kinds (docs/architecture.md): what a model file's [crane] kind may name,
// and the loader of each (in the kind's own folder under crane/). Adding a kind is one entry in
// crane_kinds.cpp; a program may also register its own kinds at run time.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "crane/crane_definition.h"
#include "crane/parameter_table.h"
#include "rfe/beam.h"

namespace rfekit::io {

struct CraneKindEntry {
  std::string kind;                 // the [crane] kind value, e.g. "onshore"
  std::string description;          // one line for --help and messages
  std::vector<std::string> tables;  // its top-level tables besides boom, crane, objective, constraint
  // Reads the kind's tables from the root table; `boom` is the file's [boom] (null when absent).
  std::function<std::unique_ptr<crane::CraneDefinition>(const crane::ParameterTable& root,
                                                        const rfe::BeamSpec* boom)>
      load;
};

// Every registered kind, the built-in ones first. Thread-safe.
std::vector<CraneKindEntry> CraneKinds();
// The entry of `kind`, or false.
bool FindCraneKind(std::string_view kind, CraneKindEntry* entry);
// Registers a kind at run time (e.g. a test's own crane). Throws std::invalid_argument when the
// name is empty or taken, or the entry has no loader.
void RegisterCraneKind(CraneKindEntry entry);

}  // namespace rfekit::io
