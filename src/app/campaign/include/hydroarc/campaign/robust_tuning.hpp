#pragma once
// Robust tuning (`hydroarc tune --campaign SPEC`): the tuner's procedure,
// budget and rules (eval/tuning.hpp) with the cost of a candidate replaced by a
// campaign statistic: the 95th percentile (type 7) of the tuning cost J over
// M = campaign.tune_samples drawn plants (per scenario of the base). The plants
// are the samples after the campaign's own, indices [samples, samples + M), so
// the tuning plants are never the plants the campaign evaluates. A drawn plant
// that is invalid in itself is left out (it would fail for any gains); gains
// that a plant's controller refuses make the candidate a failed one.

#include <cstddef>
#include <string>

#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/eval/tuning.hpp"

namespace hydroarc {

/// The statistic: p95 of J over the M plants, and the summary of the plant at
/// that rank (nearest rank) for the tuned file's header. The plants are a
/// study (eval/study.hpp) run in memory on `threads` threads (the same bits
/// for any count).
std::pair<double, RunSummary> campaignCost(const CampaignPlan& plan, std::size_t controller,
                                           const std::vector<std::string>& keys,
                                           const std::vector<double>& values,
                                           const StopToken& stop = {}, unsigned threads = 1);

/// The objective as the tuned file's header states it.
std::string campaignObjective(const CampaignPlan& plan);

/// Tunes the plan's controller number `controller` with tuneController's
/// procedure, start (from the declared nominal model of the first base) and priors.
/// opt.objective: campaignObjective(plan) when empty. Each candidate's plants
/// run on `threads` threads.
TuningResult tuneOnCampaign(const CampaignPlan& plan, std::size_t controller, TuningOptions opt,
                            unsigned threads = 1);

}  // namespace hydroarc
