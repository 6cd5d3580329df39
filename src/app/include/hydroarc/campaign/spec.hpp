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
