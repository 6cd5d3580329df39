// The realistic scenarios of the suite (r1-r3, plant.model = two_chamber) and
// their tuning profiles: each value follows from the geometry its header
// derives; each scenario names a profile whose tuning scenario declares the
// same load-pressure model and control period but is a different plant (other
// seals, valve and motion) and is not in the suite; the controllers are told
// nothing of the chambers, seals or valve (controller.* is a load-pressure
// model only).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/sim/controller_factory.hpp"

using namespace hydroarc;
namespace fs = std::filesystem;

namespace {

const fs::path kConfigs = fs::path(HYDROARC_SOURCE_DIR) / "configs";

Scenario suite(const std::string& stem) {
  return loadScenarioFile((kConfigs / "suite" / (stem + ".toml")).string());
}
Scenario tuning(const std::string& profile) {
  return loadScenarioFile((kConfigs / "tuning" / (profile + ".toml")).string());
}

// b3 = 4 beta_e / (V_t S_c) with V_t the oil of both chambers and hoses at
// theta = 0 (Merritt 1967; exact for symmetric chambers there).
double declaredB3(const Scenario& s) {
  const auto& c = s.servo.chambers;
  const double vt = c.dead_volume_a_m3 + c.dead_volume_b_m3 + 2.0 * s.servo.oil.hose_volume_m3;
  return 4.0 * s.plant.bulk_modulus_Pa / (vt * s.controller.nominal.pressure_scale_Pa);
}

const char* const kReal[] = {"r1_real_servo", "r2_servo_valve_1khz", "r3_underwater_depth"};

}  // namespace

TEST(RealSuite, EachIsATwoChamberPlantWithSealsOverlapAndAnEncoder) {
  for (const char* stem : kReal) {
    SCOPED_TRACE(stem);
    const Scenario s = suite(stem);
    EXPECT_TRUE(s.servo.twoChamber());
    EXPECT_GT(s.servo.friction.bristle_stiffness_N_per_m, 0.0);
    EXPECT_GT(s.servo.friction.stiction_excess_N, 0.0);
    EXPECT_GT(s.servo.valve.overlap_pa_V, 0.0);
    EXPECT_GT(s.servo.valve.null_leakage_m3_s, 0.0);
    EXPECT_GT(s.servo.valve.natural_frequency_rad_s, 0.0);
    EXPECT_EQ(s.sensors.encoder_bits, 17);
    EXPECT_EQ(s.simulation.computation_delay_samples, 1);
    // The declared model is the engineer's load-pressure model of these chambers.
    // (to the engineer's rounding: 4 digits, r3's 0.05 % low)
    EXPECT_NEAR(s.controller.nominal.b3_nominal / declaredB3(s), 1.0, 1e-3);
    EXPECT_NEAR(s.controller.nominal.b3_min / s.controller.nominal.b3_nominal, 0.5, 0.02);
    // Chambers above their minimum over the stops' range (the plant refuses
    // otherwise; restated from the header's numbers).
    const double akt = s.plant.ram_area_m2 * s.plant.displacement_per_rad_m;
    EXPECT_GE(s.servo.chambers.dead_volume_a_m3 + akt * s.servo.stops.lower_rad,
              s.servo.chambers.min_volume_m3);
  }
}

TEST(RealSuite, R1HasChamberTransducersAndR2ADifferentialOne) {
  const Scenario r1 = suite("r1_real_servo");
  EXPECT_TRUE(r1.sensors.chamber_a.enabled && r1.sensors.chamber_b.enabled);
  EXPECT_NE(r1.sensors.chamber_a.noise_seed, r1.sensors.chamber_b.noise_seed);
  EXPECT_NEAR(r1.sensors.chamber_a.resolution_Pa, 25e6 / 32768.0, 1.0);  // 15 bit of 25 MPa
  EXPECT_EQ(r1.controller.nominal.period_s, 1e-4);
  const Scenario r2 = suite("r2_servo_valve_1khz");
  EXPECT_FALSE(r2.sensors.chamber_a.enabled || r2.sensors.chamber_b.enabled);
  EXPECT_GT(r2.sensors.pressure_noise_std_Pa, 0.0);
  EXPECT_EQ(r2.controller.nominal.period_s, 1e-3);
  EXPECT_NEAR(r2.servo.valve.natural_frequency_rad_s / (2.0 * std::numbers::pi), 100.0, 1.0);
  // Starts at rest on the reference's first end.
  EXPECT_EQ(r2.initial.theta_rad, r2.reference.point_to_point.angle_a_rad);
}

TEST(RealSuite, R3IsS3sArmAtThreeHundredMetres) {
  const Scenario s = suite("r3_underwater_depth");
  const Scenario s3 = suite("s3_underwater_arm");
  EXPECT_EQ(s.plant.added_inertia_kgm2, s3.plant.added_inertia_kgm2);
  EXPECT_EQ(s.plant.link_mass_kg, s3.plant.link_mass_kg);
  EXPECT_EQ(s.plant.displaced_volume_m3, s3.plant.displaced_volume_m3);
  EXPECT_EQ(s.plant.quadratic_drag_Nms2, s3.plant.quadratic_drag_Nms2);
  // Sea pressure at 300 m plus the compensator's 3e4 Pa.
  EXPECT_NEAR(s.servo.return_pressure_Pa, 1.013e5 + 1025.0 * 9.81 * 300.0 + 3e4, 5e3);
  // 0.5 m of 1/4" hose to each chamber, s3's length.
  EXPECT_NEAR(s.servo.oil.hose_volume_m3, std::numbers::pi / 4.0 * 6.35e-3 * 6.35e-3 * 0.5, 1e-7);
  EXPECT_GT(s.servo.oil.air_fraction, 0.0);
  EXPECT_GT(s.servo.stops.stiffness_Nm_per_rad, 0.0);
  // b2 = K_T A S_c / I with the arm's inertia and added mass at theta = 0.
  const double inertia = s.plant.inertia_kgm2 + s.plant.added_inertia_kgm2;
  EXPECT_NEAR(
      s.controller.nominal.b2_nominal,
      s.plant.torque_arm_m * s.plant.ram_area_m2 * s.controller.nominal.pressure_scale_Pa / inertia,
      5.0);
}

TEST(RealSuite, EachNamesAProfileTunedOnAnotherPlantWithItsDeclaredModel) {
  const std::string tuned = (kConfigs / "tuned").string();
  for (const char* stem : kReal) {
    SCOPED_TRACE(stem);
    const Scenario s = suite(stem);
    ASSERT_FALSE(s.profile.empty());
    EXPECT_EQ(tunedProfileFor(s, tuned), s.profile);
    const Scenario t = tuning(s.profile);
    // Not in the suite: no suite file is the tuning scenario, by name or by value.
    for (const auto& e : fs::directory_iterator(kConfigs / "suite")) {
      EXPECT_NE(e.path().stem().string(), s.profile);
      EXPECT_NE(toToml(loadScenarioFile(e.path().string())), toToml(t)) << e.path();
    }
    // The same loop and declared model (profile keys), value for value.
    EXPECT_EQ(profileKeys(t.controller.nominal), profileKeys(s.controller.nominal));
    EXPECT_EQ(t.servo.chambers.dead_volume_a_m3, s.servo.chambers.dead_volume_a_m3);
    // Another plant and another day: seals, valve, motion and seeds differ.
    EXPECT_NE(t.servo.friction.coulomb_N, s.servo.friction.coulomb_N);
    EXPECT_NE(t.servo.friction.stiction_excess_N, s.servo.friction.stiction_excess_N);
    EXPECT_NE(t.servo.valve.natural_frequency_rad_s, s.servo.valve.natural_frequency_rad_s);
    EXPECT_NE(t.servo.valve.null_bias_V, s.servo.valve.null_bias_V);
    EXPECT_FALSE(t.reference.type == s.reference.type &&
                 t.reference.amplitude_rad == s.reference.amplitude_rad &&
                 t.reference.frequency_rad_s == s.reference.frequency_rad_s);
    EXPECT_NE(t.disturbance.offset_Nm, s.disturbance.offset_Nm);
  }
}

// The comparison's headline on the friction scenario, as a guard: with the
// committed real_10khz gains nnarc_dc tracks r1 below one encoder count and
// better than pid, and its networks do the work (adaptation off, nothing else
// changed: at least 3x worse). Values measured: 9.33e-6 rad (0.19 counts),
// pid 2.19e-5, adaptation off 2.31e-3 (docs/comparison.md).
TEST(RealSuite, OnR1NnarcDcBeatsPidBelowOneCountAndItsNetworksDoTheWork) {
  const auto run = [](ControllerType t, const std::string& extra) {
    Scenario s = suite("r1_real_servo");
    s.controller.type = t;
    applyScenarioFile(
        s, (kConfigs / "tuned" / s.profile / (std::string(controllerName(t)) + ".toml")).string());
    if (!extra.empty()) applyOverride(s, extra);
    validate(s);
    return simulateSummary(s);
  };
  const double count = SensorModel::encoderStep(17);
  const RunSummary dc = run(ControllerType::kNnarcDc, "");
  const RunSummary pid = run(ControllerType::kPid, "");
  const RunSummary off = run(ControllerType::kNnarcDc, "controller.adapt=false");
  EXPECT_FALSE(isUnstable(dc));
  EXPECT_EQ(dc.saturated_window_fraction, 0.0);
  EXPECT_LT(dc.rms_error_rad, count);
  EXPECT_LT(dc.rms_error_rad, pid.rms_error_rad);
  EXPECT_GE(off.rms_error_rad, 3.0 * dc.rms_error_rad);
}
