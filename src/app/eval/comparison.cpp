#include "hydroarc/eval/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/study.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/run_directory.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

std::vector<std::string> tomlFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.is_regular_file() && e.path().extension() == ".toml")
        files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> suiteFiles(const std::string& dir) {
  std::vector<std::string> files = tomlFilesIn(dir);
  if (files.empty())
    throw ConfigError("--suite", "\"" + dir + "\"", "a directory with *.toml files");
  return files;
}

namespace {

// The tuned fragment must be for this controller: its controller.type, if any,
// has to name it.
void applyTuned(Scenario& sc, const std::string& path, ControllerType t) {
  Scenario probe;
  probe.controller.type = t;
  applyScenarioFile(probe, path);
  if (probe.controller.type != t) {
    throw ConfigError("controller.type",
                      "\"" + std::string(controllerName(probe.controller.type)) + "\" in " + path,
                      "\"" + std::string(controllerName(t)) + "\" (the file's name)");
  }
  applyScenarioFile(sc, path);
}

}  // namespace

std::string applyTunedGains(Scenario& sc, const TunedProfile& profile, ControllerType t) {
  const fs::path tuned = fs::path(profile.dir) / (std::string(controllerName(t)) + ".toml");
  std::error_code ec;
  if (!fs::is_regular_file(tuned, ec)) return "";
  applyTuned(sc, tuned.string(), t);
  return tuned.string();
}

std::string tunedDirFor(const CompareOptions& opt) {
  if (opt.tuned_dir != kTunedBesideSuite) return opt.tuned_dir;
  // Beside the suite, not in the working directory: configs/suite -> configs/tuned.
  // Absolute first, so that "--suite ." or "suite/" has a parent too.
  fs::path suite = fs::absolute(fs::path(opt.suite_dir)).lexically_normal();
  if (suite.filename().empty()) suite = suite.parent_path();  // ".../suite/"
  return (suite.parent_path() / "tuned").string();
}

namespace {

/// compare's results: each in its entry, with the compare's own columns.
class CompareSink final : public MemorySink {
 public:
  CompareSink(const StudyPlan& plan, Comparison& out, const std::function<void()>& on_done)
      : MemorySink(plan.itemCount()), plan_(plan), out_(out), on_done_(on_done) {}
  void done(std::size_t i, StudyResult&& r) override {
    CompareEntry& e = out_.entries[i];
    e.summary = r.summary;
    e.status = r.status;
    e.unstable = isUnstable(e.summary);
    const StudyPlan::Item it = plan_.item(i);
    const int bits = plan_.base(it.scenario, it.controller).sensors.encoder_bits;
    e.rms_counts = bits > 0 ? e.summary.rms_error_rad / SensorModel::encoderStep(bits)
                            : std::numeric_limits<double>::quiet_NaN();
    MemorySink::done(i, std::move(r));
    if (on_done_) on_done_();
  }

 private:
  const StudyPlan& plan_;
  Comparison& out_;
  const std::function<void()>& on_done_;
};

}  // namespace

Comparison runComparison(const CompareOptions& opt) {
  Comparison out;
  out.controllers = opt.controllers;
  out.overrides = opt.overrides;
  const std::vector<std::string> files = suiteFiles(opt.suite_dir);
  const std::string tuned_dir = tunedDirFor(opt);
  std::vector<TunedProfile> profiles;
  if (!tuned_dir.empty()) profiles = tunedProfiles(tuned_dir);
  // A study of one sample and no draws: every controller on every suite file.
  StudyPlan study;
  study.controllers = opt.controllers;
  addStudyBases(study, files, profiles, opt.overrides,
                {"--tuned", "compared controller", "--tuned \"\""});
  out.scenarios = study.scenarios;
  out.scenario_titles = study.scenario_titles;
  for (std::size_t i = 0; i < study.itemCount(); ++i) {
    const StudyPlan::Item it = study.item(i);
    CompareEntry e;
    e.type = study.controllers[it.controller];
    e.scenario = study.scenarios[it.scenario];
    e.profile = study.profiles[it.scenario];
    e.tuned = !study.tuned_files[i].empty();
    out.entries.push_back(e);
  }

  if (opt.on_start) opt.on_start(study.itemCount());
  CompareSink sink(study, out, opt.on_run_done);
  out.threads_ran = runStudy(study, sink, opt.stop, opt.threads, study.itemCount());
  opt.stop.throwIfRequested();  // runs skipped: no table of a part of the suite
  // A run that threw (its scenario was checked above) ends the comparison: the
  // first such run in item order, whatever the threads.
  for (std::size_t i = 0; i < out.entries.size(); ++i) {
    if (sink.finished(i) && sink.results()[i].status != RunStatus::kFailed) continue;
    const CompareEntry& e = out.entries[i];
    throw std::runtime_error("compare: " + std::string(controllerName(e.type)) + " on " +
                             e.scenario + ": " + sink.results()[i].message);
  }

  // Ratios to the best deployable controller of each scenario whose run was
  // ok or chattering (as a campaign's best: a saturated run or one in its
  // safe state is no tracking result).
  const std::size_t nc = out.controllers.size();
  for (std::size_t s = 0; s < out.scenarios.size(); ++s) {
    double best_rms = std::numeric_limits<double>::infinity();
    double best_max = std::numeric_limits<double>::infinity();
    std::size_t best_k = nc;
    for (std::size_t k = 0; k < nc; ++k) {
      const CompareEntry& e = out.entries[s * nc + k];
      if (isUpperBound(e.type) || e.unstable) continue;
      if (e.status != RunStatus::kOk && e.status != RunStatus::kChattering) continue;
      if (e.summary.rms_error_rad < best_rms) {
        best_rms = e.summary.rms_error_rad;
        best_k = k;
      }
      best_max = std::min(best_max, e.summary.max_error_rad);
    }
    for (std::size_t k = 0; k < nc; ++k) {
      CompareEntry& e = out.entries[s * nc + k];
      const bool has = best_k < nc;
      e.rms_ratio =
          has ? e.summary.rms_error_rad / best_rms : std::numeric_limits<double>::quiet_NaN();
      e.max_ratio =
          has ? e.summary.max_error_rad / best_max : std::numeric_limits<double>::quiet_NaN();
      e.best = (k == best_k);
    }
  }
  return out;
}

bool isComparisonDirectoryFile(const std::string& name) {
  static const char* const kKnown[] = {"comparison.csv", "comparison.md", "report.html"};
  const bool figure =
      name.rfind("comparison_", 0) == 0 && (name.ends_with(".png") || name.ends_with(".svg"));
  return figure || isOneOf(name, kKnown);
}

std::string renderComparisonCsv(const Comparison& c) {
  // The schema's comparison fields (run_summary.hpp) between the run's
  // identity and the comparison's own columns.
  std::string o = "controller,scenario,upper_bound,gains,profile";
  for (const SummaryField& f : kSummaryFields) {
    if (!f.in(kInComparison)) continue;
    o += ',';  // piecewise: GCC 12 warns falsely (-Wrestrict) on "," + std::string
    o += f.name;
  }
  o += ",rms_error_counts,unstable,chattering,rms_ratio_to_best,max_ratio_to_best,best,status\n";
  for (const CompareEntry& e : c.entries) {
    const RunSummary& s = e.summary;
    o += std::string(controllerName(e.type)) + "," + e.scenario + "," +
         (isUpperBound(e.type) ? "1" : "0") + "," + (e.tuned ? "tuned" : "default") + "," +
         e.profile;
    forEachSummaryField(s, [&o](const SummaryField& f, auto v) {
      if (!f.in(kInComparison)) return;
      o += ',';
      o += summaryFieldText(v);
    });
    o += ',';  // empty where the scenario declares no encoder
    if (std::isfinite(e.rms_counts)) o += formatDouble(e.rms_counts);
    o += std::string(",") + (e.unstable ? "1" : "0") + "," + (isChattering(s) ? "1" : "0") + "," +
         formatDouble(e.rms_ratio) + "," + formatDouble(e.max_ratio) + "," + (e.best ? "1" : "0") +
         "," + std::string(runStatusName(e.status)) + "\n";
  }
  return o;
}

namespace {
std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string label(ControllerType t) {
  std::string n(controllerName(t));
  return isUpperBound(t) ? n + " (upper bound)" : n;
}
std::string ratio(const CompareEntry& e) {
  if (e.unstable) return "unstable";
  if (!std::isfinite(e.rms_ratio)) return "-";
  if (e.best) return "**best**";
  return fmt("%.3gx", e.rms_ratio);
}
}  // namespace

std::string renderComparisonMarkdown(const Comparison& c) {
  std::string o = "# Controller comparison\n\n";
  o += "`hydroarc compare`: every controller on every scenario file of the suite. Ratios are to "
       "the lowest RMS error among the stable, deployable controllers of the scenario; "
       "**nnarc_state is an upper bound** (it is fed the plant's true rate, a sensor the paper's "
       "arm does not have) and is never counted as best. Unstable: non-finite values, or max "
       "error >= 0.1 rad over the window. Chattering: command total variation over the window "
       "> 20 V/s (the tuning cost's allowance; a smooth command here needs ~0.2-2 V/s).\n";
  if (!c.overrides.empty()) {
    o += "\nOverrides applied to every run:";
    for (const auto& s : c.overrides) o += " `" + s + "`";
    o += "\n";
  }
  const std::size_t nc = c.controllers.size();
  o += "\n## RMS tracking error over the window [rad] (ratio to the best)\n\n| controller |";
  for (const auto& s : c.scenarios) o += " " + s + " |";
  o += "\n|---|";
  for (std::size_t s = 0; s < c.scenarios.size(); ++s) o += "---|";
  o += "\n";
  for (std::size_t k = 0; k < nc; ++k) {
    bool any_tuned = false;
    for (std::size_t s = 0; s < c.scenarios.size(); ++s) any_tuned = any_tuned || c.at(s, k).tuned;
    o += "| " + label(c.controllers[k]) + (any_tuned ? "" : " (defaults)") + " |";
    for (std::size_t s = 0; s < c.scenarios.size(); ++s) {
      const CompareEntry& e = c.at(s, k);
      // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
      o += ' ';
      o += fmt("%.3g", e.summary.rms_error_rad);
      o += " (";
      o += ratio(e);
      o += ") |";
    }
    o += "\n";
  }
  for (std::size_t s = 0; s < c.scenarios.size(); ++s) {
    o += "\n## " + c.scenarios[s] + " (`" + c.scenario_titles[s] + "`)\n\n";
    if (!c.at(s, 0).profile.empty()) {
      o += "Tuned gains of the profile `" + c.at(s, 0).profile +
           "` (the same control period and declared nominal model).\n\n";
    }
    o += "| controller | gains | RMS error [rad] | RMS [encoder counts] | max error [rad] | RMS "
         "ratio | max ratio | max abs u [V] | u TV [V/s] | saturated | non-finite | unstable | "
         "chattering | status |\n";
    o += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < nc; ++k) {
      const CompareEntry& e = c.at(s, k);
      const RunSummary& r = e.summary;
      o += "| " + label(e.type) + " | " + (e.tuned ? "tuned (" + e.profile + ")" : "defaults") +
           " | " + fmt("%.3e", r.rms_error_rad) + " | " +
           (std::isfinite(e.rms_counts) ? fmt("%.3g", e.rms_counts) : "-") + " | " +
           fmt("%.3e", r.max_error_rad) + " | " + ratio(e) + " | " +
           (std::isfinite(e.max_ratio) ? fmt("%.3gx", e.max_ratio) : "-") + " | " +
           fmt("%.3f", r.max_abs_u_V) + " | " + fmt("%.3g", r.u_total_variation_V_per_s) + " | " +
           fmt("%.4f", r.saturated_fraction) + " | " + std::to_string(r.non_finite_values) + " | " +
           (e.unstable ? "yes" : "no") + " | " + (isChattering(r) ? "yes" : "no") + " | " +
           std::string(runStatusName(e.status)) + " |\n";
    }
  }
  return o;
}

}  // namespace hydroarc
