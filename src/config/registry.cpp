#include "registry.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "hydroarc/sim/scenario_schema.hpp"
#include "shared/toml_text.hpp"

namespace hydroarc::config_detail {

namespace {

/// Visits the scenario's schema (Scenario::visitParams) and records one Spec
/// per key, its accessor composed from the path of blocks that leads to it.
template <class Path>
struct Registrar {
  std::vector<Spec>& out;
  Path path;  ///< Scenario& -> the block being visited
  std::string prefix;
  std::string root;

  template <class Get>
  void field(const ParamInfo& info, Get get) {
    add(prefix + info.name, info, get);
  }
  template <class Get>
  void rootField(const ParamInfo& info, Get get) {
    add(root + info.name, info, get);
  }
  template <class Get>
  void block(std::string_view p, Get get) {
    sub(prefix + std::string(p), get);
  }
  template <class Get>
  void rootBlock(std::string_view p, Get get) {
    sub(root + std::string(p), get);
  }

 private:
  template <class Get>
  auto compose(Get get) const {
    return [ path = path, get ](Scenario & s) -> auto& {
      return get(path(s));
    };
  }
  template <class Get>
  void sub(std::string p, Get get) {
    auto inner = compose(get);
    using Sub = std::remove_reference_t<decltype(inner(std::declval<Scenario&>()))>;
    Registrar<decltype(inner)> r{out, inner, std::move(p), root};
    Sub::visitParams(r);
  }
  template <class Get>
  void add(std::string key, const ParamInfo& info, Get get) {
    auto acc = compose(get);
    using T = std::remove_cvref_t<decltype(acc(std::declval<Scenario&>()))>;
    Spec s;
    s.key = std::move(key);
    s.type = paramTypeOf<T>();
    s.info = info;
    s.allowed = allowedText<T>(info);
    s.address = [acc](Scenario& sc) -> const void* { return &acc(sc); };
    if constexpr (std::is_same_v<T, double>) {
      s.real = acc;
    } else if constexpr (std::is_same_v<T, int>) {
      s.integer = acc;
    } else if constexpr (std::is_same_v<T, bool>) {
      s.boolean = acc;
    } else if constexpr (std::is_same_v<T, std::string>) {
      s.text = acc;
    } else {
      for (const auto& c : ChoiceNames<T>::values) s.choices.emplace_back(c.second);
      s.set_choice = [acc](Scenario& sc, std::string_view v) {
        for (const auto& [value, name] : ChoiceNames<T>::values) {
          if (name == v) acc(sc) = value;
        }
      };
      s.get_choice = [acc](Scenario& sc) { return std::string(choiceName(acc(sc))); };
    }
    out.push_back(std::move(s));
  }
};

}  // namespace

std::string table(const std::string& key) {
  return key.substr(0, key.rfind('.'));
}

Registry::Registry() {
  const auto identity = [](Scenario& s) -> Scenario& { return s; };
  Registrar<decltype(identity)> r{specs_, identity, "", ""};
  Scenario::visitParams(r);
  // Keys of one table together, tables in the order they first appear (a
  // block may declare a key of another table: simulation.control_period_s
  // lives in the nominal model). One [table] each in config.toml.
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < specs_.size(); ++i) first.emplace(table(specs_[i].key), i);
  std::stable_sort(specs_.begin(), specs_.end(), [&first](const Spec& a, const Spec& b) {
    return first.at(table(a.key)) < first.at(table(b.key));
  });
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    // Blocks may share a prefix (plant.: the plant and the servo): a name
    // declared twice would shadow one entry and write the key twice into
    // config.toml.
    if (!index_.emplace(specs_[i].key, i).second) {
      throw std::logic_error("schema: key '" + specs_[i].key + "' is declared twice");
    }
  }
}

const Registry& registry() {
  static const Registry r;
  return r;
}

namespace {

// Keys of earlier versions with their new home and why.
constexpr std::string_view kAdaptWhy =
    "the one adaptation switch of nnarc, nnarc_state, arc and nnarc_dc";
constexpr std::string_view kNnarcWhy =
    "NNARC's own gains moved from controller.* to nnarc.*; controller.* keeps the type, "
    "adapt, the declared nominal model and controller.guard.*";

// The new name of a renamed key, or of a key prefix when `prefix` (some key
// then begins with the new name); empty when `old` is no old name.
std::pair<std::string, std::string_view> renamed(std::string_view old, bool prefix) {
  if (old == "nnarc_dc.adapt" || old == "arc.adapt") return {"controller.adapt", kAdaptWhy};
  // controller.REST -> nnarc.REST for every NNARC gain (issue 18).
  constexpr std::string_view kOld = "controller.";
  if (old.size() > kOld.size() && old.substr(0, kOld.size()) == kOld) {
    const std::string now = "nnarc." + std::string(old.substr(kOld.size()));
    for (const Spec& s : registry().specs()) {
      if (prefix ? s.key.rfind(now, 0) == 0 : s.key == now) return {now, kNnarcWhy};
    }
  }
  return {};
}

}  // namespace

std::string renamedKey(std::string_view old, bool prefix) {
  const auto [now, why] = renamed(old, prefix);
  return now.empty() ? "" : "renamed to " + now + " (" + std::string(why) + ")";
}

std::string noSuchKey(std::string_view key) {
  // A renamed key is refused with its new home, never applied silently.
  const std::string r = renamedKey(key, false);
  if (!r.empty()) return "no such key: " + r;
  return "no such key (run 'hydroarc keys' for the list)";
}

std::string currentValue(const Spec& s, const Scenario& sc_in) {
  Scenario& sc = const_cast<Scenario&>(sc_in);  // accessors are shared by get and set
  switch (s.type) {
    case ParamType::kReal: {
      return formatTomlFloat(s.real(sc));
    }
    case ParamType::kInteger:
      return std::to_string(s.integer(sc));
    case ParamType::kBool:
      return s.boolean(sc) ? "true" : "false";
    case ParamType::kString:
      return toml_text::tomlString(s.text(sc));
    case ParamType::kChoice: {
      // Built in place: GCC 12's -Wrestrict misfires on "\"" + std::string (PR 105329).
      std::string v(1, '"');
      v += s.get_choice(sc);
      v += '"';
      return v;
    }
  }
  return "";
}

}  // namespace hydroarc::config_detail
