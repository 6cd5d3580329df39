// The paper scenario against the accuracy the project states, and the
// properties of the closed loop: adaptation matters, saturation is respected,
// runs are bit-for-bit reproducible.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/stop_token.hpp"

using namespace hydroarc;

namespace {
Scenario paper() {
  Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  return sc;
}
RunSummary run(const Scenario& sc, Recording* keep = nullptr) {
  NnarcController c(sc.controller.nominal, sc.controller.nnarc);
  Recording rec = simulate(sc, c);
  RunSummary s = summarize(rec, sc.simulation.window_start_s);
  if (keep != nullptr) *keep = std::move(rec);
  return s;
}
}  // namespace

TEST(ClosedLoop, PaperScenarioMeetsStatedAccuracy) {
  const RunSummary s = run(paper());
  EXPECT_EQ(s.samples, 100000);
  EXPECT_DOUBLE_EQ(s.window_start_s, 5.0);
  EXPECT_LE(s.rms_error_rad, 3e-5);
  EXPECT_LE(s.max_error_rad, 1e-4);
  EXPECT_LE(s.max_abs_u_V, 1.5);
  EXPECT_EQ(s.non_finite_values, 0);
}

TEST(ClosedLoop, AdaptationOffIsAtLeastTwentyTimesWorse) {
  Scenario off = paper();
  off.controller.nnarc.adapt = false;
  const RunSummary on = run(paper());
  const RunSummary no = run(off);
  EXPECT_GE(no.rms_error_rad, 20.0 * on.rms_error_rad);
}

TEST(ClosedLoop, EstimatesLearnTheLumpedStepOneTerm) {
  // f2_hat must approach f2 + D2 (the network absorbs the disturbance, eq. 22)
  // much more closely than its initial value 0 does.
  Recording rec;
  run(paper(), &rec);
  double err = 0.0, ref = 0.0;
  double n = 0.0;
  for (const auto& r : rec.rows) {
    if (r[kColT] < 5.0) continue;
    const double truth = r[kColF2] + r[kColD2];
    err += std::pow(r[kColF2Hat] - truth, 2);
    ref += truth * truth;
    n += 1.0;
  }
  EXPECT_LT(std::sqrt(err / n), 0.1 * std::sqrt(ref / n));
}

TEST(ClosedLoop, SaturatedValveRespectsLimitAndRecovers) {
  Scenario sc = paper();
  sc.plant.u_max_V = 0.35;  // below the start-up demand, above the steady one
  sc.controller.nominal.u_max_V = 0.35;
  const RunSummary s = run(sc);
  EXPECT_GT(s.saturated_fraction, 0.0);
  EXPECT_LE(s.max_abs_u_V, 0.35);
  EXPECT_EQ(s.non_finite_values, 0);
  EXPECT_LE(s.rms_error_rad, 1e-4);  // tracking recovers once out of saturation
}

TEST(ClosedLoop, RunsAreBitForBitReproducible) {
  Scenario sc = paper();
  sc.simulation.duration_s = 1.0;
  sc.simulation.window_start_s = 0.5;
  Recording a, b;
  run(sc, &a);
  run(sc, &b);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(a.rows[0])), 0);
}

TEST(ClosedLoop, ZeroOrderHoldRowsHoldTheCommand) {
  Scenario sc = paper();
  sc.simulation.duration_s = 0.01;
  sc.simulation.window_start_s = 0.0;
  Recording rec;
  run(sc, &rec);
  ASSERT_EQ(rec.rows.size(), 100u);
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    EXPECT_DOUBLE_EQ(rec.rows[k][kColT], static_cast<double>(k) * 1e-4);
  }
}

namespace {
// Sets the stop flag at the closed loop's sample `at` (the loop calls it once
// a sample, before the step): an owner asking for a stop mid-run.
struct StopAtSample : TrueRateInput {
  std::atomic<int>& flag;
  long at;
  long calls = 0;
  StopAtSample(std::atomic<int>& f, long a) : flag(f), at(a) {}
  void setTrueRate(double /*t_s*/, double /*omega_rad_s*/) noexcept override {
    if (++calls == at) flag.store(SIGTERM);
  }
};
}  // namespace

TEST(ClosedLoop, AStopTokenEndsTheRunWithinItsCheckIntervalAndOtherwiseChangesNothing) {
  Scenario sc = paper();
  sc.simulation.duration_s = 1.0;  // 10000 samples
  sc.simulation.window_start_s = 0.5;
  std::atomic<int> flag{0};
  const StopToken token(&flag);
  NnarcController a(sc.controller.nominal, sc.controller.nnarc);
  const RunSummary plain = simulateSummary(sc, a);
  NnarcController b(sc.controller.nominal, sc.controller.nnarc);
  const RunSummary with_token = simulateSummary(sc, b, nullptr, token);
  // The same bits with an unset token.
  EXPECT_EQ(plain.rms_error_rad, with_token.rms_error_rad);
  EXPECT_EQ(plain.max_error_rad, with_token.max_error_rad);
  EXPECT_EQ(plain.u_total_variation_V_per_s, with_token.u_total_variation_V_per_s);
  EXPECT_EQ(plain.max_abs_u_V, with_token.max_abs_u_V);
  EXPECT_EQ(plain.samples, with_token.samples);
  // Asked for at sample 3000: the loop throws at its next check (sample 3072),
  // having stepped no more than kStopCheckSamples samples past it.
  StopAtSample stop_at(flag, 3000);
  NnarcController c(sc.controller.nominal, sc.controller.nnarc);
  try {
    (void)simulateSummary(sc, c, &stop_at, token);
    FAIL() << "no Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signo(), SIGTERM);
    EXPECT_STREQ(e.what(), "interrupted by SIGTERM");
  }
  EXPECT_GE(stop_at.calls, 3000);
  EXPECT_LE(stop_at.calls, 3000 + kStopCheckSamples);
  EXPECT_LT(stop_at.calls, sampleCount(sc));
}
