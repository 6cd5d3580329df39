#pragma once
// What the config tests share: a scenario text or a --set that must be refused
// naming its key (and, for a text, its value).
#include <gtest/gtest.h>

#include <string>

#include "hydroarc/io/config.hpp"

namespace hydroarc::config_test {

// Expects a ConfigError whose key is `key` and whose message contains `value`.
inline void expectError(const std::string& toml, const std::string& key, const std::string& value) {
  try {
    loadScenarioString(toml);
    ADD_FAILURE() << "no error for: " << toml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
    EXPECT_FALSE(e.allowed().empty());
  }
}
inline void expectOverrideError(const std::string& set, const std::string& key) {
  Scenario sc;
  try {
    applyOverride(sc, set);
    ADD_FAILURE() << "no error for --set " << set;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

}  // namespace hydroarc::config_test
