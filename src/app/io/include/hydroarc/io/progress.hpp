#pragma once
// Progress of long commands (compare, tune, sweeps). On a terminal: one bar
// redrawn in place with an estimate of the time left; otherwise (CI logs,
// pipes): a plain line at every 10 % step, and at least every logInterval()
// (10 s) while work finishes (a long campaign is never silent for hours).
// Thread-safe: workers call advance().

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace hydroarc {

class Progress {
 public:
  /// `tty` < 0 detects whether `out` is a terminal; 0 / 1 force plain / bar.
  Progress(std::string label, long total, std::FILE* out = stderr, int tty = -1);
  /// The same, for work that began at `start` (the rate and the time left count from it).
  Progress(std::string label, long total, std::FILE* out, int tty,
           std::chrono::steady_clock::time_point start);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(long n = 1);
  /// Prints the final line (idempotent; also done by the destructor).
  void finish();
  /// Prints the current state now (a line in a log, the bar on a terminal).
  void report();
  /// Ends without the final line (the work was stopped; a bar gets its newline).
  void cancel();

  /// "1m05s" style; exposed for tests.
  static std::string formatSeconds(double s);
  /// The longest gap between two plain lines while advance() is called.
  void setLogInterval(std::chrono::milliseconds interval) { log_interval_ = interval; }
  static constexpr std::chrono::milliseconds kLogInterval{10000};

 private:
  void print(bool final_line);

  std::string label_;
  long total_;
  long done_ = 0;
  std::FILE* out_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  std::chrono::steady_clock::time_point last_line_{};
  std::chrono::milliseconds log_interval_ = kLogInterval;
  std::mutex mu_;
};

}  // namespace hydroarc
