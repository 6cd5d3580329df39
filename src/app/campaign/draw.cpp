#include "hydroarc/campaign/draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/model/random.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

/// One output of SplitMix64 for the state z (its finaliser after one Weyl step).
std::uint64_t mix64(std::uint64_t z) {
  SplitMix64 g(z);
  return g.next();
}

double unitInterval(SplitMix64& g) {
  return static_cast<double>(g.next() >> 11) * 0x1.0p-53;  // [0, 1)
}

double baseNumber(const Scenario& sc, const std::string& key) {
  const KeyValue v = typedKeyValue(sc, key);  // a real or an integer key (checked by the spec)
  return std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
}

/// A choice value that is not a number, as the key gets it.
KeyValue choiceKeyValue(const ChoiceValue& c) {
  if (c.kind == ChoiceValue::Kind::kBool) return c.flag;
  return c.text;
}

/// Key j's value for the drawn number x in base b.
double mapped(const Draw& d, std::size_t j, double base_value, double x) {
  return d.relative ? base_value * x : d.offset[j] + d.scale[j] * x;
}

struct MapContext {
  const CampaignPlan* plan;
  std::size_t draw;
};

/// Whether x maps into the allowed range of every key of the draw, in every base.
bool mapsInside(const CampaignPlan& plan, std::size_t di, double x) {
  const Draw& d = plan.spec.draws[di];
  for (std::size_t j = 0; j < d.keys.size(); ++j) {
    const KeyDomain dom = keyDomain(d.keys[j]);
    for (const Scenario& b : plan.bases) {
      const double v = mapped(d, j, d.relative ? baseNumber(b, d.keys[j]) : 0.0, x);
      if (!dom.range.contains(v)) return false;
      if (dom.type == ParamType::kInteger && (v != std::floor(v) || std::fabs(v) > 2.1e9))
        return false;
    }
  }
  return true;
}

bool acceptCandidate(double x, const void* ctx) {
  const auto* c = static_cast<const MapContext*>(ctx);
  return mapsInside(*c->plan, c->draw, x);
}

/// The interval of x that maps every key into its range in every base (the
/// ends' openness ignored: the ends are checked by mapsInside).
std::pair<double, double> allowedInterval(const CampaignPlan& plan, std::size_t di) {
  const Draw& d = plan.spec.draws[di];
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < d.keys.size(); ++j) {
    const Range r = keyDomain(d.keys[j]).range;
    // An unbounded key still takes finite values only: a draw whose support
    // maps past the largest double would give the run an inf.
    const double r_lo = std::max(r.lo, -std::numeric_limits<double>::max());
    const double r_hi = std::min(r.hi, std::numeric_limits<double>::max());
    for (const Scenario& b : plan.bases) {
      const double a = d.relative ? baseNumber(b, d.keys[j]) : d.scale[j];
      const double c = d.relative ? 0.0 : d.offset[j];
      double l = (r_lo - c) / a;
      double h = (r_hi - c) / a;
      if (a < 0) std::swap(l, h);
      lo = std::max(lo, l);
      hi = std::min(hi, h);
    }
  }
  return {lo, hi};
}

void checkDraw(const CampaignPlan& plan, std::size_t di) {
  const Draw& d = plan.spec.draws[di];
  const std::string p = "draw." + std::to_string(di) + ".";
  for (std::size_t j = 0; j < d.keys.size() && d.relative; ++j) {
    for (std::size_t b = 0; b < plan.bases.size(); ++b) {
      if (baseNumber(plan.bases[b], d.keys[j]) == 0.0) {
        throw ConfigError(p + "relative", "true",
                          "false for " + d.keys[j] + ", which is 0 in the base scenario '" +
                              plan.scenarios[b / plan.controllers.size()] +
                              "' (x nominal would always give 0)");
      }
    }
  }
  if (d.dist == DrawDist::kChoice) {
    for (const ChoiceValue& c : d.values) {
      if (c.kind == ChoiceValue::Kind::kNumber) {
        if (!mapsInside(plan, di, c.number)) {
          throw ConfigError(p + "values", formatDouble(c.number),
                            "values that give every key a value it allows (" + d.keys[0] + ": " +
                                keyDomain(d.keys[0]).allowed + ")");
        }
        continue;
      }
      for (const Scenario& b : plan.bases) {
        Scenario probe = b;
        for (const auto& k : d.keys) {
          try {
            setKeyValue(probe, k, choiceKeyValue(c));
          } catch (const ConfigError& e) {
            throw ConfigError(p + "values", c.toml(), keyDomain(k).allowed + " (for " + k + ")");
          }
        }
      }
    }
    return;
  }
  const auto [lo, hi] = allowedInterval(plan, di);
  const double a = d.has_low ? std::max(lo, d.low) : lo;
  const double b = d.has_high ? std::min(hi, d.high) : hi;
  std::string ranges;
  for (const auto& k : d.keys)
    ranges += (ranges.empty() ? "" : "; ") + k + ": " + keyDomain(k).allowed;
  const std::string why = "a distribution that gives values the key allows (" + ranges +
                          (d.relative ? ", times the base value" : "") + ")";
  bool empty = !(a <= b);
  if (!empty && a == b) empty = !mapsInside(plan, di, a);
  if (d.dist == DrawDist::kInteger && !empty) empty = std::ceil(a) > std::floor(b);
  if (empty) {
    throw ConfigError(p + (d.dist == DrawDist::kNormal ? "mean" : "low"),
                      formatDouble(d.dist == DrawDist::kNormal ? d.mean : d.low),
                      why + ": the whole support lies outside");
  }
  if (d.dist == DrawDist::kNormal) {
    const double s = d.std * std::sqrt(2.0);
    const double mass = 0.5 * (std::erfc((a - d.mean) / s) - std::erfc((b - d.mean) / s));
    if (!(mass >= 1e-6)) {
      throw ConfigError(p + "mean", formatDouble(d.mean),
                        why + ": the normal has a mass of " + formatDouble(mass) +
                            " (< 1e-6) inside [" + formatDouble(a) + ", " + formatDouble(b) + "]");
    }
  }
}

}  // namespace

std::string fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t sample, std::uint64_t stream) {
  return mix64(mix64(mix64(seed) ^ sample) ^ (stream + 0x632be59bd9b4e019ULL));
}

double drawNumber(const Draw& d, std::uint64_t stream_seed, bool (*accept)(double, const void*),
                  const void* ctx) {
  SplitMix64 g(stream_seed);
  switch (d.dist) {
    case DrawDist::kUniform:
      return d.low + (d.high - d.low) * unitInterval(g);
    case DrawDist::kLogUniform: {
      const double l = std::log(d.low);
      return std::exp(l + (std::log(d.high) - l) * unitInterval(g));
    }
    case DrawDist::kInteger: {
      const double n = d.high - d.low + 1.0;
      return d.low + std::floor(unitInterval(g) * n);
    }
    case DrawDist::kChoice:
      return std::floor(unitInterval(g) * static_cast<double>(d.values.size()));
    case DrawDist::kNormal: {
      // Rejection from N(mean, std) until the candidate lies in [low, high]
      // (when given) and maps into every key's range (planCampaign refused a
      // truncation holding less than 1e-6 of the mass).
      NormalSource z(g.next());
      while (true) {
        const double x = d.mean + d.std * z.next();
        if (d.has_low && x < d.low) continue;
        if (d.has_high && x > d.high) continue;
        if (accept != nullptr && !accept(x, ctx)) continue;
        return x;
      }
    }
  }
  return 0.0;
}

Scenario CampaignPlan::scenarioOf(long sample, std::size_t scenario, std::size_t controller) const {
  return sampleScenario(*this, sample, scenario, controller);
}

CampaignPlan planCampaign(const CampaignSpec& spec) {
  CampaignPlan plan;
  plan.spec = spec;
  plan.controllers = spec.controller_types;
  const std::string base = spec.basePath();
  std::error_code ec;
  std::vector<std::string> files;
  if (fs::is_directory(base, ec)) {
    files = suiteFiles(base);
  } else if (fs::is_regular_file(base, ec)) {
    files = {base};
  } else {
    throw ConfigError("campaign.base", "\"" + spec.base + "\"",
                      "a scenario TOML file or a suite folder (relative to the spec: no such "
                      "path " +
                          base + ")");
  }
  // Tuned gains as compare picks them: the profile of each base (its control
  // period and declared nominal model, after campaign.set), then the gains.
  const std::string tuned = spec.tunedDir();
  std::vector<TunedProfile> profiles;
  if (!tuned.empty()) {
    try {
      profiles = tunedProfiles(tuned);
    } catch (const ConfigError& e) {
      throw ConfigError("campaign.tuned", e.value(),
                        e.allowed() + " (or tuned = \"\" for the defaults)");
    }
  }
  addStudyBases(plan, files, profiles, spec.set,
                {"campaign.tuned", "of the campaign's controllers", "tuned = \"\""});
  for (std::size_t d = 0; d < spec.draws.size(); ++d) checkDraw(plan, d);
  plan.spec_toml = renderCampaignSpec(spec);
  // What decides every row: the resolved spec and every base scenario.
  std::string all = plan.spec_toml;
  for (std::size_t b = 0; b < plan.bases.size(); ++b) {
    all += "\n# base " + plan.scenarios[b / plan.controllers.size()] + " " +
           std::string(controllerName(plan.controllers[b % plan.controllers.size()])) + "\n" +
           toToml(plan.bases[b]);
  }
  plan.hash = fnv1a(all);
  return plan;
}

std::vector<DrawnValue> drawSample(const CampaignPlan& plan, long sample) {
  std::vector<DrawnValue> out;
  const auto& draws = plan.spec.draws;
  for (std::size_t d = 0; d < draws.size(); ++d) {
    const std::uint64_t seed = streamSeed(plan.spec.seed, static_cast<std::uint64_t>(sample),
                                          static_cast<std::uint64_t>(d));
    const MapContext ctx{&plan, d};
    DrawnValue v;
    v.number = drawNumber(draws[d], seed, acceptCandidate, &ctx);
    if (draws[d].dist == DrawDist::kChoice) {
      v.choice = static_cast<int>(v.number);
      const ChoiceValue& c = draws[d].values[static_cast<std::size_t>(v.choice)];
      v.number = c.kind == ChoiceValue::Kind::kNumber ? c.number : 0.0;
    }
    out.push_back(v);
  }
  return out;
}

std::string drawnText(const Draw& d, const DrawnValue& v) {
  if (v.choice >= 0) return d.values[static_cast<std::size_t>(v.choice)].plain();
  return formatDouble(v.number);
}

Scenario sampleScenario(const CampaignPlan& plan, long sample, std::size_t scenario,
                        std::size_t controller) {
  Scenario sc = plan.base(scenario, controller);
  const std::vector<DrawnValue> values = drawSample(plan, sample);
  for (std::size_t d = 0; d < values.size(); ++d) {
    const Draw& draw = plan.spec.draws[d];
    const DrawnValue& v = values[d];
    for (std::size_t j = 0; j < draw.keys.size(); ++j) {
      const std::string& key = draw.keys[j];
      if (v.choice >= 0 &&
          draw.values[static_cast<std::size_t>(v.choice)].kind != ChoiceValue::Kind::kNumber) {
        setKeyValue(sc, key, choiceKeyValue(draw.values[static_cast<std::size_t>(v.choice)]));
        continue;
      }
      const double b = draw.relative ? baseNumber(plan.base(scenario, controller), key) : 0.0;
      const double x = mapped(draw, j, b, v.number);
      // A drawn -0 is 0, as runs.csv records it (formatDouble), so that the row
      // and the scenario it stands for agree.
      setKeyValue(sc, key, x == 0.0 ? 0.0 : x);
    }
  }
  validate(sc);
  return sc;
}

}  // namespace hydroarc
