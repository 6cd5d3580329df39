#include "hydroarc/eval/study.hpp"

#include <exception>
#include <filesystem>
#include <mutex>

#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"

namespace hydroarc {

StudyPlan::Item StudyPlan::item(std::size_t index) const {
  const std::size_t nc = controllers.size();
  const std::size_t ns = scenarios.size();
  Item it{};
  it.controller = index % nc;
  it.scenario = (index / nc) % ns;
  it.sample = firstSample() + static_cast<long>(index / (nc * ns));
  return it;
}

std::size_t StudyPlan::index(long sample, std::size_t scenario, std::size_t controller) const {
  return (static_cast<std::size_t>(sample - firstSample()) * scenarios.size() + scenario) *
             controllers.size() +
         controller;
}

void addStudyBases(StudyPlan& plan, const std::vector<std::string>& files,
                   const std::vector<TunedProfile>& profiles,
                   const std::vector<std::string>& overrides, const BaseRefusal& refusal) {
  namespace fs = std::filesystem;
  for (const std::string& file : files) {
    const Scenario sc = loadScenarioFile(file);
    plan.scenarios.push_back(fs::path(file).stem().string());
    plan.scenario_titles.push_back(sc.name);
    // The profile of the scenario as it runs: after the overrides (the tuned
    // fragments set gains, never the nominal model).
    const TunedProfile* profile = nullptr;
    if (!profiles.empty()) {
      Scenario probe = sc;
      for (const auto& o : overrides) applyOverride(probe, o);
      profile = &pickProfile(probe, profiles, file);
      std::error_code ec;
      bool any = false;
      for (ControllerType t : plan.controllers) {
        any = any || fs::is_regular_file(
                         fs::path(profile->dir) / (std::string(controllerName(t)) + ".toml"), ec);
      }
      if (!any) {
        throw ConfigError(refusal.key, "\"" + profile->dir + "\"",
                          "a profile with <controller>.toml gains (hydroarc tune writes them) for "
                          "at least one " +
                              refusal.whose + " (it is " + file + "'s profile), or " +
                              refusal.defaults + " for the defaults");
      }
    }
    plan.profiles.push_back(profile ? profile->name : std::string());
    for (ControllerType t : plan.controllers) {
      Scenario s = sc;
      plan.tuned_files.push_back(profile ? applyTunedGains(s, *profile, t) : std::string());
      s.controller.type = t;
      for (const auto& o : overrides) applyOverride(s, o);
      validate(s);
      (void)makeController(s);  // parameter errors now, not in a worker
      plan.bases.push_back(std::move(s));
    }
  }
}

StudyResult runStudyItem(const StudyPlan& plan, std::size_t index, const StopToken& stop) {
  const StudyPlan::Item it = plan.item(index);
  StudyResult r;
  try {
    const Scenario sc = plan.scenarioOf(it.sample, it.scenario, it.controller);
    r.summary = simulateSummary(sc, stop);
    r.status = classifyRun(r.summary, sc.simulation.saturation_limit);
    if (r.status == RunStatus::kDiverged || r.status == RunStatus::kUnstable) {
      r.message = divergence(r.summary);
    }
  } catch (const Interrupted&) {
    throw;  // a stop: the item is not finished (not a failed run)
  } catch (const std::exception& e) {
    r.status = RunStatus::kFailed;
    r.summary = RunSummary{};
    r.message = e.what();
  }
  return r;
}

unsigned runStudy(const StudyPlan& plan, StudySink& sink, const StopToken& stop, unsigned threads,
                  std::size_t work) {
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mu;
  const auto worker = [&]() {
    try {
      while (!failed.load() && !stop.requested()) {
        const std::optional<std::size_t> i = sink.next();
        if (!i) break;
        sink.done(*i, runStudyItem(plan, *i, stop));
      }
    } catch (const Interrupted&) {
      // Stopped inside a run: the caller sees the stop (the item stays unfinished).
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mu);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const unsigned ran = runOnThreads(resolveThreads(threads, work), worker);
  if (error) std::rethrow_exception(error);
  return ran;
}

void MemorySink::done(std::size_t index, StudyResult&& result) {
  results_[index] = std::move(result);
  finished_[index] = 1;
}

std::vector<StudyResult> runStudyInMemory(const StudyPlan& plan, unsigned threads,
                                          const StopToken& stop, unsigned* ran) {
  MemorySink sink(plan.itemCount());
  const unsigned n = runStudy(plan, sink, stop, threads, plan.itemCount());
  if (ran != nullptr) *ran = n;
  stop.throwIfRequested();  // stopped: some items unfinished, nothing returned
  return std::move(sink.results());
}

}  // namespace hydroarc
