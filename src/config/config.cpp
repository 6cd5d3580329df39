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
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>

#include "hydroarc/sim/scenario_schema.hpp"
#include "registry.hpp"
#include "shared/toml_text.hpp"

namespace hydroarc {

namespace {

using config_detail::currentValue;
using config_detail::noSuchKey;
using config_detail::registry;
using config_detail::Spec;
using config_detail::table;

using toml_text::describe;

void applyNode(Scenario& sc, const std::string& key, const toml::node& n) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(key, describe(n), noSuchKey(key));
  }
  const std::string shown = describe(n);
  switch (spec->type) {
    case ParamType::kReal: {
      const std::optional<double> v = toml_text::asNumber(n);
      if (!v || !spec->info.range.contains(*v)) throw ConfigError(key, shown, spec->allowed);
      spec->real(sc) = *v;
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

}  // namespace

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
  applyTable(sc, toml_text::parse(toml_text, source_name), "");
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

void applyOverride(Scenario& sc, std::string_view assignment) {
  const auto [key, text] = splitAssignment(assignment);
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(key, "\"" + text + "\"", noSuchKey(key));
  }
  // The value is read as it would be in the file, so the same rules apply.
  // Strings and choices may be written without quotes on the command line;
  // quoted, they are TOML strings, basic ("...") or literal ('...').
  std::string doc = "v = " + text;
  if ((spec->type == ParamType::kString || spec->type == ParamType::kChoice) &&
      (text.empty() || (text.front() != '"' && text.front() != '\''))) {
    doc = "v = " + toml_text::tomlString(text);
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

void setKeyValue(Scenario& sc, std::string_view key_view, const KeyValue& value) {
  const std::string key(key_view);
  const Spec* spec = registry().find(key);
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          const bool whole = v == std::floor(v) && std::fabs(v) < 9.2e18;
          if (spec != nullptr && spec->type == ParamType::kInteger && whole) {
            applyNode(sc, key, toml::value<std::int64_t>(static_cast<std::int64_t>(v)));
          } else {
            applyNode(sc, key, toml::value<double>(v));
          }
        } else if constexpr (std::is_same_v<T, int>) {
          applyNode(sc, key, toml::value<std::int64_t>(v));
        } else {
          applyNode(sc, key, toml::value<T>(v));
        }
      },
      value);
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
