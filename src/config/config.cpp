#include "hydroarc/io/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>
#include <utility>

#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/scenario_schema.hpp"

namespace hydroarc {

namespace {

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
};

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

std::string table(const std::string& key) {
  return key.substr(0, key.rfind('.'));
}

class Registry {
 public:
  Registry() {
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
      // Two blocks share the controller. prefix: a name declared twice would
      // shadow one entry and write the key twice into config.toml.
      if (!index_.emplace(specs_[i].key, i).second) {
        throw std::logic_error("schema: key '" + specs_[i].key + "' is declared twice");
      }
    }
  }
  const std::vector<Spec>& specs() const { return specs_; }
  const Spec* find(std::string_view key) const {
    const auto it = index_.find(std::string(key));
    return it == index_.end() ? nullptr : &specs_[it->second];
  }

 private:
  std::vector<Spec> specs_;
  std::map<std::string, std::size_t> index_;
};

const Registry& registry() {
  static const Registry r;
  return r;
}

std::string describe(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.as_string()->get() << '"';
  } else if (n.is_floating_point()) {
    os << formatDouble(n.as_floating_point()->get());
  } else if (n.is_array()) {
    os << "(an array)";
  } else if (n.is_table()) {
    os << "(a table)";
  } else if (const auto* i = n.as_integer()) {
    os << i->get();
  } else if (const auto* b = n.as_boolean()) {
    os << (b->get() ? "true" : "false");
  } else {
    os << "(a date or time)";
  }
  return os.str();
}

void applyNode(Scenario& sc, const std::string& key, const toml::node& n) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(key, describe(n), "no such key (run 'hydroarc keys' for the list)");
  }
  const std::string shown = describe(n);
  switch (spec->type) {
    case ParamType::kReal: {
      double v = 0.0;
      if (const auto* f = n.as_floating_point()) {
        v = f->get();
      } else if (const auto* i = n.as_integer()) {
        v = static_cast<double>(i->get());
      } else {
        throw ConfigError(key, shown, spec->allowed);
      }
      if (!spec->info.range.contains(v)) throw ConfigError(key, shown, spec->allowed);
      spec->real(sc) = v;
      break;
    }
    case ParamType::kInteger: {
      const auto* i = n.as_integer();
      if (i == nullptr) throw ConfigError(key, shown, spec->allowed);
      if (!spec->info.range.contains(static_cast<double>(i->get()))) {
        throw ConfigError(key, shown, spec->allowed);
      }
      spec->integer(sc) = static_cast<int>(i->get());
      break;
    }
    case ParamType::kBool: {
      const auto* b = n.as_boolean();
      if (b == nullptr) throw ConfigError(key, shown, spec->allowed);
      spec->boolean(sc) = b->get();
      break;
    }
    case ParamType::kString: {
      const auto* s = n.as_string();
      if (s == nullptr) throw ConfigError(key, shown, spec->allowed);
      spec->text(sc) = s->get();
      break;
    }
    case ParamType::kChoice: {
      const auto* s = n.as_string();
      bool ok = s != nullptr;
      if (ok) {
        ok = false;
        for (const auto& c : spec->choices) ok = ok || c == s->get();
      }
      if (!ok) throw ConfigError(key, shown, spec->allowed);
      spec->set_choice(sc, s->get());
      break;
    }
  }
}

void applyTable(Scenario& sc, const toml::table& t, const std::string& prefix) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      applyTable(sc, *sub, key);
    } else {
      applyNode(sc, key, v);
    }
  }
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
    case ParamType::kString: {
      std::ostringstream os;
      os << toml::value<std::string>(s.text(sc));
      return os.str();
    }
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

}  // namespace

std::vector<KeyInfo> schema() {
  static const char* kTypes[] = {"real", "integer", "bool", "string", "choice"};
  const Scenario defaults;
  std::vector<KeyInfo> out;
  for (const Spec& s : registry().specs()) {
    out.push_back(KeyInfo{s.key, kTypes[static_cast<int>(s.type)], s.allowed, s.info.unit,
                          s.info.source, s.info.doc, currentValue(s, defaults)});
  }
  return out;
}

KeyDomain keyDomain(std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(a drawn key)",
                      "no such key (run 'hydroarc keys' for the list)");
  }
  return KeyDomain{spec->type, spec->info.range, spec->allowed};
}

Scenario loadScenarioString(std::string_view toml_text, std::string_view source_name) {
  Scenario sc;
  applyScenarioString(sc, toml_text, source_name);
  validate(sc);
  return sc;
}

Scenario loadScenarioFile(const std::string& path) {
  Scenario sc;
  applyScenarioFile(sc, path);
  validate(sc);
  return sc;
}

void applyScenarioString(Scenario& sc, std::string_view toml_text, std::string_view source_name) {
  toml::table t;
  try {
    t = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    // file:line:column and the parser's own words, as a compiler reports.
    const auto& b = e.source().begin;
    throw ConfigError::syntax(
        std::string(source_name) + ":" + std::to_string(b.line) + ":" + std::to_string(b.column),
        std::string(e.description()));
  }
  applyTable(sc, t, "");
}

void applyScenarioFile(Scenario& sc, const std::string& path) {
  // A directory, a FIFO or a device opens as a stream too (a directory then
  // reads as empty: silently the defaults). Only a regular file is a scenario.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw ConfigError("CONFIG", "\"" + path + "\"", "an existing TOML file (no such file)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError("CONFIG", "\"" + path + "\"",
                      std::filesystem::is_directory(status)
                          ? "a TOML file, not a directory"
                          : "a regular TOML file, not a special file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError("CONFIG", "\"" + path + "\"",
                      std::string("a readable TOML file (") + std::strerror(errno) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  applyScenarioString(sc, ss.str(), path);
}

Assignment splitAssignment(std::string_view assignment, std::string_view option) {
  const auto eq = assignment.find('=');
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  if (eq == std::string_view::npos || trim(assignment.substr(0, eq)).empty()) {
    throw ConfigError(std::string(option), "\"" + std::string(assignment) + "\"",
                      "the form key=value");
  }
  return {std::string(trim(assignment.substr(0, eq))),
          std::string(trim(assignment.substr(eq + 1)))};
}

std::vector<ControllerType> controllersReadingKey(std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(a key)",
                      "no such key (run 'hydroarc keys' for the list)");
  }
  // Where the key's value lives says which controller reads it.
  static Scenario probe;
  const void* field = spec->real      ? static_cast<const void*>(&spec->real(probe))
                      : spec->integer ? static_cast<const void*>(&spec->integer(probe))
                      : spec->boolean ? static_cast<const void*>(&spec->boolean(probe))
                      : spec->text    ? static_cast<const void*>(&spec->text(probe))
                                      : nullptr;  // a choice: controller.type, the plant's
  std::vector<ControllerType> out;
  for (ControllerType t : kAllControllerTypes) {
    if (field == nullptr || controllerReadsField(probe.controller, t, field)) out.push_back(t);
  }
  return out;
}

void applyOverride(Scenario& sc, std::string_view assignment) {
  const auto [key, text] = splitAssignment(assignment);
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(key, "\"" + text + "\"", "no such key (run 'hydroarc keys' for the list)");
  }
  // The value is read as it would be in the file, so the same rules apply.
  // Strings and choices may be written without quotes on the command line;
  // quoted, they are TOML strings, basic ("...") or literal ('...').
  std::string doc = "v = " + text;
  if ((spec->type == ParamType::kString || spec->type == ParamType::kChoice) &&
      (text.empty() || (text.front() != '"' && text.front() != '\''))) {
    std::ostringstream os;
    os << "v = " << toml::value<std::string>(text);
    doc = os.str();
  }
  toml::table t;
  try {
    t = toml::parse(std::string_view(doc), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    const bool text_key = spec->type == ParamType::kString || spec->type == ParamType::kChoice;
    throw ConfigError(key, "\"" + text + "\"",
                      text_key ? spec->allowed +
                                     ", written unquoted (the raw text) or as a TOML string "
                                     "(\"...\" or '...')"
                               : spec->allowed);
  }
  const toml::node* n = t.get("v");
  if (n == nullptr || n->is_table() || n->is_array()) {
    throw ConfigError(key, "\"" + text + "\"", spec->allowed);
  }
  applyNode(sc, key, *n);
}

std::string keyValue(const Scenario& sc, std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(read)", "no such key (run 'hydroarc keys' for the list)");
  }
  return currentValue(*spec, sc);
}

std::string toToml(const Scenario& sc) {
  std::ostringstream os;
  os << "# hydroarc resolved scenario: every key, as used for this run.\n";
  std::string current;
  for (const Spec& s : registry().specs()) {
    const std::string t = table(s.key);
    if (t != current) {
      os << "\n[" << t << "]\n";
      current = t;
    }
    os << s.key.substr(t.size() + 1) << " = " << currentValue(s, sc) << "\n";
  }
  return os.str();
}

}  // namespace hydroarc
