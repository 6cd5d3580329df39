#include "hydroarc/eval/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

namespace hydroarc {
namespace {

unsigned machineCores() {
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace

unsigned resolveThreads(unsigned requested, std::size_t work) {
  const unsigned cores = machineCores();
  unsigned n = requested > 0 ? std::min(requested, cores) : cores;
  if (work < n) n = static_cast<unsigned>(std::max<std::size_t>(1, work));
  return n;
}

std::string describeThreads(unsigned requested, std::size_t work, unsigned ran) {
  const unsigned n = resolveThreads(requested, work);
  if (ran != 0 && ran < n) {
    // Said, not hidden: the work was shared by the threads that started.
    return std::to_string(ran) + (ran == 1 ? " thread" : " threads") + " (the system refused " +
           std::to_string(n - ran) + " of the " + std::to_string(n) + " threads asked for)";
  }
  std::string s = std::to_string(n) + (n == 1 ? " thread" : " threads");
  if (requested > n && work > 0) {
    // The work's cap when it is the tighter one; the machine's otherwise.
    s += " (--threads " + std::to_string(requested) + " capped at ";
    if (work <= machineCores()) {
      s += work == 1 ? "the 1 run to do)" : "the " + std::to_string(work) + " runs to do)";
    } else {
      s += "the machine's " + std::to_string(machineCores()) +
           (machineCores() == 1 ? " core)" : " cores)");
    }
  }
  return s;
}

unsigned runOnThreads(unsigned count, const std::function<void()>& worker) {
  std::vector<std::thread> pool;
  try {
    pool.reserve(count > 0 ? count - 1 : 0);
    for (unsigned t = 1; t < count; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    // Out of threads (EAGAIN): the ones started and this one do the work.
  } catch (const std::bad_alloc&) {
  }
  worker();  // the calling thread works too
  for (auto& th : pool) th.join();
  return static_cast<unsigned>(pool.size()) + 1;
}

unsigned parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn) {
  if (n == 0) return 0;
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const unsigned ran = runOnThreads(resolveThreads(threads, n), worker);
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return ran;
}

}  // namespace hydroarc
