#pragma once
// One schema entry per key, in the manner of ros2_controllers'
// generate_parameter_library: a parameter struct lists its scalar members once,
// one line per key holding the type, the default, the allowed range, the unit,
// the source and the description:
//
//   #define HYDROARC_PID_GAINS(X) [backslash-continued lines]
//     X(double, kp, 100.0, atLeast(0.0), "V/rad", "ours", "proportional gain")
//     X(bool, feedforward, true, anyValue(), "", "ours", "velocity feed-forward")
//   struct PidGains {
//     HYDROARC_PARAMS(PidGains, HYDROARC_PID_GAINS)
//   };
//
// That line declares the member with its default and its schema entry. From the
// entries come the TOML parsing, --set, the resolved config.toml, `hydroarc
// keys`, docs/parameters.md (config layer) and the range checks (checkParams,
// below) that both the loader and the constructors of library users run, with
// one message format: ConfigError{key, value, allowed}.
//
// A struct with nested parameter blocks, or with values that are not plain
// members (array elements, keys whose names do not follow the member's),
// defines `template <class V> static void visitMore(V& v)` beside the list:
//   v.field(info, get)        one more value, get = [](auto& s) -> auto& { ... }
//   v.block(prefix, get)      a nested parameter struct, its keys prefix + names
//   v.rootBlock(prefix, get)  the same, keyed from the scenario's root
//   v.rootField(info, get)    a value keyed from the root (info.name is the whole key)
// and, for relations between its keys, `static void checkRelations(const S&,
// const KeyPath&)`.

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace hydroarc {

/// Bad input: the key, the value as written and what is allowed.
class ConfigError : public std::invalid_argument {
 public:
  /// A key or value longer than kMaxShown characters is cut in the message
  /// (and in key()/value()), with its length: a 10 MB typo is not echoed.
  static constexpr std::size_t kMaxShown = 200;
  static constexpr std::size_t kMaxAllowedShown = 2000;  ///< lists of names are longer

  ConfigError(std::string key, std::string value, std::string allowed)
      : std::invalid_argument("config key '" + shorten(key) + "' = " + shorten(value) + ": " +
                              (allowed.rfind("no such key", 0) == 0
                                   ? shorten(allowed, kMaxAllowedShown)
                                   : "allowed " + shorten(allowed, kMaxAllowedShown))),
        key_(shorten(std::move(key))),
        value_(shorten(std::move(value))),
        allowed_(shorten(std::move(allowed), kMaxAllowedShown)) {}
  /// A file that is not TOML: "path:line:column: not valid TOML: <the parser's
  /// message>", as a compiler reports it; key() is path:line:column.
  static ConfigError syntax(std::string where, const std::string& parser_message) {
    where = shorten(std::move(where));
    return ConfigError(where + ": not valid TOML: " + parser_message, where, "(not valid TOML)",
                       "valid TOML: " + parser_message);
  }
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  ConfigError(const std::string& message, std::string key, std::string value, std::string allowed)
      : std::invalid_argument(message),
        key_(std::move(key)),
        value_(std::move(value)),
        allowed_(std::move(allowed)) {}
  static std::string shorten(std::string s, std::size_t most = kMaxShown) {
    if (s.size() <= most) return s;
    const std::size_t n = s.size();
    s.resize(most);
    return s + "... (" + std::to_string(n) + " characters)";
  }
  std::string key_, value_, allowed_;
};

/// Shortest decimal that reads back to the same double (std::to_chars).
inline std::string formatDouble(double v) {
  if (v == 0.0) v = 0.0;  // print -0 as 0
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// A double as a TOML float literal: formatDouble, with ".0" where it would
/// read back as an integer ("200" -> "200.0").
inline std::string formatTomlFloat(double v) {
  std::string s = formatDouble(v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// The values a number may take: finite, and within [lo, hi] with open or
/// closed ends. Booleans, strings and choices take anyValue().
struct Range {
  double lo = -kUnbounded;
  double hi = kUnbounded;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "a finite number > 0 [s]", "an integer in [0, 100]".
  std::string describe(bool integer, std::string_view unit) const {
    std::string what = integer ? "an integer" : "a finite number";
    if (lo > -kUnbounded && hi < kUnbounded) {
      what += std::string(" in ") + (lo_open ? "(" : "[") + formatDouble(lo) + ", " +
              formatDouble(hi) + (hi_open ? ")" : "]");
    } else if (lo > -kUnbounded) {
      what += (lo_open ? " > " : " >= ") + formatDouble(lo);
    } else if (hi < kUnbounded) {
      what += (hi_open ? " < " : " <= ") + formatDouble(hi);
    }
    if (!unit.empty()) what += " [" + std::string(unit) + "]";
    return what;
  }
};

constexpr Range anyValue() {
  return Range{};
}
/// v > lo (and v <= hi).
constexpr Range above(double lo, double hi = kUnbounded) {
  return Range{lo, hi, true, false};
}
/// v >= lo (and v <= hi).
constexpr Range atLeast(double lo, double hi = kUnbounded) {
  return Range{lo, hi, false, false};
}
/// lo <= v <= hi.
constexpr Range within(double lo, double hi) {
  return Range{lo, hi, false, false};
}

/// One key's schema entry (the struct's member is declared by the same line).
struct ParamInfo {
  std::string name;  ///< key relative to the struct's prefix
  Range range{};
  std::string unit;
  std::string source;  ///< "paper", "notes" (design notes) or "ours"
  std::string doc;
};

/// Names of an enum's values in the TOML files: specialise with
/// `static constexpr std::array<std::pair<E, std::string_view>, N> values`.
template <class E>
struct ChoiceNames;

enum class ParamType { kReal, kInteger, kBool, kString, kChoice };

template <class T>
constexpr ParamType paramTypeOf() {
  if constexpr (std::is_same_v<T, double>) {
    return ParamType::kReal;
  } else if constexpr (std::is_same_v<T, int>) {
    return ParamType::kInteger;
  } else if constexpr (std::is_same_v<T, bool>) {
    return ParamType::kBool;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return ParamType::kString;
  } else {
    static_assert(std::is_enum_v<T>, "a parameter is a double, int, bool, string or enum");
    return ParamType::kChoice;
  }
}

template <class E>
std::string_view choiceName(E e) {
  for (const auto& [value, name] : ChoiceNames<E>::values) {
    if (value == e) return name;
  }
  return "?";
}

/// What a key allows, as the messages and `hydroarc keys` print it.
template <class T>
std::string allowedText(const ParamInfo& info) {
  constexpr ParamType type = paramTypeOf<T>();
  if constexpr (type == ParamType::kBool) {
    return "true or false";
  } else if constexpr (type == ParamType::kString) {
    return "any string";
  } else if constexpr (type == ParamType::kChoice) {
    std::string s = "one of";
    for (const auto& c : ChoiceNames<T>::values) s += " \"" + std::string(c.second) + "\"";
    return s;
  } else {
    return info.range.describe(type == ParamType::kInteger, info.unit);
  }
}

/// Where a struct's keys sit: `prefix` for its own keys, `root` for keys
/// written from the scenario's root (rootBlock, rootField).
struct KeyPath {
  std::string prefix;
  std::string root;
  std::string key(std::string_view name) const { return prefix + std::string(name); }
};

namespace detail {
template <class S, class V>
void visitMoreIfAny(V& v) {
  if constexpr (requires { S::visitMore(v); }) S::visitMore(v);
}
}  // namespace detail

// The list macros: X(type, name, default, range, unit, source, doc).
#define HYDROARC_PARAM_MEMBER(type, name, value, range, unit, source, doc) type name = value;
#define HYDROARC_PARAM_VISIT(type, name, value, range, unit, source, doc) \
  v.field(                                                                \
      ::hydroarc::ParamInfo{#name, ::hydroarc::range, unit, source, doc}, \
      [](auto& s_) -> auto& { return s_.name; });
/// Declares the members of LIST and `visitParams(v)`, which visits them (and
/// the struct's visitMore, if it has one).
#define HYDROARC_PARAMS(Self, LIST)              \
  LIST(HYDROARC_PARAM_MEMBER)                    \
  template <class V>                             \
  static void visitParams(V& v) {                \
    LIST(HYDROARC_PARAM_VISIT)                   \
    ::hydroarc::detail::visitMoreIfAny<Self>(v); \
  }

namespace detail {

/// Range checks of one struct's values, recursing into its blocks.
template <class S>
struct ParamChecker {
  const S& s;
  const KeyPath& path;

  template <class Get>
  void check(std::string key, const ParamInfo& info, Get get) const {
    using T = std::remove_cvref_t<decltype(get(s))>;
    if constexpr (paramTypeOf<T>() == ParamType::kReal || paramTypeOf<T>() == ParamType::kInteger) {
      const double v = static_cast<double>(get(s));
      if (!info.range.contains(v)) {
        throw ConfigError(
            std::move(key),
            paramTypeOf<T>() == ParamType::kReal ? formatDouble(v) : std::to_string(get(s)),
            allowedText<T>(info));
      }
    }
  }
  template <class Get>
  void field(const ParamInfo& info, Get get) const {
    check(path.key(info.name), info, get);
  }
  template <class Get>
  void rootField(const ParamInfo& info, Get get) const {
    check(path.root + std::string(info.name), info, get);
  }
  template <class Get>
  void block(std::string_view prefix, Get get) const;
  template <class Get>
  void rootBlock(std::string_view prefix, Get get) const;
};

}  // namespace detail

/// Checks every value of s against its entry, then the relations between its
/// keys; throws ConfigError naming the key (path.prefix + name).
template <class S>
void checkParams(const S& s, const KeyPath& path) {
  detail::ParamChecker<S> c{s, path};
  S::visitParams(c);
  if constexpr (requires { S::checkRelations(s, path); }) S::checkRelations(s, path);
}

template <class S>
template <class Get>
void detail::ParamChecker<S>::block(std::string_view prefix, Get get) const {
  checkParams(get(s), KeyPath{path.prefix + std::string(prefix), path.root});
}

template <class S>
template <class Get>
void detail::ParamChecker<S>::rootBlock(std::string_view prefix, Get get) const {
  checkParams(get(s), KeyPath{path.root + std::string(prefix), path.root});
}

/// A relation between two keys that does not hold.
[[noreturn]] inline void relationError(const std::string& key, double value,
                                       const std::string& allowed) {
  throw ConfigError(key, formatDouble(value), allowed);
}

}  // namespace hydroarc
