#include "tools/io/output.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "rfekit/version.h"

namespace rfekit::io {
namespace {

// Temporary files being written, for removal from a signal handler (async-signal-safe: fixed
// storage, lock-free atomics, unlink and _exit only). A slot is claimed (kFree -> kClaimed) before
// its path is copied and published (kReady) after, so two threads registering at once never
// share a slot, and the handler only reads paths that are complete.
constexpr int kMaxPendingFiles = 64;
constexpr int kMaxPathLength = 4096;
enum SlotState : int { kFree = 0, kClaimed = 1, kReady = 2 };
struct PendingFile {
  std::atomic<int> state{kFree};
  std::atomic<int> writer{0};  // pid of a child process writing the file, 0 if none
  char path[kMaxPathLength] = {};
};
std::array<PendingFile, kMaxPendingFiles> g_pending;
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

// Unique suffix of each temporary in this process (threads writing the same file at once).
std::atomic<unsigned long> g_temporary_counter{0};

int RegisterPending(const std::string& path) {
  if (path.size() + 1 > kMaxPathLength) return -1;
  for (int i = 0; i < kMaxPendingFiles; ++i) {
    int expected = kFree;
    if (g_pending[i].state.compare_exchange_strong(expected, kClaimed)) {
      std::memcpy(g_pending[i].path, path.c_str(), path.size() + 1);
      g_pending[i].state.store(kReady);
      return i;
    }
  }
  return -1;
}

void UnregisterPending(int slot) {
  if (slot >= 0) {
    g_pending[slot].writer.store(0);
    g_pending[slot].state.store(kFree);
  }
}

extern "C" void HandleInterrupt(int signal_number) {
  for (auto& p : g_pending) {
    if (p.state.load() != kReady) continue;
    const int writer = p.writer.load();
    if (writer > 0) {
      ::kill(writer, SIGKILL);
      ::waitpid(writer, nullptr, 0);
    }
    ::unlink(p.path);
  }
  static const char kMessage[] = "\nrfekit: interrupted; partial outputs removed\n";
  [[maybe_unused]] auto ignored = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  ::_exit(128 + signal_number);
}

}  // namespace

PendingTemporary::PendingTemporary(const std::filesystem::path& path)
    : slot_(RegisterPending(path.string())) {}

PendingTemporary::~PendingTemporary() { UnregisterPending(slot_); }

void PendingTemporary::SetWriter(int pid) {
  if (slot_ >= 0) g_pending[slot_].writer.store(pid);
}

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = HandleInterrupt;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  // A file-size limit (ulimit -f) must end in a clear write error (EFBIG: "File too large"), not
  // in SIGXFSZ killing the process with its temporaries left behind.
  ::signal(SIGXFSZ, SIG_IGN);
}

void EnsureDirectory(const std::filesystem::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder '" + dir.string() + "': " + ec.message());
}

void CheckWritableDirectory(const std::filesystem::path& dir) {
  // The nearest folder that exists: `dir` itself, or the ancestor the later write would create
  // `dir` in. Nothing is created (a run that fails later leaves no empty folder behind).
  std::filesystem::path existing = dir.empty() ? std::filesystem::path(".") : dir;
  std::error_code ec;
  while (!std::filesystem::exists(existing, ec)) {
    if (!existing.has_parent_path() || existing.parent_path() == existing) {
      existing = ".";
      break;
    }
    existing = existing.parent_path();
  }
  if (!std::filesystem::is_directory(existing, ec)) {
    throw std::runtime_error("cannot write into folder '" + dir.string() + "': '" +
                             existing.string() + "' is not a folder");
  }
  // A probe temporary, removed at once (permissions alone do not tell: root ignores them, a
  // read-only file system does not).
  const std::filesystem::path probe = TemporaryPathFor(existing / "write-check");
  const int slot = RegisterPending(probe.string());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    UnregisterPending(slot);
    throw std::runtime_error("cannot write into folder '" + dir.string() + "': " + why);
  }
  ::close(fd);
  ::unlink(probe.c_str());
  UnregisterPending(slot);
}

std::filesystem::path TemporaryPathFor(const std::filesystem::path& path) {
  // Built with += rather than operator+ chains: GCC 12 warns (-Wrestrict, a known false positive)
  // on "." + std::string.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(g_temporary_counter.fetch_add(1));
  return path.parent_path() / name;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  EnsureDirectory(path.parent_path());
  const std::string tmp = TemporaryPathFor(path).string();
  const int slot = RegisterPending(tmp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    UnregisterPending(slot);
    throw std::runtime_error("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  size_t written = 0;
  bool ok = true;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    written += static_cast<size_t>(n);
  }
  const int saved_errno = errno;
  if (ok && ::fsync(fd) != 0) ok = false;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(ok ? errno : saved_errno);
    ::unlink(tmp.c_str());
    UnregisterPending(slot);
    throw std::runtime_error("cannot write '" + path.string() + "': " + why);
  }
  UnregisterPending(slot);
}

void WriteJsonAtomically(const std::filesystem::path& path, const nlohmann::json& json) {
  WriteFileAtomically(path, json.dump(2) + "\n");
}

nlohmann::json Provenance() {
  nlohmann::json p;
  p["rfekit_version"] = kVersion;
  char host[256] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  std::string cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(colon + 2);
      break;
    }
  }
  p["machine"] = {{"host", host},
                  {"cpu", cpu},
                  {"cores", static_cast<int>(std::thread::hardware_concurrency())}};
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", &utc);
  p["started_utc"] = stamp;
  return p;
}

std::string FormatDouble(double value) {
  char buffer[32];
  // Shortest representation that reads back to the same double.
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace rfekit::io
