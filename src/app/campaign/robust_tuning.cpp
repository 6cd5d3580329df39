#include "hydroarc/campaign/robust_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {

std::pair<double, RunSummary> campaignCost(const CampaignPlan& plan, std::size_t controller,
                                           const std::vector<std::string>& keys,
                                           const std::vector<double>& values,
                                           const StopToken& stop) {
  std::vector<std::pair<double, RunSummary>> runs;
  const long first = plan.spec.samples;
  for (long i = first; i < first + plan.spec.tune_samples; ++i) {
    for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
      Scenario sc;
      try {
        sc = sampleScenario(plan, i, s, controller);
      } catch (const ConfigError&) {
        continue;  // an invalid plant, whatever the gains
      }
      for (std::size_t k = 0; k < keys.size(); ++k) {
        setKeyValue(sc, keys[k], values[k]);
      }
      validate(sc);
      const RunSummary r = simulateSummary(sc, stop);
      runs.emplace_back(tuningCost(r), r);
    }
  }
  if (runs.empty()) {
    throw std::runtime_error("campaign tuning: none of the drawn plants is a valid scenario");
  }
  std::stable_sort(runs.begin(), runs.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> costs;
  for (const auto& r : runs) costs.push_back(r.first);
  const double p95 = quantileType7(costs, 0.95);
  const auto rank = static_cast<std::size_t>(
      std::max(0.0, std::ceil(0.95 * static_cast<double>(runs.size())) - 1.0));
  return {p95, runs[rank].second};
}

std::string campaignObjective(const CampaignPlan& plan) {
  return "p95 (type 7) of J over " + std::to_string(plan.spec.tune_samples) + " drawn plants x " +
         std::to_string(plan.scenarios.size()) + " scenario(s) of campaign '" + plan.spec.name +
         "' (samples " + std::to_string(plan.spec.samples) + ".." +
         std::to_string(plan.spec.samples + plan.spec.tune_samples - 1) +
         ": not the campaign's own); the summary below is the plant at that rank";
}

TuningResult tuneOnCampaign(const CampaignPlan& plan, std::size_t controller, TuningOptions opt) {
  const ControllerType t = plan.controllers[controller];
  if (opt.objective.empty()) opt.objective = campaignObjective(plan);
  // tuneController hands every candidate the priors of the declared nominal
  // model first (fixed, not searched; the tuned file records them).
  return tuneController(plan.base(0, controller), t, opt,
                        [&plan, controller, &opt](const std::vector<std::string>& keys,
                                                  const std::vector<double>& v) {
                          return campaignCost(plan, controller, keys, v, opt.stop);
                        });
}

}  // namespace hydroarc
