// hydroarc command line: config -> scenario -> closed loop -> recorder -> files.
//   hydroarc run [CONFIG] --out DIR [--with FRAGMENT ...] [--set key=value ...]
//   hydroarc tune [--controller NAME|all] [--config F ...] --out DIR
//                                  (DIR/<profile>/<name>.toml, profile = the stem of F)
//   hydroarc tune --campaign SPEC --out DIR  (robust: p95 over drawn plants; DIR/<campaign>/)
//   hydroarc compare [--suite DIR] --out DIR [--threads N]  (comparison.csv, .md)
//   hydroarc campaign SPEC --out DIR [--threads N] [--resume] (runs.csv, aggregate.csv, .md)
//   hydroarc campaign SPEC --sample I --print-scenario [--controller NAME] [--scenario STEM]
//   hydroarc plot DIR                  (figures and report.html: python3 -m hydroarc.plot)
//   hydroarc keys                      (every scenario key, its range, unit and source)
// run (after ~2 s), tune and compare report progress on stderr (--quiet: none).
// Exit codes: 0 success, 2 bad input (nothing written; also a time series that
// would not fit in the free space), 1 other failure (a write error, another run
// writing the same --out), 130 / 143 SIGINT / SIGTERM (nothing written, the
// previous contents intact); plot returns the exit code of the Python process
// (2 for a bad directory). docs/outputs.md: the run directory and its files.

#include <spawn.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/engine.hpp"
#ifdef HYDROARC_WITH_MPI
#include "hydroarc/campaign/mpi_backend.hpp"
#endif
#include "hydroarc/campaign/robust_tuning.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/io/progress.hpp"
#include "hydroarc/io/run_output.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/version.hpp"

// The interpreter and the source tree's python/ directory, set by CMake.
#ifndef HYDROARC_PYTHON_EXECUTABLE
#define HYDROARC_PYTHON_EXECUTABLE "/usr/bin/python3"
#endif
#ifndef HYDROARC_PYTHON_DIR
#error "HYDROARC_PYTHON_DIR (the source python/ directory) must be defined by the build"
#endif

extern char** environ;

namespace {

constexpr int kExitBadInput = 2;
// Where `hydroarc tune` finds its tuning scenarios when no --config is given.
constexpr const char* kTuningDir = "configs/tuning";

// The leading comment of a written config.toml: what produced it.
std::string provenanceComment() {
  std::string c = std::string("# hydroarc ") + hydroarc::kVersion;
  if (*hydroarc::kCommit != '\0') c += std::string(", commit ") + hydroarc::kCommit;
  return c + "\n";
}

hydroarc::Scenario resolveScenario(const std::string& config, const std::vector<std::string>& withs,
                                   const std::vector<std::string>& sets, bool force_gains) {
  hydroarc::Scenario sc =
      config.empty() ? hydroarc::Scenario{} : hydroarc::loadScenarioFile(config);
  for (const auto& w : withs) hydroarc::applyScenarioFile(sc, w);
  for (const auto& s : sets) hydroarc::applyOverride(sc, s);
  hydroarc::validate(sc);
  if (!force_gains) {
    for (const auto& w : withs) hydroarc::checkGainsFitScenario(sc, w);
  }
  return sc;
}

// Seconds of wall time after which `hydroarc run` starts to show progress.
constexpr double kRunProgressAfterS = 2.0;

int runCommand(const std::string& config, const std::string& out_dir,
               const std::vector<std::string>& withs, const std::vector<std::string>& sets,
               bool quiet, bool force_gains) {
  const hydroarc::Scenario sc = resolveScenario(config, withs, sets, force_gains);
  const hydroarc::OutputParams& op = sc.output;
  const std::vector<int> columns = hydroarc::selectColumns(op.columns);
  const long n = hydroarc::sampleCount(sc);
  // Refused before anything is created (exit 2): the time series must fit.
  hydroarc::checkFreeSpace(
      out_dir, hydroarc::estimateTimeseriesBytes(op.format, n, op.decimation, columns.size()));
  // controller.type picks the controller; only nnarc_state gets the true rate.
  hydroarc::BuiltController built = hydroarc::makeController(sc);

  // Everything goes into a temporary sibling directory, published at the end.
  hydroarc::RunDirectory dir(out_dir);
  const char* ts_name = hydroarc::TimeseriesWriter::fileName(op.format);
  const auto writer =
      hydroarc::makeTimeseriesWriter(op.format, dir.tempDir() / ts_name, columns, op.decimation);

  // The loop streams: each row goes to the metrics (every sample) and the
  // writer (every decimation-th), and is gone. wall_time_s is the loop's time
  // less the time spent writing: the simulation alone, as before.
  hydroarc::SummaryAccumulator acc(sc.simulation.window_start_s);
  std::unique_ptr<hydroarc::Progress> progress;
  long k = 0;
  long reported = 0;
  std::chrono::steady_clock::duration writing{};
  const auto t0 = std::chrono::steady_clock::now();
  const auto sink = [&](const hydroarc::Row& row) {
    hydroarc::throwIfStopped();
    acc.add(row);
    const auto w0 = std::chrono::steady_clock::now();
    writer->write(row);
    writing += std::chrono::steady_clock::now() - w0;
    if ((++k & 4095) == 0 && !quiet) {
      if (!progress && std::chrono::duration<double>(w0 - t0).count() > kRunProgressAfterS) {
        progress = std::make_unique<hydroarc::Progress>("hydroarc run", n, stderr, -1, t0);
        progress->advance(k);
        progress->report();  // a long run says so at once, then every 10 %
        reported = k;
      } else if (progress) {
        progress->advance(k - reported);
        reported = k;
      }
    }
  };
  try {
    hydroarc::simulate(sc, *built.controller, sink, built.true_rate);
  } catch (...) {
    if (progress) progress->cancel();  // stopped or failed: no "done" line
    throw;
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (progress) progress->finish();
  const hydroarc::RunSummary sum = acc.finish();
  hydroarc::RunInfo info;
  info.scenario_name = sc.name;
  info.wall_time_s = std::chrono::duration<double>(t1 - t0 - writing).count();
  info.saturation_limit = sc.simulation.saturation_limit;

  const std::string summary_json = hydroarc::renderSummaryJson(sum, info);
  const std::string config_toml = provenanceComment() + hydroarc::toToml(sc);
  writer->finish(config_toml, summary_json);
  dir.writeFile("summary.json", summary_json);
  dir.writeFile("config.toml", config_toml);
  dir.publish();

  std::printf("hydroarc run: scenario '%s', controller '%s'%s, %ld samples, results in %s\n",
              sc.name.c_str(), std::string(hydroarc::controllerName(sc.controller.type)).c_str(),
              hydroarc::isUpperBound(sc.controller.type) ? " (UPPER BOUND: true rate)" : "",
              sum.samples, out_dir.c_str());
  std::printf("  %-28s %s\n", "metric", "value");
  std::printf("  %-28s [%g, %g] s\n", "steady-state window", sum.window_start_s, sum.window_end_s);
  const bool diverged = hydroarc::diverged(sum);
  // The one status vocabulary (docs/results.md): unstable or diverged, and why.
  const hydroarc::RunStatus status = hydroarc::classifyRun(sum, sc.simulation.saturation_limit);
  const bool blew_up = status == hydroarc::RunStatus::kDiverged;
  if (diverged) {
    std::printf("  %-28s %s: %s\n", "status", blew_up ? "DIVERGED" : "UNSTABLE",
                hydroarc::divergence(sum).c_str());
  } else if (status != hydroarc::RunStatus::kOk) {
    std::printf("  %-28s %s (docs/results.md)\n", "status",
                std::string(hydroarc::runStatusName(status)).c_str());
  }
  if (sum.non_finite_values > 0) {  // errors over non-finite samples mean nothing
    std::printf("  %-28s n/a (diverged)\n", "RMS tracking error");
    std::printf("  %-28s n/a (diverged)\n", "max tracking error");
  } else {
    std::printf("  %-28s %.3e rad\n", "RMS tracking error", sum.rms_error_rad);
    std::printf("  %-28s %.3e rad\n", "max tracking error", sum.max_error_rad);
  }
  std::printf("  %-28s %.4f V\n", "max |u|", sum.max_abs_u_V);
  std::printf("  %-28s %.4g V/s\n", "u total variation", sum.u_total_variation_V_per_s);
  std::printf("  %-28s %.4f (window %.4f)\n", "saturated fraction", sum.saturated_fraction,
              sum.saturated_window_fraction);
  if (sum.safe_state_samples > 0 || sum.fault_samples > 0) {
    std::printf("  %-28s %ld safe-state, %ld fault samples in the window\n", "guard",
                sum.safe_state_samples, sum.fault_samples);
  }
  std::printf("  %-28s %.3f s\n", "wall time (simulation)", info.wall_time_s);
  // A signal held back while publishing: the run is complete and published whole.
  if (hydroarc::stopSignal() != 0) return 128 + hydroarc::stopSignal();
  if (diverged) {
    std::fprintf(stderr, "hydroarc: the run %s (%s); its files are in %s\n",
                 blew_up ? "diverged" : "is unstable", hydroarc::divergence(sum).c_str(),
                 out_dir.c_str());
    return 1;
  }
  return 0;
}

std::vector<std::string> controllerNames() {
  std::vector<std::string> names;
  for (hydroarc::ControllerType t : hydroarc::kAllControllerTypes) {
    names.emplace_back(hydroarc::controllerName(t));
  }
  return names;
}

std::vector<hydroarc::ControllerType> controllerList(const std::vector<std::string>& names) {
  std::vector<hydroarc::ControllerType> out;
  for (const auto& n : names) {
    if (n == "all") {
      out.assign(hydroarc::kAllControllerTypes.begin(), hydroarc::kAllControllerTypes.end());
      return out;
    }
    const auto t = hydroarc::parseControllerName(n);
    if (!t) {
      std::string allowed = "one of";
      for (auto c : hydroarc::kAllControllerTypes) {
        allowed += " \"" + std::string(hydroarc::controllerName(c)) + "\"";
      }
      throw hydroarc::ConfigError("--controller", "\"" + n + "\"", allowed + " or \"all\"");
    }
    if (std::find(out.begin(), out.end(), *t) == out.end()) out.push_back(*t);
  }
  if (out.empty())
    out.assign(hydroarc::kAllControllerTypes.begin(), hydroarc::kAllControllerTypes.end());
  return out;
}

// The tuning files: those given, or every *.toml of configs/tuning/.
std::vector<std::string> tuningFiles(const std::vector<std::string>& configs) {
  if (!configs.empty()) return configs;
  std::vector<std::string> files = hydroarc::tomlFilesIn(kTuningDir);
  if (files.empty()) {
    throw hydroarc::ConfigError("--config", "(none given)",
                                std::string("a tuning scenario file, or *.toml files in ") +
                                    kTuningDir + " (run from the source tree)");
  }
  return files;
}

// The end-of-tuning table, one line per controller, each line after `indent`.
void printTuningTable(const char* indent, std::span<const hydroarc::TuningResult> results) {
  std::printf("%s%-22s %12s %12s %12s %6s\n", indent, "controller", "J start", "J tuned",
              "rms tuned", "sims");
  for (const auto& r : results) {
    std::printf("%s%-22s %12.3e %12.3e %12.3e %6d\n", indent,
                (std::string(hydroarc::controllerName(r.type)) +
                 (hydroarc::isUpperBound(r.type) ? " (upper bound)" : ""))
                    .c_str(),
                r.start_cost, r.best_cost, r.best_summary.rms_error_rad, r.simulations);
  }
}

// A profile folder tuned for another control period or declared nominal model
// would mix gains: OUT/<profile>/profile.toml, if there, must have the same
// profile keys as the model being tuned (`source` names it in the error).
void refuseProfileOfAnotherModel(const std::string& out_root, const std::string& profile,
                                 const hydroarc::NominalModel& nominal, const std::string& source) {
  namespace fs = std::filesystem;
  const fs::path existing = fs::path(out_root) / profile / hydroarc::kProfileFile;
  std::error_code ec;
  if (!fs::is_regular_file(existing, ec)) return;
  hydroarc::Scenario old;
  hydroarc::applyScenarioFile(old, existing.string());
  if (hydroarc::profileKeys(old.controller.nominal) != hydroarc::profileKeys(nominal)) {
    throw hydroarc::ConfigError(
        "--out", "\"" + out_root + "\"",
        "a folder whose profile '" + profile + "' was tuned for the same control period and " +
            "declared nominal model as " + source + " (" + existing.string() +
            " differs): another --out, or remove that folder");
  }
}

int tuneCommand(const std::vector<std::string>& names, const std::vector<std::string>& configs,
                const std::string& out_root, int budget, unsigned threads,
                const std::vector<std::string>& sets, bool quiet) {
  namespace fs = std::filesystem;
  const auto types = controllerList(names);
  if (budget < 1)
    throw hydroarc::ConfigError("--budget", std::to_string(budget), "an integer >= 1");
  // Every tuning scenario is loaded and checked before any simulation. One
  // profile per file, named by its stem.
  struct Profile {
    std::string name, source;
    hydroarc::Scenario tuning;
  };
  std::vector<Profile> profiles;
  for (const std::string& file : tuningFiles(configs)) {
    Profile p{fs::path(file).stem().string(), file, resolveScenario(file, {}, sets, false)};
    for (const auto& s : sets) p.source += " --set " + s;
    for (const auto& q : profiles) {
      if (q.name == p.name) {
        throw hydroarc::ConfigError("--config", "\"" + file + "\"",
                                    "tuning files with distinct names (the profile is the "
                                    "file's stem; \"" +
                                        q.source + "\" has it too)");
      }
    }
    refuseProfileOfAnotherModel(out_root, p.name, p.tuning.controller.nominal, file);
    profiles.push_back(std::move(p));
  }
  hydroarc::TuningOptions opt;
  opt.budget = budget;

  // One step per simulation of the budget, of every controller and profile.
  // The callback only counts; it never feeds back into the search.
  const std::size_t jobs = profiles.size() * types.size();
  std::unique_ptr<hydroarc::Progress> progress;
  if (!quiet) {
    progress = std::make_unique<hydroarc::Progress>(
        "hydroarc tune", static_cast<long>(budget) * static_cast<long>(jobs));
    opt.on_simulation = [p = progress.get()] { p->advance(); };
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<hydroarc::TuningResult> results(jobs);
  hydroarc::parallelFor(jobs, threads, [&](std::size_t i) {
    const Profile& p = profiles[i / types.size()];
    results[i] = hydroarc::tuneController(p.tuning, types[i % types.size()], opt);
    // A search that stops short of its budget still completes its share.
    if (progress && results[i].simulations < budget)
      progress->advance(budget - results[i].simulations);
  });
  const auto t1 = std::chrono::steady_clock::now();
  if (progress) progress->finish();

  // Each profile's folder is written whole (its files renamed into place together).
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const Profile& p = profiles[k];
    std::vector<std::pair<std::string, std::string>> files;
    files.emplace_back(hydroarc::kProfileFile,
                       hydroarc::renderProfileToml(p.tuning, p.source, p.name));
    for (std::size_t j = 0; j < types.size(); ++j) {
      const auto& r = results[k * types.size() + j];
      files.emplace_back(std::string(hydroarc::controllerName(r.type)) + ".toml",
                         hydroarc::renderTunedToml(r, opt, p.source, p.name));
    }
    hydroarc::writeFilesAtomically((fs::path(out_root) / p.name).string(), files);
  }
  std::printf(
      "hydroarc tune: %zu profile(s), budget %d simulations per controller, %s, "
      "%.1f s; files in %s/<profile>\n",
      profiles.size(), budget, hydroarc::describeThreads(threads, jobs).c_str(),
      std::chrono::duration<double>(t1 - t0).count(), out_root.c_str());
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const auto& sc = results[k * types.size()].scales;
    std::printf("  profile %s (%s, scenario '%s'): w_h %.4g rad/s, w_c %.4g rad/s\n",
                profiles[k].name.c_str(), profiles[k].source.c_str(),
                profiles[k].tuning.name.c_str(), sc.w_h, sc.w_c);
    printTuningTable("    ", std::span(results).subspan(k * types.size(), types.size()));
  }
  return 0;
}

int compareCommand(const std::vector<std::string>& names, const std::string& suite,
                   const std::string& tuned, const std::string& out_dir, unsigned threads,
                   const std::vector<std::string>& sets, bool quiet) {
  hydroarc::CompareOptions opt;
  opt.suite_dir = suite;
  opt.tuned_dir = tuned;
  opt.threads = threads;
  opt.overrides = sets;
  opt.controllers = controllerList(names);
  // Created once every run has loaded and validated, so bad input prints no
  // progress; one step per finished simulation (controller x scenario).
  std::unique_ptr<hydroarc::Progress> progress;
  if (!quiet) {
    opt.on_start = [&progress](std::size_t n) {
      progress = std::make_unique<hydroarc::Progress>("hydroarc compare", static_cast<long>(n));
    };
    opt.on_run_done = [&progress] { progress->advance(); };
  }
  // The directory is locked and checked before any simulation runs, and
  // published whole (the figures and report of an earlier comparison go).
  hydroarc::RunDirectory dir(out_dir, hydroarc::isComparisonDirectoryFile);
  const auto t0 = std::chrono::steady_clock::now();
  const hydroarc::Comparison c = hydroarc::runComparison(opt);
  const auto t1 = std::chrono::steady_clock::now();
  if (progress) progress->finish();
  dir.writeFile("comparison.csv", hydroarc::renderComparisonCsv(c));
  dir.writeFile("comparison.md", hydroarc::renderComparisonMarkdown(c));
  dir.publish();
  std::printf(
      "hydroarc compare: %zu scenarios x %zu controllers, %s, %.1f s; results in "
      "%s\n",
      c.scenarios.size(), c.controllers.size(),
      hydroarc::describeThreads(threads, c.scenarios.size() * c.controllers.size()).c_str(),
      std::chrono::duration<double>(t1 - t0).count(), out_dir.c_str());
  for (std::size_t s = 0; s < c.scenarios.size(); ++s) {
    std::printf("  %s:", c.scenarios[s].c_str());
    for (std::size_t k = 0; k < c.controllers.size(); ++k) {
      const auto& e = c.at(s, k);
      std::printf(" %s %.2e%s%s", std::string(hydroarc::controllerName(e.type)).c_str(),
                  e.summary.rms_error_rad, e.unstable ? " (unstable)" : "",
                  e.best ? " (best)" : "");
    }
    std::printf("\n");
  }
  return 0;
}

// tune --campaign SPEC: the tuner's procedure with a campaign statistic as the
// cost (robust tuning); OUT/<campaign name>/ holds profile.toml and the gains.
int tuneCampaignCommand(const std::vector<std::string>& names, const std::string& spec_path,
                        const std::string& out_root, int budget, unsigned threads,
                        const std::vector<std::string>& sets, bool quiet) {
  namespace fs = std::filesystem;
  if (budget < 1)
    throw hydroarc::ConfigError("--budget", std::to_string(budget), "an integer >= 1");
  const hydroarc::CampaignPlan plan =
      hydroarc::planCampaign(hydroarc::loadCampaignSpec(spec_path, sets));
  const std::vector<hydroarc::ControllerType> types =
      names.empty() ? plan.controllers : controllerList(names);
  std::vector<std::size_t> index;
  for (auto t : types) {
    const auto it = std::find(plan.controllers.begin(), plan.controllers.end(), t);
    if (it == plan.controllers.end()) {
      throw hydroarc::ConfigError("--controller",
                                  "\"" + std::string(hydroarc::controllerName(t)) + "\"",
                                  "a controller of the campaign (campaign.controllers)");
    }
    index.push_back(static_cast<std::size_t>(it - plan.controllers.begin()));
  }
  std::string source = spec_path;
  for (const auto& s : sets) source += " --set " + s;
  // One set of gains, one profile.toml: every base must declare the same model.
  const auto keys = hydroarc::profileKeys(plan.base(0, 0).controller.nominal);
  for (std::size_t s = 1; s < plan.scenarios.size(); ++s) {
    if (hydroarc::profileKeys(plan.base(s, 0).controller.nominal) != keys) {
      throw hydroarc::ConfigError(
          "campaign.base", "\"" + plan.spec.base + "\"",
          "scenarios that share one control period and declared nominal model for tune "
          "--campaign (one tuned profile; '" +
              plan.scenarios[0] + "' and '" + plan.scenarios[s] + "' differ)");
    }
  }
  refuseProfileOfAnotherModel(out_root, plan.spec.name, plan.base(0, 0).controller.nominal,
                              spec_path);
  hydroarc::TuningOptions opt;
  opt.budget = budget;
  opt.objective = hydroarc::campaignObjective(plan);
  std::unique_ptr<hydroarc::Progress> progress;
  if (!quiet) {
    progress = std::make_unique<hydroarc::Progress>(
        "hydroarc tune", static_cast<long>(budget) * static_cast<long>(types.size()));
    opt.on_simulation = [p = progress.get()] { p->advance(); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<hydroarc::TuningResult> results(types.size());
  hydroarc::parallelFor(types.size(), threads, [&](std::size_t i) {
    results[i] = hydroarc::tuneOnCampaign(plan, index[i], opt);
    if (progress && results[i].simulations < budget)
      progress->advance(budget - results[i].simulations);
  });
  const auto t1 = std::chrono::steady_clock::now();
  if (progress) progress->finish();
  const std::string profile = plan.spec.name;
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back(hydroarc::kProfileFile,
                     hydroarc::renderProfileToml(plan.base(0, 0), source, profile));
  for (const auto& r : results) {
    files.emplace_back(std::string(hydroarc::controllerName(r.type)) + ".toml",
                       hydroarc::renderTunedToml(r, opt, source, profile));
  }
  hydroarc::writeFilesAtomically((fs::path(out_root) / profile).string(), files);
  std::printf(
      "hydroarc tune --campaign: campaign '%s', budget %d candidates per controller, each "
      "%ld plants x %zu scenario(s) (p95 of J), %s, %.1f s; files in %s/%s\n",
      plan.spec.name.c_str(), budget, plan.spec.tune_samples, plan.scenarios.size(),
      hydroarc::describeThreads(threads, types.size()).c_str(),
      std::chrono::duration<double>(t1 - t0).count(), out_root.c_str(), profile.c_str());
  printTuningTable("  ", results);
  return 0;
}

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
int printCampaignScenario(const hydroarc::CampaignPlan& plan, const CampaignArgs& a) {
  if (a.sample < 0 || a.sample >= plan.spec.samples) {
    throw hydroarc::ConfigError("--sample", std::to_string(a.sample),
                                "an integer in [0, " + std::to_string(plan.spec.samples) + ")");
  }
  std::size_t c = 0;
  if (!a.controller.empty()) {
    const auto t = hydroarc::parseControllerName(a.controller);
    const auto it = t ? std::find(plan.controllers.begin(), plan.controllers.end(), *t)
                      : plan.controllers.end();
    if (it == plan.controllers.end()) {
      std::string allowed = "one of the campaign's controllers:";
      for (auto x : plan.controllers)
        allowed += " \"" + std::string(hydroarc::controllerName(x)) + "\"";
      throw hydroarc::ConfigError("--controller", "\"" + a.controller + "\"", allowed);
    }
    c = static_cast<std::size_t>(it - plan.controllers.begin());
  }
  std::size_t s = 0;
  if (!a.scenario.empty()) {
    const auto it = std::find(plan.scenarios.begin(), plan.scenarios.end(), a.scenario);
    if (it == plan.scenarios.end()) {
      std::string allowed = "one of the campaign's scenarios:";
      for (const auto& x : plan.scenarios) allowed += " \"" + x + "\"";
      throw hydroarc::ConfigError("--scenario", "\"" + a.scenario + "\"", allowed);
    }
    s = static_cast<std::size_t>(it - plan.scenarios.begin());
  }
  const hydroarc::Scenario sc = hydroarc::sampleScenario(plan, a.sample, s, c);
  std::printf("%s# campaign '%s', sample %ld, scenario '%s', controller '%s'\n%s",
              provenanceComment().c_str(), plan.spec.name.c_str(), a.sample,
              plan.scenarios[s].c_str(),
              std::string(hydroarc::controllerName(plan.controllers[c])).c_str(),
              hydroarc::toToml(sc).c_str());
  return 0;
}

int campaignCommand(const CampaignArgs& a) {
  hydroarc::CampaignOptions opt;
  opt.out_dir = a.out_dir;
  opt.threads = a.threads;
  opt.resume = a.resume;
  opt.quiet = a.quiet;
  opt.program = hydroarc::programLine();
  const auto make_plan = [&a] {
    return hydroarc::planCampaign(hydroarc::loadCampaignSpec(a.spec, a.sets));
  };
#ifdef HYDROARC_WITH_MPI
  // Under mpirun only: MPI_Init is never called otherwise (nor by run, tune...).
  if (hydroarc::launchedUnderMpi() && !a.print_scenario && a.sample < 0 && !a.out_dir.empty()) {
    hydroarc::installStopHandlers();
    return hydroarc::runCampaignMpi(make_plan, opt);
  }
#endif
  const hydroarc::CampaignPlan plan = make_plan();
  if (a.print_scenario || a.sample >= 0) {
    if (!a.print_scenario || !a.out_dir.empty()) {
      throw hydroarc::ConfigError("--sample", std::to_string(a.sample),
                                  "with --print-scenario and without --out");
    }
    return printCampaignScenario(plan, a);
  }
  if (a.out_dir.empty()) {
    throw hydroarc::ConfigError("--out", "(missing)", "the campaign's output directory");
  }
  hydroarc::installStopHandlers();
  return hydroarc::runCampaignLocal(plan, opt);
}

// PYTHONPATH=<source python/>[:$PYTHONPATH] python3 -m hydroarc.plot DIR, with
// no shell in between; returns the child's exit code.
int plotCommand(const std::string& dir) {
  const std::string python = HYDROARC_PYTHON_EXECUTABLE;
  std::string pythonpath = std::string("PYTHONPATH=") + HYDROARC_PYTHON_DIR;
  std::vector<std::string> env_store;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    if (std::strncmp(*e, "PYTHONPATH=", 11) == 0) {
      if ((*e)[11] != '\0') pythonpath += std::string(":") + (*e + 11);
    } else {
      env_store.emplace_back(*e);
    }
  }
  env_store.push_back(pythonpath);
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  std::vector<std::string> args_store = {python, "-m", "hydroarc.plot", dir};
  std::vector<char*> argv;
  for (auto& a : args_store) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = 0;
  const int err = ::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (err != 0) {
    std::fprintf(stderr, "hydroarc: failure: cannot run %s: %s\n", python.c_str(),
                 std::strerror(err));
    return 1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::fprintf(stderr, "hydroarc: failure: waiting for %s: %s\n", python.c_str(),
                   std::strerror(errno));
      return 1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    std::fprintf(stderr, "hydroarc: failure: %s killed by signal %d\n", python.c_str(),
                 WTERMSIG(status));
    return 128 + WTERMSIG(status);
  }
  return 1;
}

// Edit distance (insertions, deletions, substitutions) between two words.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'run'?)" for the nearest of `words` within two edits, or a
// word it begins; "" when none is near.
std::string didYouMean(const std::string& word, const std::vector<std::string>& words) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& w : words) {
    const std::size_t d = w.rfind(word, 0) == 0 ? 1 : editDistance(word, w);
    if (d < best_d) {
      best_d = d;
      best = w;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string joinWords(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

// hydroarc keys [PREFIX]: the keys that begin with PREFIX (all without one).
int keysCommand(bool markdown, const std::string& prefix) {
  std::vector<hydroarc::KeyInfo> keys;
  for (const auto& k : hydroarc::schema()) {
    if (k.key.rfind(prefix, 0) == 0) keys.push_back(k);
  }
  if (keys.empty()) {
    std::vector<std::string> tables;
    for (const auto& k : hydroarc::schema()) {
      const std::string t = k.key.substr(0, k.key.find('.'));
      if (std::find(tables.begin(), tables.end(), t) == tables.end()) tables.push_back(t);
    }
    std::fprintf(stderr, "hydroarc keys: no key begins with '%s'%s; the tables: %s\n",
                 prefix.c_str(), didYouMean(prefix, tables).c_str(), joinWords(tables).c_str());
    return kExitBadInput;
  }
  if (markdown) {
    std::printf(
        "| key | type | default | allowed | source | meaning |\n|---|---|---|---|---|---|\n");
    for (const auto& k : keys) {
      std::printf("| `%s` | %s | `%s` | %s | %s | %s |\n", k.key.c_str(), k.type.c_str(),
                  k.default_value.c_str(), k.allowed.c_str(), k.source.c_str(), k.doc.c_str());
    }
    return 0;
  }
  for (const auto& k : keys) {
    std::printf("%-36s %-8s default %-14s allowed %s (%s) - %s\n", k.key.c_str(), k.type.c_str(),
                k.default_value.c_str(), k.allowed.c_str(), k.source.c_str(), k.doc.c_str());
  }
  return 0;
}

// What each controller is, for `hydroarc list controllers`.
const char* controllerSummary(hydroarc::ControllerType t) {
  switch (t) {
    case hydroarc::ControllerType::kNnarc:
      return "observer-based NNARC, the paper's controller";
    case hydroarc::ControllerType::kDrc:
      return "the same structure with adaptation off (deterministic robust control)";
    case hydroarc::ControllerType::kNnarcState:
      return "UPPER BOUND: NNARC with the true joint rate (a sensor the arm lacks)";
    case hydroarc::ControllerType::kPid:
      return "PID + nominal velocity feed-forward (the industrial default)";
    case hydroarc::ControllerType::kArc:
      return "model-based adaptive robust control (Yao et al.)";
    case hydroarc::ControllerType::kNnarcDc:
      return "desired-compensation NNARC with integral action (ours)";
  }
  return "";
}

// hydroarc list scenarios|controllers|profiles: what compare and campaign take.
int listCommand(const std::string& what, const std::string& suite, const std::string& tuned) {
  namespace fs = std::filesystem;
  if (what == "controllers") {
    for (hydroarc::ControllerType t : hydroarc::kAllControllerTypes) {
      std::printf("%-12s %s\n", std::string(hydroarc::controllerName(t)).c_str(),
                  controllerSummary(t));
    }
    return 0;
  }
  if (what == "scenarios") {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(suite, ec)) {
      if (e.path().extension() == ".toml") files.push_back(e.path());
    }
    if (ec || files.empty()) {
      throw hydroarc::ConfigError("--suite", "\"" + suite + "\"",
                                  "a directory of scenario files (*.toml)");
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const hydroarc::Scenario sc = hydroarc::loadScenarioFile(f.string());
      std::printf("%-28s %-22s control period %s s, %s s\n", f.filename().string().c_str(),
                  sc.name.c_str(), hydroarc::formatDouble(sc.controlPeriod()).c_str(),
                  hydroarc::formatDouble(sc.simulation.duration_s).c_str());
    }
    return 0;
  }
  // profiles
  const std::string root = tuned == hydroarc::kTunedBesideSuite
                               ? (fs::path(suite).parent_path() / "tuned").string()
                               : tuned;
  for (const auto& p : hydroarc::tunedProfiles(root)) {
    std::printf("%-16s control period %s s (%s)\n", p.name.c_str(),
                hydroarc::formatDouble(p.nominal.period_s).c_str(), p.dir.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, reported and
  // cleaned up like any write error, instead of killing the process with its
  // temporaries left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"hydroarc: observer-based NN adaptive robust control of a hydraulic swing cylinder"};
  app.require_subcommand(1);
  app.set_version_flag("--version", hydroarc::programLine());

  std::string config;
  std::string out_dir;
  std::vector<std::string> sets;
  std::vector<std::string> withs;
  CLI::App* run = app.add_subcommand("run", "run one scenario and write its results");
  run->footer(
      "Example: hydroarc run configs/suite/s2_sensors.toml --controller pid --with "
      "configs/tuned/1khz/pid.toml --out results/s2_pid");
  run->add_option("config", config, "scenario TOML file (default: built-in paper scenario)");
  run->add_option("--out,-o", out_dir, "output directory")->required();
  run->add_option(
      "--with", withs,
      "apply a TOML fragment after CONFIG, e.g. configs/tuned/1khz/pid.toml (repeatable)");
  run->add_option("--set", sets, "override a key: --set key=value (repeatable)");
  std::string run_controller;
  run->add_option("--controller", run_controller,
                  "the controller to run (the same as --set controller.type=NAME)")
      ->check(CLI::IsMember(controllerNames()));
  bool force_gains = false;
  run->add_flag("--force-gains", force_gains,
                "apply --with gains tuned for another control period or declared model");
  bool quiet = false;
  run->add_flag("--quiet,-q", quiet, "no progress on stderr (shown for runs over ~2 s)");

  std::vector<std::string> names;
  std::vector<std::string> tune_configs;
  int budget = 200;
  unsigned threads = 0;
  CLI::App* tune = app.add_subcommand(
      "tune",
      "tune controllers' gains on each tuning scenario (one profile each) with one procedure "
      "and budget");
  tune->add_option("--controller", names, "a controller name or all (repeatable; default all)");
  tune->add_option("--config", tune_configs,
                   "tuning scenario; its stem names the profile (repeatable; default every "
                   "*.toml of configs/tuning)");
  tune->add_option("--budget", budget, "closed-loop simulations per controller (default 200)");
  tune->add_option("--out,-o", out_dir,
                   "root of the profiles: writes OUT/<profile>/, e.g. configs/tuned")
      ->required();
  tune->add_option("--threads", threads, "worker threads (default: all cores)");
  std::string tune_campaign;
  tune->add_option("--campaign", tune_campaign,
                   "robust tuning: minimise p95 of the cost over campaign.tune_samples plants "
                   "drawn by this campaign spec (instead of --config); writes OUT/<campaign>/")
      ->excludes("--config");
  tune->add_option("--set", sets,
                   "override a key of the tuning scenario, or with --campaign a spec key "
                   "(repeatable)");
  tune->add_flag("--quiet,-q", quiet, "no progress on stderr");

  std::string suite = "configs/suite";
  std::string tuned_dir = hydroarc::kTunedBesideSuite;
  CLI::App* compare =
      app.add_subcommand("compare", "run every controller on every scenario of a suite");
  compare->add_option("--suite", suite, "directory of scenario files (default configs/suite)");
  compare->add_option("--tuned", tuned_dir,
                      "root of the tuned profiles <profile>/<controller>.toml; each scenario "
                      "uses the profile of its control period and declared nominal model "
                      "(default: the folder 'tuned' beside the suite's folder, e.g. "
                      "configs/tuned; \"\" = defaults)");
  compare->add_option("--controller", names, "a controller name or all (repeatable; default all)");
  compare->add_option("--out,-o", out_dir, "output directory")->required();
  compare->add_option("--threads", threads, "worker threads (default: all cores)");
  compare->add_option("--set", sets, "override a key in every run (repeatable)");
  compare->add_flag("--quiet,-q", quiet, "no progress on stderr");

  CampaignArgs ca;
  CLI::App* campaign = app.add_subcommand(
      "campaign", "Monte Carlo campaign: every controller on plants drawn from a spec");
  campaign->add_option("spec", ca.spec, "campaign spec TOML (docs/campaigns.md)")->required();
  campaign->add_option("--out,-o", ca.out_dir, "output directory");
  campaign->add_option("--threads", ca.threads, "worker threads (default: all cores)");
  campaign->add_flag("--resume", ca.resume, "finish a stopped campaign from its journal");
  campaign->add_flag("--quiet,-q", ca.quiet, "no progress on stderr");
  campaign->add_option("--set", ca.sets,
                       "override a spec key (campaign.KEY, draw.N.KEY) or a scenario key of "
                       "every base (repeatable)");
  CLI::Option* print_scenario = campaign->add_flag(
      "--print-scenario", ca.print_scenario,
      "write the sample's scenario as TOML to stdout (hydroarc run reproduces it)");
  // Options of --print-scenario alone: refused without it, not ignored.
  campaign->add_option("--sample", ca.sample, "with --print-scenario: the sample (from 0)")
      ->needs(print_scenario);
  campaign
      ->add_option("--controller", ca.controller,
                   "with --print-scenario: the controller (default: the first)")
      ->needs(print_scenario);
  campaign
      ->add_option("--scenario", ca.scenario,
                   "with --print-scenario: the scenario of a suite (default: the first)")
      ->needs(print_scenario);

  std::string plot_dir;
  CLI::App* plot = app.add_subcommand(
      "plot",
      "figures and report.html of a run, comparison or campaign directory (python3 -m "
      "hydroarc.plot)");
  plot->add_option("dir", plot_dir, "run, comparison or campaign directory")->required();

  bool markdown = false;
  CLI::App* keys =
      app.add_subcommand("keys", "list every scenario key with its range, unit and source");
  keys->add_flag("--markdown", markdown, "print a Markdown table");
  std::string key_prefix;
  keys->add_option("prefix", key_prefix, "only the keys that begin with it, e.g. plant.valve.");

  std::string list_what;
  CLI::App* list = app.add_subcommand(
      "list", "list what the commands take: scenarios of a suite, controllers, tuned profiles");
  list->add_option("what", list_what, "scenarios, controllers or profiles")
      ->required()
      ->check(CLI::IsMember({"scenarios", "controllers", "profiles"}));
  list->add_option("--suite", suite,
                   "with scenarios or profiles: the suite (default configs/suite)");
  list->add_option("--tuned", tuned_dir,
                   "with profiles: the root of the profiles (default: 'tuned' beside the suite)");

  // Each command's --help ends with an example (docs/cli.md has more).
  tune->footer(
      "Example: hydroarc tune --controller pid --config configs/tuning/1khz.toml --out "
      "configs/tuned");
  compare->footer("Example: hydroarc compare --suite configs/suite --out results/compare");
  campaign->footer(
      "Example: hydroarc campaign configs/campaigns/s4_box.toml --set campaign.samples=50 "
      "--out results/s4_box\n         hydroarc campaign configs/campaigns/s4_box.toml "
      "--print-scenario --sample 7 --controller arc > s7.toml");
  plot->footer("Example: hydroarc plot results/paper");
  keys->footer("Example: hydroarc keys plant.valve.");
  list->footer("Example: hydroarc list profiles --suite configs/suite");

  // A first word that is no command and no option: name the nearest command.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::vector<std::string> commands;
    for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
    if (std::find(commands.begin(), commands.end(), word) == commands.end()) {
      std::fprintf(stderr, "hydroarc: error: unknown command '%s'%s; the commands: %s\n",
                   word.c_str(), didYouMean(word, commands).c_str(), joinWords(commands).c_str());
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  try {
    if (run->parsed()) {
      hydroarc::installStopHandlers();
      if (!run_controller.empty()) sets.insert(sets.begin(), "controller.type=" + run_controller);
      return runCommand(config, out_dir, withs, sets, quiet, force_gains);
    }
    if (tune->parsed() && !tune_campaign.empty())
      return tuneCampaignCommand(names, tune_campaign, out_dir, budget, threads, sets, quiet);
    if (tune->parsed())
      return tuneCommand(names, tune_configs, out_dir, budget, threads, sets, quiet);
    if (campaign->parsed()) return campaignCommand(ca);
    if (compare->parsed())
      return compareCommand(names, suite, tuned_dir, out_dir, threads, sets, quiet);
    if (plot->parsed()) return plotCommand(plot_dir);
    if (list->parsed()) return listCommand(list_what, suite, tuned_dir);
    return keysCommand(markdown, key_prefix);
  } catch (const hydroarc::Interrupted& e) {
    // The temporary directory is gone (RunDirectory); --out is as it was.
    std::fprintf(stderr, "hydroarc: %s; nothing written, the output directory is as it was\n",
                 e.what());
    return 128 + e.signo();
  } catch (const hydroarc::ConfigError& e) {
    std::fprintf(stderr, "hydroarc: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hydroarc: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydroarc: failure: %s\n", e.what());
    return 1;
  }
}
