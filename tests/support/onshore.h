#pragma once
// The onshore crane of a loaded model file, for tests that look at its parameters or build its
// models directly (tools/io/model_file.h loads any crane kind as a crane::CraneDefinition).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "crane/onshore/onshore_crane.h"
#include "crane/onshore/onshore_params.h"
#include "tools/io/model_file.h"

namespace rfekit::test {

// The onshore definition of a loaded model; throws std::logic_error when the file is of another
// kind (a test that expects the onshore crane should fail, not crash).
inline const crane::onshore::OnshoreCrane& OnshoreOf(const io::LoadedModel& model) {
  const auto* onshore = dynamic_cast<const crane::onshore::OnshoreCrane*>(model.crane.get());
  if (onshore == nullptr) {
    throw std::logic_error("model '" + model.source + "' is not an onshore crane");
  }
  return *onshore;
}

// Its parameters, by value (a LoadedModel is often a temporary).
inline crane::onshore::OnshoreCraneParams OnshoreParams(const io::LoadedModel& model) {
  return OnshoreOf(model).Params();
}

// The parameters of an onshore model file / text / the built-in model.
inline crane::onshore::OnshoreCraneParams LoadOnshoreParams(const std::filesystem::path& path) {
  return OnshoreParams(io::LoadModel(path));
}
inline crane::onshore::OnshoreCraneParams LoadOnshoreParamsFromString(
    std::string_view text, std::string_view source_name = io::kStringSourceName) {
  return OnshoreParams(io::LoadModelFromString(text, source_name));
}
inline crane::onshore::OnshoreCraneParams LoadBuiltinOnshoreParams() {
  return OnshoreParams(io::LoadBuiltinModel());
}

}  // namespace rfekit::test
