// The scenario's keys as the config layer holds them: one Spec per key of
// Scenario::visitParams, each with a typed accessor into the scenario tree,
// in config.toml's order. Private to src/config (config.cpp, keys.cpp).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/sim/scenario.hpp"

namespace hydroarc::config_detail {

/// One key: its schema entry and a typed accessor into the scenario tree.
struct Spec {
  std::string key;
  ParamType type = ParamType::kReal;
  ParamInfo info;
  std::string allowed;
  std::function<double&(Scenario&)> real;
  std::function<int&(Scenario&)> integer;
  std::function<bool&(Scenario&)> boolean;
  std::function<std::string&(Scenario&)> text;
  std::vector<std::string> choices;
  std::function<void(Scenario&, std::string_view)> set_choice;
  std::function<std::string(Scenario&)> get_choice;
  /// Where the value lives in the scenario, for every type (choices included):
  /// which block holds a key says which controllers read it.
  std::function<const void*(Scenario&)> address;
};

class Registry {
 public:
  Registry();
  const std::vector<Spec>& specs() const { return specs_; }
  const Spec* find(std::string_view key) const {
    const auto it = index_.find(std::string(key));
    return it == index_.end() ? nullptr : &specs_[it->second];
  }

 private:
  std::vector<Spec> specs_;
  std::map<std::string, std::size_t> index_;
};

/// The one registry, built on first use.
const Registry& registry();

/// What to say of a key that is not in the registry: "no such key ...", or,
/// for a key that was renamed, "no such key: renamed to NEW (why)" (see
/// hydroarc::renamedKey).
std::string noSuchKey(std::string_view key);

/// "renamed to NEW (why)" for an old key (or key prefix), else empty.
std::string renamedKey(std::string_view old, bool prefix);

/// The table of a key: "plant" for "plant.inertia_kgm2".
std::string table(const std::string& key);

/// The value of a key in sc as it would be written in TOML.
std::string currentValue(const Spec& s, const Scenario& sc);

}  // namespace hydroarc::config_detail
