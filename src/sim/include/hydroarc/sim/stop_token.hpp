#pragma once
// Stopping a closed loop from outside it: a StopToken reads a flag that a
// signal handler (the CLI's, io/run_directory.hpp) or any other owner sets, and
// the loop (closed_loop.hpp) reads the token every kStopCheckSamples samples
// and throws Interrupted. A default token never stops. The flag is a
// lock-free std::atomic<int>, so that a signal handler may set it
// (async-signal-safe) and worker threads may read it.

#include <atomic>
#include <stdexcept>
#include <string>

namespace hydroarc {

/// The run was stopped (a signal: SIGINT, SIGTERM, or another owner's code);
/// the CLI's exit code is 128 + signo.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signo);
  int signo() const { return signo_; }

 private:
  int signo_;
};

class StopToken {
 public:
  static_assert(std::atomic<int>::is_always_lock_free, "a signal handler sets the flag");
  StopToken() = default;
  /// A token that stops once *flag != 0 (its value is the signal number).
  explicit StopToken(const std::atomic<int>* flag) : flag_(flag) {}
  /// This token that also stops once *other != 0 (e.g. a stop that reached
  /// another rank of a campaign, beside this process's signal handlers).
  StopToken orWhen(const std::atomic<int>* other) const noexcept {
    StopToken t = *this;
    t.other_ = other;
    return t;
  }
  /// The flag's value (or the other's): 0 while no stop is requested.
  int signal() const noexcept {
    const int s = flag_ != nullptr ? flag_->load(std::memory_order_relaxed) : 0;
    return s != 0 || other_ == nullptr ? s : other_->load(std::memory_order_relaxed);
  }
  bool requested() const noexcept { return signal() != 0; }
  /// Throws Interrupted if a stop is requested.
  void throwIfRequested() const {
    if (const int s = signal(); s != 0) throw Interrupted(s);
  }

 private:
  const std::atomic<int>* flag_ = nullptr;
  const std::atomic<int>* other_ = nullptr;
};

/// The closed loop reads its token once every this many control samples:
/// 1024 samples are 0.1 s of a 10 kHz loop, a few ms of wall time.
inline constexpr long kStopCheckSamples = 1024;

}  // namespace hydroarc
