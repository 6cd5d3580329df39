// hydroarc campaign SPEC --out DIR [--threads N] [--resume]: every controller on
// plants drawn from a spec (runs.csv, aggregate.csv, .md; docs/campaigns.md), and
// hydroarc campaign SPEC --sample I --print-scenario [--controller NAME] [--scenario STEM].
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/engine.hpp"
#ifdef HYDROARC_WITH_MPI
#include "hydroarc/campaign/mpi_backend.hpp"
#endif
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/run_directory.hpp"
#include "hydroarc/version.hpp"

namespace hydroarc::cli {
namespace {

struct CampaignArgs {
  std::string spec;
  std::string out_dir;
  unsigned threads = 0;
  bool resume = false;
  bool quiet = false;
  std::vector<std::string> sets;
  long sample = -1;
  bool print_scenario = false;
  std::string controller;
  std::string scenario;
};

// --sample I --print-scenario: sample I's scenario for one controller (and
// scenario of a suite) as TOML on stdout; `hydroarc run` of it gives the row's
// metrics bit for bit.
int printCampaignScenario(const CampaignPlan& plan, const CampaignArgs& a) {
  if (a.sample < 0 || a.sample >= plan.spec.samples) {
    throw ConfigError("--sample", std::to_string(a.sample),
                      "an integer in [0, " + std::to_string(plan.spec.samples) + ")");
  }
  std::size_t c = 0;
  if (!a.controller.empty()) {
    const auto t = parseControllerName(a.controller);
    const auto it = t ? std::find(plan.controllers.begin(), plan.controllers.end(), *t)
                      : plan.controllers.end();
    if (it == plan.controllers.end()) {
      std::string allowed = "one of the campaign's controllers:";
      for (auto x : plan.controllers) allowed += " \"" + std::string(controllerName(x)) + "\"";
      throw ConfigError("--controller", "\"" + a.controller + "\"", allowed);
    }
    c = static_cast<std::size_t>(it - plan.controllers.begin());
  }
  std::size_t s = 0;
  if (!a.scenario.empty()) {
    const auto it = std::find(plan.scenarios.begin(), plan.scenarios.end(), a.scenario);
    if (it == plan.scenarios.end()) {
      std::string allowed = "one of the campaign's scenarios:";
      for (const auto& x : plan.scenarios) allowed += " \"" + x + "\"";
      throw ConfigError("--scenario", "\"" + a.scenario + "\"", allowed);
    }
    s = static_cast<std::size_t>(it - plan.scenarios.begin());
  }
  const Scenario sc = sampleScenario(plan, a.sample, s, c);
  std::printf("%s# campaign '%s', sample %ld, scenario '%s', controller '%s'\n%s",
              provenanceComment().c_str(), plan.spec.name.c_str(), a.sample,
              plan.scenarios[s].c_str(), std::string(controllerName(plan.controllers[c])).c_str(),
              toToml(sc).c_str());
  return 0;
}

int campaignCommand(const CampaignArgs& a) {
  CampaignOptions opt;
  opt.out_dir = a.out_dir;
  opt.threads = a.threads;
  opt.resume = a.resume;
  opt.quiet = a.quiet;
  opt.program = programLine();
  const auto make_plan = [&a] { return planCampaign(loadCampaignSpec(a.spec, a.sets)); };
#ifdef HYDROARC_WITH_MPI
  // Under mpirun only: MPI_Init is never called otherwise (nor by run, tune...).
  if (launchedUnderMpi() && !a.print_scenario && a.sample < 0 && !a.out_dir.empty()) {
    installStopHandlers();
    return runCampaignMpi(make_plan, opt, [&a](const CampaignPlan& plan) {
      warnUnreadSets(a.sets, plan.controllers);
    });
  }
#endif
  const CampaignPlan plan = make_plan();
  warnUnreadSets(a.sets, plan.controllers);
  if (a.print_scenario || a.sample >= 0) {
    if (!a.print_scenario || !a.out_dir.empty()) {
      throw ConfigError("--sample", std::to_string(a.sample),
                        "with --print-scenario and without --out");
    }
    return printCampaignScenario(plan, a);
  }
  if (a.out_dir.empty()) {
    throw ConfigError("--out", "(missing)", "the campaign's output directory");
  }
  installStopHandlers();
  return runCampaignLocal(plan, opt);
}

}  // namespace

Command addCampaignCommand(CLI::App& app) {
  auto a = std::make_shared<CampaignArgs>();
  CLI::App* campaign = app.add_subcommand(
      "campaign", "Monte Carlo campaign: every controller on plants drawn from a spec");
  campaign->add_option("spec", a->spec, "campaign spec TOML (docs/campaigns.md)")->required();
  campaign->add_option("--out,-o", a->out_dir, "output directory");
  campaign->add_option("--threads", a->threads, "worker threads (default: all cores)");
  campaign->add_flag("--resume", a->resume, "finish a stopped campaign from its journal");
  campaign->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
  campaign->add_option("--set", a->sets,
                       "override a spec key (campaign.KEY, draw.N.KEY) or a scenario key of "
                       "every base (repeatable)");
  CLI::Option* print_scenario = campaign->add_flag(
      "--print-scenario", a->print_scenario,
      "write the sample's scenario as TOML to stdout (hydroarc run reproduces it)");
  // Options of --print-scenario alone: refused without it, not ignored.
  campaign->add_option("--sample", a->sample, "with --print-scenario: the sample (from 0)")
      ->needs(print_scenario);
  campaign
      ->add_option("--controller", a->controller,
                   "with --print-scenario: the controller (default: the first)")
      ->needs(print_scenario);
  campaign
      ->add_option("--scenario", a->scenario,
                   "with --print-scenario: the scenario of a suite (default: the first)")
      ->needs(print_scenario);
  campaign->footer(
      "Example: hydroarc campaign configs/campaigns/s4_box.toml --set campaign.samples=50 "
      "--out results/s4_box\n         hydroarc campaign configs/campaigns/s4_box.toml "
      "--print-scenario --sample 7 --controller arc > s7.toml");
  return {campaign, [a] { return campaignCommand(*a); }};
}

}  // namespace hydroarc::cli
