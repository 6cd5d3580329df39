// The study engine (eval/study.hpp): the item order and its inverse, each
// item's result equal to its own simulation whatever the threads, a bad item
// a failed result (never a lost study), a stop that takes no item and returns
// nothing, a sink's error rethrown, and the campaign and the robust tuning
// objective as studies (the same rows, the same cost on 1 and 2 threads).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "campaign_support.hpp"
#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/campaign/robust_tuning.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/study.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

using namespace hydroarc;
using namespace hydroarc::campaign_test;

namespace {

Scenario shortRun(ControllerType t, double disturbance_scale) {
  Scenario sc = loadScenarioFile(kSrc + "/configs/paper.toml");
  applyOverride(sc, "simulation.duration_s=0.2");
  applyOverride(sc, "simulation.window_start_s=0.1");
  sc.controller.type = t;
  setKeyValue(sc, "disturbance.offset_Nm", 30.0 * disturbance_scale);
  validate(sc);
  return sc;
}

/// Two scenarios (the paper's, and with twice its disturbance) x pid, arc.
StudyPlan twoByTwo() {
  StudyPlan p;
  p.scenarios = {"paper", "twice"};
  p.scenario_titles = {"paper", "twice"};
  p.controllers = {ControllerType::kPid, ControllerType::kArc};
  for (double k : {1.0, 2.0}) {
    for (ControllerType t : p.controllers) {
      p.bases.push_back(shortRun(t, k));
      p.tuned_files.emplace_back();
    }
  }
  return p;
}

/// Samples 3..5 of each base, the supply pressure scaled by the sample; sample
/// 4 of the second scenario is an invalid scenario.
struct VariedPlan final : StudyPlan {
  long firstSample() const override { return 3; }
  long sampleCount() const override { return 3; }
  Scenario scenarioOf(long sample, std::size_t s, std::size_t c) const override {
    Scenario sc = base(s, c);
    if (sample == 4 && s == 1) throw ConfigError("plant.supply_pressure_Pa", "-1", "> 0");
    setKeyValue(sc, "plant.supply_pressure_Pa", 10e6 * (1.0 + 0.01 * static_cast<double>(sample)));
    validate(sc);
    return sc;
  }
};

/// Every field of the results schema, bit for bit (NaN equal to itself).
bool sameBits(const RunSummary& a, const RunSummary& b) {
  std::vector<double> va, vb;
  forEachSummaryField(a,
                      [&](const SummaryField&, auto x) { va.push_back(static_cast<double>(x)); });
  forEachSummaryField(b,
                      [&](const SummaryField&, auto x) { vb.push_back(static_cast<double>(x)); });
  return va.size() == vb.size() &&
         std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(Study, ItemsAreSampleScenarioControllerMajorAndIndexIsTheirInverse) {
  VariedPlan p;
  static_cast<StudyPlan&>(p) = twoByTwo();
  ASSERT_EQ(p.itemCount(), 3u * 2u * 2u);
  for (std::size_t i = 0; i < p.itemCount(); ++i) {
    const StudyPlan::Item it = p.item(i);
    EXPECT_EQ(it.controller, i % 2);
    EXPECT_EQ(it.scenario, (i / 2) % 2);
    EXPECT_EQ(it.sample, 3 + static_cast<long>(i / 4));  // absolute sample numbers
    EXPECT_EQ(p.index(it.sample, it.scenario, it.controller), i);
  }
  // A plan without draws is one sample of its bases: compare's items.
  const StudyPlan one = twoByTwo();
  EXPECT_EQ(one.itemCount(), 4u);
  EXPECT_EQ(one.item(3).sample, 0);
}

TEST(Study, EachResultIsItsOwnRunWhateverTheThreads) {
  const StudyPlan p = twoByTwo();
  const std::vector<StudyResult> one = runStudyInMemory(p, 1, {});
  unsigned ran = 0;
  const std::vector<StudyResult> two = runStudyInMemory(p, 2, {}, &ran);
  EXPECT_LE(ran, 2u);
  ASSERT_EQ(one.size(), 4u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    const StudyPlan::Item it = p.item(i);
    const Scenario& sc = p.base(it.scenario, it.controller);
    const RunSummary alone = simulateSummary(sc);
    EXPECT_TRUE(sameBits(one[i].summary, alone)) << i;
    EXPECT_TRUE(sameBits(two[i].summary, alone)) << i;
    EXPECT_EQ(one[i].status, classifyRun(alone, sc.simulation.saturation_limit)) << i;
    EXPECT_EQ(two[i].status, one[i].status) << i;
    EXPECT_EQ(two[i].message, one[i].message) << i;
  }
  // The disturbance differs between the scenarios: their results do too.
  EXPECT_NE(one[0].summary.rms_error_rad, one[2].summary.rms_error_rad);
}

TEST(Study, AnInvalidItemIsAFailedResultAndTheOthersRun) {
  VariedPlan p;
  static_cast<StudyPlan&>(p) = twoByTwo();
  const std::vector<StudyResult> r = runStudyInMemory(p, 2, {});
  for (std::size_t i = 0; i < r.size(); ++i) {
    const StudyPlan::Item it = p.item(i);
    if (it.sample == 4 && it.scenario == 1) {
      EXPECT_EQ(r[i].status, RunStatus::kFailed) << i;
      EXPECT_NE(r[i].message.find("plant.supply_pressure_Pa"), std::string::npos) << r[i].message;
      EXPECT_EQ(r[i].summary.samples, 0) << i;
    } else {
      EXPECT_NE(r[i].status, RunStatus::kFailed) << i << ": " << r[i].message;
      EXPECT_TRUE(sameBits(r[i].summary,
                           simulateSummary(p.scenarioOf(it.sample, it.scenario, it.controller))))
          << i;
    }
  }
}

namespace {

/// Counts what the runner asks of it; throws from done() when told to.
class CountingSink final : public StudySink {
 public:
  explicit CountingSink(std::size_t n, long throw_at = -1) : n_(n), throw_at_(throw_at) {}
  std::optional<std::size_t> next() override {
    const std::size_t i = asked.fetch_add(1);
    if (i >= n_) return std::nullopt;
    return i;
  }
  void done(std::size_t index, StudyResult&&) override {
    if (static_cast<long>(index) == throw_at_) throw std::runtime_error("sink refused");
    ++finished;
  }
  std::atomic<std::size_t> asked{0};
  std::atomic<std::size_t> finished{0};

 private:
  std::size_t n_;
  long throw_at_;
};

}  // namespace

TEST(Study, ARequestedStopTakesNoItemAndReturnsNothing) {
  const StudyPlan p = twoByTwo();
  std::atomic<int> flag{15};
  const StopToken stop(&flag);
  CountingSink sink(p.itemCount());
  (void)runStudy(p, sink, stop, 2, p.itemCount());
  EXPECT_EQ(sink.asked.load(), 0u);
  EXPECT_EQ(sink.finished.load(), 0u);
  EXPECT_THROW((void)runStudyInMemory(p, 2, stop), Interrupted);
}

namespace {
/// 50 samples of twoByTwo's bases: 200 runs of a few ms each.
struct ManySamples final : StudyPlan {
  long sampleCount() const override { return 50; }
};
}  // namespace

TEST(Study, ASinksErrorStopsEveryThreadAndIsRethrown) {
  ManySamples p;
  static_cast<StudyPlan&>(p) = twoByTwo();
  CountingSink sink(p.itemCount(), 0);  // item 0's result is refused
  try {
    (void)runStudy(p, sink, {}, 2, p.itemCount());
    ADD_FAILURE() << "the sink's error was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "sink refused");
  }
  // The other thread stops at its next item: far from all 200 are taken
  // (it would need to run 199 while the first runs one).
  EXPECT_LT(sink.asked.load(), p.itemCount() / 2) << sink.asked.load();
}

TEST(Study, ACampaignIsAStudyOfItsDraws) {
  const CampaignPlan c =
      plan(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = "
                    "1.3\nrelative = true\n",
                    3, "[\"pid\", \"arc\"]"));
  const StudyPlan& study = c;
  EXPECT_EQ(study.sampleCount(), 3);
  ASSERT_EQ(study.itemCount(), c.itemCount());
  const std::vector<std::string> rows = campaignRows(c, 2, {});  // the in-memory sink
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const CampaignPlan::Item it = c.item(i);
    // The study's scenario of an item is the drawn one, and its row the run of it.
    const Scenario drawn = sampleScenario(c, it.sample, it.scenario, it.controller);
    EXPECT_EQ(study.scenarioOf(it.sample, it.scenario, it.controller).plant.inertia_kgm2,
              drawn.plant.inertia_kgm2);
    EXPECT_EQ(rows[i], renderRow(c, runItem(c, i))) << i;  // as the journal's sink renders it
    EXPECT_TRUE(sameBits(parseRow(c, rows[i]).summary, simulateSummary(drawn))) << i;
  }
}

TEST(Study, TheRobustTuningObjectiveIsTheSameOnOneAndTwoThreads) {
  const CampaignPlan c =
      plan(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = "
                    "1.3\nrelative = true\n",
                    2),
           {"campaign.tune_samples=5"});
  const auto [j1, s1] = campaignCost(c, 0, {"pid.kp"}, {80.0}, {}, 1);
  const auto [j2, s2] = campaignCost(c, 0, {"pid.kp"}, {80.0}, {}, 2);
  EXPECT_EQ(j1, j2);
  EXPECT_TRUE(sameBits(s1, s2));
  // Gains the controller refuses fail the candidate: an error naming the key,
  // not every plant left out as invalid in itself.
  try {
    (void)campaignCost(c, 0, {"pid.kp"}, {-1.0}, {}, 2);
    ADD_FAILURE() << "refused gains were scored";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pid.kp"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("none of the drawn plants"), std::string::npos)
        << e.what();
  }
}

TEST(Study, BasesTakeTheirProfilesGainsAndARefusalNamesTheCommandsKey) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("hydroarc_study_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "p");
  const std::string paper = kSrc + "/configs/paper.toml";
  std::ofstream(root / "p" / kProfileFile)
      << renderProfileToml(loadScenarioFile(paper), "test", "p");
  std::ofstream(root / "p" / "pid.toml") << "[controller]\ntype = \"pid\"\n[pid]\nkp = 123.0\n";
  const std::vector<TunedProfile> profiles = tunedProfiles(root.string());
  StudyPlan p;
  p.controllers = {ControllerType::kPid, ControllerType::kArc};
  addStudyBases(p, {paper}, profiles,
                {"simulation.duration_s=0.2", "simulation.window_start_s=0.1"},
                {"--tuned", "compared controller", "--tuned \"\""});
  ASSERT_EQ(p.bases.size(), 2u);
  EXPECT_EQ(p.scenarios, std::vector<std::string>{"paper"});
  EXPECT_EQ(p.profiles, std::vector<std::string>{"p"});
  EXPECT_EQ(fs::path(p.tuned_files[0]), root / "p" / "pid.toml");  // pid's gains, arc's defaults
  EXPECT_EQ(p.tuned_files[1], "");
  EXPECT_EQ(std::get<double>(typedKeyValue(p.base(0, 0), "pid.kp")), 123.0);
  EXPECT_EQ(p.base(0, 1).controller.type, ControllerType::kArc);
  // The overrides come after the gains: one of a gain the file sets wins.
  StudyPlan o;
  o.controllers = {ControllerType::kPid};
  addStudyBases(o, {paper}, profiles,
                {"simulation.duration_s=0.2", "simulation.window_start_s=0.1", "pid.kp=77"},
                {"--tuned", "compared controller", "--tuned \"\""});
  EXPECT_EQ(std::get<double>(typedKeyValue(o.base(0, 0), "pid.kp")), 77.0);
  // A profile with no gains for any of the controllers: refused in the command's words.
  StudyPlan q;
  q.controllers = {ControllerType::kArc};
  try {
    addStudyBases(q, {paper}, profiles, {},
                  {"campaign.tuned", "of the campaign's controllers", "tuned = \"\""});
    ADD_FAILURE() << "a profile without arc's gains ran the defaults";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "campaign.tuned");
    EXPECT_NE(e.allowed().find("of the campaign's controllers"), std::string::npos) << e.what();
    EXPECT_NE(e.allowed().find("tuned = \"\" for the defaults"), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

TEST(Study, AStoppedCampaignsEndSaysHowToResumeInTheCallersWords) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hydroarc_end_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CampaignPlan c = plan(specText("", 2));
  std::atomic<int> flag{2};  // SIGINT before the first item
  CampaignOptions opt;
  opt.out_dir = (dir / "c").string();
  opt.quiet = true;
  opt.stop = StopToken(&flag);
  opt.resume_hint = "call again with resume=True";
  {
    CampaignRun run(c, opt);
    (void)runStudy(c, run, opt.stop, 1, run.pendingCount());
    const CampaignEnd end = endCampaign(run, c, opt, std::chrono::steady_clock::now(), "1 thread");
    EXPECT_EQ(end.code, 128 + 2);
    EXPECT_FALSE(end.published);
    EXPECT_EQ(end.out, "");
    EXPECT_NE(end.err.find("stopped by signal 2: 0 of 2 rows are in the journal"),
              std::string::npos)
        << end.err;
    EXPECT_NE(end.err.find("; call again with resume=True\n"), std::string::npos) << end.err;
  }
  EXPECT_FALSE(fs::exists(dir / "c"));  // nothing published
  // Resumed without a stop: published, the end-of-run lines on out.
  opt.stop = {};
  opt.resume = true;
  {
    CampaignRun run(c, opt);
    (void)runStudy(c, run, opt.stop, 1, run.pendingCount());
    const CampaignEnd end = endCampaign(run, c, opt, std::chrono::steady_clock::now(), "1 thread");
    EXPECT_EQ(end.code, 0);
    EXPECT_TRUE(end.published);
    EXPECT_EQ(end.err, "");
    EXPECT_EQ(end.out.rfind("hydroarc campaign 't': 2 samples x 1 scenarios x 1 controllers = 2 "
                            "runs (2 now, 0 from the journal), 1 thread, ",
                            0),
              0u)
        << end.out;
  }
  EXPECT_TRUE(fs::is_regular_file(dir / "c" / "runs.csv"));
  fs::remove_all(dir);
}
