#pragma once
// Map files (docs/map.md): the map of base functions in one HDF5 file written with the HDF5 C
// API, and the node store of a build in progress (one small JSON file per finished node in the
// sidecar folder MAP.h5.nodes/, each written atomically), from which `--resume` continues.
//
// Only one process writes the HDF5 file (rank 0 under MPI), to a temporary name renamed when
// complete (output.h), so an interrupted build never leaves a half-written map.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/study/map.h"

namespace rfekit::io {

// Everything a map file holds.
struct MapContents {
  study::MapGrid grid;
  study::MapDecisionLayout layout;
  std::vector<study::MapNodeResult> nodes;  // all of them, in node order
  bool verified = false;                    // the optima were replayed on the full model
  std::string rfekit_version, created;      // created: UTC, ISO 8601
  std::string model_source, model_text, model_hash;  // the model file before any axis value
  nlohmann::json options;                   // the study options in effect
  std::string settings_hash;                // of model text, axes and options (the node store's)
};

// Writes `contents` to `path` atomically. Throws std::runtime_error naming the path on failure.
void WriteMapFile(const std::filesystem::path& path, const MapContents& contents);

// Reads a map file. Throws io::InputError naming the file and the missing or malformed dataset.
MapContents ReadMapFile(const std::filesystem::path& path);

// --- node store of a build in progress ---------------------------------------------------------

// MAP.h5 -> MAP.h5.nodes
std::filesystem::path NodeStoreFolder(const std::filesystem::path& map_path);

// Prepares the node store for a build whose settings hash is `settings_hash` (with `settings`
// kept beside it for people). Fresh build (!resume): removes an earlier store and starts an
// empty one. Resume: keeps the store when its settings hash matches; throws io::InputError
// naming both hashes when it was made with other settings (model, axes or options); starts an
// empty one when there is none.
void PrepareNodeStore(const std::filesystem::path& folder, const std::string& settings_hash,
                      const nlohmann::json& settings, bool resume);

// One node as JSON (also the form ranks send to rank 0 under MPI): doubles in their shortest
// exact form, NaN as null. NodeFromJson throws std::runtime_error for a malformed object.
nlohmann::json NodeJson(const study::MapNodeResult& node, const study::MapDecisionLayout& layout);
study::MapNodeResult NodeFromJson(const nlohmann::json& j, study::MapDecisionLayout* layout);

// Writes one finished node into the store atomically (node-NNNNNNNN.json).
void WriteNodeFile(const std::filesystem::path& folder, const std::string& settings_hash,
                   const study::MapNodeResult& node, const study::MapDecisionLayout& layout);

// The nodes in the store (by node number) with their layouts; files of another settings hash
// or of a node outside [0, node_count) are refused with io::InputError.
std::map<std::int64_t, study::MapNodeResult> ReadNodeStore(
    const std::filesystem::path& folder, const std::string& settings_hash,
    std::int64_t node_count, std::map<std::int64_t, study::MapDecisionLayout>* layouts);

}  // namespace rfekit::io
