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

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

constexpr long kMaxSamples = 1000000000;

const char* const kCampaignKeys[] = {"name", "base", "controllers",  "tuned", "samples",
                                     "seed", "set",  "tune_samples", "format"};
const char* const kDrawKeys[] = {"key",  "keys", "name",   "dist",     "low",   "high",
                                 "mean", "std",  "values", "relative", "scale", "offset"};
const char* const kDistNames[] = {"uniform", "log_uniform", "normal", "integer", "choice"};

std::string tomlQuoted(std::string_view s) {
  std::ostringstream os;
  os << toml::value<std::string>(std::string(s));
  return os.str();
}

std::string describe(const toml::node& n) {
  if (const auto* s = n.as_string()) return tomlQuoted(s->get());
  if (const auto* f = n.as_floating_point()) return formatDouble(f->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_array()) return "(an array)";
  if (n.is_table()) return "(a table)";
  return "(a date or time)";
}

template <std::size_t N>
bool known(const char* const (&list)[N], std::string_view k) {
  for (const char* x : list) {
    if (k == x) return true;
  }
  return false;
}

template <std::size_t N>
std::string listText(const char* const (&list)[N]) {
  std::string s;
  for (const char* x : list) s += (s.empty() ? "" : ", ") + std::string(x);
  return s;
}

std::string text(const toml::node& n, const std::string& key) {
  const auto* s = n.as_string();
  if (s == nullptr) throw ConfigError(key, describe(n), "a string");
  return s->get();
}

double number(const toml::node& n, const std::string& key) {
  double v = 0.0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    throw ConfigError(key, describe(n), "a finite number");
  }
  if (!std::isfinite(v)) throw ConfigError(key, describe(n), "a finite number");
  return v;
}

std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo,
                     std::int64_t hi) {
  const auto* i = n.as_integer();
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (i == nullptr || i->get() < lo || i->get() > hi) throw ConfigError(key, describe(n), allowed);
  return i->get();
}

const toml::array& array(const toml::node& n, const std::string& key, const char* of) {
  const auto* a = n.as_array();
  if (a == nullptr) throw ConfigError(key, describe(n), std::string("an array of ") + of);
  return *a;
}

std::vector<std::string> strings(const toml::node& n, const std::string& key) {
  std::vector<std::string> out;
  const toml::array& a = array(n, key, "strings");
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(text(a[i], key));
  return out;
}

/// A number, or an array of numbers of the keys' count, for scale / offset.
std::vector<double> numbers(const toml::node& n, const std::string& key, std::size_t count) {
  std::vector<double> out;
  if (const auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number((*a)[i], key));
    if (out.size() != count) {
      throw ConfigError(
          key, "(an array of " + std::to_string(out.size()) + ")",
          "a number, or an array of " + std::to_string(count) + " numbers (one per key)");
    }
  } else {
    out.assign(count, number(n, key));
  }
  return out;
}

bool validName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

/// Fixed columns of runs.csv: a draw may not be named like one.
bool isFixedColumn(const std::string& s) {
  for (const char* f : {"sample", "scenario", "controller", "status", "message"}) {
    if (s == f) return true;
  }
  for (const SummaryField& f : kSummaryFields) {
    if (s == f.name) return true;
  }
  return false;
}

Draw parseDraw(const toml::table& t, std::size_t index) {
  const std::string p = "draw." + std::to_string(index) + ".";
  for (auto&& [k, v] : t) {
    if (!known(kDrawKeys, k.str())) {
      throw ConfigError(p + std::string(k.str()), describe(v),
                        "no such key (a [[draw]] takes " + listText(kDrawKeys) + ")");
    }
  }
  Draw d;
  const toml::node* key = t.get("key");
  const toml::node* keys = t.get("keys");
  if ((key == nullptr) == (keys == nullptr)) {
    throw ConfigError(p + "key", key ? describe(*key) : "(missing)",
                      "exactly one of key = \"a.b\" or keys = [\"a.b\", ...]");
  }
  if (key != nullptr) {
    d.keys.push_back(text(*key, p + "key"));
  } else {
    d.several_keys = true;
    d.keys = strings(*keys, p + "keys");
    if (d.keys.empty()) throw ConfigError(p + "keys", "[]", "at least one scenario key");
  }
  std::set<std::string> seen;
  for (const auto& k : d.keys) {
    const std::string where = p + (d.several_keys ? "keys" : "key");
    KeyDomain dom;
    try {
      dom = keyDomain(k);
    } catch (const ConfigError& e) {  // a renamed key says its new name
      throw ConfigError(where, tomlQuoted(k),
                        renamedKey(k).empty() ? "a scenario key (run 'hydroarc keys' for the list)"
                                              : e.allowed());
    }
    (void)dom;
    if (k == "controller.type") {
      throw ConfigError(where, tomlQuoted(k),
                        "a key other than controller.type (campaign.controllers names the "
                        "controllers; every sample runs each of them)");
    }
    if (!seen.insert(k).second) throw ConfigError(where, tomlQuoted(k), "each key once");
  }
  const toml::node* dist = t.get("dist");
  if (dist == nullptr) {
    throw ConfigError(p + "dist", "(missing)",
                      "one of \"uniform\" \"log_uniform\" \"normal\" \"integer\" \"choice\"");
  }
  const std::string dn = text(*dist, p + "dist");
  bool found = false;
  for (int i = 0; i < 5; ++i) {
    if (dn == kDistNames[i]) {
      d.dist = static_cast<DrawDist>(i);
      found = true;
    }
  }
  if (!found) {
    throw ConfigError(p + "dist", tomlQuoted(dn),
                      "one of \"uniform\" \"log_uniform\" \"normal\" \"integer\" \"choice\"");
  }
  // Which parameters each distribution takes; any other is refused.
  const auto uses = [&](const char* k) {
    switch (d.dist) {
      case DrawDist::kUniform:
      case DrawDist::kLogUniform:
      case DrawDist::kInteger:
        return std::strcmp(k, "low") == 0 || std::strcmp(k, "high") == 0;
      case DrawDist::kNormal:
        return std::strcmp(k, "low") == 0 || std::strcmp(k, "high") == 0 ||
               std::strcmp(k, "mean") == 0 || std::strcmp(k, "std") == 0;
      case DrawDist::kChoice:
        return std::strcmp(k, "values") == 0;
    }
    return false;
  };
  for (const char* k : {"low", "high", "mean", "std", "values"}) {
    const toml::node* n = t.get(k);
    if (n != nullptr && !uses(k)) {
      throw ConfigError(p + k, describe(*n), "not used by dist = \"" + dn + "\"");
    }
    if (n == nullptr && uses(k) &&
        !(d.dist == DrawDist::kNormal &&
          (std::strcmp(k, "low") == 0 || std::strcmp(k, "high") == 0))) {
      throw ConfigError(p + k, "(missing)", "required by dist = \"" + dn + "\"");
    }
  }
  if (const toml::node* n = t.get("low")) {
    d.has_low = true;
    d.low = number(*n, p + "low");
  }
  if (const toml::node* n = t.get("high")) {
    d.has_high = true;
    d.high = number(*n, p + "high");
  }
  if (d.has_low && d.has_high && !(d.low < d.high)) {
    throw ConfigError(p + "high", formatDouble(d.high), "a number > low = " + formatDouble(d.low));
  }
  if (d.dist == DrawDist::kLogUniform && !(d.low > 0.0)) {
    throw ConfigError(p + "low", formatDouble(d.low), "a number > 0 (log_uniform)");
  }
  if (d.dist == DrawDist::kInteger) {
    for (const auto& [k, v] : {std::pair{"low", d.low}, std::pair{"high", d.high}}) {
      if (v != std::floor(v) || std::fabs(v) > 9.0e15) {
        throw ConfigError(p + k, formatDouble(v), "an integer (dist = \"integer\")");
      }
    }
  }
  if (d.dist == DrawDist::kNormal) {
    d.mean = number(*t.get("mean"), p + "mean");
    d.std = number(*t.get("std"), p + "std");
    if (!(d.std > 0.0)) throw ConfigError(p + "std", formatDouble(d.std), "a number > 0");
  }
  if (d.dist == DrawDist::kChoice) {
    const toml::array& a = array(*t.get("values"), p + "values", "numbers, strings or booleans");
    if (a.empty()) throw ConfigError(p + "values", "[]", "at least one value");
    for (std::size_t i = 0; i < a.size(); ++i) {
      ChoiceValue c;
      if (const auto* s = a[i].as_string()) {
        c.kind = ChoiceValue::Kind::kString;
        c.text = s->get();
      } else if (const auto* b = a[i].as_boolean()) {
        c.kind = ChoiceValue::Kind::kBool;
        c.flag = b->get();
      } else {
        c.number = number(a[i], p + "values");
      }
      d.values.push_back(std::move(c));
    }
  }
  if (const toml::node* n = t.get("relative")) {
    const auto* b = n->as_boolean();
    if (b == nullptr) throw ConfigError(p + "relative", describe(*n), "true or false");
    d.relative = b->get();
  }
  const std::size_t nk = d.keys.size();
  d.scale.assign(nk, 1.0);
  d.offset.assign(nk, 0.0);
  for (const char* k : {"scale", "offset"}) {
    const toml::node* n = t.get(k);
    if (n == nullptr) continue;
    if (d.relative) {
      throw ConfigError(p + k, describe(*n),
                        "only with relative = false (a relative draw multiplies the base value)");
    }
    (std::strcmp(k, "scale") == 0 ? d.scale : d.offset) = numbers(*n, p + k, nk);
  }
  for (double s : d.scale) {
    if (s == 0.0) throw ConfigError(p + "scale", "0", "a number other than 0");
  }
  // Keys' types: numbers for every distribution but a choice of non-numbers.
  bool numeric_values = true;
  for (const auto& c : d.values)
    numeric_values = numeric_values && c.kind == ChoiceValue::Kind::kNumber;
  for (std::size_t j = 0; j < nk; ++j) {
    const std::string where = p + (d.several_keys ? "keys" : "key");
    const KeyDomain dom = keyDomain(d.keys[j]);
    const bool is_num = dom.type == ParamType::kReal || dom.type == ParamType::kInteger;
    if (d.dist != DrawDist::kChoice || numeric_values) {
      if (!is_num) {
        throw ConfigError(where, tomlQuoted(d.keys[j]),
                          "a numeric key for dist = \"" + dn + "\" (the key takes " + dom.allowed +
                              "; a choice of its values can draw it)");
      }
    } else if (d.scale[j] != 1.0 || d.offset[j] != 0.0) {
      throw ConfigError(p + "scale", formatDouble(d.scale[j]),
                        "1 and offset 0 for a choice of non-numbers");
    }
    if (d.relative && dom.type != ParamType::kReal) {
      throw ConfigError(p + "relative", "true",
                        "false for key " + d.keys[j] + " (only real keys are drawn relative)");
    }
    if (dom.type == ParamType::kInteger) {
      if (d.dist != DrawDist::kInteger && d.dist != DrawDist::kChoice) {
        throw ConfigError(p + "dist", tomlQuoted(dn),
                          "\"integer\" or \"choice\" for the integer key " + d.keys[j]);
      }
      if (d.scale[j] != std::floor(d.scale[j]) || d.offset[j] != std::floor(d.offset[j])) {
        throw ConfigError(p + "scale", formatDouble(d.scale[j]),
                          "integers (scale and offset) for the integer key " + d.keys[j]);
      }
      for (const auto& c : d.values) {
        if (c.number != std::floor(c.number)) {
          throw ConfigError(p + "values", formatDouble(c.number),
                            "integers for the integer key " + d.keys[j]);
        }
      }
    }
  }
  if (const toml::node* n = t.get("name")) {
    d.name = text(*n, p + "name");
  } else {
    for (const auto& k : d.keys) d.name += (d.name.empty() ? "" : "+") + k;
  }
  // A column of runs.csv and a dataset of runs.h5 (which refuses . and ..).
  if (!validName(d.name) || isFixedColumn(d.name) || d.name == "." || d.name == "..") {
    throw ConfigError(p + "name", tomlQuoted(d.name),
                      "letters, digits and _ . + - (a column of runs.csv, not a fixed column's "
                      "name, not . or ..)");
  }
  return d;
}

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
  if (t.get("v") == nullptr && string_key) t = parse("v = " + tomlQuoted(value));
  if (array_key && t.get("v") != nullptr && !t.get("v")->is_array()) {
    t = parse("v = [" + value + "]");
    if (t.get("v") == nullptr) t = parse("v = [" + tomlQuoted(value) + "]");
  } else if (array_key && t.get("v") == nullptr) {
    t = parse("v = [" + tomlQuoted(value) + "]");
  }
  if (t.get("v") == nullptr) throw ConfigError(key, "\"" + value + "\"", "a TOML value");
  return t;
}

bool isStringField(std::string_view f) {
  return f == "name" || f == "base" || f == "tuned" || f == "key" || f == "dist" || f == "format";
}
bool isArrayField(std::string_view f) {
  return f == "controllers" || f == "set" || f == "keys" || f == "values";
}

void applySet(toml::table& doc, std::vector<std::string>& scenario_sets,
              const std::string& assignment) {
  const auto [key, value] = splitAssignment(assignment);
  const std::string allowed =
      "campaign.<" + listText(kCampaignKeys) + ">, draw.<N>.<" + listText(kDrawKeys) +
      "> (N from 0, in file order) or a scenario key (applied to every base)";
  if (key.rfind("campaign.", 0) == 0) {
    const std::string f = key.substr(9);
    if (!known(kCampaignKeys, f)) throw ConfigError(key, "\"" + value + "\"", allowed);
    toml::table v = parseValue(key, value, isStringField(f), isArrayField(f));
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
    if (!known(kDrawKeys, f)) throw ConfigError(key, "\"" + value + "\"", allowed);
    toml::table* d = (*draws)[n].as_table();
    if (d == nullptr) throw ConfigError("draw", "(not a table)", "[[draw]] tables");
    toml::table v = parseValue(key, value, isStringField(f), isArrayField(f));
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
      return tomlQuoted(text);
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
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError::syntax(
        std::string(source) + ":" + std::to_string(b.line) + ":" + std::to_string(b.column),
        std::string(e.description()));
  }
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
    if (!known(kCampaignKeys, k.str())) {
      throw ConfigError("campaign." + std::string(k.str()), describe(v),
                        "no such key ([campaign] takes " + listText(kCampaignKeys) + ")");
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
    if (!t) throw ConfigError("campaign.controllers", tomlQuoted(name), allowed);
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
      throw ConfigError("campaign.format", tomlQuoted(f),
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
        throw ConfigError("campaign.set", tomlQuoted(a),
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
          throw ConfigError("draw." + std::to_string(i) + ".key", tomlQuoted(k),
                            "a key no other [[draw]] draws");
        }
      }
      if (!names.insert(d.name).second) {
        throw ConfigError("draw." + std::to_string(i) + ".name", tomlQuoted(d.name),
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
  o << "name = " << tomlQuoted(s.name) << "\n";
  o << "base = " << tomlQuoted(s.basePath()) << "\n";
  o << "controllers = [";
  for (std::size_t i = 0; i < s.controller_types.size(); ++i) {
    o << (i ? ", " : "") << tomlQuoted(controllerName(s.controller_types[i]));
  }
  o << "]\n";
  o << "tuned = " << tomlQuoted(s.tunedDir()) << "\n";
  o << "samples = " << s.samples << "\n";
  o << "seed = " << s.seed << "\n";
  o << "tune_samples = " << s.tune_samples << "\n";
  o << "format = " << (s.format == OutputFormat::kHdf5 ? "\"hdf5\"" : "\"csv\"") << "\n";
  o << "set = [";
  for (std::size_t i = 0; i < s.set.size(); ++i) o << (i ? ", " : "") << tomlQuoted(s.set[i]);
  o << "]\n";
  for (const Draw& d : s.draws) {
    o << "\n[[draw]]\n";
    o << "name = " << tomlQuoted(d.name) << "\n";
    if (d.several_keys) {
      o << "keys = [";
      for (std::size_t i = 0; i < d.keys.size(); ++i) o << (i ? ", " : "") << tomlQuoted(d.keys[i]);
      o << "]\n";
    } else {
      o << "key = " << tomlQuoted(d.keys[0]) << "\n";
    }
    o << "dist = " << tomlQuoted(drawDistName(d.dist)) << "\n";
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
