#pragma once
// A minimal deterministic work pool for independent simulations: every index
// runs exactly once, on whichever thread takes it; callers write the result of
// index i to slot i only, so the outcome cannot depend on the thread count or
// on scheduling.

#include <cstddef>
#include <functional>

namespace hydroarc {

/// requested > 0: that many; 0: std::thread::hardware_concurrency() (at least 1).
unsigned resolveThreads(unsigned requested);

/// Runs fn(i) for i in [0, n) on min(threads, n) threads (threads resolved as
/// above). If some fn(i) throw, the exception of the lowest such i is rethrown
/// after every thread has joined.
void parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn);

}  // namespace hydroarc
