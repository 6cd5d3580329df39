#pragma once
// A run directory is published whole or not at all (docs/outputs.md): everything
// is written into a fresh sibling `.NAME.tmp.<pid>` and renamed onto NAME at the
// end, under an flock on `.NAME.lock` that refuses a second concurrent run.
// SIGINT / SIGTERM are recorded by the handlers here: the loop stops between
// samples, the temporary directory is removed and the previous contents stay
// (exit 128 + signal). A run whose files would not fit in the free space is
// refused first.

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>

#include "hydroarc/sim/stop_token.hpp"

namespace hydroarc {

/// The time series would not fit in the target file system (a bad-input
/// error: nothing was written; the message has the estimate, the free space
/// and the hint to raise output.decimation).
class InsufficientSpace : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Installs handlers for SIGINT and SIGTERM that only record the signal
/// (checked by throwIfStopped between samples), and ignores SIGXFSZ so that
/// a file-size limit is a write error with a message, not a kill.
void installStopHandlers();
/// The signal received since installStopHandlers (0: none).
int stopSignal();
/// A token over the signal handlers' flag, for the closed loops a command runs
/// (compare, tune): they stop within kStopCheckSamples samples of a signal.
StopToken signalStopToken();
/// Throws Interrupted if a signal was received.
void throwIfStopped();

/// Throws InsufficientSpace if `bytes` exceed the free space (std::filesystem::space)
/// of the file system that will hold `out_dir` (its nearest existing ancestor).
void checkFreeSpace(const std::string& out_dir, std::uintmax_t bytes);

/// The files a run directory may hold from an earlier run: the run's outputs
/// and what `hydroarc plot` writes there. Anything else makes RunDirectory
/// refuse to replace the directory.
bool isRunDirectoryFile(const std::string& name);
/// Whether `name` is one of `known` (a writer's temporary of one is its own
/// too: RunDirectory checks temporaryBase(name) as well).
bool isOneOf(const std::string& name, std::span<const char* const> known);
/// A field of the results schema as runs.csv and comparison.csv write it: a
/// real in shortest round-trip form, a count in digits.
std::string summaryFieldText(double v);
std::string summaryFieldText(long v);
/// The file a writer's temporary stands for: ".NAME.tmp.<pid>" (C++) and
/// ".NAME.<pid>.<hex>.tmp" (hydroarc.plot) give NAME; anything else "".
std::string temporaryBase(const std::string& name);

/// A run directory being written. The constructor takes the lock, checks that
/// an existing directory holds only run files, and creates the temporary
/// sibling; publish() renames it onto the directory (the earlier contents,
/// figures and report included, are removed); the destructor removes the
/// temporary directory if it was not published and releases the lock. Errors
/// are std::runtime_error naming the path and the operating system's reason.
class RunDirectory {
 public:
  /// Which names an existing directory may hold (the files this kind of
  /// directory is made of); isRunDirectoryFile for a run's.
  using OwnFile = bool (*)(const std::string& name);
  explicit RunDirectory(const std::string& out_dir, OwnFile own_file = isRunDirectoryFile);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  /// Where the files go until publish().
  const std::filesystem::path& tempDir() const { return temp_; }
  const std::filesystem::path& finalDir() const { return final_; }
  /// Writes a whole small file into the temporary directory.
  void writeFile(const std::string& name, const std::string& content) const;
  /// Publishes the directory (SIGINT/SIGTERM are held back while it renames).
  /// Throws Interrupted, publishing nothing, if a signal arrived before.
  void publish();

 private:
  void releaseLock();
  std::filesystem::path final_;
  std::filesystem::path temp_;
  std::filesystem::path lock_path_;
  int lock_fd_ = -1;
  bool published_ = false;
};

}  // namespace hydroarc
