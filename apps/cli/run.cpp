// hydroarc run [CONFIG] --out DIR [--with FRAGMENT ...] [--set key=value ...]:
// one scenario, streamed to its time series and summary, published whole.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/io/progress.hpp"
#include "hydroarc/io/run_directory.hpp"
#include "hydroarc/io/timeseries_writer.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"

namespace hydroarc::cli {
namespace {

// Seconds of wall time after which `hydroarc run` starts to show progress.
constexpr double kRunProgressAfterS = 2.0;

struct RunArgs {
  std::string config;
  std::string out_dir;
  std::vector<std::string> withs;
  std::vector<std::string> sets;
  std::string controller;
  bool force_gains = false;
  bool quiet = false;
};

int runCommand(const RunArgs& a) {
  std::vector<std::string> sets = a.sets;
  if (!a.controller.empty()) sets.insert(sets.begin(), "controller.type=" + a.controller);
  const Scenario sc = resolveScenario(a.config, a.withs, sets, a.force_gains);
  warnUnreadSets(a.sets, {sc.controller.type});
  const std::string& out_dir = a.out_dir;
  const bool quiet = a.quiet;
  const OutputParams& op = sc.output;
  const std::vector<int> columns = selectColumns(op.columns);
  const long n = sampleCount(sc);
  // Refused before anything is created (exit 2): the time series must fit.
  checkFreeSpace(out_dir, estimateTimeseriesBytes(op.format, n, op.decimation, columns.size()));
  // controller.type picks the controller; only nnarc_state gets the true rate.
  BuiltController built = makeController(sc);

  // Everything goes into a temporary sibling directory, published at the end.
  RunDirectory dir(out_dir);
  const char* ts_name = TimeseriesWriter::fileName(op.format);
  const auto writer =
      makeTimeseriesWriter(op.format, dir.tempDir() / ts_name, columns, op.decimation);

  // The loop streams: each row goes to the metrics (every sample) and the
  // writer (every decimation-th), and is gone. wall_time_s is the loop's time
  // less the time spent writing: the simulation alone, as before.
  SummaryAccumulator acc(sc.simulation.window_start_s);
  std::unique_ptr<Progress> progress;
  long k = 0;
  long reported = 0;
  std::chrono::steady_clock::duration writing{};
  const auto t0 = std::chrono::steady_clock::now();
  const auto sink = [&](const Row& row) {
    throwIfStopped();
    acc.add(row);
    const auto w0 = std::chrono::steady_clock::now();
    writer->write(row);
    writing += std::chrono::steady_clock::now() - w0;
    if ((++k & 4095) == 0 && !quiet) {
      if (!progress && std::chrono::duration<double>(w0 - t0).count() > kRunProgressAfterS) {
        progress = std::make_unique<Progress>("hydroarc run", n, stderr, -1, t0);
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
    simulate(sc, *built.controller, sink, built.true_rate);
  } catch (...) {
    if (progress) progress->cancel();  // stopped or failed: no "done" line
    throw;
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (progress) progress->finish();
  const RunSummary sum = acc.finish();
  RunInfo info;
  info.scenario_name = sc.name;
  info.wall_time_s = std::chrono::duration<double>(t1 - t0 - writing).count();
  info.saturation_limit = sc.simulation.saturation_limit;

  const std::string summary_json = renderSummaryJson(sum, info);
  const std::string config_toml = provenanceComment() + toToml(sc);
  writer->finish(config_toml, summary_json);
  dir.writeFile("summary.json", summary_json);
  dir.writeFile("config.toml", config_toml);
  dir.publish();

  std::printf("hydroarc run: scenario '%s', controller '%s'%s, %ld samples, results in %s\n",
              sc.name.c_str(), std::string(controllerName(sc.controller.type)).c_str(),
              isUpperBound(sc.controller.type) ? " (UPPER BOUND: true rate)" : "", sum.samples,
              out_dir.c_str());
  std::printf("  %-28s %s\n", "metric", "value");
  std::printf("  %-28s [%g, %g] s\n", "steady-state window", sum.window_start_s, sum.window_end_s);
  const bool diverged = hydroarc::diverged(sum);
  // The one status vocabulary (docs/results.md): unstable or diverged, and why.
  const RunStatus status = classifyRun(sum, sc.simulation.saturation_limit);
  const bool blew_up = status == RunStatus::kDiverged;
  if (diverged) {
    std::printf("  %-28s %s: %s\n", "status", blew_up ? "DIVERGED" : "UNSTABLE",
                divergence(sum).c_str());
  } else if (status != RunStatus::kOk) {
    std::printf("  %-28s %s (docs/results.md)\n", "status",
                std::string(runStatusName(status)).c_str());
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
  if (stopSignal() != 0) return 128 + stopSignal();
  if (diverged) {
    std::fprintf(stderr, "hydroarc: the run %s (%s); its files are in %s\n",
                 blew_up ? "diverged" : "is unstable", divergence(sum).c_str(), out_dir.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

Command addRunCommand(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "run one scenario and write its results");
  run->footer(
      "Example: hydroarc run configs/suite/s2_sensors.toml --controller pid --with "
      "configs/tuned/1khz/pid.toml --out results/s2_pid");
  run->add_option("config", a->config, "scenario TOML file (default: built-in paper scenario)");
  run->add_option("--out,-o", a->out_dir, "output directory")->required();
  run->add_option(
      "--with", a->withs,
      "apply a TOML fragment after CONFIG, e.g. configs/tuned/1khz/pid.toml (repeatable)");
  run->add_option("--set", a->sets, "override a key: --set key=value (repeatable)");
  run->add_option("--controller", a->controller,
                  "the controller to run (the same as --set controller.type=NAME)")
      ->check(CLI::IsMember(controllerNames()));
  run->add_flag("--force-gains", a->force_gains,
                "apply --with gains tuned for another control period or declared model");
  run->add_flag("--quiet,-q", a->quiet, "no progress on stderr (shown for runs over ~2 s)");
  return {run, [a] {
            installStopHandlers();
            return runCommand(*a);
          }};
}

}  // namespace hydroarc::cli
