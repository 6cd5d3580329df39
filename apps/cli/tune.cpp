// hydroarc tune [--controller NAME|all] [--config F ...] --out DIR
//   (DIR/<profile>/<name>.toml, profile = the stem of F), and
// hydroarc tune --campaign SPEC --out DIR (robust: p95 over drawn plants;
//   DIR/<campaign>/). One procedure and budget for every controller.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/campaign/robust_tuning.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/io/progress.hpp"

namespace hydroarc::cli {
namespace {

// Where `hydroarc tune` finds its tuning scenarios when no --config is given.
constexpr const char* kTuningDir = "configs/tuning";

// The tuning files: those given, or every *.toml of configs/tuning/.
std::vector<std::string> tuningFiles(const std::vector<std::string>& configs) {
  if (!configs.empty()) return configs;
  std::vector<std::string> files = tomlFilesIn(kTuningDir);
  if (files.empty()) {
    throw ConfigError("--config", "(none given)",
                      std::string("a tuning scenario file, or *.toml files in ") + kTuningDir +
                          " (run from the source tree)");
  }
  return files;
}

// The end-of-tuning table, one line per controller, each line after `indent`.
void printTuningTable(const char* indent, std::span<const TuningResult> results) {
  std::printf("%s%-22s %12s %12s %12s %6s\n", indent, "controller", "J start", "J tuned",
              "rms tuned", "sims");
  for (const auto& r : results) {
    std::printf(
        "%s%-22s %12.3e %12.3e %12.3e %6d\n", indent,
        (std::string(controllerName(r.type)) + (isUpperBound(r.type) ? " (upper bound)" : ""))
            .c_str(),
        r.start_cost, r.best_cost, r.best_summary.rms_error_rad, r.simulations);
  }
}

// A profile folder tuned for another control period or declared nominal model
// would mix gains: OUT/<profile>/profile.toml, if there, must have the same
// profile keys as the model being tuned (`source` names it in the error).
void refuseProfileOfAnotherModel(const std::string& out_root, const std::string& profile,
                                 const NominalModel& nominal, const std::string& source) {
  namespace fs = std::filesystem;
  const fs::path existing = fs::path(out_root) / profile / kProfileFile;
  std::error_code ec;
  if (!fs::is_regular_file(existing, ec)) return;
  Scenario old;
  applyScenarioFile(old, existing.string());
  if (profileKeys(old.controller.nominal) != profileKeys(nominal)) {
    throw ConfigError("--out", "\"" + out_root + "\"",
                      "a folder whose profile '" + profile +
                          "' was tuned for the same control period and " +
                          "declared nominal model as " + source + " (" + existing.string() +
                          " differs): another --out, or remove that folder");
  }
}

// tune --campaign's threads: the searches that ran and, when the cores they
// leave are shared by each candidate's plants, how many threads a candidate
// asks for (the system may start fewer), and why --threads was capped.
std::string describeSearchThreads(unsigned requested, std::size_t searches, unsigned ran,
                                  unsigned per_search) {
  if (per_search <= 1) return describeThreads(requested, searches, ran);
  std::string s = std::to_string(ran) + (ran == 1 ? " search" : " searches") + " x " +
                  std::to_string(per_search) + " threads for each candidate's plants";
  if (requested > ran * per_search) {
    s += " (--threads " + std::to_string(requested) + " capped at the machine's cores and the " +
         "plants)";
  }
  return s;
}

void checkBudget(int budget) {
  if (budget < 1) throw ConfigError("--budget", std::to_string(budget), "an integer >= 1");
}

// The searches of both forms: `jobs` searches of `budget` candidates each on
// `threads` threads, with progress (one step a candidate; it only counts,
// never feeds back). Stopped: throws Interrupted, and nothing is written.
struct Searches {
  std::vector<TuningResult> results;
  unsigned ran = 0;  ///< the threads that ran
  double seconds = 0.0;
};
Searches runSearches(std::size_t jobs, unsigned threads, int budget, bool quiet, TuningOptions& opt,
                     const std::function<TuningResult(std::size_t)>& search) {
  std::unique_ptr<Progress> progress;
  // The callback points into the progress display: gone with it, on every way out.
  struct Unhook {
    TuningOptions& opt;
    ~Unhook() { opt.on_simulation = nullptr; }
  } unhook{opt};
  if (!quiet) {
    progress = std::make_unique<Progress>("hydroarc tune",
                                          static_cast<long>(budget) * static_cast<long>(jobs));
    opt.on_simulation = [p = progress.get()] { p->advance(); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  Searches out;
  out.results.resize(jobs);
  out.ran = parallelFor(jobs, threads, [&](std::size_t i) {
    if (opt.stop.requested()) return;  // no new search once a stop is asked for
    out.results[i] = search(i);
    // A search that stops short of its budget still completes its share.
    if (progress && out.results[i].simulations < budget)
      progress->advance(budget - out.results[i].simulations);
  });
  // Stopped: no profile of a part of the budget is written (the folders are as
  // they were).
  opt.stop.throwIfRequested();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress->finish();
  return out;
}

// One profile's folder OUT/<profile>/, written whole (its files renamed into
// place together): profile.toml from `tuning`, and each result's gains.
void writeProfile(const std::string& out_root, const std::string& profile, const Scenario& tuning,
                  const std::string& source, std::span<const TuningResult> results,
                  const TuningOptions& opt) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back(kProfileFile, renderProfileToml(tuning, source, profile));
  for (const auto& r : results) {
    files.emplace_back(std::string(controllerName(r.type)) + ".toml",
                       renderTunedToml(r, opt, source, profile));
  }
  writeFilesAtomically((std::filesystem::path(out_root) / profile).string(), files);
}

int tuneCommand(const std::vector<std::string>& names, const std::vector<std::string>& configs,
                const std::string& out_root, int budget, unsigned threads,
                const std::vector<std::string>& sets, bool quiet) {
  namespace fs = std::filesystem;
  const auto types = controllerList(names);
  checkBudget(budget);
  // Every tuning scenario is loaded and checked before any simulation. One
  // profile per file, named by its stem.
  struct Profile {
    std::string name, source;
    Scenario tuning;
  };
  std::vector<Profile> profiles;
  for (const std::string& file : tuningFiles(configs)) {
    Profile p{fs::path(file).stem().string(), file, resolveScenario(file, {}, sets, false)};
    for (const auto& s : sets) p.source += " --set " + s;
    for (const auto& q : profiles) {
      if (q.name == p.name) {
        throw ConfigError("--config", "\"" + file + "\"",
                          "tuning files with distinct names (the profile is the "
                          "file's stem; \"" +
                              q.source + "\" has it too)");
      }
    }
    refuseProfileOfAnotherModel(out_root, p.name, p.tuning.controller.nominal, file);
    profiles.push_back(std::move(p));
  }
  TuningOptions opt;
  opt.budget = budget;
  opt.stop = signalStopToken();
  const std::size_t jobs = profiles.size() * types.size();
  const Searches done = runSearches(jobs, threads, budget, quiet, opt, [&](std::size_t i) {
    return tuneController(profiles[i / types.size()].tuning, types[i % types.size()], opt);
  });
  const std::vector<TuningResult>& results = done.results;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    writeProfile(out_root, profiles[k].name, profiles[k].tuning, profiles[k].source,
                 std::span(results).subspan(k * types.size(), types.size()), opt);
  }
  std::printf(
      "hydroarc tune: %zu profile(s), budget %d simulations per controller, %s, "
      "%.1f s; files in %s/<profile>\n",
      profiles.size(), budget, describeThreads(threads, jobs, done.ran).c_str(), done.seconds,
      out_root.c_str());
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const auto& sc = results[k * types.size()].scales;
    std::printf("  profile %s (%s, scenario '%s'): w_h %.4g rad/s, w_c %.4g rad/s\n",
                profiles[k].name.c_str(), profiles[k].source.c_str(),
                profiles[k].tuning.name.c_str(), sc.w_h, sc.w_c);
    printTuningTable("    ", std::span(results).subspan(k * types.size(), types.size()));
  }
  return 0;
}

// tune --campaign SPEC: the tuner's procedure with a campaign statistic as the
// cost (robust tuning); OUT/<campaign name>/ holds profile.toml and the gains.
int tuneCampaignCommand(const std::vector<std::string>& names, const std::string& spec_path,
                        const std::string& out_root, int budget, unsigned threads,
                        const std::vector<std::string>& sets, bool quiet) {
  checkBudget(budget);
  const CampaignPlan plan = planCampaign(loadCampaignSpec(spec_path, sets));
  const std::vector<ControllerType> types =
      names.empty() ? plan.controllers : controllerList(names);
  std::vector<std::size_t> index;
  for (auto t : types) {
    const auto it = std::find(plan.controllers.begin(), plan.controllers.end(), t);
    if (it == plan.controllers.end()) {
      throw ConfigError("--controller", "\"" + std::string(controllerName(t)) + "\"",
                        "a controller of the campaign (campaign.controllers)");
    }
    index.push_back(static_cast<std::size_t>(it - plan.controllers.begin()));
  }
  std::string source = spec_path;
  for (const auto& s : sets) source += " --set " + s;
  // One set of gains, one profile.toml: every base must declare the same model.
  const auto keys = profileKeys(plan.base(0, 0).controller.nominal);
  for (std::size_t s = 1; s < plan.scenarios.size(); ++s) {
    if (profileKeys(plan.base(s, 0).controller.nominal) != keys) {
      throw ConfigError(
          "campaign.base", "\"" + plan.spec.base + "\"",
          "scenarios that share one control period and declared nominal model for tune "
          "--campaign (one tuned profile; '" +
              plan.scenarios[0] + "' and '" + plan.scenarios[s] + "' differ)");
    }
  }
  refuseProfileOfAnotherModel(out_root, plan.spec.name, plan.base(0, 0).controller.nominal,
                              spec_path);
  TuningOptions opt;
  opt.budget = budget;
  opt.objective = campaignObjective(plan);
  opt.stop = signalStopToken();
  // The controllers' searches in parallel, and the cores left over shared by
  // each candidate's plants (one controller on 2 cores: 2 threads a candidate).
  const unsigned searches = resolveThreads(threads, types.size());
  const unsigned cores = resolveThreads(threads, std::numeric_limits<std::size_t>::max());
  const auto plants = static_cast<std::size_t>(plan.spec.tune_samples) * plan.scenarios.size();
  const unsigned per_search = resolveThreads(std::max(1u, cores / searches), plants);
  const Searches done = runSearches(types.size(), searches, budget, quiet, opt, [&](std::size_t i) {
    return tuneOnCampaign(plan, index[i], opt, per_search);
  });
  const unsigned ran = done.ran;
  const std::vector<TuningResult>& results = done.results;
  const std::string profile = plan.spec.name;
  writeProfile(out_root, profile, plan.base(0, 0), source, results, opt);
  std::printf(
      "hydroarc tune --campaign: campaign '%s', budget %d candidates per controller, each "
      "%ld plants x %zu scenario(s) (p95 of J), %s, %.1f s; files in %s/%s\n",
      plan.spec.name.c_str(), budget, plan.spec.tune_samples, plan.scenarios.size(),
      describeSearchThreads(threads, types.size(), ran, per_search).c_str(), done.seconds,
      out_root.c_str(), profile.c_str());
  printTuningTable("  ", results);
  return 0;
}

struct TuneArgs {
  std::vector<std::string> names;
  std::vector<std::string> configs;
  std::string out_root;
  int budget = 200;
  unsigned threads = 0;
  std::string campaign;
  std::vector<std::string> sets;
  bool quiet = false;
};

}  // namespace

Command addTuneCommand(CLI::App& app) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* tune = app.add_subcommand(
      "tune",
      "tune controllers' gains on each tuning scenario (one profile each) with one procedure "
      "and budget");
  tune->add_option("--controller", a->names, "a controller name or all (repeatable; default all)");
  tune->add_option("--config", a->configs,
                   "tuning scenario; its stem names the profile (repeatable; default every "
                   "*.toml of configs/tuning)");
  tune->add_option("--budget", a->budget, "closed-loop simulations per controller (default 200)");
  tune->add_option("--out,-o", a->out_root,
                   "root of the profiles: writes OUT/<profile>/, e.g. configs/tuned")
      ->required();
  tune->add_option("--threads", a->threads, "worker threads (default: all cores)");
  tune->add_option("--campaign", a->campaign,
                   "robust tuning: minimise p95 of the cost over campaign.tune_samples plants "
                   "drawn by this campaign spec (instead of --config); writes OUT/<campaign>/")
      ->excludes("--config");
  tune->add_option("--set", a->sets,
                   "override a key of the tuning scenario, or with --campaign a spec key "
                   "(repeatable)");
  tune->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
  tune->footer(
      "Example: hydroarc tune --controller pid --config configs/tuning/1khz.toml --out "
      "configs/tuned");
  return {tune, [a] {
            installStopHandlers();  // SIGINT/SIGTERM: stop, write nothing (exit 128 + signal)
            if (!a->campaign.empty()) {
              return tuneCampaignCommand(a->names, a->campaign, a->out_root, a->budget, a->threads,
                                         a->sets, a->quiet);
            }
            return tuneCommand(a->names, a->configs, a->out_root, a->budget, a->threads, a->sets,
                               a->quiet);
          }};
}

}  // namespace hydroarc::cli
