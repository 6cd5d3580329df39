// Sensor and timing models between plant and controller: encoder quantisation,
// seeded pressure noise, the computation delay, and how the closed loop logs
// them (true state in theta/p_load, readings in theta_meas/p_load_meas, the
// command held by the valve in u_applied).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/sim/closed_loop.hpp"

using namespace hydroarc;

namespace {

Recording shortRun(const Scenario& sc_in, double duration) {
  Scenario sc = sc_in;
  sc.simulation.duration_s = duration;
  sc.simulation.window_start_s = 0.0;
  NnarcController c(sc.controller.nominal, sc.controller.nnarc);
  return simulate(sc, c);
}

}  // namespace

TEST(Sensors, EncoderQuantisationByHand) {
  // 17 bits: q = 2 pi / 131072 = 4.79369e-5 rad; 0.1 rad / q = 2086.05 -> count 2086.
  const double q = 6.283185307179586 / 131072.0;
  EXPECT_DOUBLE_EQ(SensorModel::encoderStep(17), q);
  EXPECT_DOUBLE_EQ(SensorModel::quantiseAngle(0.1, 17), 2086.0 * q);
  EXPECT_DOUBLE_EQ(SensorModel::quantiseAngle(-0.1, 17), -2086.0 * q);
  EXPECT_DOUBLE_EQ(SensorModel::quantiseAngle(2086.6 * q, 17), 2087.0 * q);
  // 1 bit: q = pi; 1.0 rad rounds to 0, 2.0 rad to pi.
  EXPECT_EQ(SensorModel::quantiseAngle(1.0, 1), 0.0);
  EXPECT_DOUBLE_EQ(SensorModel::quantiseAngle(2.0, 1), 3.141592653589793);
  EXPECT_EQ(SensorModel::quantiseAngle(0.123456789, 0), 0.123456789);  // off: exact
  // The error never exceeds half a count, and a reading re-quantises to itself.
  for (int i = -1000; i <= 1000; ++i) {
    const double th = 0.000731 * i;
    const double m = SensorModel::quantiseAngle(th, 17);
    ASSERT_LE(std::fabs(m - th), 0.5 * q * (1 + 1e-12));
    ASSERT_EQ(SensorModel::quantiseAngle(m, 17), m);
  }
}

TEST(Sensors, PressureNoiseIsSeededGaussianAndOffByDefault) {
  const PlantState x{0.25, 0.0, 2e6, 0.0};
  SensorModel ideal(SensorParams{});
  const Measurement m0 = ideal.measure(0.5, x);
  EXPECT_EQ(m0.t_s, 0.5);
  EXPECT_EQ(m0.theta_rad, 0.25);
  EXPECT_EQ(m0.p_load_Pa, 2e6);

  SensorParams p;
  p.pressure_noise_std_Pa = 3e4;
  p.pressure_noise_seed = 5;
  SensorModel a(p), b(p);
  p.pressure_noise_seed = 6;
  SensorModel c(p);
  double s1 = 0.0, s2 = 0.0;
  bool differs = false;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double ea = a.measure(0.0, x).p_load_Pa - 2e6;
    ASSERT_EQ(ea, b.measure(0.0, x).p_load_Pa - 2e6);  // same seed, same bits
    differs = differs || ea != c.measure(0.0, x).p_load_Pa - 2e6;
    s1 += ea;
    s2 += ea * ea;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(s1 / n, 0.0, 500.0);                  // standard error 95 Pa
  EXPECT_NEAR(std::sqrt(s2 / n), 3e4, 0.01 * 3e4);  // standard error 0.22 %
}

TEST(Sensors, CommandDelayShiftsBySamples) {
  CommandDelay none(0);
  EXPECT_EQ(none.push(1.5), 1.5);
  CommandDelay two(2);
  const double out[] = {two.push(1.0), two.push(2.0), two.push(3.0), two.push(4.0), two.push(5.0)};
  EXPECT_EQ(out[0], 0.0);  // nothing computed yet: the driver holds 0 V
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 1.0);
  EXPECT_EQ(out[3], 2.0);
  EXPECT_EQ(out[4], 3.0);
}

TEST(ClosedLoopSensors, DefaultsPassTheTrueValuesThrough) {
  const Recording rec = shortRun(Scenario{}, 0.02);
  ASSERT_EQ(rec.rows.size(), 200u);
  for (const Row& r : rec.rows) {
    ASSERT_EQ(r[kColThetaMeas], r[kColTheta]);
    ASSERT_EQ(r[kColPLoadMeas], r[kColPLoad]);
    ASSERT_EQ(r[kColUApplied], r[kColU]);
    ASSERT_EQ(r[kColTauD], 30.0 + 10.0 * std::sin(kPaperFrequencyRadPerS * r[kColT]));
  }
}

TEST(ClosedLoopSensors, DelayQuantisationAndNoiseAreApplied) {
  Scenario sc;
  sc.controller.nominal.period_s = 1e-3;
  sc.simulation.computation_delay_samples = 1;
  sc.sensors.encoder_bits = 17;
  sc.sensors.pressure_noise_std_Pa = 2e4;
  const Recording rec = shortRun(sc, 0.2);
  ASSERT_EQ(rec.rows.size(), 200u);
  const double q = SensorModel::encoderStep(17);
  EXPECT_EQ(rec.rows[0][kColUApplied], 0.0);
  double s2 = 0.0;
  for (std::size_t k = 1; k < rec.rows.size(); ++k) {
    const Row& r = rec.rows[k];
    ASSERT_EQ(r[kColUApplied], rec.rows[k - 1][kColU]);  // computed one sample earlier
    ASSERT_EQ(r[kColThetaMeas], SensorModel::quantiseAngle(r[kColTheta], 17));
    ASSERT_LE(std::fabs(r[kColThetaMeas] - r[kColTheta]), 0.5 * q * (1 + 1e-12));
    s2 += std::pow(r[kColPLoadMeas] - r[kColPLoad], 2);
  }
  EXPECT_NEAR(std::sqrt(s2 / 199.0), 2e4, 0.15 * 2e4);  // 199 draws: standard error 5 %
  // Same seed, same bits.
  const Recording again = shortRun(sc, 0.2);
  EXPECT_EQ(std::memcmp(rec.rows.data(), again.rows.data(), rec.rows.size() * sizeof(Row)), 0);
}
