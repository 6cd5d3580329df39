// The C API: creation errors, NULL safety, and the same numbers as the C++ core.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/hydroarc.h"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/plant_simulator.hpp"

TEST(CApi, BadTomlGivesNullAndAMessageNamingTheKey) {
  char err[256];
  EXPECT_EQ(hydroarc_controller_create("[observer]\nepsilon_s = -1\n", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("observer.epsilon_s"), std::string::npos) << err;
  EXPECT_EQ(hydroarc_controller_create(nullptr, err, sizeof err), nullptr);
  EXPECT_EQ(hydroarc_controller_create_from_file("/nonexistent.toml", err, sizeof err), nullptr);
  // A directory once opened as an empty scenario: silently the paper's defaults.
  EXPECT_EQ(hydroarc_controller_create_from_file("/tmp", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("directory"), std::string::npos) << err;
  EXPECT_EQ(hydroarc_plant_create("[[", err, sizeof err), nullptr);
  char tiny[8];
  EXPECT_EQ(hydroarc_controller_create("[plant]\nx = 1\n", tiny, sizeof tiny), nullptr);
  EXPECT_EQ(std::strlen(tiny), 7u);  // truncated, terminated
  EXPECT_EQ(hydroarc_controller_create("[plant]\nx = 1\n", nullptr, 0), nullptr);
}

// A controller's configuration needs none of the simulation's relations: a
// file with a run too short for the default metrics window (refused as a
// scenario) makes the same controller as the C++ factory; its own relations
// and ranges are still checked.
TEST(CApi, AControllerOnlyConfigurationNeedsNoMetricsWindow) {
  const char* text =
      "[controller]\ntype = \"pid\"\n[simulation]\ncontrol_period_s = 0.001\nduration_s = 1.0\n";
  EXPECT_THROW(hydroarc::loadScenarioString(text), hydroarc::ConfigError);  // window 5 s > 1 s
  char err[256];
  hydroarc_controller* c = hydroarc_controller_create(text, err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  EXPECT_EQ(hydroarc_controller_period(c), 0.001);
  hydroarc_controller_destroy(c);
  EXPECT_EQ(hydroarc_controller_create("[pid]\nkp = -1\n", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("pid.kp"), std::string::npos) << err;
  // ARC's divisors: a relation of the controller's own keys, refused as before.
  EXPECT_EQ(hydroarc_controller_create(
                "[controller]\ntype = \"arc\"\n[arc.b2]\ninitial = 30000.0\n", err, sizeof err),
            nullptr);
  EXPECT_NE(std::string(err).find("arc.b2.initial"), std::string::npos) << err;
}

TEST(CApi, NullArgumentsAreRefused) {
  hydroarc_command u{};
  hydroarc_measurement m{};
  hydroarc_reference r{};
  EXPECT_EQ(hydroarc_controller_step(nullptr, &m, &r, &u), -1);
  EXPECT_EQ(hydroarc_controller_reset(nullptr, &m), -1);
  EXPECT_EQ(hydroarc_controller_estimates(nullptr, nullptr), -1);
  EXPECT_EQ(hydroarc_plant_advance(nullptr, 0.0), -1);
  hydroarc_controller_destroy(nullptr);
  hydroarc_plant_destroy(nullptr);
}

TEST(CApi, ANonFiniteCommandDoesNotAdvanceThePlant) {
  char err[256];
  hydroarc_plant* p = hydroarc_plant_create("", err, sizeof err);
  ASSERT_NE(p, nullptr) << err;
  hydroarc_measurement before{}, after{};
  hydroarc_plant_measure(p, &before);
  EXPECT_EQ(hydroarc_plant_advance(p, std::numeric_limits<double>::quiet_NaN()), -1);
  EXPECT_EQ(hydroarc_plant_advance(p, std::numeric_limits<double>::infinity()), -1);
  hydroarc_plant_measure(p, &after);
  EXPECT_EQ(after.t_s, before.t_s);
  EXPECT_EQ(hydroarc_plant_advance(p, 0.1), 0);
  hydroarc_plant_measure(p, &after);
  EXPECT_GT(after.t_s, before.t_s);
  hydroarc_plant_destroy(p);
}

TEST(CApi, SameBitsAsTheCppController) {
  char err[256];
  hydroarc_controller* c = hydroarc_controller_create("", err, sizeof err);
  hydroarc_plant* p = hydroarc_plant_create("", err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  ASSERT_NE(p, nullptr) << err;
  EXPECT_DOUBLE_EQ(hydroarc_controller_period(c), 1e-4);

  hydroarc::Scenario sc;
  hydroarc::NnarcController cpp(sc.controller.nominal, sc.controller.nnarc);
  hydroarc::PlantSimulator plant(sc);

  hydroarc_measurement m{};
  hydroarc_plant_measure(p, &m);
  hydroarc_controller_reset(c, &m);
  cpp.reset(plant.measure());
  for (int k = 0; k < 5000; ++k) {
    hydroarc_reference r{};
    hydroarc_command u{};
    hydroarc_plant_measure(p, &m);
    hydroarc_plant_reference(p, &r);
    ASSERT_EQ(hydroarc_controller_step(c, &m, &r, &u), 0);
    const hydroarc::ValveCommand v = cpp.step(plant.measure(), plant.reference());
    ASSERT_EQ(u.u_V, v.u_V) << k;
    ASSERT_EQ(u.status, v.status);
    hydroarc_plant_advance(p, u.u_V);
    plant.advance(v.u_V);
  }
  hydroarc_estimates e{};
  ASSERT_EQ(hydroarc_controller_estimates(c, &e), 0);
  EXPECT_EQ(e.b2_hat, cpp.estimates().b2_hat);
  EXPECT_TRUE(std::isfinite(hydroarc_plant_true_rate(p)));
  hydroarc_controller_destroy(c);
  hydroarc_plant_destroy(p);
}

TEST(CApi, ControllerTypeIsHonouredAndTheUpperBoundRefused) {
  char err[256];
  hydroarc_controller* pid =
      hydroarc_controller_create("[controller]\ntype = \"pid\"\n", err, sizeof err);
  ASSERT_NE(pid, nullptr) << err;
  hydroarc_controller* nn = hydroarc_controller_create("", err, sizeof err);
  hydroarc_measurement m{0.0, 0.01, 1e5, NAN, 0.0, 0.0, 0u};
  hydroarc_reference r{0.0, 0.785, 0.0, -1.9};
  hydroarc_command a{}, b{};
  hydroarc_controller_reset(pid, &m);
  hydroarc_controller_reset(nn, &m);
  hydroarc_controller_step(pid, &m, &r, &a);
  hydroarc_controller_step(nn, &m, &r, &b);
  EXPECT_NE(a.u_V, b.u_V);
  hydroarc_controller_destroy(pid);
  hydroarc_controller_destroy(nn);
  EXPECT_EQ(hydroarc_controller_create("[controller]\ntype = \"nnarc_state\"\n", err, sizeof err),
            nullptr);
  EXPECT_NE(std::string(err).find("upper bound"), std::string::npos) << err;
}

TEST(CApi, VersionIsTheProjectVersion) {
  // HYDROARC_PROJECT_VERSION: project(VERSION) of the top-level CMakeLists.txt.
  EXPECT_STREQ(hydroarc_version(), HYDROARC_PROJECT_VERSION);
}

namespace {
std::string fileText(const char* path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

// The two-chamber arm with both chamber sensors, through the C API: the
// chamber pressures reach the controller (it forms p_L = p_A - p_B from them),
// and the loop has the bits of the C++ loop.
TEST(CApi, ChamberPressuresReachTheControllerWithTheBitsOfCpp) {
  // The example two-chamber arm has both chamber transducers (noisy).
  const std::string toml = fileText(HYDROARC_SOURCE_DIR "/configs/plant/two_chamber.toml");
  char err[512];
  hydroarc_controller* c = hydroarc_controller_create(toml.c_str(), err, sizeof err);
  hydroarc_plant* p = hydroarc_plant_create(toml.c_str(), err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  ASSERT_NE(p, nullptr) << err;
  const hydroarc::Scenario sc = hydroarc::loadScenarioString(toml);
  hydroarc::BuiltController cpp = hydroarc::makeController(sc);
  hydroarc::PlantSimulator plant(sc);
  hydroarc_measurement m{};
  hydroarc_plant_measure(p, &m);
  EXPECT_EQ(m.chambers, HYDROARC_HAS_P_A | HYDROARC_HAS_P_B);
  EXPECT_EQ(m.p_A_Pa, plant.measure().p_A_Pa);
  EXPECT_EQ(m.p_B_Pa, plant.measure().p_B_Pa);
  hydroarc_controller_reset(c, &m);
  cpp.controller->reset(plant.measure());
  for (int k = 0; k < 3000; ++k) {
    hydroarc_reference r{};
    hydroarc_command u{};
    hydroarc_plant_measure(p, &m);
    hydroarc_plant_reference(p, &r);
    ASSERT_EQ(hydroarc_controller_step(c, &m, &r, &u), 0);
    const hydroarc::ValveCommand v = cpp.controller->step(plant.measure(), plant.reference());
    ASSERT_EQ(u.u_V, v.u_V) << k;
    ASSERT_EQ(u.status, v.status) << k;
    hydroarc_plant_advance(p, u.u_V);
    plant.advance(v.u_V);
  }
  hydroarc_controller_destroy(c);
  hydroarc_plant_destroy(p);
}

// A chamber field without its bit is absent, whatever it holds: a
// zero-initialised measurement never reads as p_A = p_B = 0 Pa (p_L = 0).
TEST(CApi, TheLibrarysAbiIsTheHeaders) {
  EXPECT_EQ(hydroarc_c_abi(), HYDROARC_C_ABI);
  EXPECT_EQ(HYDROARC_C_ABI, 2);
}

TEST(CApi, AChamberPressureWithoutItsBitIsAbsent) {
  char err[256];
  hydroarc_controller* a = hydroarc_controller_create("", err, sizeof err);
  hydroarc_controller* b = hydroarc_controller_create("", err, sizeof err);
  ASSERT_NE(a, nullptr) << err;
  hydroarc_measurement plain{0.0, 0.01, 2e6, NAN, 0.0, 0.0, 0u};
  hydroarc_measurement garbage = plain;
  garbage.p_A_Pa = INFINITY;  // a guard fault if it were read
  garbage.p_B_Pa = -1.0;
  const hydroarc_reference r{0.0, 0.785, 0.0, -1.9};
  hydroarc_command ua{}, ub{};
  hydroarc_controller_reset(a, &plain);
  hydroarc_controller_reset(b, &garbage);
  for (int k = 0; k < 50; ++k) {
    plain.t_s = garbage.t_s = 1e-4 * k;
    ASSERT_EQ(hydroarc_controller_step(a, &plain, &r, &ua), 0);
    ASSERT_EQ(hydroarc_controller_step(b, &garbage, &r, &ub), 0);
    ASSERT_EQ(ua.u_V, ub.u_V) << k;
    ASSERT_EQ(ua.status, ub.status) << k;
  }
  // With its bit, the same reading is a fault.
  garbage.chambers = HYDROARC_HAS_P_A | HYDROARC_HAS_P_B;
  garbage.t_s = 1e-4 * 50;
  ASSERT_EQ(hydroarc_controller_step(b, &garbage, &r, &ub), 0);
  EXPECT_NE(ub.status & HYDROARC_FAULT_NONFINITE, 0u) << ub.status;
  hydroarc_controller_destroy(a);
  hydroarc_controller_destroy(b);
}
