#include "hydroarc/campaign/robust_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {

namespace {

/// The objective's study: the tuning plants of one controller (samples
/// [samples, samples + tune_samples) of every scenario, as the campaign draws
/// them) with a candidate's gains set on each.
class TuningPlants final : public StudyPlan {
 public:
  TuningPlants(const CampaignPlan& campaign, std::size_t controller,
               const std::vector<std::string>& keys, const std::vector<double>& values)
      : campaign_(campaign), controller_(controller), keys_(keys), values_(values) {
    scenarios = campaign.scenarios;
    scenario_titles = campaign.scenario_titles;
    controllers = {campaign.controllers[controller]};
    for (std::size_t s = 0; s < campaign.scenarios.size(); ++s) {
      bases.push_back(campaign.base(s, controller));
      tuned_files.push_back(campaign.tuned_files[s * campaign.controllers.size() + controller]);
    }
  }
  long firstSample() const override { return campaign_.spec.samples; }
  long sampleCount() const override { return campaign_.spec.tune_samples; }
  Scenario scenarioOf(long sample, std::size_t scenario, std::size_t) const override {
    Scenario sc = plant(sample, scenario);
    for (std::size_t k = 0; k < keys_.size(); ++k) setKeyValue(sc, keys_[k], values_[k]);
    validate(sc);  // gains the plant's controller refuses: the candidate fails
    return sc;
  }
  /// The drawn plant before the candidate's gains (ConfigError: invalid in itself).
  Scenario plant(long sample, std::size_t scenario) const {
    return sampleScenario(campaign_, sample, scenario, controller_);
  }

 private:
  const CampaignPlan& campaign_;
  std::size_t controller_;
  const std::vector<std::string>& keys_;
  const std::vector<double>& values_;
};

}  // namespace

std::pair<double, RunSummary> campaignCost(const CampaignPlan& plan, std::size_t controller,
                                           const std::vector<std::string>& keys,
                                           const std::vector<double>& values, const StopToken& stop,
                                           unsigned threads) {
  const TuningPlants plants(plan, controller, keys, values);
  const std::vector<StudyResult> results = runStudyInMemory(plants, threads, stop);
  std::vector<std::pair<double, RunSummary>> runs;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].status == RunStatus::kFailed) {
      const StudyPlan::Item it = plants.item(i);
      try {
        (void)plants.plant(it.sample, it.scenario);
      } catch (const ConfigError&) {
        continue;  // an invalid plant, whatever the gains: left out
      }
      throw std::runtime_error(results[i].message);  // the candidate's gains failed
    }
    runs.emplace_back(tuningCost(results[i].summary), results[i].summary);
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

TuningResult tuneOnCampaign(const CampaignPlan& plan, std::size_t controller, TuningOptions opt,
                            unsigned threads) {
  const ControllerType t = plan.controllers[controller];
  if (opt.objective.empty()) opt.objective = campaignObjective(plan);
  // tuneController hands every candidate the priors of the declared nominal
  // model first (fixed, not searched; the tuned file records them).
  return tuneController(plan.base(0, controller), t, opt,
                        [&plan, controller, &opt, threads](const std::vector<std::string>& keys,
                                                           const std::vector<double>& v) {
                          return campaignCost(plan, controller, keys, v, opt.stop, threads);
                        });
}

}  // namespace hydroarc
