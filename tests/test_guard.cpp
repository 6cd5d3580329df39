// The measurement guard as a state machine, each check triggered on its own
// and at its boundary: a fault flag set by exactly its cause, the limit value
// itself accepted, the first value past it refused (docs/tests.md, mutation
// testing: these checks survived a skipped or loosened condition before).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "hydroarc/control/measurement_guard.hpp"

using namespace hydroarc;

namespace {

constexpr double kT = 1e-4;
constexpr std::uint32_t kAnyFault =
    kFaultNonFinite | kFaultOutOfRange | kFaultFrozen | kFaultTimestamp | kFaultReference;

// A reference that moves 1 mrad per sample (so a stuck encoder is a fault).
ReferenceSample movingRef(long k) {
  return ReferenceSample{1e-3 * static_cast<double>(k), 10.0, 0.0, 0.0};
}

// Sample k of a healthy sensor: time k T, an angle and a pressure that change.
Measurement good(long k) {
  const double t = static_cast<double>(k) * kT;
  return Measurement{t, 0.1 + 1e-4 * static_cast<double>(k), 1e5 + static_cast<double>(k)};
}

struct Guard {
  GuardParams p{};
  MeasurementGuard g{p, kT};
  long k = 0;
  // n healthy samples; each must pass without a flag.
  void healthy(int n) {
    for (int i = 0; i < n; ++i, ++k) {
      const GuardVerdict v = g.check(good(k), movingRef(k));
      ASSERT_EQ(v.status, 0u) << "healthy sample " << k;
      ASSERT_TRUE(v.control && v.adapt);
    }
  }
  GuardVerdict at(Measurement m) { return g.check(m, movingRef(k++)); }
};

}  // namespace

TEST(Guard, EachFaultFlagHasExactlyItsCause) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    Guard G;
    G.healthy(3);
    Measurement m = good(G.k);
    m.p_load_Pa = nan;
    const GuardVerdict v = G.at(m);
    EXPECT_EQ(v.status & kAnyFault, kFaultNonFinite);
    EXPECT_FALSE(v.control);
    EXPECT_FALSE(v.adapt);
    EXPECT_TRUE(v.status & kStatusSafeState);
  }
  {
    Guard G;
    G.healthy(3);
    ReferenceSample r = movingRef(G.k);
    r.d3theta_rad_s3 = std::numeric_limits<double>::infinity();
    const GuardVerdict v = G.g.check(good(G.k), r);
    EXPECT_EQ(v.status & kAnyFault, kFaultReference);
    EXPECT_FALSE(v.control);
  }
  {
    Guard G;
    G.healthy(3);
    Measurement m = good(G.k);
    m.t_s = good(G.k - 1).t_s;  // the clock did not advance
    const GuardVerdict v = G.at(m);
    EXPECT_EQ(v.status & kAnyFault, kFaultTimestamp);
    EXPECT_FALSE(v.control);
  }
}

TEST(Guard, RangeLimitsAcceptTheLimitAndRefuseBeyondIt) {
  for (const double sign : {1.0, -1.0}) {
    Guard G;
    G.healthy(3);
    Measurement m = good(G.k);
    m.theta_rad = sign * G.p.theta_limit_rad;
    EXPECT_EQ(G.at(m).status & kAnyFault, 0u) << "|theta| = limit is plausible";
    m = good(G.k);
    m.theta_rad = sign * std::nextafter(G.p.theta_limit_rad, 10.0);
    EXPECT_EQ(G.at(m).status & kAnyFault, kFaultOutOfRange);
  }
  for (const double sign : {1.0, -1.0}) {
    Guard G;
    G.healthy(3);
    Measurement m = good(G.k);
    m.p_load_Pa = sign * G.p.p_limit_Pa;
    EXPECT_EQ(G.at(m).status & kAnyFault, 0u) << "|p_L| = limit is plausible";
    m = good(G.k);
    m.p_load_Pa = sign * std::nextafter(G.p.p_limit_Pa, 1e300);
    EXPECT_EQ(G.at(m).status & kAnyFault, kFaultOutOfRange);
  }
}

TEST(Guard, IntervalLimitIsMaxIntervalFactorPeriods) {
  // An interval of exactly max_interval_factor T (as the guard computes it,
  // t - t_prev) is handled as jitter; the next representable time is a
  // time-stamp fault.
  Guard G;
  G.healthy(3);
  const double prev = good(G.k - 1).t_s;
  const double limit = G.p.max_interval_factor * kT;
  double t = prev + limit;
  while (t - prev > limit) t = std::nextafter(t, 0.0);
  double beyond = std::nextafter(t, 1.0);
  while (!(beyond - prev > limit)) beyond = std::nextafter(beyond, 1.0);
  Guard H = G;
  Measurement m = good(G.k);
  m.t_s = t;
  const GuardVerdict ok = G.at(m);
  EXPECT_EQ(ok.status & kAnyFault, 0u);
  EXPECT_TRUE(ok.status & kStatusJitter);
  EXPECT_EQ(ok.dt_s, t - prev);
  m.t_s = beyond;
  EXPECT_EQ(H.at(m).status & kAnyFault, kFaultTimestamp);
}

TEST(Guard, JitterBelowOnePpmIsThePeriod) {
  Guard G;
  G.healthy(3);
  double prev = good(G.k - 1).t_s;
  Measurement m = good(G.k);
  m.t_s = prev + kT * (1.0 + 0.5e-6);
  GuardVerdict v = G.at(m);
  EXPECT_EQ(v.status, 0u);
  EXPECT_EQ(v.dt_s, kT);  // rounding of the time stamp: the period itself
  prev = m.t_s;
  m = good(G.k);
  m.t_s = prev + kT * (1.0 + 2e-6);
  v = G.at(m);
  EXPECT_EQ(v.status, static_cast<std::uint32_t>(kStatusJitter));
  EXPECT_EQ(v.dt_s, m.t_s - prev);
  EXPECT_TRUE(v.control && v.adapt);
}

TEST(Guard, FrozenEncoderTripsAtFrozenSamplesAndNotBefore) {
  Guard G;
  G.healthy(3);
  const Measurement last = good(G.k - 1);
  // The same angle bit for bit, the pressure still alive: frozen_samples - 1
  // repeats pass, the frozen_samples-th is a fault.
  for (int i = 1; i < G.p.frozen_samples; ++i) {
    Measurement m = good(G.k);
    m.theta_rad = last.theta_rad;
    ASSERT_EQ(G.at(m).status & kAnyFault, 0u) << "repeat " << i;
  }
  Measurement m = good(G.k);
  m.theta_rad = last.theta_rad;
  EXPECT_EQ(G.at(m).status & kAnyFault, kFaultFrozen);
}

TEST(Guard, FrozenPressureTripsAtPressureFrozenSamples) {
  Guard G;
  G.p.pressure_frozen_samples = 7;
  G.g = MeasurementGuard(G.p, kT);
  G.healthy(3);
  const Measurement last = good(G.k - 1);
  for (int i = 1; i < G.p.pressure_frozen_samples; ++i) {
    Measurement m = good(G.k);
    m.p_load_Pa = last.p_load_Pa;
    ASSERT_EQ(G.at(m).status & kAnyFault, 0u) << "repeat " << i;
  }
  Measurement m = good(G.k);
  m.p_load_Pa = last.p_load_Pa;
  EXPECT_EQ(G.at(m).status & kAnyFault, kFaultFrozen);
}

TEST(Guard, RecoveryTakesRecoverSamplesGoodSamples) {
  Guard G;
  G.p.recover_samples = 5;
  G.g = MeasurementGuard(G.p, kT);
  G.healthy(3);
  Measurement bad = good(G.k);
  bad.theta_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(G.at(bad).status & kAnyFault, kFaultNonFinite);
  for (int i = 1; i < G.p.recover_samples; ++i) {
    const GuardVerdict v = G.at(good(G.k));
    EXPECT_EQ(v.reinit, i == 1) << i;
    EXPECT_TRUE(v.status & kStatusRecovering) << i;
    EXPECT_FALSE(v.control) << i;
    EXPECT_EQ(G.g.state(), GuardState::kRecovering);
  }
  const GuardVerdict v = G.at(good(G.k));
  EXPECT_EQ(v.status, 0u);
  EXPECT_TRUE(v.control && v.adapt);
  EXPECT_EQ(G.g.state(), GuardState::kNormal);
}

TEST(Guard, LowSupplyStopsLearningButNotControl) {
  Guard G;
  G.healthy(3);
  Measurement m = good(G.k);
  m.p_supply_Pa = G.p.supply_min_Pa;  // at the minimum: fine
  GuardVerdict v = G.at(m);
  EXPECT_EQ(v.status, 0u);
  EXPECT_TRUE(v.adapt);
  m = good(G.k);
  m.p_supply_Pa = std::nextafter(G.p.supply_min_Pa, 0.0);
  v = G.at(m);
  EXPECT_EQ(v.status, static_cast<std::uint32_t>(kStatusLowSupply));
  EXPECT_TRUE(v.control);
  EXPECT_FALSE(v.adapt);
}
