#pragma once
// Scenario files (TOML) and --set overrides, validated against one declared
// schema: every key has a type, an allowed range, a unit and a source. Any
// violation throws ConfigError naming the key, the value and what is allowed.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, std::string value, std::string allowed);
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string key_, value_, allowed_;
};

/// One documented key of the schema, for `hydroarc keys` and the README.
struct KeyInfo {
  std::string key;
  std::string type;     ///< "real", "integer", "bool", "string" or "choice"
  std::string allowed;  ///< human-readable range or choices
  std::string unit;
  std::string source;  ///< "paper", "notes" (design notes) or "ours"
  std::string doc;
  std::string default_value;
};

std::vector<KeyInfo> schema();

/// Defaults (the paper scenario) overridden by a TOML document.
Scenario loadScenarioFile(const std::string& path);
Scenario loadScenarioString(std::string_view toml_text, std::string_view source_name = "<string>");

/// Applies the keys of a TOML document on top of sc (e.g. a tuned-gains
/// fragment, configs/tuned/<controller>.toml), with the same per-key checks;
/// throws ConfigError. Call validate() once everything is applied.
void applyScenarioString(Scenario& sc, std::string_view toml_text,
                         std::string_view source_name = "<string>");
void applyScenarioFile(Scenario& sc, const std::string& path);

/// Applies "key=value" with the key's type and range; throws ConfigError.
void applyOverride(Scenario& sc, std::string_view assignment);

/// Checks relations between keys (step ratios, windows, bounds); throws ConfigError.
void validate(const Scenario& sc);

/// The fully resolved scenario as TOML (every key, full precision).
std::string toToml(const Scenario& sc);

/// The current value of one key as it would be written in TOML (e.g. "200.0",
/// "true", "\"pid\""); throws ConfigError for an unknown key.
std::string keyValue(const Scenario& sc, std::string_view key);

/// Shortest decimal that reads back to the same double (std::to_chars).
std::string formatDouble(double v);

}  // namespace hydroarc
