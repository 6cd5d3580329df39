// Controller-step latency and closed-loop throughput (Google Benchmark).
//   make bench
// NnarcStepLatency times each of 10^6 steps on its own (steady_clock, its own
// overhead ~20 ns included) and reports the median, 99th and 99.9th
// percentiles as counters [ns]. PaperScenario (the full time series, stored)
// and PaperSummary (simulateSummary: the summary alone, what the tuner, the
// comparison and campaigns run) report the real-time factor and the paper
// runs per second of CPU time, i.e. per core (runs_per_s_core).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/plant_simulator.hpp"

using namespace hydroarc;

namespace {

// A plausible, changing measurement: the controller's guard would (rightly)
// flag a bit-identical pressure as a stuck transducer and time only its
// safe-state path.
Measurement meas(double t, const ReferenceSample& r) {
  return Measurement{t, r.theta_rad + 1e-5 * std::sin(300.0 * t), -8e5 + 2e4 * std::sin(7.0 * t)};
}

ReferenceSample ref(double t) {
  const double a = 0.5, w = 1.5707963267948966;
  return ReferenceSample{a * std::sin(w * t), a * w * std::cos(w * t), -a * w * w * std::sin(w * t),
                         -a * w * w * w * std::cos(w * t)};
}

void NnarcStepMean(benchmark::State& state) {
  const NominalModel p;
  NnarcController c(p);
  c.reset(Measurement{});
  long k = 0;
  std::uint32_t status = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k++) * p.period_s;
    const ReferenceSample r = ref(t);
    const ValveCommand cmd = c.step(meas(t, r), r);
    status |= cmd.status;
    benchmark::DoNotOptimize(cmd);
  }
  if (status & kStatusSafeState) state.SkipWithError("the benchmark hit the safe state");
}
BENCHMARK(NnarcStepMean);

void NnarcStepLatency(benchmark::State& state) {
  const long n = state.range(0);
  std::vector<double> ns(static_cast<std::size_t>(n));
  // Inputs precomputed so only the step is timed.
  std::vector<ReferenceSample> refs(static_cast<std::size_t>(n));
  const NominalModel p;
  for (long k = 0; k < n; ++k)
    refs[static_cast<std::size_t>(k)] = ref(static_cast<double>(k) * p.period_s);
  std::vector<Measurement> ms(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ms[i] = meas(static_cast<double>(k) * p.period_s, refs[i]);
  }
  std::uint32_t status = 0;
  for (auto _ : state) {
    NnarcController c(p);
    c.reset(Measurement{});
    for (long k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const auto t0 = std::chrono::steady_clock::now();
      const ValveCommand cmd = c.step(ms[i], refs[i]);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(cmd);
      status |= cmd.status;
      ns[i] = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
  }
  if (status & kStatusSafeState) state.SkipWithError("the benchmark hit the safe state");
  std::sort(ns.begin(), ns.end());
  const auto pct = [&](double q) {
    return ns[static_cast<std::size_t>(q * static_cast<double>(n - 1))];
  };
  state.counters["p50_ns"] = pct(0.5);
  state.counters["p99_ns"] = pct(0.99);
  state.counters["p999_ns"] = pct(0.999);
  state.counters["max_ns"] = ns.back();
  state.counters["steps"] = static_cast<double>(n);
}
BENCHMARK(NnarcStepLatency)->Arg(1000000)->Iterations(1)->Unit(benchmark::kMillisecond);

// Counters of a benchmark that runs one paper scenario per iteration. Rates
// are per second of the process's CPU time: on a loaded machine they are the
// runs per second one core gives.
void paperCounters(benchmark::State& state, const Scenario& sc) {
  const auto runs = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] =
      benchmark::Counter(sc.simulation.duration_s * runs, benchmark::Counter::kIsRate);
  state.counters["runs_per_s_core"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
}

void PaperScenario(benchmark::State& state) {
  Scenario sc;  // the built-in defaults are the paper scenario
  for (auto _ : state) {
    NnarcController c(sc.controller.nominal, sc.controller.nnarc);
    benchmark::DoNotOptimize(simulate(sc, c));
  }
  paperCounters(state, sc);
}
BENCHMARK(PaperScenario)->Unit(benchmark::kMillisecond);

void PaperSummary(benchmark::State& state) {
  Scenario sc;
  for (auto _ : state) benchmark::DoNotOptimize(simulateSummary(sc));
  paperCounters(state, sc);
}
BENCHMARK(PaperSummary)->Unit(benchmark::kMillisecond);

// The plant side of one paper control period alone (sensors, disturbance, 10
// RK4 steps), with the command of a plausible run: the part of PaperSummary
// that is not the controller. Per period [ns].
void PaperPlantPeriod(benchmark::State& state) {
  const Scenario sc;
  PlantSimulator plant(sc);
  long k = 0;
  for (auto _ : state) {
    if (++k == sampleCount(sc)) {  // stay within the paper run's time span
      plant.reset();
      k = 0;
    }
    const double t = plant.time();
    benchmark::DoNotOptimize(plant.advance(0.4 * std::sin(1.5707963267948966 * t) + 0.05));
  }
}
BENCHMARK(PaperPlantPeriod);

}  // namespace

BENCHMARK_MAIN();
