#pragma once
// Threads for independent work: the thread count a job gets, the thread start
// (runOnThreads, under the study engine's runner and parallelFor) and a loop
// over indices for work that is not a study's runs (the tuner's searches).
// Every index runs exactly once, on whichever thread takes it; callers write
// the result of index i to slot i only, so the outcome cannot depend on the
// thread count or on scheduling.

#include <cstddef>
#include <functional>
#include <string>

namespace hydroarc {

/// The threads a job of `work` items gets: `requested` (0 = every core),
/// capped at the machine's cores and at the work (at least 1). More threads
/// than cores only share them, and the system may refuse to start very many.
unsigned resolveThreads(unsigned requested, std::size_t work);

/// "N threads", and when the request was capped, why: for the commands' lines.
/// `ran` (if not 0): the threads that really ran (runOnThreads), said when the
/// system refused some.
std::string describeThreads(unsigned requested, std::size_t work, unsigned ran = 0);

/// Runs worker() on `count` threads, the calling thread one of them, and joins
/// them all. A thread the system refuses to start is not an error: the others
/// share the work (every worker takes items until none is left). Returns the
/// number of threads that ran.
unsigned runOnThreads(unsigned count, const std::function<void()>& worker);

/// Runs fn(i) for i in [0, n) on resolveThreads(threads, n) threads: jobs
/// that are not runs of a study (the tuner's searches; simulations go through
/// runStudy, eval/study.hpp). If some
/// fn(i) throw, the exception of the lowest such i is rethrown after every
/// thread has joined. Returns the threads that ran (runOnThreads).
unsigned parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn);

}  // namespace hydroarc
