// Run-time faults, tested as a state machine with synthetic time: bad values,
// frozen sensors, stalled clocks, sample-time jitter, a supply-pressure drop.
// The controller never outputs a non-finite command, goes to its safe state
// (0 V: valve centred, hydraulic lock) with a flag, freezes adaptation while
// its inputs are bad, and recovers when they come back.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/rk4.hpp"

using namespace hydroarc;

namespace {

constexpr double kT = 1e-4;

ReferenceSample ref(double t) {
  return SineReference{}.sample(t);
}

// A controller that has run 0.5 s on the paper plant, so its loop is settled.
struct Loop {
  SwingCylinderParams pp{};
  SwingCylinder plant{pp};
  Eigen::Matrix<double, 4, 1> x = Eigen::Matrix<double, 4, 1>::Zero();
  double t = 0.0;
  NnarcController c{NominalModel{}};
  SeaDisturbance dist{};

  Measurement measure() const { return Measurement{t, x(0), x(2)}; }
  // Advances the plant by n plant steps of 1e-5 s with u held.
  void advance(double u, int n) {
    const auto f = [&](double tt, const Eigen::Matrix<double, 4, 1>& v) {
      const PlantState d = plant.derivative(PlantState{v(0), v(1), v(2), v(3)}, u, dist.torque(tt));
      return Eigen::Matrix<double, 4, 1>(d.theta_rad, d.omega_rad_s, d.p_load_Pa, d.spool_V);
    };
    for (int i = 0; i < n; ++i) {
      x = rk4Step(f, t, x, 1e-5);
      t += 1e-5;
    }
  }
  ValveCommand stepNominal() {
    const ValveCommand cmd = c.step(measure(), ref(t));
    advance(cmd.u_V, 10);
    return cmd;
  }
  void settle(double seconds) {
    c.reset(measure());
    while (t < seconds) stepNominal();
  }
};

bool weightsInBounds(const NnarcController& c) {
  const auto in = [](const auto& net) {
    for (int j = 0; j < net.neurons(); ++j) {
      const double w = net.weight(j);
      if (!std::isfinite(w) || w < net.params().w_min || w > net.params().w_max) return false;
    }
    return true;
  };
  return in(c.f2Net()) && in(c.b2Net()) && in(c.f3Net()) && in(c.b3Net());
}

}  // namespace

TEST(Faults, NonFiniteAngleEntersSafeStateAndRecovers) {
  Loop L;
  L.settle(0.5);
  const double w = L.c.f2Net().weight(40);
  const int recover = NominalModel{}.guard.recover_samples;
  for (int k = 0; k < 30; ++k) {
    Measurement m = L.measure();
    m.theta_rad = std::nan("");
    const ValveCommand cmd = L.c.step(m, ref(L.t));
    EXPECT_EQ(cmd.u_V, 0.0);
    EXPECT_TRUE(cmd.status & kStatusSafeState);
    EXPECT_TRUE(cmd.status & kFaultNonFinite);
    EXPECT_TRUE(cmd.status & kStatusAdaptationFrozen);
    L.advance(cmd.u_V, 10);
  }
  EXPECT_EQ(L.c.f2Net().weight(40), w);
  // Good data again: recover_samples samples of hysteresis, then control.
  for (int k = 0; k < recover - 1; ++k) {
    const ValveCommand cmd = L.stepNominal();
    EXPECT_TRUE(cmd.status & kStatusRecovering) << k;
    EXPECT_EQ(cmd.u_V, 0.0);
  }
  const ValveCommand back = L.stepNominal();
  EXPECT_FALSE(back.status & (kStatusSafeState | kStatusRecovering));
  EXPECT_NE(back.u_V, 0.0);
  // And it tracks again: after 0.5 s more, the error is small.
  const double t_end = L.t + 0.5;
  double worst = 0.0;
  while (L.t < t_end) {
    L.stepNominal();
    if (L.t > t_end - 0.2) worst = std::max(worst, std::fabs(L.x(0) - ref(L.t).theta_rad));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_TRUE(weightsInBounds(L.c));
}

TEST(Faults, OutOfRangePressureIsAFault) {
  Loop L;
  L.settle(0.1);
  Measurement m = L.measure();
  m.p_load_Pa = 50e6;  // beyond any transducer of this 10 MPa system
  const ValveCommand cmd = L.c.step(m, ref(L.t));
  EXPECT_TRUE(cmd.status & kFaultOutOfRange);
  EXPECT_EQ(cmd.u_V, 0.0);
}

TEST(Faults, FrozenEncoderIsDetectedOnlyWhileTheReferenceMoves) {
  const GuardParams g;
  // Reference moving at 0.785 rad/s: 200 identical angles = 20 ms = 0.016 rad of motion.
  MeasurementGuard guard(g, kT);
  guard.reset();
  std::uint32_t seen = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * kT;
    seen |= guard.check(Measurement{t, 0.1, 1e6 + k}, ref(t)).status;
  }
  EXPECT_TRUE(seen & kFaultFrozen);
  // Reference at rest (a dwell): the same angle for ever is legitimate.
  MeasurementGuard still(g, kT);
  const ReferenceSample rest{0.1, 0.0, 0.0, 0.0};
  still.reset();
  seen = 0;
  for (int k = 0; k < 5000; ++k)
    seen |= still.check(Measurement{k * kT, 0.1, 1e6 + k}, rest).status;
  EXPECT_FALSE(seen & kFaultFrozen);
}

TEST(Faults, StuckPressureTransducerIsDetected) {
  MeasurementGuard guard{GuardParams{}, kT};
  guard.reset();
  std::uint32_t seen = 0;
  for (int k = 0; k < 300; ++k)
    seen |= guard.check(Measurement{k * kT, 1e-4 * k, 2e6}, ref(k * kT)).status;
  EXPECT_TRUE(seen & kFaultFrozen);
}

TEST(Faults, StalledClockIsAFaultAndResumes) {
  Loop L;
  L.settle(0.2);
  const Measurement m = L.measure();
  L.c.step(m, ref(L.t));
  const ValveCommand same = L.c.step(m, ref(L.t));  // the same time stamp again
  EXPECT_TRUE(same.status & kFaultTimestamp);
  EXPECT_EQ(same.u_V, 0.0);
  // A jump far into the future is a fault too, once; then the clock re-bases.
  const ValveCommand jump = L.c.step(Measurement{m.t_s + 1.0, m.theta_rad, m.p_load_Pa}, ref(L.t));
  EXPECT_TRUE(jump.status & kFaultTimestamp);
  const ValveCommand next =
      L.c.step(Measurement{m.t_s + 1.0 + kT, m.theta_rad + 1e-5, m.p_load_Pa}, ref(L.t));
  EXPECT_FALSE(next.status & kFaultTimestamp);
  EXPECT_TRUE(next.status & kStatusRecovering);
}

TEST(Faults, SampleTimeJitterIsHandledWithoutSafeState) {
  // Intervals of 0.6 T .. 1.4 T (whole plant steps), seeded; tracking must hold.
  Loop L;
  L.settle(0.5);
  std::uint64_t s = 12345;
  double worst = 0.0;
  std::uint32_t seen = 0;
  while (L.t < 3.0) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const int n = 6 + static_cast<int>((s >> 33) % 9);  // 6..14 plant steps
    const ValveCommand cmd = L.c.step(L.measure(), ref(L.t));
    seen |= cmd.status;
    EXPECT_TRUE(std::isfinite(cmd.u_V));
    L.advance(cmd.u_V, n);
    if (L.t > 2.0) worst = std::max(worst, std::fabs(L.x(0) - ref(L.t).theta_rad));
  }
  EXPECT_TRUE(seen & kStatusJitter);
  EXPECT_FALSE(seen & kStatusSafeState);
  EXPECT_LT(worst, 2e-4);
  EXPECT_TRUE(weightsInBounds(L.c));
}

TEST(Faults, SupplyPressureDropKeepsCommandBoundedAndWeightsInBounds) {
  for (bool measured : {false, true}) {
    Loop L;
    L.settle(1.0);
    // The power unit loses 60 % of its pressure at once.
    L.pp.supply_pressure_Pa = 4e6;
    L.plant = SwingCylinder(L.pp);
    std::uint32_t seen = 0;
    double worst = 0.0;
    while (L.t < 4.0) {
      Measurement m = L.measure();
      if (measured) m.p_supply_Pa = L.pp.supply_pressure_Pa;
      const ValveCommand cmd = L.c.step(m, ref(L.t));
      seen |= cmd.status;
      ASSERT_TRUE(std::isfinite(cmd.u_V));
      ASSERT_LE(std::fabs(cmd.u_V), 1.5);
      L.advance(cmd.u_V, 10);
      if (L.t > 3.0) worst = std::max(worst, std::fabs(L.x(0) - ref(L.t).theta_rad));
    }
    EXPECT_TRUE(weightsInBounds(L.c));
    EXPECT_FALSE(seen & kStatusLowSupply);  // 4 MPa is above the 3 MPa alarm
    EXPECT_LT(worst, 5e-3) << "measured " << measured;
  }
  // Below the declared minimum the flag is raised and learning stops.
  Loop L;
  L.settle(0.2);
  Measurement m = L.measure();
  m.p_supply_Pa = 1e6;
  const ValveCommand cmd = L.c.step(m, ref(L.t));
  EXPECT_TRUE(cmd.status & kStatusLowSupply);
  EXPECT_TRUE(cmd.status & kStatusAdaptationFrozen);
}

TEST(Faults, GarbageInputsNeverGiveANonFiniteCommand) {
  NnarcController c{NominalModel{}};
  c.reset(Measurement{});
  std::uint64_t s = 99;
  const auto next = [&s]() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  };
  const double specials[] = {std::nan(""), INFINITY, -INFINITY, 1e300, -1e300, 0.0, 5e-324};
  for (int k = 0; k < 100000; ++k) {
    Measurement m{k * kT, 0.5 * std::sin(k * 1e-3), 1e6 * std::cos(k * 1e-3)};
    const std::uint64_t r = next();
    if (r % 7 == 0) m.theta_rad = specials[(r >> 8) % 7];
    if (r % 11 == 0) m.p_load_Pa = specials[(r >> 16) % 7];
    if (r % 13 == 0) m.t_s = specials[(r >> 24) % 7];
    const ValveCommand cmd = c.step(m, ref(k * kT));
    ASSERT_TRUE(std::isfinite(cmd.u_V)) << k;
    ASSERT_LE(std::fabs(cmd.u_V), 1.5);
  }
  EXPECT_TRUE(weightsInBounds(c));
}

// A NaN or infinite reference (a broken planner) is a fault like a broken
// sensor, for every controller: valve centred, nothing learnt, then recovery.
TEST(Faults, NonFiniteReferenceDrivesEveryControllerToItsSafeState) {
  for (ControllerType type : kAllControllerTypes) {
    if (isUpperBound(type)) continue;
    Scenario sc;
    sc.controller.type = type;
    BuiltController b = makeController(sc);
    Controller& c = *b.controller;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    int k = 0;
    const auto meas = [&k] {
      return Measurement{.t_s = k * kT, .theta_rad = 0.0, .p_load_Pa = 1e6 + k};
    };
    for (; k < 10; ++k) c.step(meas(), ReferenceSample{});
    for (const ReferenceSample bad :
         {ReferenceSample{.theta_rad = nan}, ReferenceSample{.dtheta_rad_s = inf},
          ReferenceSample{.ddtheta_rad_s2 = -inf}, ReferenceSample{.d3theta_rad_s3 = nan}}) {
      const ValveCommand cmd = c.step(meas(), bad);
      ++k;
      EXPECT_EQ(cmd.u_V, 0.0) << controllerName(type);
      EXPECT_TRUE(cmd.status & kFaultReference) << controllerName(type);
      EXPECT_TRUE(cmd.status & kStatusSafeState) << controllerName(type);
      EXPECT_EQ(c.guardState(), GuardState::kSafe);
    }
    for (int i = 0; i < 60; ++i, ++k) c.step(meas(), ReferenceSample{});
    EXPECT_EQ(c.guardState(), GuardState::kNormal) << controllerName(type);
    EXPECT_TRUE(std::isfinite(c.step(meas(), ReferenceSample{}).u_V));
  }
}

// The frozen-encoder check measures the reference's motion from the first
// sample: an arm held at rest at theta_d = 0.3 rad with a quantised encoder
// that never changes is not a frozen encoder (the anchor was 0 before, which
// would have tripped it as soon as 200 identical readings accumulated).
TEST(Faults, FrozenEncoderAnchorIsTheFirstSamplesReference) {
  MeasurementGuard guard(GuardParams{}, kT);
  guard.reset();
  const ReferenceSample dwell{.theta_rad = 0.3};
  std::uint32_t seen = 0;
  for (int k = 0; k < 1000; ++k)
    seen |= guard.check(Measurement{k * kT, 0.3, 1e6 + k}, dwell).status;
  EXPECT_FALSE(seen & kFaultFrozen);
}
