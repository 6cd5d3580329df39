#pragma once
// The config layer's TOML helpers, shared privately with the app layer (the
// campaign spec reads TOML with the scenario's rules): one way to show a value
// in an error, one TOML string quoting, one conversion of a syntax error. Not
// installed, not a layer's public header: it needs toml++, which every layer
// links privately.

#include <toml++/toml.h>

#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "hydroarc/io/config.hpp"

namespace hydroarc::toml_text {

/// s as TOML writes a string (a literal '...' where it can, else "..." with escapes).
inline std::string tomlString(std::string_view s) {
  std::ostringstream os;
  os << toml::value<std::string>(std::string(s));
  return os.str();
}

/// A string as an error message shows it: in double quotes, with '"', '\\'
/// and control characters escaped as TOML would (so that the message stays one
/// line and the value can be told from its quotes).
inline std::string shownString(std::string_view s) {
  std::string o(1, '"');
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += buf;
    } else {
      o += c;
    }
  }
  o += '"';
  return o;
}

/// A value as an error message shows it: a string by shownString, numbers in
/// shortest round-trip form, an array or a table named.
inline std::string describe(const toml::node& n) {
  if (const auto* s = n.as_string()) return shownString(s->get());
  if (const auto* f = n.as_floating_point()) return formatDouble(f->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_array()) return "(an array)";
  if (n.is_table()) return "(a table)";
  return "(a date or time)";
}

/// A number (a float, or an integer as a double), or nothing for another type.
inline std::optional<double> asNumber(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

/// Parses a TOML document; a syntax error is a ConfigError naming
/// source:line:column with the parser's own words, as a compiler reports.
inline toml::table parse(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError::syntax(
        std::string(source) + ":" + std::to_string(b.line) + ":" + std::to_string(b.column),
        std::string(e.description()));
  }
}

}  // namespace hydroarc::toml_text
