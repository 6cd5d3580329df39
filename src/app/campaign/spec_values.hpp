#pragma once
// The campaign spec's TOML readers (private to src/app/campaign): each value
// read with its key's type, a refusal naming the key, the value and what is
// allowed; spec.cpp reads [campaign] and --set, spec_draw.cpp each [[draw]].

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/run_summary.hpp"
#include "toml_text.hpp"

namespace hydroarc::spec_detail {

using toml_text::describe;
using toml_text::tomlString;

inline const char* const kDistNames[] = {"uniform", "log_uniform", "normal", "integer", "choice"};

using toml_text::describe;
using toml_text::tomlString;

/// The schema entry of `k` in `list` (kCampaignSpecKeys, kDrawSpecKeys), or nullptr.
template <std::size_t N>
const SpecKey* find(const SpecKey (&list)[N], std::string_view k) {
  for (const SpecKey& x : list) {
    if (k == x.name) return &x;
  }
  return nullptr;
}

template <std::size_t N>
std::string listText(const SpecKey (&list)[N]) {
  std::string s;
  for (const SpecKey& x : list) s += (s.empty() ? "" : ", ") + std::string(x.name);
  return s;
}

inline std::string text(const toml::node& n, const std::string& key) {
  const auto* s = n.as_string();
  if (s == nullptr) throw ConfigError(key, describe(n), "a string");
  return s->get();
}

inline double number(const toml::node& n, const std::string& key) {
  const std::optional<double> v = toml_text::asNumber(n);
  if (!v || !std::isfinite(*v)) throw ConfigError(key, describe(n), "a finite number");
  return *v;
}

inline std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo,
                            std::int64_t hi) {
  const auto* i = n.as_integer();
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (i == nullptr || i->get() < lo || i->get() > hi) throw ConfigError(key, describe(n), allowed);
  return i->get();
}

inline const toml::array& array(const toml::node& n, const std::string& key, const char* of) {
  const auto* a = n.as_array();
  if (a == nullptr) throw ConfigError(key, describe(n), std::string("an array of ") + of);
  return *a;
}

inline std::vector<std::string> strings(const toml::node& n, const std::string& key) {
  std::vector<std::string> out;
  const toml::array& a = array(n, key, "strings");
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(text(a[i], key));
  return out;
}

/// A number, or an array of numbers of the keys' count, for scale / offset.
inline std::vector<double> numbers(const toml::node& n, const std::string& key, std::size_t count) {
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

inline bool validName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

/// Fixed columns of runs.csv: a draw may not be named like one.
inline bool isFixedColumn(const std::string& s) {
  for (const char* f : {"sample", "scenario", "controller", "status", "message"}) {
    if (s == f) return true;
  }
  for (const SummaryField& f : kSummaryFields) {
    if (s == f.name) return true;
  }
  return false;
}

/// One [[draw]] table (draw.<index>.* in messages), checked on its own.
Draw parseDraw(const toml::table& t, std::size_t index);

}  // namespace hydroarc::spec_detail
