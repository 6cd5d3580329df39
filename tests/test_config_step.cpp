// The plant step's refusals (simulation.plant_step_s): a step that could not
// finish, the stated stable-step bound checked as the bound, the spool lag named
// only when there is one, RK4's stable region.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "config_support.hpp"
#include "hydroarc/io/config.hpp"

using namespace hydroarc;

using namespace hydroarc::config_test;

TEST(Config, APlantStepThatCouldNotFinishIsRefused) {
  // 1e-300 once overflowed the substep count; the plant never moved.
  expectError("[simulation]\nplant_step_s = 1e-300\n", "simulation.plant_step_s", "1e-300");
  // 1e-9: 1e5 steps a period is allowed, but 10 s of them are 1e10 + ... steps.
  expectError("[simulation]\nplant_step_s = 1e-9\nduration_s = 100.0\n", "simulation.plant_step_s",
              "RK4 steps");
}

TEST(Config, TheStatedStableStepBoundIsTheBound) {
  // The refusal states RK4's limit for the plant ("<= H s, ..."): a step just
  // inside it is accepted, one just outside refused.
  std::string allowed;
  try {
    loadScenarioString("[simulation]\ncontrol_period_s = 1e-3\nplant_step_s = 1e-3\n");
    FAIL() << "1e-3 s accepted";
  } catch (const ConfigError& e) {
    allowed = e.allowed();
  }
  ASSERT_EQ(allowed.rfind("<= ", 0), 0u) << allowed;
  const double bound = std::strtod(allowed.c_str() + 3, nullptr);
  ASSERT_GT(bound, 1e-5) << allowed;  // the paper plant's limit is about 4.2e-4 s
  ASSERT_LT(bound, 1e-3) << allowed;
  // One plant step a period, just inside and just outside the bound.
  Scenario sc;
  sc.controller.nominal.period_s = sc.simulation.plant_step_s = bound * (1.0 - 1e-6);
  EXPECT_NO_THROW(validate(sc)) << sc.simulation.plant_step_s;
  sc.controller.nominal.period_s = sc.simulation.plant_step_s = bound * (1.0 + 1e-6);
  try {
    validate(sc);
    ADD_FAILURE() << "accepted " << sc.simulation.plant_step_s;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "simulation.plant_step_s") << e.what();
  }
}

TEST(Config, TheStepRefusalNamesTheSpoolLagOnlyWhenThereIsOne) {
  const auto allowed = [](const std::string& toml) {
    try {
      loadScenarioString(toml);
    } catch (const ConfigError& e) {
      return e.allowed();
    }
    return std::string("accepted");
  };
  const std::string stiff = "[simulation]\ncontrol_period_s = 1e-3\nplant_step_s = 1e-3\n";
  EXPECT_EQ(allowed(stiff).find("spool lag"), std::string::npos) << allowed(stiff);
  const std::string lag = stiff + "[plant]\nvalve_time_constant_s = 2e-3\n";
  EXPECT_NE(allowed(lag).find("spool lag 0.002 s"), std::string::npos) << allowed(lag);
}

TEST(Config, APlantStepOutsideRk4sStableRegionIsRefusedWithTheBound) {
  // 5e-4 at 1 kHz gave RMS 0.34 rad with exit 0, 1e-3 NaN.
  for (const char* step : {"5e-4", "1e-3"}) {
    const std::string toml =
        std::string("[simulation]\ncontrol_period_s = 1e-3\nplant_step_s = ") + step + "\n";
    try {
      loadScenarioString(toml);
      ADD_FAILURE() << step;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "simulation.plant_step_s");
      EXPECT_NE(e.allowed().find("RK4's stability limit"), std::string::npos) << e.what();
    }
  }
  // Inside the bound (4.2e-4 for the paper's plant) it runs and is accepted.
  EXPECT_NO_THROW(
      loadScenarioString("[simulation]\ncontrol_period_s = 1e-3\nplant_step_s = 2.5e-4\n"));
  // A softer plant (10x the oil volume) allows a larger step.
  EXPECT_NO_THROW(
      loadScenarioString("[simulation]\ncontrol_period_s = 1e-3\nplant_step_s = "
                         "5e-4\n[plant]\ntotal_volume_m3 = 7e-5\n"));
}
