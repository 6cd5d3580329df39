// The two-chamber servo plant's scenario: the refusals of validate() (the relations
// between its keys, and a plant step outside its fastest mode, naming the keys),
// and configs/plant/two_chamber.toml loading with the hydraulic frequency its
// comment states. Equations: docs/plant.md ("Stable step").
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "hydroarc/io/config.hpp"
#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/sim/scenario.hpp"
#include "servo_support.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_test;

// ---------------------------------------------------------------- refusals

TEST(ServoValidate, DefaultsAreAcceptedAndTheLoadPressurePlantIgnoresTheNewKeys) {
  EXPECT_EQ(refusedKey(twoChamberScenario()), "");
  Scenario lp;
  lp.servo.chambers.dead_volume_a_m3 = 1e-7;  // would be refused by two_chamber
  EXPECT_EQ(refusedKey(lp), "");
}

TEST(ServoValidate, RefusesRelationsNamingTheKeys) {
  Scenario sc = twoChamberScenario();
  sc.servo.chambers.dead_volume_a_m3 = 3.552e-6;  // the paper's V_t/2: empties at -0.07 rad
  EXPECT_EQ(refusedKey(sc), "plant.chambers.dead_volume_a_m3");
  sc = twoChamberScenario();
  sc.servo.chambers.dead_volume_b_m3 = 5e-5;
  EXPECT_EQ(refusedKey(sc), "plant.chambers.dead_volume_b_m3");
  sc = twoChamberScenario();
  sc.initial.theta_rad = 1.2;
  EXPECT_EQ(refusedKey(sc), "plant.initial_angle_rad");
  sc = twoChamberScenario();
  sc.servo.stops.upper_rad = -1.5;
  EXPECT_EQ(refusedKey(sc), "plant.stops.upper_rad");
  sc = twoChamberScenario();
  sc.servo.valve.overlap_bt_V = 1.5;
  EXPECT_EQ(refusedKey(sc), "plant.valve.overlap_bt_V");
  sc = twoChamberScenario();
  sc.servo.valve.null_bias_V = sc.plant.u_max_V;  // a bias of the whole stroke: refused
  EXPECT_EQ(refusedKey(sc), "plant.valve.null_bias_V");
  sc.servo.valve.null_bias_V = std::nextafter(sc.plant.u_max_V, 0.0);
  EXPECT_EQ(refusedKey(sc), "");
  sc = twoChamberScenario();
  sc.servo.oil.vapour_pressure_Pa = 3e5;
  EXPECT_EQ(refusedKey(sc), "plant.oil.vapour_pressure_Pa");
  sc = twoChamberScenario();
  sc.servo.valve.natural_frequency_rad_s = 500.0;
  sc.plant.valve_time_constant_s = 1e-3;
  std::string msg;
  EXPECT_EQ(refusedKey(sc, &msg), "plant.valve.natural_frequency_rad_s");
  EXPECT_NE(msg.find("plant.valve_time_constant_s"), std::string::npos) << msg;
}

TEST(ServoValidate, RefusesAStepOutsideTheFastestModeNamingItsKeys) {
  // Each case makes one mode the fastest unstable one at its plant step (the
  // floor is softened first, so that it is not the one named).
  struct Case {
    std::function<void(Scenario&)> set;
    double step_s;
    std::string key;
  };
  const Case cases[] = {
      {[](Scenario& sc) { sc.servo.stops.stiffness_Nm_per_rad = 1e9; }, 2e-5,
       "plant.stops.stiffness_Nm_per_rad"},
      {[](Scenario& sc) { sc.servo.friction.bristle_stiffness_N_per_m = 1e9; }, 1e-5,
       "plant.friction.bristle_stiffness_N_per_m"},
      {[](Scenario& sc) { sc.servo.valve.natural_frequency_rad_s = 1e5; }, 5e-5,
       "plant.valve.natural_frequency_rad_s"},
      {[](Scenario& sc) { sc.servo.valve.critical_drop_Pa = 100.0; }, 1e-5,
       "plant.valve.critical_drop_Pa"},
      {[](Scenario& sc) { sc.servo.oil.floor_width_Pa = 100.0; }, 1e-5, "plant.oil.floor_width_Pa"},
  };
  for (const Case& c : cases) {
    Scenario sc = twoChamberScenario();
    sc.servo.oil.floor_width_Pa = 1.9e5;
    sc.simulation.plant_step_s = c.step_s;
    EXPECT_EQ(refusedKey(sc), "") << c.key;  // the baseline is accepted at that step
    c.set(sc);
    std::string msg;
    EXPECT_EQ(refusedKey(sc, &msg), "simulation.plant_step_s") << c.key;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    // And a step small enough for that mode is accepted.
    sc.simulation.plant_step_s = 1e-9;
    sc.simulation.duration_s = 0.01;
    sc.simulation.window_start_s = 0.0;
    EXPECT_EQ(refusedKey(sc, &msg), "") << c.key << ": " << msg;
  }
}

// ---------------------------------------------------------------- example scenario

TEST(ServoConfig, TheExampleScenarioLoadsAndStatesItsHydraulicFrequency) {
  const Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/plant/two_chamber.toml");
  ASSERT_TRUE(sc.servo.twoChamber());
  validate(sc);
  EXPECT_TRUE(sc.sensors.chamber_a.enabled && sc.sensors.chamber_b.enabled);
  // The file's comment: w_h ~ 1.1e3 rad/s at theta = 0, from the oil and the hoses in series.
  const SwingCylinderParams& c = sc.plant;
  const double v = sc.servo.chambers.dead_volume_a_m3 + sc.servo.oil.hose_volume_m3;
  const double beta = servo::effectiveBulkModulus(sc.servo.oil, c.bulk_modulus_Pa, 5.3e6, v);
  const double wh = std::sqrt(c.torque_arm_m * c.ram_area_m2 * c.ram_area_m2 *
                              c.displacement_per_rad_m * beta * (2.0 / v) / c.inertia_kgm2);
  EXPECT_NEAR(wh, 1.1e3, 0.05e3);
}
