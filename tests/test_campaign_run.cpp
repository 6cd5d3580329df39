// Campaigns (issue 11) once planned: the journal's torn-line handling and its
// rows read back in place, the statistics (type-7 quantiles, bootstrap, best
// and failure counts), the memory and disk footprint, and robust tuning's cost.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "campaign_support.hpp"
#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/campaign/robust_tuning.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace {

namespace fs = std::filesystem;
using namespace campaign_test;

TEST(CampaignJournal, TornAndDamagedLinesAreDroppedAndCut) {
  const CampaignPlan p =
      plan(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = "
                    "1.3\nrelative = true\n",
                    3));
  const fs::path dir =
      fs::temp_directory_path() / ("hydroarc_journal_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "c";
  std::vector<std::string> rows;
  for (std::size_t i = 0; i < 3; ++i) rows.push_back(renderRow(p, runItem(p, i)));
  fs::path path;
  {
    Journal j(out, p, false, "test");
    path = j.path();
    j.append(0, rows[0]);
    j.append(2, rows[2]);
    j.append(2, rows[2]);  // already there: not written twice
    EXPECT_EQ(j.finished(), 2u);
  }
  // A row whose checksum does not match, then a torn last line.
  {
    std::ofstream f(path, std::ios::app | std::ios::binary);
    f << rows[1] << ",0123456789abcdef\n" << rows[1].substr(0, 20);
  }
  // Without --resume an existing journal is refused; with it the rows come back.
  EXPECT_THROW(Journal(out, p, false, "test"), ConfigError);
  EXPECT_THROW(Journal(out, p, true, "another build"), ConfigError);
  {
    Journal j(out, p, true, "test");
    EXPECT_EQ(j.finished(), 2u);
    EXPECT_EQ(j.dropped(), 1u);
    EXPECT_EQ(j.row(0), rows[0]);
    EXPECT_FALSE(j.has(1));
    EXPECT_EQ(j.row(1), "");
    EXPECT_EQ(j.row(2), rows[2]);
    j.append(1, rows[1]);
  }
  {
    Journal j(out, p, true, "test");
    EXPECT_EQ(j.finished(), 3u);
    EXPECT_EQ(j.dropped(), 1u);  // the damaged line is still there, the torn tail is gone
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(j.row(i), rows[i]) << i;  // read back in place
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str().back(), '\n');
  // Another spec (another hash) is refused on resume.
  const CampaignPlan q =
      plan(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = "
                    "1.2\nrelative = true\n",
                    3));
  EXPECT_THROW(Journal(out, q, true, "test"), ConfigError);
  fs::remove_all(dir);
}

TEST(CampaignStatistics, QuantilesAreType7) {
  const std::vector<double> x = {1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(quantileType7(x, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantileType7(x, 0.9), 3.7);  // numpy.quantile(..., method="linear")
  EXPECT_DOUBLE_EQ(quantileType7(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantileType7(x, 1.0), 4.0);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(quantileType7({1.0, inf}, 0.5), inf);
  EXPECT_EQ(quantileType7({1.0, 2.0, inf}, 0.5), 2.0);
  EXPECT_TRUE(std::isnan(quantileType7({}, 0.5)));
}

TEST(CampaignStatistics, BootstrapIsSeededAndBracketsTheMedian) {
  std::vector<double> v;
  for (int i = 0; i < 200; ++i) v.push_back(static_cast<double>((i * 37) % 200));
  const auto a = bootstrapInterval(v, 0.5, 1000, 42);
  const auto b = bootstrapInterval(v, 0.5, 1000, 42);
  const auto c = bootstrapInterval(v, 0.5, 1000, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_LT(a.first, 99.5);
  EXPECT_GT(a.second, 99.5);
  // The median of 0..199 has a standard error of about 1.25 sqrt(pi/2)... ~ 7 here: a
  // 95 % interval of width between 10 and 60.
  EXPECT_GT(a.second - a.first, 10.0);
  EXPECT_LT(a.second - a.first, 60.0);
}

TEST(CampaignStatistics, AggregateCountsBestAndFailures) {
  const CampaignPlan p = plan(specText("", 3, "[\"pid\", \"arc\", \"nnarc_state\"]"));
  std::vector<RunRow> rows(p.itemCount());
  const double rms[3][3] = {{1e-5, 2e-5, 1e-7}, {3e-5, 2e-5, 1e-7}, {1e-5, 0.5, 1e-7}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto it = p.item(i);
    RunRow& r = rows[i];
    r.sample = it.sample;
    r.controller = it.controller;
    r.summary.rms_error_rad = rms[it.sample][it.controller];
    r.summary.max_error_rad = 2 * r.summary.rms_error_rad;
    r.status = classifyRun(r.summary);
  }
  const std::vector<AggregateEntry> a = aggregateCampaign(p, rows);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a[0].best, 2.0 / 3.0, 1e-15);  // pid: samples 0 and 2
  EXPECT_NEAR(a[1].best, 1.0 / 3.0, 1e-15);  // arc: sample 1 (unstable in sample 2)
  EXPECT_TRUE(std::isnan(a[2].best));        // the upper bound is never best
  EXPECT_EQ(a[1].unstable, 1);
  EXPECT_NEAR(a[1].failure_rate, 1.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(a[0].rms_median, 1e-5);
  EXPECT_DOUBLE_EQ(a[0].rms_worst, 3e-5);
}

TEST(CampaignFootprint, TheRowEstimateBoundsRealRowsAndHugeCampaignsAreRefused) {
  const CampaignPlan p = plan(
      specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = 1.3\n"
               "relative = true\n",
               4));
  const CampaignFootprint f = campaignFootprint(p);
  for (std::size_t i = 0; i < p.itemCount(); ++i) {
    EXPECT_LE(static_cast<double>(renderRow(p, runItem(p, i)).size() + 1), f.row_bytes) << i;
  }
  // Disk holds every row twice (journal and runs.csv); memory holds no row of
  // runs.csv (streamed from the journal), only its place and the outcome the
  // aggregates need: under 64 bytes an item, however long the rows.
  EXPECT_GE(f.disk_bytes, 2.0 * f.row_bytes * static_cast<double>(p.itemCount()));
  EXPECT_LT(f.memory_bytes, 64.0 * static_cast<double>(p.itemCount()));
  EXPECT_LT(f.memory_bytes, f.row_bytes * static_cast<double>(p.itemCount()));
  EXPECT_NO_THROW(checkCampaignFits(p, {}));
  // 1e9 samples: refused before anything runs (once std::bad_alloc).
  const CampaignPlan huge = plan(
      specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = 1.3\n"
               "relative = true\n",
               1000000000));
  try {
    checkCampaignFits(huge, {});
    ADD_FAILURE() << "1e9 samples fit";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "campaign.samples");
    EXPECT_NE(e.allowed().find("GB of memory"), std::string::npos) << e.what();
  }
}

TEST(CampaignTuning, CostIsP95OverPlantsBeyondTheCampaignsOwn) {
  const CampaignPlan p = plan(
      specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = 1.3\n"
               "relative = true\n",
               5),
      {"campaign.tune_samples=3"});
  const std::vector<std::string> keys = {"pid.kp"};
  const std::vector<double> gains = {80.0};
  const auto [j, summary] = campaignCost(p, 0, keys, gains);
  // By hand: samples 5, 6, 7 (after the campaign's 0..4), the gain applied, J of each.
  std::vector<double> costs;
  std::vector<RunSummary> runs;
  for (long i = 5; i < 8; ++i) {
    Scenario sc = sampleScenario(p, i, 0, 0);
    applyOverride(sc, "pid.kp=80");
    runs.push_back(simulateSummary(sc));
    costs.push_back(tuningCost(runs.back()));
  }
  std::vector<double> sorted = costs;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(j, quantileType7(sorted, 0.95));
  EXPECT_EQ(summary.rms_error_rad, [&] {  // nearest rank ceil(0.95 * 3) = 3: the largest J
    std::size_t k = 0;
    for (std::size_t i = 1; i < 3; ++i) k = costs[i] > costs[k] ? i : k;
    return runs[k].rms_error_rad;
  }());
  // The procedure spends its budget of candidates and never ends worse than its start.
  TuningOptions opt;
  opt.budget = 3;
  const TuningResult r = tuneOnCampaign(p, 0, opt);
  EXPECT_EQ(r.simulations, 3);
  EXPECT_LE(r.best_cost, r.start_cost);
  TuningOptions shown;
  shown.objective = campaignObjective(p);
  EXPECT_NE(renderTunedToml(r, shown, "spec", "t").find("Objective (robust tuning): p95"),
            std::string::npos);
}

TEST(CampaignTuning, NoValidDrawnPlantIsRefusedNotScored) {
  // Every drawn window starts after the run ends: no tuning plant is a valid
  // scenario, and the cost of no plant is an error, not a quantile of nothing.
  const CampaignPlan p =
      plan(specText("[[draw]]\nkey = \"simulation.window_start_s\"\ndist = \"uniform\"\nlow = 0.5\n"
                    "high = 0.6\n",
                    2),
           {"campaign.tune_samples=3"});
  try {
    (void)campaignCost(p, 0, {"pid.kp"}, {80.0});
    ADD_FAILURE() << "a cost over no valid plant";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("none of the drawn plants"), std::string::npos)
        << e.what();
  }
}

TEST(CampaignTuning, CandidatesRunWithThePriorsTheTunedFileRecords) {
  // nnarc has priors (its networks' start values from the declared model).
  const CampaignPlan p = plan(
      specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.9\nhigh = 1.1\n"
               "relative = true\n",
               2, "[\"nnarc\"]"),
      {"campaign.tune_samples=2"});
  TuningOptions opt;
  opt.budget = 1;
  const TuningResult r = tuneOnCampaign(p, 0, opt);
  ASSERT_FALSE(r.priors.empty());
  std::vector<std::string> keys;
  std::vector<double> values;
  for (const auto& [k, v] : r.priors) {
    keys.push_back(k);
    values.push_back(v);
  }
  keys.insert(keys.end(), r.keys.begin(), r.keys.end());
  values.insert(values.end(), r.best.begin(), r.best.end());  // budget 1: the start, rounded
  EXPECT_EQ(r.start_cost, campaignCost(p, 0, keys, values).first);
}

// The token a campaign's runs take stops on this process's flag or on a stop
// noted from another rank (StopToken::orWhen), whichever comes first.
TEST(CampaignStop, ATokenStopsOnEitherFlag) {
  std::atomic<int> here{0}, remote{0};
  const StopToken t = StopToken(&here).orWhen(&remote);
  EXPECT_FALSE(t.requested());
  remote = 15;
  EXPECT_EQ(t.signal(), 15);
  here = 2;
  EXPECT_EQ(t.signal(), 2);  // this process's own signal first
  EXPECT_THROW(t.throwIfRequested(), Interrupted);
  EXPECT_FALSE(StopToken().orWhen(nullptr).requested());
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

using namespace campaign_test;

// The aggregate's quantiles of five runs against type 7 by hand:
// Q(p) = x_(1 + (n - 1) p) interpolated, n = 5.
TEST(CampaignStatistics, AggregateQuantilesByHand) {
  const CampaignPlan p = plan(specText("", 5, "[\"pid\"]"));
  std::vector<RunRow> rows(p.itemCount());
  const double rms[5] = {4e-6, 1e-6, 5e-6, 2e-6, 3e-6};  // unsorted on purpose
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto it = p.item(i);
    rows[i].sample = it.sample;
    rows[i].controller = it.controller;
    rows[i].summary.rms_error_rad = rms[it.sample];
    rows[i].summary.max_error_rad = 2 * rms[it.sample];
    rows[i].status = classifyRun(rows[i].summary);
  }
  const std::vector<AggregateEntry> a = aggregateCampaign(p, rows);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a[0].rms_median, 3e-6, 1e-18);
  EXPECT_NEAR(a[0].rms_p90, 4.6e-6, 1e-18);   // 1 + 4 x 0.90 = 4.6
  EXPECT_NEAR(a[0].rms_p95, 4.8e-6, 1e-18);   // 1 + 4 x 0.95 = 4.8
  EXPECT_NEAR(a[0].rms_p99, 4.96e-6, 1e-18);  // 1 + 4 x 0.99 = 4.96
  EXPECT_EQ(a[0].rms_worst, 5e-6);
}

}  // namespace
}  // namespace hydroarc
