// Typed get and set by key (issue 18): setKeyValue sets a schema key from a
// typed value with the checks of a file's value, and agrees with the text path
// (applyOverride) bit for bit; typedKeyValue reads it back without text.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

#include "hydroarc/io/config.hpp"

namespace hydroarc {
namespace {

TEST(TypedKeys, SetAgreesWithTheTextPathAndReadsBack) {
  // A real whose shortest text has 17 digits, an integer, a bool, a choice, a string.
  const double inertia = 0.022 * (1.0 + 1e-16 * 3.0) + 1.234567890123e-7;
  Scenario typed, text;
  setKeyValue(typed, "plant.inertia_kgm2", inertia);
  applyOverride(text, "plant.inertia_kgm2=" + formatDouble(inertia));
  EXPECT_EQ(typed.plant.inertia_kgm2, text.plant.inertia_kgm2);
  EXPECT_EQ(std::get<double>(typedKeyValue(typed, "plant.inertia_kgm2")), inertia);
  setKeyValue(typed, "simulation.computation_delay_samples", 3.0);  // a drawn integer
  EXPECT_EQ(std::get<int>(typedKeyValue(typed, "simulation.computation_delay_samples")), 3);
  setKeyValue(typed, "simulation.computation_delay_samples", 2);
  EXPECT_EQ(typed.simulation.computation_delay_samples, 2);
  setKeyValue(typed, "pid.feedforward", false);
  EXPECT_FALSE(std::get<bool>(typedKeyValue(typed, "pid.feedforward")));
  setKeyValue(typed, "reference.type", std::string("chirp"));
  EXPECT_EQ(std::get<std::string>(typedKeyValue(typed, "reference.type")), "chirp");
  setKeyValue(typed, "scenario.name", std::string("a \"quoted\" name"));
  EXPECT_EQ(typed.name, "a \"quoted\" name");
}

TEST(TypedKeys, SetRefusesWhatAFileWouldNamingKeyAndValue) {
  Scenario sc;
  const auto refusal = [&sc](const std::string& key, const KeyValue& v) {
    try {
      setKeyValue(sc, key, v);
    } catch (const ConfigError& e) {
      return std::string(e.key()) + " | " + e.what();
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("plant.inertia_kgm2", -1.0).find("plant.inertia_kgm2 | "), std::string::npos);
  EXPECT_NE(refusal("plant.inertia_kgm2", -1.0).find("-1"), std::string::npos);
  EXPECT_NE(refusal("plant.inertia_kgm2", std::nan("")), "accepted");
  EXPECT_NE(refusal("simulation.computation_delay_samples", 2.5), "accepted");   // not whole
  EXPECT_NE(refusal("simulation.computation_delay_samples", 1e12), "accepted");  // out of range
  EXPECT_NE(refusal("reference.type", std::string("square")), "accepted");
  EXPECT_NE(refusal("pid.feedforward", 1.0), "accepted");  // a number for a bool
  EXPECT_NE(refusal("plant.no_such_key", 1.0).find("no such key"), std::string::npos);
  EXPECT_EQ(sc.plant.inertia_kgm2, Scenario{}.plant.inertia_kgm2);  // nothing set by a refusal
}

}  // namespace
}  // namespace hydroarc
