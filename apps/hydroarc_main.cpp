// hydroarc command line: config -> scenario -> closed loop -> recorder -> files.
//   hydroarc run [CONFIG] --out DIR [--set key=value ...]
//   hydroarc keys                      (every scenario key, its range, unit and source)
// Exit codes: 0 success, 2 bad input (nothing written), 1 other failure.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/metrics.hpp"

namespace {

constexpr int kExitBadInput = 2;

hydroarc::Scenario resolveScenario(const std::string& config,
                                   const std::vector<std::string>& sets) {
  hydroarc::Scenario sc =
      config.empty() ? hydroarc::Scenario{} : hydroarc::loadScenarioFile(config);
  for (const auto& s : sets) hydroarc::applyOverride(sc, s);
  hydroarc::validate(sc);
  sc.controller.period_s = sc.simulation.control_period_s;
  return sc;
}

int runCommand(const std::string& config, const std::string& out_dir,
               const std::vector<std::string>& sets) {
  const hydroarc::Scenario sc = resolveScenario(config, sets);
  hydroarc::NnarcController controller(sc.controller);

  const auto t0 = std::chrono::steady_clock::now();
  const hydroarc::Recording rec = hydroarc::simulate(sc, controller);
  const auto t1 = std::chrono::steady_clock::now();
  const hydroarc::RunSummary sum = hydroarc::summarize(rec, sc.simulation.window_start_s);
  hydroarc::RunInfo info;
  info.scenario_name = sc.name;
  info.wall_time_s = std::chrono::duration<double>(t1 - t0).count();

  hydroarc::writeFilesAtomically(out_dir, {{"timeseries.csv", hydroarc::renderTimeseriesCsv(rec)},
                                           {"summary.json", hydroarc::renderSummaryJson(sum, info)},
                                           {"config.toml", hydroarc::toToml(sc)}});

  std::printf("hydroarc run: scenario '%s', %ld samples, results in %s\n", sc.name.c_str(),
              sum.samples, out_dir.c_str());
  std::printf("  %-28s %s\n", "metric", "value");
  std::printf("  %-28s [%g, %g] s\n", "steady-state window", sum.window_start_s, sum.window_end_s);
  std::printf("  %-28s %.3e rad\n", "RMS tracking error", sum.rms_error_rad);
  std::printf("  %-28s %.3e rad\n", "max tracking error", sum.max_error_rad);
  std::printf("  %-28s %.4f V\n", "max |u|", sum.max_abs_u_V);
  std::printf("  %-28s %.4g V/s\n", "u total variation", sum.u_total_variation_V_per_s);
  std::printf("  %-28s %.4f\n", "saturated fraction", sum.saturated_fraction);
  std::printf("  %-28s %.3f s\n", "wall time (simulation)", info.wall_time_s);
  if (sum.non_finite_values > 0) {
    std::fprintf(stderr, "hydroarc: warning: %ld non-finite values in the run\n",
                 sum.non_finite_values);
    return 1;
  }
  return 0;
}

int keysCommand(bool markdown) {
  if (markdown) {
    std::printf("| key | type | default | allowed | source | meaning |\n|---|---|---|---|---|---|\n");
    for (const auto& k : hydroarc::schema()) {
      std::printf("| `%s` | %s | `%s` | %s | %s | %s |\n", k.key.c_str(), k.type.c_str(),
                  k.default_value.c_str(), k.allowed.c_str(), k.source.c_str(), k.doc.c_str());
    }
    return 0;
  }
  for (const auto& k : hydroarc::schema()) {
    std::printf("%-36s %-8s default %-14s allowed %s (%s) - %s\n", k.key.c_str(), k.type.c_str(),
                k.default_value.c_str(), k.allowed.c_str(), k.source.c_str(), k.doc.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hydroarc: observer-based NN adaptive robust control of a hydraulic swing cylinder"};
  app.require_subcommand(1);

  std::string config;
  std::string out_dir;
  std::vector<std::string> sets;
  CLI::App* run = app.add_subcommand("run", "run one scenario and write its results");
  run->add_option("config", config, "scenario TOML file (default: built-in paper scenario)");
  run->add_option("--out,-o", out_dir, "output directory")->required();
  run->add_option("--set", sets, "override a key: --set key=value (repeatable)");

  bool markdown = false;
  CLI::App* keys =
      app.add_subcommand("keys", "list every scenario key with its range, unit and source");
  keys->add_flag("--markdown", markdown, "print a Markdown table");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  try {
    if (run->parsed()) return runCommand(config, out_dir, sets);
    return keysCommand(markdown);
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
