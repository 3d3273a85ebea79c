#pragma once
// Outputs that are never half-written (docs/reliability.md): every file goes to a temporary name
// in its destination folder and is renamed over the destination only when complete. An
// interrupted run (SIGINT, SIGTERM) removes its temporary files and leaves earlier results intact.

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rfekit::io {

// Installs SIGINT/SIGTERM handlers that remove the temporary files of writes in progress and
// exit with status 128 + signal, and ignores SIGXFSZ (a file-size limit then fails the write with
// EFBIG, reported like any write error). Called once by main().
void InstallInterruptHandlers();

// Registers a temporary file (and optionally the child process writing it) with the interrupt
// handler for the lifetime of the guard: on SIGINT/SIGTERM the child is killed and the file
// removed. For temporaries written by other programs (gnuplot draws into one).
class PendingTemporary {
 public:
  explicit PendingTemporary(const std::filesystem::path& path);
  ~PendingTemporary();
  PendingTemporary(const PendingTemporary&) = delete;
  PendingTemporary& operator=(const PendingTemporary&) = delete;
  void SetWriter(int pid);  // the child process writing the file; 0 = none

 private:
  int slot_;
};

// Writes `content` to `path` atomically (temporary file in the same folder, fsync, rename).
// Creates the parent folder when missing. Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// A fresh temporary name for a write to `path`: ".NAME.tmp.PID.N" in the same folder (same file
// system, so the final rename is atomic), N unique in the process, so threads writing the same
// file at once never share a temporary (the last rename wins, each file whole). Thread-safe;
// the interrupt handler's registry of temporaries is too.
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);

// Writes `json` (pretty, 2 spaces, trailing newline) atomically.
void WriteJsonAtomically(const std::filesystem::path& path, const nlohmann::json& json);

// Creates `dir` (and parents); throws std::runtime_error naming it when that fails.
void EnsureDirectory(const std::filesystem::path& dir);

// Checks that files can be written into `dir` (or, when it does not exist yet, into the nearest
// existing ancestor a later write would create it in), by a probe temporary removed at once;
// creates nothing. Commands call it before any work, so an unwritable --out is reported at once,
// not after the computation. Throws std::runtime_error naming the folder and the reason.
void CheckWritableDirectory(const std::filesystem::path& dir);

// Provenance common to every summary.json: rfekit version, machine (host, CPU model, cores),
// start time (UTC, ISO 8601).
nlohmann::json Provenance();

// Formats a double in the shortest form that reads back to the same value (CSV output).
std::string FormatDouble(double value);

}  // namespace rfekit::io
