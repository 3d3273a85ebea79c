#include "tools/cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace rfekit::cli {

ProgressLine::ProgressLine(bool quiet) : quiet_(quiet), terminal_(isatty(fileno(stderr)) == 1) {}

void ProgressLine::Update(const std::string& text, bool force) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!terminal_) {
    if (!force && last_ != std::chrono::steady_clock::time_point{} &&
        now - last_ < std::chrono::seconds(10))
      return;
    last_ = now;
    std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
    return;
  }
  if (!force && open_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  std::string line = "\r" + text;
  if (text.size() < last_width_) line += std::string(last_width_ - text.size(), ' ');
  last_width_ = text.size();
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  open_ = true;
}

void ProgressLine::Finish() {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_) std::fputs("\n", stderr);
  open_ = false;
  last_width_ = 0;
}

void ProgressLine::Message(const std::string& text) {
  Finish();
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(stderr, "%s\n", text.c_str());
}

}  // namespace rfekit::cli
