#pragma once
// Every controller on every scenario of a suite, in parallel and
// deterministically (each run is independent and lands in its own slot).
// Each scenario (after the --set overrides) picks its tuned profile
// (eval/profiles.hpp: the same control period and declared nominal model);
// per controller, configs/tuned/<profile>/<name>.toml (if present) is applied
// on top of the scenario file, then controller.type, then the overrides.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// CompareOptions::tuned_dir's default: the folder `tuned` beside the suite's
/// folder (configs/suite -> configs/tuned), whatever the working directory.
inline constexpr const char* kTunedBesideSuite = "<beside the suite>";

struct CompareOptions {
  std::string suite_dir = "configs/suite";
  /// Root of the tuned profiles <profile>/profile.toml, <profile>/<controller>.toml;
  /// kTunedBesideSuite, a path (relative to the working directory) or "" =
  /// defaults for everyone. A root without profiles, a scenario that matches no
  /// profile or more than one, and a picked profile holding no gains for any
  /// compared controller are refused (ConfigError).
  std::string tuned_dir = kTunedBesideSuite;
  unsigned threads = 0;                ///< 0 = all cores
  std::vector<std::string> overrides;  ///< key=value, applied to every run
  std::vector<ControllerType> controllers{kAllControllerTypes.begin(), kAllControllerTypes.end()};
  /// Progress hooks (optional; they never change a result): on_start(n) once
  /// all n runs are loaded and checked, before the first simulation;
  /// on_run_done() after each simulation, from the worker threads (so it must
  /// be thread-safe).
  std::function<void(std::size_t)> on_start;
  std::function<void()> on_run_done;
  /// A requested stop ends the comparison within kStopCheckSamples samples of
  /// each run in flight: runComparison throws Interrupted and returns nothing.
  StopToken stop;
};

struct CompareEntry {
  ControllerType type = ControllerType::kNnarc;
  std::string scenario;               ///< file stem, e.g. "s1_paper"
  bool tuned = false;                 ///< gains from tuned_dir (false: the defaults)
  std::string profile;                ///< the scenario's tuned profile ("" with --tuned "")
  bool unstable = false;              ///< status unstable or diverged
  RunStatus status = RunStatus::kOk;  ///< the one vocabulary (docs/results.md)
  RunSummary summary{};
  double rms_ratio = 0.0;  ///< rms / best rms of the scenario (NaN if there is no best)
  double max_ratio = 0.0;  ///< max error / best max error
  /// RMS error in counts of the scenario's encoder (rms / (2 pi / 2^bits));
  /// NaN where the scenario declares no encoder (sensors.encoder_bits = 0).
  double rms_counts = 0.0;
  bool best =
      false;  ///< lowest RMS among the deployable controllers whose run was ok or chattering
};

struct Comparison {
  std::vector<std::string> scenarios;        ///< file stems, sorted
  std::vector<std::string> scenario_titles;  ///< scenario.name of each file
  std::vector<ControllerType> controllers;
  std::vector<CompareEntry> entries;  ///< scenario-major, controllers in order
  std::vector<std::string> overrides;
  unsigned threads_ran = 0;  ///< the threads that ran (fewer than asked if the system refused some)
  const CompareEntry& at(std::size_t scenario, std::size_t controller) const {
    return entries[scenario * controllers.size() + controller];
  }
};

/// The *.toml files directly in dir, sorted (none if dir is not a directory).
std::vector<std::string> tomlFilesIn(const std::string& dir);
/// Scenario files (*.toml) of a suite directory, sorted; throws ConfigError if none.
std::vector<std::string> suiteFiles(const std::string& dir);

/// The tuned root CompareOptions::tuned_dir stands for (kTunedBesideSuite resolved).
std::string tunedDirFor(const CompareOptions& opt);

struct TunedProfile;  // eval/profiles.hpp

/// THE place that applies a scenario's tuned gains (compare and campaign call
/// it; the profile comes from pickProfile): profile.dir/<name of t>.toml is
/// applied to sc if it is there (its controller.type, if any, must name t:
/// ConfigError otherwise). Returns the file applied, or "" (the defaults).
std::string applyTunedGains(Scenario& sc, const TunedProfile& profile, ControllerType t);

/// Loads and checks everything first (ConfigError / invalid_argument before
/// any simulation), then runs the suite as a study of one sample
/// (runStudy, eval/study.hpp). A run that throws despite the checks ends the
/// comparison (std::runtime_error naming the controller and scenario of the
/// first such run in item order): no table with a hole.
Comparison runComparison(const CompareOptions& opt);

std::string renderComparisonCsv(const Comparison& c);
/// Names a comparison directory may hold: its two files, and the figures
/// (comparison_<metric>.png/.svg) and report.html `hydroarc plot` adds.
bool isComparisonDirectoryFile(const std::string& name);
std::string renderComparisonMarkdown(const Comparison& c);

}  // namespace hydroarc
