#pragma once
// Model files (DESIGN.md 4, 5.1; every key in docs/model-files.md): TOML read with toml++ and
// validated into the plain data structs rfe::BeamSpec and crane::OnshoreCraneParams. Every
// problem throws tools::InputError naming file:line:col of the offending value, the key path,
// what was expected (with its unit) and what was found. Unknown keys are errors at every level,
// with the nearest known key as a hint.
//
// Defaults: a key absent from the file keeps the default of its struct (the MODELS.md 4.4
// proposals). A file without [boom] gets OnshoreCraneParams::DefaultBoom(); a file with [boom]
// describes the whole boom (BeamSpec defaults for what it leaves out: 20 elements, no damping,
// no point masses) and needs at least one [[boom.section]] with length, EI and mass_per_length.

#include <filesystem>
#include <string>
#include <string_view>

#include "crane/onshore_params.h"
#include "rfe/beam.h"

namespace rfekit::tools {

// The text of examples/onshore.toml, embedded at build time (generated file, see
// cmake/embed_text.cmake), and the source name its errors carry.
extern const char* const kBuiltinModelToml;
inline constexpr std::string_view kBuiltinSourceName = "built-in";
inline constexpr std::string_view kStringSourceName = "<string>";

// The [boom] table of a model file (for `rfekit modes`). The file may hold [boom] alone or a
// whole crane; the other top-level tables are only checked to be known names, their contents
// are not validated here. Throws InputError when [boom] is missing or invalid.
rfe::BeamSpec LoadBeamSpec(const std::filesystem::path& path);
rfe::BeamSpec LoadBeamSpecFromString(std::string_view text,
                                     std::string_view source_name = kStringSourceName);

// A whole onshore crane model, validated key by key and for physical consistency at phi0
// (luffing-rope moment arm, deck below the boom tip, drum away from the tip, y_min below the tip).
crane::OnshoreCraneParams LoadOnshoreModel(const std::filesystem::path& path);
crane::OnshoreCraneParams LoadOnshoreModelFromString(
    std::string_view text, std::string_view source_name = kStringSourceName);

// The built-in default model (kBuiltinModelToml, source name "built-in").
crane::OnshoreCraneParams LoadBuiltinOnshoreModel();

// True when the file holds any top-level table besides [boom] (i.e. it describes a crane, not a
// boom alone). Parses the file (TOML syntax errors throw InputError) but validates nothing else.
bool ModelHasCrane(const std::filesystem::path& path);
bool ModelHasCraneFromString(std::string_view text,
                             std::string_view source_name = kStringSourceName);

}  // namespace rfekit::tools
