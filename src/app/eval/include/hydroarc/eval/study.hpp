#pragma once
// The study engine: one plan and one runner for every command that simulates
// many independent runs (docs/campaigns.md, "The study engine").
//
// A plan is scenarios x controllers x samples, each (scenario, controller)
// with its base (the file, its tuned gains, the controller), and the scenario
// each sample runs:
//   - compare: one sample, no draws (the bases as they are: this class);
//   - a campaign: campaign.samples samples, each the base with the values its
//     draws give (CampaignPlan overrides scenarioOf);
//   - robust tuning's objective: the tuning plants after the campaign's own,
//     with a candidate's gains set on each (campaign/robust_tuning.cpp).
// runStudy runs the items a sink hands out on threads (runOnThreads, the
// thread start of every parallel loop) and gives each result back to the sink: in memory (compare,
// the tuning objective, Python without a directory), the campaign's journal
// (CampaignRun), an MPI worker's queue. Each item's result depends on its
// index only, so every sink sees the same bits whatever the threads or ranks.

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/sim/run_summary.hpp"
#include "hydroarc/sim/scenario.hpp"
#include "hydroarc/sim/stop_token.hpp"

namespace hydroarc {

/// Scenarios x controllers x samples. Items are ordered sample-major, then
/// scenario, then controller (a compare's items are scenario-major).
struct StudyPlan {
  std::vector<std::string> scenarios;        ///< file stems (one for a single base file)
  std::vector<std::string> scenario_titles;  ///< scenario.name of each
  std::vector<ControllerType> controllers;
  /// Base scenario of (scenario s, controller c) at s * controllers.size() + c:
  /// the file, the tuned gains, controller.type and the overrides; validated.
  std::vector<Scenario> bases;
  std::vector<std::string> tuned_files;  ///< the gains file applied to each base ("" = defaults)
  std::vector<std::string> profiles;     ///< each scenario's tuned profile ("" = none)

  // Copyable (a campaign's plan is returned and assigned whole). Copying a
  // derived plan into a StudyPlan keeps its bases and drops what it derives
  // (its draws): pass plans by reference.
  StudyPlan() = default;
  StudyPlan(const StudyPlan&) = default;
  StudyPlan(StudyPlan&&) = default;
  StudyPlan& operator=(const StudyPlan&) = default;
  StudyPlan& operator=(StudyPlan&&) = default;
  virtual ~StudyPlan() = default;

  /// The samples of every (scenario, controller) are firstSample() ..
  /// firstSample() + sampleCount() - 1: one sample, 0, unless a derived plan
  /// draws them (its count then has its one home in its spec).
  virtual long firstSample() const { return 0; }
  virtual long sampleCount() const { return 1; }
  /// The scenario that sample `sample` of (scenario, controller) runs: the
  /// base, unless a derived plan varies it. Throws (ConfigError) for a
  /// scenario that is invalid: the item is then a failed run.
  virtual Scenario scenarioOf(long sample, std::size_t scenario, std::size_t controller) const {
    (void)sample;
    return base(scenario, controller);
  }

  std::size_t itemCount() const {
    return static_cast<std::size_t>(sampleCount()) * scenarios.size() * controllers.size();
  }
  struct Item {
    long sample;
    std::size_t scenario;
    std::size_t controller;
  };
  Item item(std::size_t index) const;
  std::size_t index(long sample, std::size_t scenario, std::size_t controller) const;
  const Scenario& base(std::size_t scenario, std::size_t controller) const {
    return bases[scenario * controllers.size() + controller];
  }
};

struct TunedProfile;  // eval/profiles.hpp

/// How a study's bases are refused, in its command's words: the key named,
/// whose controllers a profile must hold gains for, and how to ask for the
/// defaults instead.
struct BaseRefusal {
  std::string key;       ///< "--tuned", "campaign.tuned"
  std::string whose;     ///< "compared controller", "of the campaign's controllers"
  std::string defaults;  ///< "--tuned \"\"", "tuned = \"\""
};

/// The bases of a study from its scenario files, as compare and a campaign
/// build them (one way): for each file, its tuned profile (pickProfile of the
/// scenario after the overrides; none when `profiles` is empty), then for each
/// of plan.controllers the profile's gains (applyTunedGains), controller.type
/// and the overrides, validated and its controller built (parameter errors
/// now, not in a worker). Appends to scenarios, scenario_titles, bases,
/// tuned_files and profiles. A picked profile with no gains for any of the
/// controllers would silently run the defaults: refused (ConfigError, key
/// refusal.key).
void addStudyBases(StudyPlan& plan, const std::vector<std::string>& files,
                   const std::vector<TunedProfile>& profiles,
                   const std::vector<std::string>& overrides, const BaseRefusal& refusal);

/// One item's outcome: its status in the one vocabulary (docs/results.md),
/// its summary (all zero when failed) and why (a failed run's error, an
/// unstable or diverged run's divergence; "" otherwise).
struct StudyResult {
  RunStatus status = RunStatus::kFailed;
  RunSummary summary{};
  std::string message;
};

/// Runs item `index` of the plan (simulateSummary of scenarioOf). Never
/// throws for a bad item: an invalid scenario or a run that throws is a failed
/// result. A requested `stop` throws Interrupted (the item is unfinished).
StudyResult runStudyItem(const StudyPlan& plan, std::size_t index, const StopToken& stop = {});

/// Where a study's items come from and its results go. Both are called from
/// the worker threads: they must be thread-safe.
class StudySink {
 public:
  StudySink() = default;
  StudySink(const StudySink&) = delete;
  StudySink& operator=(const StudySink&) = delete;
  virtual ~StudySink() = default;
  /// The next item to run; nullopt when none is left (or the sink stops).
  virtual std::optional<std::size_t> next() = 0;
  /// The result of item `index` (each handed-out item once, unless stopped).
  virtual void done(std::size_t index, StudyResult&& result) = 0;
};

/// The one runner: resolveThreads(threads, work) threads (0 = all cores;
/// `work` is the number of items the sink will hand out) each take the next
/// item from the sink and give it its result. Once `stop` is requested no
/// item is taken, and the runs in flight stop within kStopCheckSamples
/// samples, unfinished (never given to the sink). An exception from the sink
/// stops the other threads and is rethrown. Returns the threads that ran
/// (fewer than asked when the system refused some).
unsigned runStudy(const StudyPlan& plan, StudySink& sink, const StopToken& stop, unsigned threads,
                  std::size_t work);

/// Items 0 .. n-1 in order, each handed out once (thread-safe): the cursor of
/// a sink that runs the whole plan.
class ItemCursor {
 public:
  explicit ItemCursor(std::size_t n) : n_(n) {}
  std::optional<std::size_t> next() {
    const std::size_t i = next_.fetch_add(1);
    if (i >= n_) return std::nullopt;
    return i;
  }

 private:
  std::size_t n_;
  std::atomic<std::size_t> next_{0};
};

/// Every item of the plan, each result in its slot (item order).
class MemorySink : public StudySink {
 public:
  explicit MemorySink(std::size_t items) : cursor_(items), results_(items), finished_(items) {}
  std::optional<std::size_t> next() override { return cursor_.next(); }
  void done(std::size_t index, StudyResult&& result) override;
  /// Whether item i has its result.
  bool finished(std::size_t i) const { return finished_[i] != 0; }
  std::vector<StudyResult>& results() { return results_; }

 private:
  ItemCursor cursor_;
  std::vector<StudyResult> results_;
  std::vector<unsigned char> finished_;  ///< one writer per slot
};

/// The whole plan in memory (runStudy with a MemorySink): the results in item
/// order. Stopped: throws Interrupted (no part of a study is returned).
/// `ran` (optional): the threads that ran.
std::vector<StudyResult> runStudyInMemory(const StudyPlan& plan, unsigned threads,
                                          const StopToken& stop, unsigned* ran = nullptr);

}  // namespace hydroarc
