// The scenario suite (configs/suite): every file loads and validates, each
// states what it represents, the scenarios are what their comments say they
// are, and half a second of each runs with finite outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/metrics.hpp"

using namespace hydroarc;
namespace fs = std::filesystem;

namespace {

const fs::path kSuite = fs::path(HYDROARC_SOURCE_DIR) / "configs" / "suite";

std::vector<fs::path> suiteFiles() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kSuite)) {
    if (e.path().extension() == ".toml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Scenario load(const std::string& stem) {
  return loadScenarioFile((kSuite / (stem + ".toml")).string());
}

}  // namespace

TEST(Suite, HoldsEveryNamedScenario) {
  std::set<std::string> stems;
  for (const auto& p : suiteFiles()) stems.insert(p.stem().string());
  for (const char* s :
       {"s1_paper", "s2_sensors", "s3_underwater_arm", "s4_mismatch", "s5_disturbances",
        "s6_references", "s6b_point_to_point", "s6c_chirp", "s7_soft_arm"}) {
    EXPECT_EQ(stems.count(s), 1u) << s;
  }
}

TEST(Suite, EveryFileLoadsValidatesAndSaysWhatItIs) {
  const auto files = suiteFiles();
  ASSERT_GE(files.size(), 8u);
  for (const auto& p : files) {
    SCOPED_TRACE(p.string());
    Scenario sc;
    ASSERT_NO_THROW(sc = loadScenarioFile(p.string()));
    EXPECT_NO_THROW(validate(sc));
    EXPECT_EQ(sc.name, p.stem().string());
    // A comment block first: at least three comment lines before any key.
    std::ifstream in(p);
    std::string line;
    int comments = 0;
    while (std::getline(in, line) && !line.empty() && line[0] == '#') ++comments;
    EXPECT_GE(comments, 3);
    // The resolved scenario re-reads to itself.
    EXPECT_EQ(toToml(loadScenarioString(toToml(sc))), toToml(sc));
  }
}

TEST(Suite, S1IsThePaperScenario) {
  Scenario s1 = load("s1_paper");
  const Scenario paper = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  s1.name = paper.name;
  EXPECT_EQ(toToml(s1), toToml(paper));
  EXPECT_EQ(toToml(s1), toToml(Scenario{}));  // and the built-in defaults
}

TEST(Suite, S2HasTheStatedSensorsAndTiming) {
  const Scenario s = load("s2_sensors");
  EXPECT_EQ(s.sensors.encoder_bits, 17);
  EXPECT_GT(s.sensors.pressure_noise_std_Pa, 0.0);
  EXPECT_NEAR(1.0 / (2.0 * 3.141592653589793 * s.plant.valve_time_constant_s), 100.0, 2.0);
  EXPECT_DOUBLE_EQ(s.controller.nominal.period_s, 1e-3);
  EXPECT_EQ(s.simulation.computation_delay_samples, 1);
  EXPECT_EQ(substepsPerSample(s), 100);
}

TEST(Suite, S3ValuesFollowFromTheStatedGeometry) {
  const Scenario s = load("s3_underwater_arm");
  const double rho = 1025.0, pi = 3.141592653589793;
  const double L = 0.30, D = 0.05, mf = 3.0 * 0.022 / (L * L), Vf = pi * D * D / 4.0 * L;
  const double mp = 0.5, Vp = mp / 2650.0, lp = 0.30;
  const double ia_forearm = rho * pi * D * D / 4.0 * L * L * L / 3.0;
  EXPECT_NEAR(s.plant.added_inertia_kgm2, ia_forearm + mp * lp * lp + 0.5 * rho * Vp * lp * lp,
              1e-5);
  EXPECT_NEAR(s.plant.added_inertia_variation_kgm2, 0.5 * ia_forearm, 1e-5);
  EXPECT_NEAR(s.plant.link_mass_kg, mf + mp, 1e-4);
  EXPECT_NEAR(s.plant.mass_centre_m, (mf * L / 2 + mp * lp) / (mf + mp), 1e-4);
  EXPECT_NEAR(s.plant.displaced_volume_m3, Vf + Vp, 1e-7);
  EXPECT_NEAR(s.plant.buoyancy_centre_m, (Vf * L / 2 + Vp * lp) / (Vf + Vp), 1e-4);
  const double dp = std::cbrt(6.0 * Vp / pi);
  EXPECT_NEAR(
      s.plant.quadratic_drag_Nms2,
      rho * 1.2 * D * std::pow(L, 4) / 8.0 + 0.5 * rho * 0.5 * pi * dp * dp / 4.0 * lp * lp * lp,
      1e-4);
  EXPECT_NEAR(s.plant.total_volume_m3, 7.104e-6 + 2.0 * 0.5 * pi / 4.0 * 6.35e-3 * 6.35e-3, 1e-8);
  // And the s2 sensors and timing.
  const Scenario s2 = load("s2_sensors");
  EXPECT_EQ(s.sensors.encoder_bits, s2.sensors.encoder_bits);
  EXPECT_EQ(s.sensors.pressure_noise_std_Pa, s2.sensors.pressure_noise_std_Pa);
  EXPECT_EQ(s.plant.valve_time_constant_s, s2.plant.valve_time_constant_s);
  EXPECT_EQ(s.controller.nominal.period_s, s2.controller.nominal.period_s);
  EXPECT_EQ(s.simulation.computation_delay_samples, s2.simulation.computation_delay_samples);
}

TEST(Suite, S7IsASoftArmDerivedAsItsCommentSays) {
  const Scenario s = load("s7_soft_arm");
  const double rho = 1025.0, pi = 3.141592653589793;
  const double L = 0.60, D = 0.06, mf = 1.6, Vf = pi * D * D / 4.0 * L;
  const double mp = 3.0, Vp = mp / 2650.0, lp = 0.45;
  EXPECT_NEAR(s.plant.inertia_kgm2, mf * L * L / 3.0, 1e-6);
  const double ia_forearm = rho * pi * D * D / 4.0 * L * L * L / 3.0;
  EXPECT_NEAR(s.plant.added_inertia_kgm2, ia_forearm + mp * lp * lp + 0.5 * rho * Vp * lp * lp,
              1e-5);
  EXPECT_EQ(s.plant.added_inertia_variation_kgm2, 0.0);
  EXPECT_NEAR(s.plant.link_mass_kg, mf + mp, 1e-9);
  EXPECT_NEAR(s.plant.mass_centre_m, (mf * L / 2 + mp * lp) / (mf + mp), 1e-4);
  EXPECT_NEAR(s.plant.displaced_volume_m3, Vf + Vp, 1e-7);
  EXPECT_NEAR(s.plant.buoyancy_centre_m, (Vf * L / 2 + Vp * lp) / (Vf + Vp), 1e-4);
  const double dp = std::cbrt(6.0 * Vp / pi);
  EXPECT_NEAR(
      s.plant.quadratic_drag_Nms2,
      rho * 1.2 * D * std::pow(L, 4) / 8.0 + 0.5 * rho * 0.5 * pi * dp * dp / 4.0 * lp * lp * lp,
      1e-3);
  EXPECT_NEAR(s.plant.total_volume_m3, 7.104e-6 + 2.0 * 1.5 * pi / 4.0 * 6.35e-3 * 6.35e-3, 1e-8);
  // The hydraulic mode, from the plant's equations (x3 = p_L / S_c), is 30-60 Hz.
  const double sc = s.controller.nominal.pressure_scale_Pa;
  const double inertia = s.plant.inertia_kgm2 + s.plant.added_inertia_kgm2;
  const double b2 = s.plant.torque_arm_m * s.plant.ram_area_m2 * sc / inertia;
  const double b3 = 4.0 * s.plant.bulk_modulus_Pa / (s.plant.total_volume_m3 * sc);
  const double wh =
      std::sqrt(b2 * b3 * s.plant.ram_area_m2 * s.plant.displacement_per_rad_m) / (2.0 * pi);
  EXPECT_NEAR(wh, 34.06, 0.05);
  // Declared: not the truth, but the truth within the declared bounds.
  const NominalModel& n = s.controller.nominal;
  EXPECT_EQ(n.b2_nominal, 180.0);
  EXPECT_EQ(n.b3_nominal, 5.6e6);
  EXPECT_GE(b2, n.b2_min);
  EXPECT_GE(b3, n.b3_min);
  EXPECT_NE(b2, n.b2_nominal);
  EXPECT_NE(b3, n.b3_nominal);
  // The soft tuning scenario declares the same model (compare picks its gains),
  // on another payload and oil.
  const Scenario t = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/tuning/soft_1khz.toml");
  EXPECT_EQ(t.controller.nominal.period_s, n.period_s);
  EXPECT_EQ(t.controller.nominal.b2_nominal, n.b2_nominal);
  EXPECT_EQ(t.controller.nominal.b3_nominal, n.b3_nominal);
  EXPECT_EQ(t.controller.nominal.b2_min, n.b2_min);
  EXPECT_EQ(t.controller.nominal.b3_min, n.b3_min);
  EXPECT_NE(t.plant.added_inertia_kgm2, s.plant.added_inertia_kgm2);
  // And the s2 sensors and timing.
  const Scenario s2 = load("s2_sensors");
  EXPECT_EQ(s.sensors.encoder_bits, s2.sensors.encoder_bits);
  EXPECT_EQ(s.sensors.pressure_noise_std_Pa, s2.sensors.pressure_noise_std_Pa);
  EXPECT_EQ(s.plant.valve_time_constant_s, s2.plant.valve_time_constant_s);
  EXPECT_EQ(s.controller.nominal.period_s, s2.controller.nominal.period_s);
  EXPECT_EQ(s.simulation.computation_delay_samples, s2.simulation.computation_delay_samples);
}

TEST(Suite, S4PlantIsThirtyPercentOffTheControllersNominal) {
  const Scenario s = load("s4_mismatch");
  const Scenario nominal{};
  EXPECT_NEAR(s.plant.bulk_modulus_Pa / nominal.plant.bulk_modulus_Pa, 0.7, 1e-12);
  EXPECT_NEAR(s.plant.valve_gain / s.controller.nominal.valve_gain, 0.7, 1e-12);
  EXPECT_NEAR(s.plant.viscous_Nms_per_rad / nominal.plant.viscous_Nms_per_rad, 1.3, 1e-12);
  EXPECT_NEAR(s.plant.inertia_kgm2 / nominal.plant.inertia_kgm2, 1.3, 1e-12);
  EXPECT_NEAR(s.plant.supply_pressure_Pa / s.controller.nominal.supply_pressure_Pa, 0.7, 1e-12);
  // The controller is the nominal one, untouched.
  Scenario c = s;
  c.name = nominal.name;
  c.plant = nominal.plant;
  EXPECT_EQ(toToml(c), toToml(nominal));
}

TEST(Suite, HalfASecondOfEveryScenarioRunsFinite) {
  for (const auto& p : suiteFiles()) {
    SCOPED_TRACE(p.string());
    Scenario sc = loadScenarioFile(p.string());
    applyOverride(sc, "simulation.duration_s=0.5");
    applyOverride(sc, "simulation.window_start_s=0.25");
    validate(sc);
    NnarcController c(sc.controller.nominal, sc.controller.nnarc);
    const Recording rec = simulate(sc, c);
    ASSERT_EQ(static_cast<long>(rec.rows.size()), sampleCount(sc));
    for (const Row& r : rec.rows) {
      for (int col : {kColTheta, kColOmega, kColPLoad, kColU, kColThetaRef, kColThetaMeas,
                      kColPLoadMeas, kColUApplied, kColTauD, kColF2, kColB2}) {
        ASSERT_TRUE(std::isfinite(r[static_cast<std::size_t>(col)]))
            << kColumnNames[static_cast<std::size_t>(col)] << " at t = " << r[kColT];
      }
      ASSERT_LE(std::fabs(r[kColU]), sc.plant.u_max_V);
    }
    EXPECT_EQ(summarize(rec, sc.simulation.window_start_s).non_finite_values, 0);
    // Seeded noise and all: the same scenario gives the same bits.
    NnarcController c2(sc.controller.nominal, sc.controller.nnarc);
    const Recording again = simulate(sc, c2);
    ASSERT_EQ(again.rows.size(), rec.rows.size());
    EXPECT_EQ(std::memcmp(again.rows.data(), rec.rows.data(), rec.rows.size() * sizeof(Row)), 0);
  }
}
