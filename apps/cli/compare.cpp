// hydroarc compare [--suite DIR] --out DIR [--threads N]: every controller on
// every scenario of a suite (comparison.csv, comparison.md), published whole.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/io/progress.hpp"
#include "hydroarc/io/run_directory.hpp"

namespace hydroarc::cli {
namespace {

int compareCommand(const std::vector<std::string>& names, const std::string& suite,
                   const std::string& tuned, const std::string& out_dir, unsigned threads,
                   const std::vector<std::string>& sets, bool quiet) {
  CompareOptions opt;
  opt.suite_dir = suite;
  opt.tuned_dir = tuned;
  opt.threads = threads;
  opt.overrides = sets;
  opt.controllers = controllerList(names);
  opt.stop = signalStopToken();
  warnUnreadSets(sets, opt.controllers);
  // Created once every run has loaded and validated, so bad input prints no
  // progress; one step per finished simulation (controller x scenario).
  std::unique_ptr<Progress> progress;
  if (!quiet) {
    opt.on_start = [&progress](std::size_t n) {
      progress = std::make_unique<Progress>("hydroarc compare", static_cast<long>(n));
    };
    opt.on_run_done = [&progress] { progress->advance(); };
  }
  // The directory is locked and checked before any simulation runs, and
  // published whole (the figures and report of an earlier comparison go).
  RunDirectory dir(out_dir, isComparisonDirectoryFile);
  const auto t0 = std::chrono::steady_clock::now();
  const Comparison c = runComparison(opt);
  const auto t1 = std::chrono::steady_clock::now();
  if (progress) progress->finish();
  dir.writeFile("comparison.csv", renderComparisonCsv(c));
  dir.writeFile("comparison.md", renderComparisonMarkdown(c));
  dir.publish();
  std::printf(
      "hydroarc compare: %zu scenarios x %zu controllers, %s, %.1f s; results in "
      "%s\n",
      c.scenarios.size(), c.controllers.size(),
      describeThreads(threads, c.scenarios.size() * c.controllers.size(), c.threads_ran).c_str(),
      std::chrono::duration<double>(t1 - t0).count(), out_dir.c_str());
  for (std::size_t s = 0; s < c.scenarios.size(); ++s) {
    std::printf("  %s:", c.scenarios[s].c_str());
    for (std::size_t k = 0; k < c.controllers.size(); ++k) {
      const auto& e = c.at(s, k);
      std::printf(" %s %.2e%s%s", std::string(controllerName(e.type)).c_str(),
                  e.summary.rms_error_rad, e.unstable ? " (unstable)" : "",
                  e.best ? " (best)" : "");
    }
    std::printf("\n");
  }
  return 0;
}

struct CompareArgs {
  std::vector<std::string> names;
  std::string suite = "configs/suite";
  std::string tuned_dir = kTunedBesideSuite;
  std::string out_dir;
  unsigned threads = 0;
  std::vector<std::string> sets;
  bool quiet = false;
};

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* compare =
      app.add_subcommand("compare", "run every controller on every scenario of a suite");
  compare->add_option("--suite", a->suite, "directory of scenario files (default configs/suite)");
  compare->add_option("--tuned", a->tuned_dir,
                      "root of the tuned profiles <profile>/<controller>.toml; each scenario "
                      "uses the profile it names (scenario.profile), else the one of its "
                      "control period and declared nominal model "
                      "(default: the folder 'tuned' beside the suite's folder, e.g. "
                      "configs/tuned; \"\" = defaults)");
  compare->add_option("--controller", a->names,
                      "a controller name or all (repeatable; default all)");
  compare->add_option("--out,-o", a->out_dir, "output directory")->required();
  compare->add_option("--threads", a->threads, "worker threads (default: all cores)");
  compare->add_option("--set", a->sets, "override a key in every run (repeatable)");
  compare->add_flag("--quiet,-q", a->quiet, "no progress on stderr");
  compare->footer("Example: hydroarc compare --suite configs/suite --out results/compare");
  return {compare, [a] {
            installStopHandlers();  // SIGINT/SIGTERM: stop, publish nothing (exit 128 + signal)
            return compareCommand(a->names, a->suite, a->tuned_dir, a->out_dir, a->threads, a->sets,
                                  a->quiet);
          }};
}

}  // namespace hydroarc::cli
