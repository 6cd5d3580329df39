#pragma once
// From a campaign spec to the scenario of each work item: the base scenarios
// (one per scenario file and controller, tuned gains and campaign.set applied),
// the draws of sample i and the scenario they give.
//
// Determinism: the numbers of sample i come from a counter-based stream, a
// SplitMix64 (model/random.hpp) seeded by a hash of (campaign.seed, i, draw
// index), never from a shared sequential generator: sample i is the same
// whatever the threads, ranks or order, and whichever other samples run.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/eval/study.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// One drawn number (or choice value) of one sample.
struct DrawnValue {
  double number = 0.0;  ///< the drawn number (the index's value for a choice)
  int choice = -1;      ///< index into Draw::values for a choice, else -1
};

/// Everything a campaign runs, loaded and checked before any simulation: a
/// study (eval/study.hpp) of campaign.samples samples whose scenarios are the
/// bases with the values of each sample's draws.
struct CampaignPlan : StudyPlan {
  CampaignSpec spec;
  std::string spec_toml;  ///< renderCampaignSpec
  std::string hash;       ///< 16 hex digits over spec_toml and every base's resolved TOML

  long sampleCount() const override { return spec.samples; }
  /// sampleScenario: the base with sample `sample`'s drawn values.
  Scenario scenarioOf(long sample, std::size_t scenario, std::size_t controller) const override;
};

/// Loads the base scenario(s), applies the tuned gains (applyTunedGains, as
/// compare picks them), the controller and campaign.set, validates them, and
/// checks the draws against the keys' ranges and the bases' values: a draw
/// whose whole support maps outside a key's allowed range, a choice value the
/// key refuses, a relative draw of a key that is 0 in a base, a normal with
/// (almost) no mass inside its truncation: ConfigError naming the draw.
CampaignPlan planCampaign(const CampaignSpec& spec);

/// The drawn values of sample i (one per draw), from (seed, i, draw index) only.
std::vector<DrawnValue> drawSample(const CampaignPlan& plan, long sample);

/// The value of draw d written in runs.csv (a number, or a choice value).
std::string drawnText(const Draw& d, const DrawnValue& v);

/// The scenario of sample i for (scenario s, controller c): the base with the
/// drawn values applied (applyOverride) and validated. Throws ConfigError if
/// the drawn scenario is invalid (the item is then recorded as failed).
Scenario sampleScenario(const CampaignPlan& plan, long sample, std::size_t scenario,
                        std::size_t controller);

/// FNV-1a (64 bit) of s as 16 hex digits: the plan's hash and the journal's
/// row checksums.
std::string fnv1a(std::string_view s);

/// The counter-based generator's seed for (seed, sample, stream): exposed for tests.
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t sample, std::uint64_t stream);

/// Draws one value of d from the stream seeded by `stream_seed` (tests use it
/// for the distributions' statistics). `accept` tells whether a candidate of a
/// truncated normal maps into every key's range (nullptr: accept all).
double drawNumber(const Draw& d, std::uint64_t stream_seed,
                  bool (*accept)(double, const void*) = nullptr, const void* ctx = nullptr);

}  // namespace hydroarc
