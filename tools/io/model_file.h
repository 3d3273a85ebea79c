#pragma once
// Model files (every key in docs/model-files.md): TOML read with toml++. The file's
// [crane] kind names its crane kind ("onshore" when absent); the registry (crane_kinds.h) maps the
// kind to the loader in the kind's folder under crane/, which reads its tables through the
// crane::ParameterTable that this layer implements. Common to every kind and read here: [boom]
// (the RFE beam), [objective] and [[constraint]] (changes to the kind's default criteria).
//
// Every problem throws io::InputError naming file:line:col of the offending value, the key path,
// what was expected (with its unit) and what was found. Unknown keys are errors at every level,
// with the nearest known key as a hint.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "crane/crane_definition.h"
#include "rfe/beam.h"

namespace rfekit::io {

// The text of examples/onshore.toml, embedded at build time (generated file, see
// cmake/embed_text.cmake), and the source names errors carry.
extern const char* const kBuiltinModelToml;
inline constexpr std::string_view kBuiltinSourceName = "built-in";
inline constexpr std::string_view kStringSourceName = "<string>";

// A loaded model file.
struct LoadedModel {
  std::string source;  // the path, "built-in" or the given source name
  std::string text;    // the file's text (for reports and provenance)
  std::shared_ptr<const crane::CraneDefinition> crane;
};

// A whole crane model, validated key by key and by its kind's consistency checks.
LoadedModel LoadModel(const std::filesystem::path& path);
LoadedModel LoadModelFromString(std::string_view text,
                                std::string_view source_name = kStringSourceName);
// The built-in default model (kBuiltinModelToml, source name "built-in").
LoadedModel LoadBuiltinModel();

// The [boom] table of a model file (for `rfekit modes`). The file may hold [boom] alone or a
// whole crane; the other top-level tables are only checked to be tables. Throws InputError when
// [boom] is missing or invalid.
rfe::BeamSpec LoadBeamSpec(const std::filesystem::path& path);
rfe::BeamSpec LoadBeamSpecFromString(std::string_view text,
                                     std::string_view source_name = kStringSourceName);

// True when the file holds any top-level table besides [boom] (i.e. it describes a crane, not a
// boom alone). Parses the file (TOML syntax errors throw InputError) but validates nothing else.
bool ModelHasCrane(const std::filesystem::path& path);
bool ModelHasCraneFromString(std::string_view text,
                             std::string_view source_name = kStringSourceName);

}  // namespace rfekit::io
