#pragma once
// A progress line on stderr for long runs (docs/architecture.md): on a terminal rewritten in place
// at most ten times a second; into a file or a pipe (a log, CI) one whole line per forced update
// and at most one every ten seconds otherwise, so the log stays readable. Silenced by --quiet.
// Thread-safe.

#include <chrono>
#include <mutex>
#include <string>

namespace rfekit::cli {

class ProgressLine {
 public:
  explicit ProgressLine(bool quiet);
  ~ProgressLine() { Finish(); }

  // Shows `text` (rate-limited unless `force`).
  void Update(const std::string& text, bool force = false);
  // Ends the current line (if any) so that later output starts on a fresh line.
  void Finish();
  // Prints a whole message line on stderr (not rate-limited; silenced by quiet).
  void Message(const std::string& text);

 private:
  bool quiet_;
  bool terminal_;
  bool open_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
  size_t last_width_ = 0;
};

}  // namespace rfekit::cli
