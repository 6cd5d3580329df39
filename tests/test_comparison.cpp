// The controller factory and its keys, the tuner, and the comparison: key
// validation errors, the tuning cost, deterministic tuning, a reduced suite in
// CI (table shape, finite values) and the same bits with 1 or N threads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/starting_gains.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

using namespace hydroarc;
namespace fs = std::filesystem;

namespace {
void expectKeyError(const std::string& toml, const std::string& key) {
  try {
    loadScenarioString(toml);
    ADD_FAILURE() << "no error for: " << toml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

std::string readFile(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A temporary suite of two scenario files derived from configs/paper.toml.
struct TempSuite {
  fs::path dir;
  TempSuite() {
    static int counter = 0;  // unique per process and per suite
    dir = fs::temp_directory_path() /
          ("hydroarc_suite_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
    fs::create_directories(dir / "suite");
    const std::string paper = readFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
    std::ofstream(dir / "suite" / "a_paper.toml") << paper;
    // b_heavy: the defaults (the paper scenario) with twice the mean load.
    std::ofstream(dir / "suite" / "b_heavy.toml")
        << "[scenario]\nname = \"heavy\"\n[disturbance]\noffset_Nm = 60.0\n";
  }
  ~TempSuite() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

CompareOptions shortRuns(const fs::path& suite) {
  CompareOptions o;
  o.suite_dir = suite.string();
  o.tuned_dir = "";
  o.overrides = {"simulation.duration_s=0.4", "simulation.window_start_s=0.2"};
  return o;
}
}  // namespace

TEST(Factory, ControllerTypeKeySelectsTheController) {
  Scenario sc;
  EXPECT_EQ(sc.controller.type, ControllerType::kNnarc);
  for (ControllerType t : kAllControllerTypes) {
    applyOverride(sc, "controller.type=" + std::string(controllerName(t)));
    EXPECT_EQ(sc.controller.type, t);
    EXPECT_NE(toToml(sc).find("type = \"" + std::string(controllerName(t)) + "\""),
              std::string::npos);
  }
  // drc is nnarc with adaptation off: every sample flags frozen adaptation.
  sc.controller.type = ControllerType::kDrc;
  BuiltController drc = makeController(sc);
  const ReferenceSample r{};
  EXPECT_TRUE(drc.controller->step(Measurement{}, r).status & kStatusAdaptationFrozen);
  sc.controller.type = ControllerType::kNnarc;
  BuiltController nnarc = makeController(sc);
  EXPECT_FALSE(nnarc.controller->step(Measurement{}, r).status & kStatusAdaptationFrozen);
}

TEST(Factory, EveryControllerFollowsTheControlPeriodAndSharedNominals) {
  Scenario sc;
  applyOverride(sc, "simulation.control_period_s=2e-4");
  applyOverride(sc, "controller.valve_gain=6e-8");
  // One home: every controller the factory builds holds that nominal model.
  for (ControllerType t : kAllControllerTypes) {
    sc.controller.type = t;
    const BuiltController b = makeController(sc);
    EXPECT_DOUBLE_EQ(b.controller->nominal().period_s, 2e-4);
    EXPECT_DOUBLE_EQ(b.controller->nominal().valve_gain, 6e-8);
    EXPECT_DOUBLE_EQ(b.controller->nominal().observer.epsilon_s,
                     sc.controller.nominal.observer.epsilon_s);
  }
}

TEST(Factory, BadControllerKeysAreRejectedWithTheirNames) {
  expectKeyError("[controller]\ntype = \"lqr\"\n", "controller.type");
  expectKeyError("[controller]\ntype = 3\n", "controller.type");
  expectKeyError("[pid]\nkp = -1.0\n", "pid.kp");
  expectKeyError("[pid]\nderivative_filter_s = 2.0\n", "pid.derivative_filter_s");
  expectKeyError("[pid]\nfeedforward = 1\n", "pid.feedforward");
  expectKeyError("[pid]\nkq = 1.0\n", "pid.kq");
  expectKeyError("[arc.b2]\ninitial = 3000.0\n", "arc.b2.initial");  // < controller.b2_min
  expectKeyError("[arc.b2]\nmin = 5000.0\n", "arc.b2.min");  // no such key: controller.b2_min
  expectKeyError("[arc.damping]\nmax = -1.0\n", "arc.damping.max");
  expectKeyError("[arc.leakage]\ninitial = 1e9\n", "arc.leakage.initial");
  expectKeyError("[arc]\nlambda = 0.0\n", "arc.lambda");
  expectKeyError("[controller]\ndisplacement_m3_per_rad = 0.0\n",
                 "controller.displacement_m3_per_rad");
}

TEST(Tuning, CostIsTheStatedFormula) {
  RunSummary s;
  s.rms_error_rad = 1e-4;
  s.max_error_rad = 2e-4;
  EXPECT_DOUBLE_EQ(tuningCost(s), 1e-4);
  s.saturated_fraction = 0.1;  // x (1 + 10 * 0.1)
  EXPECT_DOUBLE_EQ(tuningCost(s), 2e-4);
  s.u_total_variation_V_per_s = 60.0;  // x (1 + 60/20 - 1)
  EXPECT_DOUBLE_EQ(tuningCost(s), 6e-4);
  s.u_total_variation_V_per_s = 10.0;  // below the allowance: no penalty
  EXPECT_DOUBLE_EQ(tuningCost(s), 2e-4);
  s.max_error_rad = 0.1;  // unstable
  EXPECT_DOUBLE_EQ(tuningCost(s), kFailedCostRad);
  s.max_error_rad = 1e-3;
  s.non_finite_values = 1;
  EXPECT_DOUBLE_EQ(tuningCost(s), kFailedCostRad);
}

TEST(Tuning, SpendsTheBudgetDeterministicallyAndNeverEndsWorse) {
  Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  sc.simulation.duration_s = 0.3;
  sc.simulation.window_start_s = 0.15;
  TuningOptions opt;
  opt.budget = 12;
  const TuningResult a = tuneController(sc, ControllerType::kPid, opt);
  const TuningResult b = tuneController(sc, ControllerType::kPid, opt);
  EXPECT_EQ(a.simulations, 12);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.best_cost, b.best_cost);
  EXPECT_LE(a.best_cost, a.start_cost);
  EXPECT_EQ(a.keys, tunedKeys(ControllerType::kPid));

  // The fragment sets exactly the evaluated gains, and names its controller.
  const std::string toml = renderTunedToml(a, opt, "test", "p");
  EXPECT_NE(toml.find("budget 12"), std::string::npos);
  EXPECT_NE(toml.find("for the profile 'p'"), std::string::npos);
  EXPECT_NE(toml.find("# Start: plant-derived (w_h = 5804 rad/s"), std::string::npos) << toml;
  // The start is the plant's, not the compiled-in defaults.
  const auto start = plantStartingGains(sc.controller.nominal, ControllerType::kPid);
  for (std::size_t i = 0; i < start.size(); ++i) EXPECT_EQ(a.start[i], start[i].second);
  Scenario back;
  applyScenarioString(back, toml, "tuned");
  EXPECT_EQ(back.controller.type, ControllerType::kPid);
  EXPECT_EQ(back.controller.pid.kp, a.best[0]);
  EXPECT_EQ(back.controller.pid.ki, a.best[1]);
  EXPECT_EQ(back.controller.pid.kd, a.best[2]);
  EXPECT_EQ(back.controller.pid.derivative_filter_s, a.best[3]);
  const RunSummary again = evaluateGains(sc, ControllerType::kPid, a.keys, a.best);
  EXPECT_EQ(tuningCost(again), a.best_cost);
}

TEST(Parallel, EveryIndexRunsOnceAndErrorsComeBackInOrder) {
  std::vector<int> hits(100, 0);
  parallelFor(hits.size(), 3, [&](std::size_t i) { hits[i] += 1; });
  for (int h : hits) EXPECT_EQ(h, 1);
  try {
    parallelFor(10, 2, [](std::size_t i) {
      if (i == 3 || i == 7) throw std::runtime_error("item " + std::to_string(i));
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 3");
  }
}

TEST(Parallel, ThreadsAreCappedAtTheMachineAndTheWorkAndSaySo) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  EXPECT_EQ(resolveThreads(0, 1000000), cores);
  EXPECT_EQ(resolveThreads(100000, 1000000), cores);  // once: abort, exit 134
  EXPECT_EQ(resolveThreads(100000, 1), 1u);
  EXPECT_EQ(resolveThreads(3, 0), 1u);
  EXPECT_EQ(resolveThreads(1, 1000), 1u);
  EXPECT_NE(describeThreads(100000, 1000000).find("capped at the machine's"), std::string::npos);
  EXPECT_EQ(describeThreads(100000, 0).find("0 runs"), std::string::npos);
  EXPECT_NE(describeThreads(100000, 1).find("capped at the 1 run to do"), std::string::npos);
  EXPECT_EQ(describeThreads(1, 5), "1 thread");
  // Every index still runs once with a request far beyond the machine.
  std::vector<int> hits(50, 0);
  parallelFor(hits.size(), 100000, [&](std::size_t i) { hits[i] += 1; });
  for (int h : hits) EXPECT_EQ(h, 1);
  // runOnThreads: the caller is one of the threads; every worker returns.
  std::atomic<int> ran{0};
  EXPECT_EQ(runOnThreads(3, [&ran] { ++ran; }), 3u);
  EXPECT_EQ(ran.load(), 3);
  EXPECT_EQ(parallelFor(1, 2, [](std::size_t) {}), 1u);  // capped at the work, and said
  // Threads the system refused are said, with how many ran (the report line).
  EXPECT_EQ(describeThreads(2, 10, 2), describeThreads(2, 10));
  if (resolveThreads(2, 10) == 2) {  // a machine of 2 cores or more
    EXPECT_EQ(describeThreads(2, 10, 1),
              "1 thread (the system refused 1 of the 2 threads asked for)");
  }
}

TEST(Comparison, ReducedSuiteHasTheTableShapeAndFiniteValues) {
  TempSuite t;
  CompareOptions o = shortRuns(t.dir / "suite");
  const Comparison c = runComparison(o);
  ASSERT_EQ(c.scenarios.size(), 2u);
  EXPECT_EQ(c.scenarios[0], "a_paper");
  EXPECT_EQ(c.scenario_titles[1], "heavy");
  ASSERT_EQ(c.entries.size(), 2u * kAllControllerTypes.size());
  for (std::size_t s = 0; s < 2; ++s) {
    int best = 0;
    for (std::size_t k = 0; k < c.controllers.size(); ++k) {
      const CompareEntry& e = c.at(s, k);
      EXPECT_EQ(e.type, kAllControllerTypes[k]);
      EXPECT_TRUE(std::isfinite(e.summary.rms_error_rad)) << controllerName(e.type);
      EXPECT_TRUE(std::isfinite(e.summary.max_abs_u_V));
      EXPECT_TRUE(std::isfinite(e.rms_ratio));
      EXPECT_EQ(e.summary.non_finite_values, 0);
      EXPECT_EQ(e.summary.samples, 4000);
      EXPECT_FALSE(e.tuned);
      if (isUpperBound(e.type)) {
        EXPECT_FALSE(e.best);  // never "best"
      }
      if (e.best) {
        ++best;
        EXPECT_DOUBLE_EQ(e.rms_ratio, 1.0);
      } else if (!isUpperBound(e.type)) {
        EXPECT_GE(e.rms_ratio, 1.0);
      }
    }
    EXPECT_EQ(best, 1);
  }
  const std::string csv = renderComparisonCsv(c);
  // The run's identity, the schema's comparison fields in its order, then the
  // comparison's own columns; the schema's first fields spelled out.
  std::string header = "controller,scenario,upper_bound,gains,profile";
  for (const SummaryField& f : kSummaryFields) {
    if (f.in(kInComparison)) header += std::string(",") + std::string(f.name);
  }
  header +=
      ",rms_error_counts,unstable,chattering,rms_ratio_to_best,max_ratio_to_best,best,status\n";
  EXPECT_EQ(csv.substr(0, header.size()), header);
  EXPECT_EQ(csv.rfind("controller,scenario,upper_bound,gains,profile,rms_error_rad,max_error_rad,"
                      "max_abs_u_V,u_total_variation_V_per_s,saturated_fraction,non_finite_values,",
                      0),
            0u);
  // A header and one row per scenario (2) and controller.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'),
            static_cast<long>(1 + 2 * kAllControllerTypes.size()));
  const std::string md = renderComparisonMarkdown(c);
  EXPECT_NE(md.find("nnarc_state (upper bound)"), std::string::npos);
  EXPECT_NE(md.find("**best**"), std::string::npos);
}

TEST(Comparison, SameBitsWithOneOrManyThreads) {
  TempSuite t;
  CompareOptions o = shortRuns(t.dir / "suite");
  o.threads = 1;
  const Comparison one = runComparison(o);
  o.threads = 3;
  const Comparison many = runComparison(o);
  EXPECT_EQ(renderComparisonCsv(one), renderComparisonCsv(many));
  EXPECT_EQ(renderComparisonMarkdown(one), renderComparisonMarkdown(many));
}

TEST(Comparison, TunedFragmentsAreAppliedAndMustNameTheirController) {
  TempSuite t;
  CompareOptions o = shortRuns(t.dir / "suite");
  o.controllers = {ControllerType::kPid};
  // One profile for the suite's (the paper's) control period and nominal model.
  const fs::path profile = t.dir / "tuned" / "paper";
  fs::create_directories(profile);
  std::ofstream(profile / kProfileFile) << renderProfileToml(Scenario{}, "test", "paper");
  o.tuned_dir = (t.dir / "tuned").string();
  std::ofstream(profile / "pid.toml") << "[controller]\ntype = \"pid\"\n[pid]\nkp = 0.0\n";
  const Comparison tuned = runComparison(o);
  EXPECT_TRUE(tuned.entries[0].tuned);
  EXPECT_EQ(tuned.entries[0].profile, "paper");
  o.tuned_dir = "";
  const Comparison plain = runComparison(o);
  EXPECT_NE(tuned.entries[0].summary.rms_error_rad, plain.entries[0].summary.rms_error_rad);
  EXPECT_EQ(plain.entries[0].profile, "");

  o.tuned_dir = (t.dir / "tuned").string();
  std::ofstream(profile / "pid.toml") << "[controller]\ntype = \"arc\"\n";
  try {
    runComparison(o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "controller.type");
  }
  // A profile with no gains for any compared controller is refused.
  fs::remove(profile / "pid.toml");
  try {
    runComparison(o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "--tuned");
  }
}

TEST(Comparison, EmptySuiteIsAnError) {
  EXPECT_THROW(suiteFiles("/nonexistent/suite"), ConfigError);
}
