#pragma once
// Runs the rfekit binary (or any shell command) from a test and captures its exit code and output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace rfekit::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr, interleaved
};

// Runs `command` with /bin/sh, stderr merged into stdout.
inline CommandResult RunShell(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

// Runs `rfekit ARGS` (the binary of this build; RFEKIT_BINARY is set by tests/CMakeLists.txt).
inline CommandResult RunRfekit(const std::string& args) {
  return RunShell(std::string("'") + RFEKIT_BINARY + "' " + args);
}

}  // namespace rfekit::testing
