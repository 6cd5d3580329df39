#pragma once
// Scenario files (TOML) and --set overrides, validated against one declared
// schema: every key has a type, an allowed range, a unit and a source. Any
// violation throws ConfigError naming the key, the value and what is allowed.

#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hydroarc/params/param.hpp"  // ConfigError, formatDouble
#include "hydroarc/sim/scenario.hpp"  // Scenario, validate

namespace hydroarc {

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

/// What one key may take: its type, its numeric range (reals and integers;
/// anyValue() for the others) and the allowed text of the messages. Throws
/// ConfigError for an unknown key (the campaign spec checks drawn keys with it).
struct KeyDomain {
  ParamType type = ParamType::kReal;
  Range range{};
  std::string allowed;
};
KeyDomain keyDomain(std::string_view key);

/// What became of a key of an earlier version: "renamed to NEW (why)" for
/// nnarc_dc.adapt and arc.adapt (-> controller.adapt) and for NNARC's gains
/// as they were named (controller.lambda -> nnarc.lambda, controller.f2.gamma
/// -> nnarc.f2.gamma, ...), else empty. With `prefix`, `old` may begin such
/// keys (controller.f2. -> nnarc.f2.). Every refusal of an unknown key says it:
/// "no such key: renamed to nnarc.lambda (...)".
std::string renamedKey(std::string_view old, bool prefix = false);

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

/// "key = value" split at its first '=', blanks around each part trimmed: the
/// one parser of --set for scenarios and campaign specs. ConfigError naming
/// `option` unless the form is key=value with a key.
struct Assignment {
  std::string key;
  std::string value;
};
Assignment splitAssignment(std::string_view assignment, std::string_view option = "--set");

/// The controllers that read a key: all of them for a key outside the gains
/// blocks (the plant, the nominal model...), else those of its block (pid.* only
/// pid; see controllerReadsField). Conservative: a controller that ignores part
/// of its block (drc the adaptation gains of the networks, pid the observer) is
/// still listed, so a warning built on it is never wrong, only sometimes
/// missing. ConfigError for an unknown key.
std::vector<ControllerType> controllersReadingKey(std::string_view key);

/// The fully resolved scenario as TOML (every key, full precision).
std::string toToml(const Scenario& sc);

/// The current value of one key, typed: a real, an integer, a bool, or a
/// string (a string key, or a choice by its name); ConfigError for an unknown key.
using KeyValue = std::variant<double, int, bool, std::string>;
KeyValue typedKeyValue(const Scenario& sc, std::string_view key);

/// Sets one key to a typed value with the checks a file's value gets (its type
/// and range: ConfigError naming the key, the value and what is allowed),
/// never writing it out as text and reading it back. A whole double for an
/// integer key is taken as that integer (a drawn integer arrives as a double).
void setKeyValue(Scenario& sc, std::string_view key, const KeyValue& value);

/// The current value of one key as it would be written in TOML (e.g. "200.0",
/// "true", "\"pid\""); throws ConfigError for an unknown key.
std::string keyValue(const Scenario& sc, std::string_view key);

}  // namespace hydroarc
