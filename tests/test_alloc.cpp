// Proves the real-time claim: after construction and reset, a controller step
// performs no heap allocation. Every operator new in this binary is counted.
#include <gtest/gtest.h>

// The replaced operator new/delete below pair malloc with free; GCC's
// -Wmismatched-new-delete cannot see that once they are inlined (-O2).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <dlfcn.h>
#include <pthread.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/control/nnarc_dc.hpp"
#include "hydroarc/control/nnarc_state.hpp"
#include "hydroarc/control/pid.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_locks{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

// Every mutex lock in this binary is counted too: the executable's definition
// interposes the C library's, which it then forwards to.
extern "C" int pthread_mutex_lock(pthread_mutex_t* m) noexcept {
  using Fn = int (*)(pthread_mutex_t*);
  static const Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "pthread_mutex_lock"));
  if (real == nullptr) std::abort();
  g_locks.fetch_add(1, std::memory_order_relaxed);
  return real(m);
}

using namespace hydroarc;

TEST(RealTime, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  delete v;
  EXPECT_GT(g_allocations.load(), before);
}

TEST(RealTime, ControllerStepAndResetAllocateNothing) {
  for (RobustGainMode mode : {RobustGainMode::kConstant, RobustGainMode::kNonlinear}) {
    NnarcParams p;
    p.robust_gain = mode;
    NnarcController c(p);  // construction may allocate (matrix exponential, fits)
    const long before = g_allocations.load();
    c.reset(Measurement{0.0, 0.0, 0.0});
    double sum = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const double t = k * p.nominal.period_s;
      const ReferenceSample r{0.5 * std::sin(1.5 * t), 0.75 * std::cos(1.5 * t),
                              -1.125 * std::sin(1.5 * t), -1.6875 * std::cos(1.5 * t)};
      // A plausible measurement, including saturation and a bad value.
      const double theta = (k == 5000) ? std::nan("") : r.theta_rad + 1e-3 * std::sin(0.01 * k);
      sum += c.step(Measurement{t, theta, 1e6 * std::sin(0.003 * k)}, r).u_V;
    }
    EXPECT_EQ(g_allocations.load(), before);
    EXPECT_TRUE(std::isfinite(sum));
  }
}

// The other controllers under the same discipline: pid, arc, nnarc_dc and the
// upper bound nnarc_state (drc is NnarcController, covered above).
TEST(RealTime, BaselineControllersStepAndResetAllocateNothing) {
  PidController pid{NominalModel{}};
  ArcController arc{NominalModel{}};
  NnarcStateController state{NominalModel{}};
  NnarcDcController dc{NominalModel{}};
  Controller* all[] = {&pid, &arc, &state, &dc};
  const long before = g_allocations.load();
  double sum = 0.0;
  for (Controller* c : all) {
    c->reset(Measurement{0.0, 0.0, 0.0});
    for (int k = 0; k < 20000; ++k) {
      const double t = k * 1e-4;
      const ReferenceSample r{0.5 * std::sin(1.5 * t), 0.75 * std::cos(1.5 * t),
                              -1.125 * std::sin(1.5 * t), -1.6875 * std::cos(1.5 * t)};
      const double theta = (k == 5000) ? std::nan("") : r.theta_rad + 1e-3 * std::sin(0.01 * k);
      state.setTrueRate(t, r.dtheta_rad_s);
      const ValveCommand u = c->step(Measurement{t, theta, 1e6 * std::sin(0.003 * k)}, r);
      sum += u.u_V;
      (void)c->estimates();
    }
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

// A summary-only run (simulateSummary: what the tuner, the comparison and
// campaigns run) allocates in its set-up only: as many allocations for 3 s as
// for 1 s, for every controller, with the noise, delay and spool-lag paths on.
TEST(RealTime, SummaryRunAllocatesNothingPerSample) {
  const auto allocationsOf = [](Scenario sc, double duration_s) {
    sc.simulation.duration_s = duration_s;
    sc.simulation.window_start_s = 0.5;
    const long before = g_allocations.load();
    const RunSummary s = simulateSummary(sc);
    const long n = g_allocations.load() - before;
    EXPECT_EQ(s.samples, sampleCount(sc));
    EXPECT_FALSE(diverged(s)) << divergence(s);
    return n;
  };
  for (ControllerType t : kAllControllerTypes) {
    SCOPED_TRACE(std::string(controllerName(t)));
    Scenario sc;
    sc.controller.type = t;
    sc.disturbance.noise_std_Nm = 2.0;
    sc.sensors.pressure_noise_std_Pa = 1e4;
    sc.simulation.computation_delay_samples = 2;
    sc.plant.valve_time_constant_s = 1e-3;
    const long one = allocationsOf(sc, 1.0);
    EXPECT_GT(one, 0);  // the set-up allocates (the counter sees it)
    EXPECT_EQ(allocationsOf(sc, 3.0), one);
  }
}

// No exception can leave a step: every controller's step is noexcept (a throw
// inside would terminate, never unwind into the loop).
static_assert(noexcept(std::declval<Controller&>().step(Measurement{}, ReferenceSample{})));
static_assert(noexcept(std::declval<NnarcController&>().step(Measurement{}, ReferenceSample{})));
static_assert(noexcept(std::declval<NnarcDcController&>().step(Measurement{}, ReferenceSample{})));

TEST(RealTime, LockCounterSeesLocks) {
  std::mutex m;
  const long before = g_locks.load();
  m.lock();
  m.unlock();
  EXPECT_GT(g_locks.load(), before);
}

TEST(RealTime, ControllerStepsTakeNoLock) {
  NnarcController nn{NominalModel{}};
  PidController pid{NominalModel{}};
  ArcController arc{NominalModel{}};
  NnarcDcController dc{NominalModel{}};
  Controller* all[] = {&nn, &pid, &arc, &dc};
  for (Controller* c : all) c->reset(Measurement{0.0, 0.0, 0.0});
  const long before = g_locks.load();
  double sum = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 1e-4;
    const ReferenceSample r{0.5 * std::sin(1.5 * t), 0.75 * std::cos(1.5 * t),
                            -1.125 * std::sin(1.5 * t), -1.6875 * std::cos(1.5 * t)};
    for (Controller* c : all)
      sum += c->step(Measurement{t, r.theta_rad, 1e6 * std::sin(0.003 * k)}, r).u_V;
  }
  EXPECT_EQ(g_locks.load(), before);
  EXPECT_TRUE(std::isfinite(sum));
}
