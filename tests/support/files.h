#pragma once
// Small file helpers shared by the tests.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace rfekit::testing {

// The whole file as bytes ("" when it cannot be opened).
inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace rfekit::testing
