// The two-chamber servo plant (plant.model = two_chamber) in the loop: the
// simulator running it (p_L shown as p_A - p_B), the chamber pressure sensors (NaN
// when absent, offset, resolution, their own noise streams, refused on the
// load-pressure plant), every controller forming p_L from p_A and p_B, the guard on
// each chamber sensor, and the paper's closed loop on symmetric chambers against
// the load-pressure plant's run. Equations: docs/plant.md.
#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/control/measurement_guard.hpp"
#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/sim/scenario.hpp"
#include "servo_support.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_index;
using namespace hydroarc::servo_test;

// ---------------------------------------------------------------- simulator

TEST(ServoSimulator, RunsTheTwoChamberPlantAndShowsPLAsPaMinusPb) {
  Scenario sc = twoChamberScenario();
  sc.initial.p_load_Pa = 1e6;
  validate(sc);
  PlantSimulator sim(sc);
  const ServoVector x0 = sim.servoState();
  EXPECT_EQ(x0(kPa) - x0(kPb), 1e6);
  EXPECT_NEAR(x0(kPa) + x0(kPb), 2.0 * sc.servo.return_pressure_Pa + sc.plant.supply_pressure_Pa,
              1e-8);
  for (int k = 0; k < 200; ++k) sim.advance(0.3);
  const ServoVector x = sim.servoState();
  EXPECT_EQ(sim.state().p_load_Pa, x(kPa) - x(kPb));
  EXPECT_EQ(sim.state().theta_rad, x(kTheta));
  EXPECT_EQ(sim.measure().p_load_Pa, x(kPa) - x(kPb));  // ideal sensors
  EXPECT_GT(x(kTheta), 0.0);
}

// ---------------------------------------------------------------- sensors

TEST(ServoSensors, AbsentChamberSensorsReadNaNAndChangeNothingElse) {
  Scenario lp;  // the paper's plant
  PlantSimulator a(lp);
  EXPECT_TRUE(std::isnan(a.measure().p_A_Pa));
  EXPECT_TRUE(std::isnan(a.measure().p_B_Pa));
  Scenario tc = twoChamberScenario();
  PlantSimulator b(tc);
  b.advance(0.2);
  EXPECT_TRUE(std::isnan(b.measure().p_A_Pa));
  EXPECT_TRUE(std::isnan(b.measure().p_B_Pa));
  // Turning them on leaves theta and p_L's readings as they were.
  tc.sensors.chamber_a.enabled = tc.sensors.chamber_b.enabled = true;
  tc.sensors.chamber_a.noise_std_Pa = 1e4;
  PlantSimulator c(tc);
  c.advance(0.2);
  EXPECT_EQ(c.measure().theta_rad, b.measure().theta_rad);
  EXPECT_EQ(c.measure().p_load_Pa, b.measure().p_load_Pa);
}

TEST(ServoSensors, OffsetResolutionAndOwnNoiseStreams) {
  Scenario sc = twoChamberScenario();
  sc.sensors.chamber_a.enabled = sc.sensors.chamber_b.enabled = true;
  sc.sensors.chamber_a.offset_Pa = 2e4;
  sc.sensors.chamber_b.resolution_Pa = 1e3;
  validate(sc);
  PlantSimulator sim(sc);
  for (int k = 0; k < 10; ++k) sim.advance(0.4);
  const ServoVector x = sim.servoState();
  EXPECT_EQ(sim.measure().p_A_Pa, x(kPa) + 2e4);
  EXPECT_EQ(sim.measure().p_B_Pa, 1e3 * std::round(x(kPb) / 1e3));
  EXPECT_LE(std::fabs(sim.measure().p_B_Pa - x(kPb)), 500.0);
  // Noise: mean 0 and the stated std over 4000 samples (5 sigma bounds), and
  // B's stream is its own: A's seed does not change B's readings.
  sc.sensors.chamber_a = sc.sensors.chamber_b = ChamberSensorParams{};
  sc.sensors.chamber_a.enabled = sc.sensors.chamber_b.enabled = true;
  sc.sensors.chamber_a.noise_std_Pa = sc.sensors.chamber_b.noise_std_Pa = 5e3;
  Scenario other = sc;
  other.sensors.chamber_a.noise_seed = 77;
  PlantSimulator s1(sc), s2(other);
  double sum = 0.0, sum2 = 0.0, corr = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const double ea = s1.measure().p_A_Pa - s1.servoState()(kPa);
    const double eb = s1.measure().p_B_Pa - s1.servoState()(kPb);
    sum += ea;
    sum2 += ea * ea;
    corr += ea * eb;
    EXPECT_EQ(s1.measure().p_B_Pa, s2.measure().p_B_Pa);
    if (k < 3) {
      EXPECT_NE(s1.measure().p_A_Pa, s2.measure().p_A_Pa);
    }
    s1.advance(0.0);
    s2.advance(0.0);
  }
  EXPECT_LT(std::fabs(sum / n), 5.0 * 5e3 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 5e3, 5.0 * 5e3 / std::sqrt(2.0 * n));
  EXPECT_LT(std::fabs(corr / n), 5.0 * 5e3 * 5e3 / std::sqrt(n));  // A and B independent
}

TEST(ServoSensors, RefusedOnTheLoadPressurePlant) {
  Scenario sc;
  sc.sensors.chamber_b.enabled = true;
  EXPECT_EQ(refusedKey(sc), "sensors.chamber_b.enabled");
  Scenario a;  // each sensor on its own
  a.sensors.chamber_a.enabled = true;
  EXPECT_EQ(refusedKey(a), "sensors.chamber_a.enabled");
}

// ---------------------------------------------------------------- controllers

namespace {

Measurement chamberReading(double t, double theta, double pa, double pb, double p_load) {
  Measurement m;
  m.t_s = t;
  m.theta_rad = theta;
  m.p_load_Pa = p_load;
  m.p_A_Pa = pa;
  m.p_B_Pa = pb;
  return m;
}

}  // namespace

TEST(ServoControllers, FormTheLoadPressureFromTheChamberSensors) {
  // Every controller type: fed chamber readings and a wrong p_L reading, it
  // commands exactly what it commands when fed p_L = p_A - p_B alone.
  for (ControllerType type : kAllControllerTypes) {
    Scenario sc;
    sc.controller.type = type;
    auto with_chambers = makeController(sc).controller;
    auto plain = makeController(sc).controller;
    ReferenceSample r;
    for (int k = 0; k < 50; ++k) {
      const double t = k * 1e-4, th = 1e-3 * k, pa = 5.3e6 + 1e4 * k, pb = 4.9e6 - 3e3 * k;
      r.theta_rad = 0.002 * k;
      const ValveCommand a = with_chambers->step(chamberReading(t, th, pa, pb, -7e6), r);
      const ValveCommand b = plain->step(chamberReading(t, th, NAN, NAN, pa - pb), r);
      ASSERT_EQ(a.u_V, b.u_V) << controllerName(type) << " " << k;
      ASSERT_EQ(a.status, b.status) << controllerName(type) << " " << k;
    }
  }
}

TEST(ServoControllers, GuardChecksEachChamberSensor) {
  Scenario sc;
  auto c = makeController(sc).controller;
  ReferenceSample r;
  for (int k = 0; k < 5; ++k) c->step(chamberReading(k * 1e-4, 0.0, 5.3e6, 5.1e6, 0.0), r);
  // p_B fails (NaN) while p_A is good: a fault, the valve centred.
  const ValveCommand f = c->step(chamberReading(5e-4, 0.0, 5.3e6, NAN, 0.0), r);
  EXPECT_NE(f.status & kFaultNonFinite, 0u);
  EXPECT_NE(f.status & kStatusSafeState, 0u);
  EXPECT_EQ(f.u_V, 0.0);
  const ValveCommand g = c->step(chamberReading(6e-4, 0.0, INFINITY, 5.1e6, 0.0), r);
  EXPECT_NE(g.status & kFaultNonFinite, 0u);
}

TEST(ServoControllers, GuardFaultsOneBadChamberSensorEvenWithAGoodLoadReading) {
  MeasurementGuard guard(GuardParams{}, 1e-4);
  const ReferenceSample r;
  EXPECT_EQ(guard.check(chamberReading(0.0, 0.0, 5.3e6, 5.1e6, 2e5), r).status & kFaultNonFinite,
            0u);
  EXPECT_NE(guard.check(chamberReading(1e-4, 0.0, 5.3e6, NAN, 2e5), r).status & kFaultNonFinite,
            0u);
  EXPECT_NE(
      guard.check(chamberReading(2e-4, 0.0, -INFINITY, 5.1e6, 2e5), r).status & kFaultNonFinite,
      0u);
  // Without chamber sensors (both NaN) nothing changes.
  MeasurementGuard plain(GuardParams{}, 1e-4);
  EXPECT_EQ(plain.check(chamberReading(0.0, 0.0, NAN, NAN, 2e5), r).status, 0u);
}

// ---------------------------------------------------------------- closed loop

TEST(ServoSimulator, ClosedLoopOnSymmetricPaperChambersIsThePaperRun) {
  // The paper's NNARC closed loop, small reference: the two-chamber plant with V_A0 = V_B0 =
  // V_t/2, no leakage, no floor tracks as the load-pressure plant does (the limit above, end to
  // end through the simulator, the sensors and the controller): RMS within 1 %.
  Scenario lp;
  lp.reference.amplitude_rad = 0.02;
  lp.simulation.duration_s = 2.0;
  lp.simulation.window_start_s = 1.0;
  lp.simulation.plant_step_s = 5e-6;  // the paper chambers' laminar mode needs < 9.4e-6 s
  Scenario tc = lp;
  tc.servo = twoChamber();
  tc.servo.chambers.dead_volume_a_m3 = tc.servo.chambers.dead_volume_b_m3 =
      0.5 * tc.plant.total_volume_m3;
  tc.servo.chambers.min_volume_m3 = 1e-6;
  tc.servo.stops.lower_rad = -0.05;
  tc.servo.stops.upper_rad = 0.05;
  tc.servo.oil.floor_width_Pa = 0.0;
  validate(tc);
  const RunSummary a = simulateSummary(lp), b = simulateSummary(tc);
  ASSERT_EQ(b.non_finite_values, 0);
  EXPECT_GT(a.rms_error_rad, 0.0);
  EXPECT_NEAR(b.rms_error_rad / a.rms_error_rad, 1.0, 0.01);
  EXPECT_EQ(b.saturated_fraction, a.saturated_fraction);
}
