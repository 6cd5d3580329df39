#pragma once
// A Monte Carlo campaign's spec (docs/campaigns.md): a base scenario (or a
// suite folder), the controllers, the sample count and seed, and one
// distribution per drawn schema key. A spec is a TOML file with a schema like
// every other input: each key is checked, an unknown key is refused naming it,
// `--set key=value` edits spec keys with the same checks; any violation throws
// ConfigError{key, value, allowed}.
//
// clang-format off
//   [campaign]
//   name = "s4_box"                     # default: the file's stem
//   base = "../suite/s4_mismatch.toml"  # a scenario file or a suite folder (relative to the spec)
//   controllers = ["all"]               # names (hydroarc keys: controller.type) or "all"
//   tuned = "../tuned"                  # gains folder; default: as compare picks; "" = defaults
//   samples = 1000
//   seed = 1
//   set = ["simulation.duration_s=2.0"] # scenario overrides applied to every base
//   tune_samples = 16                   # hydroarc tune --campaign: plants per candidate
//   format = "csv"                      # runs.csv, or "hdf5": runs.h5
//
//   [[draw]]
//   key = "plant.bulk_modulus_Pa"       # or keys = [...]: one drawn number for several keys
//   dist = "uniform"                    # uniform | log_uniform | normal | integer | choice
//   low = 0.7                           # uniform, log_uniform, integer; normal: optional truncation
//   high = 1.3
//   mean = 1.0                          # normal
//   std = 0.1                           # normal
//   values = [1, 2, 3]                  # choice (numbers, strings or booleans)
//   relative = true                     # value = base value x drawn number ("x nominal")
//   scale = 1.0                         # absolute draws: value = offset + scale x drawn number
//   offset = 0.0                        #   (numbers, or arrays with one entry per key)
//   name = "beta_factor"                # the column in runs.csv (default: the key)
// clang-format on

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// What a spec key holds (its TOML type), for parsing, --set and the docs.
enum class SpecValue {
  kString,
  kStrings,  ///< an array of strings (--set takes one bare value as an array of one)
  kInteger,
  kNumber,
  kNumbers,  ///< a number, or an array of one number per key
  kBool,
  kValues,  ///< an array of numbers, strings or booleans
};

/// One key of the spec schema.
struct SpecKey {
  std::string_view name;
  SpecValue value;
  std::string_view default_text;  ///< as docs/campaigns.md shows it ("required": none)
  std::string_view description;
};

// The spec's schema (X: name, value, default, description): the [campaign]
// table's keys and those of each [[draw]] table. parseCampaignSpec, --set, the
// key lists of its errors and docs/campaigns.md's key table (tested equal) all
// come from these lists.
#define HYDROARC_CAMPAIGN_SPEC_KEYS(X)                                                          \
  X(name, kString, "the file's stem",                                                           \
    "the campaign's name: letters, digits, _ . + - (tune --campaign writes OUT/<name>)")        \
  X(base, kString, "required", "a scenario TOML file or a suite folder (relative to the spec)") \
  X(controllers, kStrings, "[\"all\"]", "controller names (controller.type) or [\"all\"]")      \
  X(tuned, kString, "as compare picks",                                                         \
    "the tuned gains' root folder (relative to the spec); \"\" = the controllers' defaults")    \
  X(samples, kInteger, "required", "the number of drawn plants, 1 to 1e9")                      \
  X(seed, kInteger, "1", "the seed of every draw (>= 0)")                                       \
  X(set, kStrings, "[]", "scenario overrides, key=value, applied to every base")                \
  X(tune_samples, kInteger, "16", "hydroarc tune --campaign: plants per candidate, 1 to 1e5")   \
  X(format, kString, "\"csv\"", "\"csv\" (runs.csv) or \"hdf5\" (runs.h5)")
#define HYDROARC_DRAW_SPEC_KEYS(X)                                                               \
  X(key, kString, "required, or keys", "the scenario key drawn (hydroarc keys)")                 \
  X(keys, kStrings, "required, or key", "several keys that take one drawn number")               \
  X(name, kString, "the key(s), joined by +", "its column in runs.csv")                          \
  X(dist, kString, "required", "uniform, log_uniform, normal, integer or choice")                \
  X(low, kNumber, "required but for normal", "the lower bound (normal: optional truncation)")    \
  X(high, kNumber, "required but for normal", "the upper bound (normal: optional truncation)")   \
  X(mean, kNumber, "required for normal", "normal: the mean")                                    \
  X(std, kNumber, "required for normal", "normal: the standard deviation (> 0)")                 \
  X(values, kValues, "required for choice", "choice: the values (numbers, strings or booleans)") \
  X(relative, kBool, "false", "value = base value x drawn number (x nominal; real keys only)")   \
  X(scale, kNumbers, "1", "absolute draws: value = offset + scale x drawn number (one per key)") \
  X(offset, kNumbers, "0", "absolute draws: the offset (one per key)")

#define HYDROARC_SPEC_KEY_ENTRY(name, value, default_text, description) \
  SpecKey{#name, SpecValue::value, default_text, description},
inline constexpr SpecKey kCampaignSpecKeys[] = {
    HYDROARC_CAMPAIGN_SPEC_KEYS(HYDROARC_SPEC_KEY_ENTRY)};
inline constexpr SpecKey kDrawSpecKeys[] = {HYDROARC_DRAW_SPEC_KEYS(HYDROARC_SPEC_KEY_ENTRY)};
#undef HYDROARC_SPEC_KEY_ENTRY

enum class DrawDist { kUniform, kLogUniform, kNormal, kInteger, kChoice };

std::string_view drawDistName(DrawDist d);

/// One value of a choice: a number, a string or a boolean.
struct ChoiceValue {
  enum class Kind { kNumber, kString, kBool };
  Kind kind = Kind::kNumber;
  double number = 0.0;
  std::string text;
  bool flag = false;
  /// As TOML writes it (also the form applied with applyOverride).
  std::string toml() const;
  /// As runs.csv shows it (strings unquoted).
  std::string plain() const;
};

struct Draw {
  std::string name;               ///< column of runs.csv
  std::vector<std::string> keys;  ///< one key (`key`) or several (`keys`)
  bool several_keys = false;      ///< written as `keys`
  DrawDist dist = DrawDist::kUniform;
  bool has_low = false, has_high = false;
  double low = 0.0, high = 0.0;
  double mean = 0.0, std = 0.0;
  std::vector<ChoiceValue> values;
  bool relative = false;
  std::vector<double> scale;   ///< one per key (absolute draws), default 1
  std::vector<double> offset;  ///< one per key (absolute draws), default 0
};

struct CampaignSpec {
  std::string source;    ///< the spec file as given ("<string>" when parsed from text)
  std::string base_dir;  ///< folder that relative paths are read from
  std::string name;
  std::string base;                              ///< as written
  std::vector<std::string> controllers;          ///< as written
  std::vector<ControllerType> controller_types;  ///< resolved, in order, no repeats
  bool tuned_given = false;
  std::string tuned;  ///< as written ("" = defaults)
  long samples = 0;
  std::uint64_t seed = 1;
  long tune_samples = 16;  ///< M of `hydroarc tune --campaign` (robust tuning)
  /// runs.csv or runs.h5 (the same values; the journal is CSV either way).
  OutputFormat format = OutputFormat::kCsv;
  std::vector<std::string> set;  ///< key=value on every base scenario
  std::vector<Draw> draws;

  /// base and tuned folder as paths to open (absolute); tuned "" = defaults.
  std::string basePath() const;
  std::string tunedDir() const;
};

/// Parses and checks a spec (the keys and the distributions' parameters;
/// drawn keys must be schema keys of a numeric type, or any type for a choice).
/// `overrides` are --set assignments: campaign.KEY=value, draw.N.KEY=value
/// (N counted from 0 in file order), or a scenario key (added to campaign.set).
/// What needs the base scenarios (ranges against relative values, choice
/// values) is checked by planCampaign (draw.hpp).
CampaignSpec parseCampaignSpec(std::string_view toml_text, std::string_view source,
                               const std::string& base_dir,
                               const std::vector<std::string>& overrides = {});
/// Reads SPEC (a regular file) and parses it, paths relative to its folder.
CampaignSpec loadCampaignSpec(const std::string& path,
                              const std::vector<std::string>& overrides = {});

/// The resolved spec as TOML: every key, paths absolute, numbers in full
/// precision; parseCampaignSpec of it gives the same spec (spec.toml).
std::string renderCampaignSpec(const CampaignSpec& spec);

}  // namespace hydroarc
