#include "hydroarc/campaign/spec.hpp"

#include <toml++/toml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/io/config.hpp"
#include "spec_values.hpp"
#include "toml_text.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

using namespace spec_detail;

constexpr long kMaxSamples = 1000000000;

/// Reads a --set value as TOML; a bare word for a string key is a string, and a
/// single value for an array key is an array of one.
toml::table parseValue(const std::string& key, const std::string& value, bool string_key,
                       bool array_key) {
  const auto parse = [](const std::string& doc) {
    try {
      return toml::parse(std::string_view(doc), std::string_view("--set"));
    } catch (const toml::parse_error&) {
      return toml::table{};
    }
  };
  toml::table t = parse("v = " + value);
  if (t.get("v") == nullptr && string_key) t = parse("v = " + tomlString(value));
  if (array_key && t.get("v") != nullptr && !t.get("v")->is_array()) {
    t = parse("v = [" + value + "]");
    if (t.get("v") == nullptr) t = parse("v = [" + tomlString(value) + "]");
  } else if (array_key && t.get("v") == nullptr) {
    t = parse("v = [" + tomlString(value) + "]");
  }
  if (t.get("v") == nullptr) throw ConfigError(key, "\"" + value + "\"", "a TOML value");
  return t;
}

/// How --set reads a value for a spec key: a bare word as a string, a single
/// value as an array of one.
bool isStringField(const SpecKey& k) {
  return k.value == SpecValue::kString;
}
bool isArrayField(const SpecKey& k) {
  return k.value == SpecValue::kStrings || k.value == SpecValue::kValues;
}

void applySet(toml::table& doc, std::vector<std::string>& scenario_sets,
              const std::string& assignment) {
  const auto [key, value] = splitAssignment(assignment);
  const std::string allowed =
      "campaign.<" + listText(kCampaignSpecKeys) + ">, draw.<N>.<" + listText(kDrawSpecKeys) +
      "> (N from 0, in file order) or a scenario key (applied to every base)";
  if (key.rfind("campaign.", 0) == 0) {
    const std::string f = key.substr(9);
    const SpecKey* sk = find(kCampaignSpecKeys, f);
    if (sk == nullptr) throw ConfigError(key, "\"" + value + "\"", allowed);
    toml::table v = parseValue(key, value, isStringField(*sk), isArrayField(*sk));
    if (doc.get("campaign") == nullptr) doc.insert("campaign", toml::table{});
    toml::table* c = doc.get("campaign")->as_table();
    if (c == nullptr) throw ConfigError("campaign", "(not a table)", "a [campaign] table");
    c->insert_or_assign(f, *v.get("v"));
    return;
  }
  if (key.rfind("draw.", 0) == 0) {
    const std::string rest = key.substr(5);
    const auto dot = rest.find('.');
    const std::string idx = rest.substr(0, dot);
    const std::string f = dot == std::string::npos ? "" : rest.substr(dot + 1);
    toml::array* draws = doc.get("draw") ? doc.get("draw")->as_array() : nullptr;
    const std::size_t count = draws ? draws->size() : 0;
    std::size_t n = 0;
    bool ok =
        !idx.empty() && idx.find_first_not_of("0123456789") == std::string::npos && idx.size() < 10;
    if (ok) n = std::stoul(idx);
    if (!ok || n >= count) {
      throw ConfigError(key, "\"" + value + "\"",
                        "draw.<N>.<field> with N in [0, " + std::to_string(count) +
                            ") (the spec has " + std::to_string(count) + " [[draw]] tables)");
    }
    const SpecKey* sk = find(kDrawSpecKeys, f);
    if (sk == nullptr) throw ConfigError(key, "\"" + value + "\"", allowed);
    toml::table* d = (*draws)[n].as_table();
    if (d == nullptr) throw ConfigError("draw", "(not a table)", "[[draw]] tables");
    toml::table v = parseValue(key, value, isStringField(*sk), isArrayField(*sk));
    d->insert_or_assign(f, *v.get("v"));
    if (f == "key") d->erase("keys");
    if (f == "keys") d->erase("key");
    return;
  }
  // A scenario key: checked against the schema now, applied to every base.
  try {
    (void)keyDomain(key);
  } catch (const ConfigError& e) {  // a renamed key says its new name
    throw ConfigError(key, "\"" + value + "\"", renamedKey(key).empty() ? allowed : e.allowed());
  }
  Scenario probe;
  applyOverride(probe, key + "=" + value);  // the key's own type and range
  scenario_sets.push_back(key + "=" + value);
}

}  // namespace

std::string_view drawDistName(DrawDist d) {
  return kDistNames[static_cast<int>(d)];
}

std::string ChoiceValue::toml() const {
  switch (kind) {
    case Kind::kString:
      return tomlString(text);
    case Kind::kBool:
      return flag ? "true" : "false";
    case Kind::kNumber:
      break;
  }
  return formatTomlFloat(number);
}

std::string ChoiceValue::plain() const {
  switch (kind) {
    case Kind::kString:
      return text;
    case Kind::kBool:
      return flag ? "true" : "false";
    case Kind::kNumber:
      break;
  }
  return formatDouble(number);
}

std::string CampaignSpec::basePath() const {
  fs::path p(base);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  return fs::absolute(p).lexically_normal().string();
}

std::string CampaignSpec::tunedDir() const {
  if (!tuned_given) {
    // As compare picks: the folder `tuned` beside the suite's folder; for a
    // base file, beside the folder that holds it.
    const std::string b = basePath();
    std::error_code ec;
    const std::string suite = fs::is_directory(b, ec) ? b : fs::path(b).parent_path().string();
    CompareOptions o;
    o.suite_dir = suite;
    o.tuned_dir = kTunedBesideSuite;
    return tunedDirFor(o);
  }
  if (tuned.empty()) return "";
  fs::path p(tuned);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  return fs::absolute(p).lexically_normal().string();
}

CampaignSpec parseCampaignSpec(std::string_view toml_text, std::string_view source,
                               const std::string& base_dir,
                               const std::vector<std::string>& overrides) {
  toml::table doc = toml_text::parse(toml_text, source);
  CampaignSpec s;
  s.source = std::string(source);
  s.base_dir = base_dir;
  for (auto&& [k, v] : doc) {
    if (k.str() != "campaign" && k.str() != "draw") {
      throw ConfigError(std::string(k.str()), describe(v),
                        "no such key (a spec has a [campaign] table and [[draw]] tables)");
    }
  }
  std::vector<std::string> scenario_sets;
  for (const auto& o : overrides) applySet(doc, scenario_sets, o);

  const toml::node* cn = doc.get("campaign");
  if (cn == nullptr || !cn->is_table()) {
    throw ConfigError("campaign", cn ? describe(*cn) : "(missing)",
                      "a [campaign] table with base and samples");
  }
  const toml::table& c = *cn->as_table();
  for (auto&& [k, v] : c) {
    if (find(kCampaignSpecKeys, k.str()) == nullptr) {
      throw ConfigError("campaign." + std::string(k.str()), describe(v),
                        "no such key ([campaign] takes " + listText(kCampaignSpecKeys) + ")");
    }
  }
  if (const toml::node* n = c.get("name")) {
    s.name = text(*n, "campaign.name");
  } else {
    s.name = fs::path(std::string(source)).stem().string();
  }
  // It names a folder (tune --campaign writes OUT/<name>/) and the summary.
  if (!validName(s.name) || s.name == "." || s.name == "..") {
    throw ConfigError("campaign.name", "\"" + s.name + "\"",
                      "letters, digits, _ . + - (a folder name, not . or ..)");
  }
  const toml::node* base = c.get("base");
  if (base == nullptr) {
    throw ConfigError("campaign.base", "(missing)",
                      "a scenario TOML file or a suite folder (relative to the spec)");
  }
  s.base = text(*base, "campaign.base");
  if (s.base.empty()) {
    throw ConfigError("campaign.base", "\"\"", "a scenario TOML file or a suite folder");
  }
  s.controllers = {"all"};
  if (const toml::node* n = c.get("controllers"))
    s.controllers = strings(*n, "campaign.controllers");
  std::string allowed = "controller names:";
  for (auto t : kAllControllerTypes) allowed += " \"" + std::string(controllerName(t)) + "\"";
  allowed += ", or [\"all\"]";
  for (const auto& name : s.controllers) {
    if (name == "all") {
      s.controller_types.assign(kAllControllerTypes.begin(), kAllControllerTypes.end());
      break;
    }
    const auto t = parseControllerName(name);
    if (!t) throw ConfigError("campaign.controllers", tomlString(name), allowed);
    bool dup = false;
    for (auto x : s.controller_types) dup = dup || x == *t;
    if (!dup) s.controller_types.push_back(*t);
  }
  if (s.controller_types.empty()) throw ConfigError("campaign.controllers", "[]", allowed);
  if (const toml::node* n = c.get("tuned")) {
    s.tuned_given = true;
    s.tuned = text(*n, "campaign.tuned");
  }
  const toml::node* samples = c.get("samples");
  if (samples == nullptr) {
    throw ConfigError("campaign.samples", "(missing)",
                      "an integer in [1, " + std::to_string(kMaxSamples) + "]");
  }
  s.samples = static_cast<long>(integer(*samples, "campaign.samples", 1, kMaxSamples));
  if (const toml::node* n = c.get("seed")) {
    s.seed = static_cast<std::uint64_t>(
        integer(*n, "campaign.seed", 0, std::numeric_limits<std::int64_t>::max()));
  }
  if (const toml::node* n = c.get("tune_samples")) {
    s.tune_samples = static_cast<long>(integer(*n, "campaign.tune_samples", 1, 100000));
  }
  if (const toml::node* n = c.get("format")) {
    const std::string f = text(*n, "campaign.format");
    if (f == "csv") {
      s.format = OutputFormat::kCsv;
    } else if (f == "hdf5") {
      s.format = OutputFormat::kHdf5;
    } else {
      throw ConfigError("campaign.format", tomlString(f),
                        "\"csv\" (runs.csv) or \"hdf5\" (runs.h5)");
    }
  }
  if (const toml::node* n = c.get("set")) {
    s.set = strings(*n, "campaign.set");
    for (const auto& a : s.set) {
      Scenario probe;
      try {
        applyOverride(probe, a);
      } catch (const ConfigError& e) {
        throw ConfigError("campaign.set", tomlString(a),
                          std::string("key=value of a scenario key: ") + e.what());
      }
    }
  }
  for (auto& a : scenario_sets) s.set.push_back(std::move(a));

  if (const toml::node* dn = doc.get("draw")) {
    const auto* arr = dn->as_array();
    if (arr == nullptr || !arr->is_array_of_tables()) {
      throw ConfigError("draw", describe(*dn), "[[draw]] tables");
    }
    std::set<std::string> keys;
    std::set<std::string> names;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      Draw d = parseDraw(*(*arr)[i].as_table(), i);
      for (const auto& k : d.keys) {
        if (!keys.insert(k).second) {
          throw ConfigError("draw." + std::to_string(i) + ".key", tomlString(k),
                            "a key no other [[draw]] draws");
        }
      }
      if (!names.insert(d.name).second) {
        throw ConfigError("draw." + std::to_string(i) + ".name", tomlString(d.name),
                          "a name no other [[draw]] has");
      }
      s.draws.push_back(std::move(d));
    }
  }
  return s;
}

CampaignSpec loadCampaignSpec(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    throw ConfigError("SPEC", "\"" + path + "\"", "an existing campaign TOML file (no such file)");
  }
  if (!fs::is_regular_file(st)) {
    throw ConfigError("SPEC", "\"" + path + "\"", "a regular campaign TOML file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError("SPEC", "\"" + path + "\"",
                      std::string("a readable file (") + std::strerror(errno) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string dir = fs::absolute(fs::path(path)).parent_path().string();
  return parseCampaignSpec(ss.str(), path, dir, overrides);
}

std::string renderCampaignSpec(const CampaignSpec& s) {
  std::ostringstream o;
  o << "# hydroarc campaign spec, resolved: every key, --set applied, paths absolute.\n\n";
  o << "[campaign]\n";
  o << "name = " << tomlString(s.name) << "\n";
  o << "base = " << tomlString(s.basePath()) << "\n";
  o << "controllers = [";
  for (std::size_t i = 0; i < s.controller_types.size(); ++i) {
    o << (i ? ", " : "") << tomlString(controllerName(s.controller_types[i]));
  }
  o << "]\n";
  o << "tuned = " << tomlString(s.tunedDir()) << "\n";
  o << "samples = " << s.samples << "\n";
  o << "seed = " << s.seed << "\n";
  o << "tune_samples = " << s.tune_samples << "\n";
  o << "format = " << (s.format == OutputFormat::kHdf5 ? "\"hdf5\"" : "\"csv\"") << "\n";
  o << "set = [";
  for (std::size_t i = 0; i < s.set.size(); ++i) o << (i ? ", " : "") << tomlString(s.set[i]);
  o << "]\n";
  for (const Draw& d : s.draws) {
    o << "\n[[draw]]\n";
    o << "name = " << tomlString(d.name) << "\n";
    if (d.several_keys) {
      o << "keys = [";
      for (std::size_t i = 0; i < d.keys.size(); ++i) o << (i ? ", " : "") << tomlString(d.keys[i]);
      o << "]\n";
    } else {
      o << "key = " << tomlString(d.keys[0]) << "\n";
    }
    o << "dist = " << tomlString(drawDistName(d.dist)) << "\n";
    if (d.dist == DrawDist::kNormal) {
      o << "mean = " << formatTomlFloat(d.mean) << "\n";
      o << "std = " << formatTomlFloat(d.std) << "\n";
    }
    if (d.has_low) o << "low = " << formatTomlFloat(d.low) << "\n";
    if (d.has_high) o << "high = " << formatTomlFloat(d.high) << "\n";
    if (d.dist == DrawDist::kChoice) {
      o << "values = [";
      for (std::size_t i = 0; i < d.values.size(); ++i) o << (i ? ", " : "") << d.values[i].toml();
      o << "]\n";
    }
    o << "relative = " << (d.relative ? "true" : "false") << "\n";
    if (!d.relative) {
      for (const auto& [k, v] : {std::pair{"scale", &d.scale}, std::pair{"offset", &d.offset}}) {
        o << k << " = [";
        for (std::size_t i = 0; i < v->size(); ++i)
          o << (i ? ", " : "") << formatTomlFloat((*v)[i]);
        o << "]\n";
      }
    }
  }
  return o.str();
}

}  // namespace hydroarc
