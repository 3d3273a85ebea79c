#pragma once
// Small file helpers shared by the tests.

#include <unistd.h>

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

// A folder of this test process under the temporary directory, "rfekit_<prefix>_<name>_<pid>"
// (ctest runs the tests of one file in parallel processes), removed if it exists and created
// again when `create`.
inline std::filesystem::path FreshTempDir(const std::string& prefix, const std::string& name,
                                          bool create) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("rfekit_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  if (create) std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace rfekit::testing
