// A campaign spec's [[draw]] table (spec.hpp): its keys, its distribution's
// parameters and the drawn keys' types, checked on their own; what needs the
// base scenarios is checked by planCampaign (draw.cpp).
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "spec_values.hpp"

namespace hydroarc::spec_detail {

Draw parseDraw(const toml::table& t, std::size_t index) {
  const std::string p = "draw." + std::to_string(index) + ".";
  for (auto&& [k, v] : t) {
    if (find(kDrawSpecKeys, k.str()) == nullptr) {
      throw ConfigError(p + std::string(k.str()), describe(v),
                        "no such key (a [[draw]] takes " + listText(kDrawSpecKeys) + ")");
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
      throw ConfigError(where, tomlString(k),
                        renamedKey(k).empty() ? "a scenario key (run 'hydroarc keys' for the list)"
                                              : e.allowed());
    }
    (void)dom;
    if (k == "controller.type") {
      throw ConfigError(where, tomlString(k),
                        "a key other than controller.type (campaign.controllers names the "
                        "controllers; every sample runs each of them)");
    }
    if (!seen.insert(k).second) throw ConfigError(where, tomlString(k), "each key once");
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
    throw ConfigError(p + "dist", tomlString(dn),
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
        throw ConfigError(where, tomlString(d.keys[j]),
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
        throw ConfigError(p + "dist", tomlString(dn),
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
    throw ConfigError(p + "name", tomlString(d.name),
                      "letters, digits and _ . + - (a column of runs.csv, not a fixed column's "
                      "name, not . or ..)");
  }
  return d;
}

}  // namespace hydroarc::spec_detail
