#include "tools/io/crane_kinds.h"

#include <mutex>
#include <stdexcept>

#include "crane/aframe/aframe_crane.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/telescopic/telescopic_crane.h"

namespace rfekit::io {
namespace {

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

std::vector<CraneKindEntry>& Registry() {
  // The built-in kinds: one line each.
  static std::vector<CraneKindEntry> kinds = {
      {"onshore", "boom crane on the quay lifting a load off a heaving ship deck (part I)",
       crane::onshore::OnshoreTables(), crane::onshore::LoadOnshoreCrane},
      {"aframe", "A-frame on a heaving, pitching vessel holding its load still (part II)",
       crane::aframe::AFrameTables(), crane::aframe::LoadAFrameCrane},
      {"telescopic",
       "telescopic truck crane slewing its load to a target with no residual sway (part II)",
       crane::telescopic::TelescopicTables(), crane::telescopic::LoadTelescopicCrane},
  };
  return kinds;
}

}  // namespace

std::vector<CraneKindEntry> CraneKinds() {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  return Registry();
}

bool FindCraneKind(std::string_view kind, CraneKindEntry* entry) {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const CraneKindEntry& e : Registry()) {
    if (e.kind == kind) {
      *entry = e;
      return true;
    }
  }
  return false;
}

void RegisterCraneKind(CraneKindEntry entry) {
  if (entry.kind.empty()) throw std::invalid_argument("RegisterCraneKind: the kind needs a name");
  if (!entry.load) throw std::invalid_argument("RegisterCraneKind: kind '" + entry.kind + "' has no loader");
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const CraneKindEntry& e : Registry()) {
    if (e.kind == entry.kind) {
      throw std::invalid_argument("RegisterCraneKind: kind '" + entry.kind + "' is registered already");
    }
  }
  Registry().push_back(std::move(entry));
}

}  // namespace rfekit::io
