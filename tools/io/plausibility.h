#pragma once
// Plausibility warnings of a loaded model (crane/plausibility.h, docs/model-files.md), located at
// the key's line of the model file: "FILE:LINE:COL: warning: key 'load.mass': the load's mass is
// 15 kg, outside the usual 50 ... 1e+06 kg (is it in tonnes? the file takes kg)".

#include <string>
#include <vector>

#include "tools/io/model_file.h"

namespace rfekit::io {

// One line per note of the model's crane kind.
std::vector<std::string> PlausibilityWarnings(const LoadedModel& model);

// Throws io::InputError for the first note (`--strict`): the same text as an error, at the key.
void RequirePlausible(const LoadedModel& model);

}  // namespace rfekit::io
