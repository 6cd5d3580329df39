// The tuner's plant-derived start (eval/starting_gains) and the tuned profiles
// (eval/profiles): the rules give finite positive gains within every key's
// range for a range of declared arms; with those gains, before any tuning,
// every controller is stable and smooth on the three tuning scenarios (the one
// exception, nnarc_state on the 10 kHz stiff arm, is asserted as such); and a
// scenario picks its profile by control period and declared nominal model,
// with no match and two matches refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/eval/starting_gains.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

using namespace hydroarc;
namespace fs = std::filesystem;

namespace {

// The start and the priors on a scenario, as the tuner applies them.
Scenario withPlantStart(Scenario sc, ControllerType t) {
  sc.controller.type = t;
  for (const auto& [k, v] : plantPriors(sc.controller.nominal, t)) {
    applyOverride(sc, k + "=" + formatDouble(v));
  }
  for (const auto& [k, v] : plantStartingGains(sc.controller.nominal, t)) {
    applyOverride(sc, k + "=" + formatDouble(v));
  }
  validate(sc);
  return sc;
}

struct TempDir {
  fs::path dir;
  TempDir() {
    static int counter = 0;
    dir = fs::temp_directory_path() /
          ("hydroarc_profiles_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// A profile folder root/name tuned on `tuning`, with a pid.toml.
void writeProfile(const fs::path& root, const std::string& name, const Scenario& tuning) {
  fs::create_directories(root / name);
  std::ofstream(root / name / kProfileFile) << renderProfileToml(tuning, "test", name);
  std::ofstream(root / name / "pid.toml") << "[controller]\ntype = \"pid\"\n";
}

Scenario at(double period_s) {
  Scenario sc;
  sc.controller.nominal.period_s = period_s;
  return sc;
}

}  // namespace

TEST(StartingGains, FinitePositiveAndInRangeForARangeOfDeclaredArms) {
  // From ~50x softer to ~5x stiffer arms than the paper's, slow and fast loops.
  int cases = 0;
  for (double b2 : {100.0, 180.0, 8527.0, 30000.0}) {
    for (double b3 : {2.5e6, 5.6e6, 7.883e7, 3e8}) {
      for (double d : {1e-5, 5.01202e-5, 2e-4}) {
        for (double period : {1e-5, 1e-4, 1e-3, 5e-3}) {
          Scenario sc;
          NominalModel& n = sc.controller.nominal;
          n.b2_nominal = b2;
          n.b2_min = 0.5 * b2;
          n.b3_nominal = b3;
          n.b3_min = 0.5 * b3;
          n.displacement_m3_per_rad = d;
          n.period_s = period;
          const PlantScales s = plantScales(n);
          // Arms with a hydraulic mode from 16 Hz to ~5 kHz and a cross-term gain
          // G <= 5 (the paper arm's is 2.2, the soft arm's 0.64; a slower arm
          // with a larger G needs eps = 2 sqrt(G - 1) / w_c > 1 s, which the
          // tuner refuses: below).
          if (s.w_h < 100.0 || s.w_h > 3e4 || s.cross_gain > 5.0) continue;
          EXPECT_NEAR(s.w_h, std::sqrt(b2 * b3 * d), 1e-9 * s.w_h);
          EXPECT_LE(s.w_c, s.w_h / kHydraulicMargin * (1 + 1e-12));
          EXPECT_LE(s.w_c, s.w_s / kSamplingMargin * (1 + 1e-12));
          // arc's own start values must lie within the declared bounds for the
          // scenario to be valid at all (whichever controller runs).
          sc.controller.arc.b2 = {.initial = b2, .max = 3.0 * b2, .gamma = 30.0};
          sc.controller.arc.b3 = {.initial = b3, .max = 3.0 * b3, .gamma = 30.0};
          for (ControllerType t : kAllControllerTypes) {
            const auto g = plantStartingGains(n, t);
            const auto keys = tunedKeys(t);
            ASSERT_EQ(g.size(), keys.size()) << controllerName(t);
            for (std::size_t i = 0; i < g.size(); ++i) {
              EXPECT_EQ(g[i].first, keys[i]);
              EXPECT_TRUE(std::isfinite(g[i].second) && g[i].second > 0.0)
                  << g[i].first << " = " << g[i].second << " for b2 " << b2 << ", b3 " << b3;
            }
            // Every value within its key's range, the priors within their relations.
            EXPECT_NO_THROW(withPlantStart(sc, t))
                << controllerName(t) << " b2 " << b2 << " b3 " << b3 << " d " << d << " T "
                << period << " w_h " << s.w_h << " G " << s.cross_gain;
          }
          ++cases;
        }
      }
    }
  }
  EXPECT_GE(cases, 60);
}

TEST(StartingGains, TheTunerRefusesAStartOutsideAKeysRange) {
  // A declared hydraulic mode of 0.25 Hz: the observer's eps would exceed 1 s.
  Scenario sc;
  sc.controller.nominal.b2_nominal = 100.0;
  sc.controller.nominal.b2_min = 50.0;
  sc.controller.nominal.b3_nominal = 2.5e6;
  sc.controller.nominal.b3_min = 1e6;
  sc.controller.nominal.displacement_m3_per_rad = 1e-5;
  TuningOptions opt;
  opt.budget = 2;
  try {
    tuneController(sc, ControllerType::kDrc, opt);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "observer.epsilon_s");
    EXPECT_NE(std::string(e.what()).find("from the declared nominal model"), std::string::npos);
  }
}

TEST(StartingGains, FollowTheDeclaredPlantAndRate) {
  NominalModel paper;  // the paper arm: w_h = 5804 rad/s
  paper.period_s = 1e-4;
  const PlantScales fast = plantScales(paper);
  EXPECT_NEAR(fast.w_h, 5804.0, 1.0);
  EXPECT_NEAR(fast.w_c, fast.w_h / kHydraulicMargin, 1e-9);  // the plant limits at 10 kHz
  NominalModel slow = paper;
  slow.period_s = 1e-3;
  EXPECT_NEAR(plantScales(slow).w_c, 2.0 * std::numbers::pi / 1e-3 / kSamplingMargin,
              1e-9);  // the rate
  NominalModel soft = slow;
  soft.b2_nominal = 180.0;
  soft.b2_min = 100.0;
  soft.b3_nominal = 5.6e6;
  soft.b3_min = 2.5e6;
  EXPECT_NEAR(plantScales(soft).w_c, plantScales(soft).w_h / kHydraulicMargin, 1e-9);
  // A softer arm gets a slower loop, a slower observer and a lower PID gain.
  const auto value = [](const NominalModel& n, ControllerType t, const std::string& key) {
    for (const auto& [k, v] : plantStartingGains(n, t)) {
      if (k == key) return v;
    }
    ADD_FAILURE() << key;
    return 0.0;
  };
  EXPECT_LT(value(soft, ControllerType::kNnarc, "nnarc.lambda"),
            value(slow, ControllerType::kNnarc, "nnarc.lambda"));
  EXPECT_GT(value(soft, ControllerType::kArc, "observer.epsilon_s"),
            value(slow, ControllerType::kArc, "observer.epsilon_s"));
  EXPECT_LT(value(soft, ControllerType::kPid, "pid.kp"),
            value(slow, ControllerType::kPid, "pid.kp"));
  // The stiff arm's cross term G = b2 / (b3 A K_theta) = 2.16 > 1 slows the
  // observer below 1/(5 w_c) and 3 T; the soft arm's (0.64) does not.
  EXPECT_NEAR(plantScales(slow).cross_gain, 2.16, 0.01);
  EXPECT_GT(value(slow, ControllerType::kDrc, "observer.epsilon_s"),
            std::max(1.0 / (5.0 * plantScales(slow).w_c), 3.0 * slow.period_s));
  EXPECT_DOUBLE_EQ(value(soft, ControllerType::kDrc, "observer.epsilon_s"),
                   std::max(1.0 / (5.0 * plantScales(soft).w_c), 3.0 * soft.period_s));
  // Priors: the estimates start at the declared values, not the paper's.
  const auto priors = plantPriors(soft, ControllerType::kArc);
  ASSERT_FALSE(priors.empty());
  bool b2_initial = false;
  for (const auto& [k, v] : priors) {
    if (k == "arc.b2.initial") {
      EXPECT_EQ(v, 180.0);
      b2_initial = true;
    }
  }
  EXPECT_TRUE(b2_initial);
  EXPECT_TRUE(plantPriors(soft, ControllerType::kPid).empty());
}

// The closed-loop test of the rules: 3 s of each tuning scenario (metrics over
// [1, 3] s) with the plant-derived start, before any tuning.
TEST(StartingGains, EveryControllerStableAndSmoothOnTheTuningScenariosBeforeTuning) {
  for (const char* profile : {"1khz", "10khz", "soft_1khz"}) {
    const Scenario tuning =
        loadScenarioFile(std::string(HYDROARC_SOURCE_DIR "/configs/tuning/") + profile + ".toml");
    for (ControllerType t : kAllControllerTypes) {
      Scenario sc = withPlantStart(tuning, t);
      sc.simulation.duration_s = 3.0;
      sc.simulation.window_start_s = 1.0;
      const RunSummary s = summarize(simulateScenario(sc), sc.simulation.window_start_s);
      const std::string what = std::string(profile) + " " + std::string(controllerName(t)) +
                               ": rms " + std::to_string(s.rms_error_rad) + " rad, TV " +
                               std::to_string(s.u_total_variation_V_per_s) + " V/s";
      if (t == ControllerType::kNnarcState && std::string(profile) == "10khz") {
        // The known exception (docs/tuning.md): fed the unfiltered true rate,
        // its cross term's velocity feedback b2_hat / (b3_hat A K_theta) >= 1
        // on the stiff arm, which the 0.4 ms valve and the one-sample delay
        // turn into a limit cycle whatever the gains.
        EXPECT_TRUE(isChattering(s)) << what << " (if this passes, update docs/tuning.md)";
        continue;
      }
      EXPECT_FALSE(isUnstable(s)) << what;
      EXPECT_FALSE(isChattering(s)) << what;
      EXPECT_EQ(s.saturated_fraction, 0.0) << what;
    }
  }
}

TEST(Profiles, KeysAreTheControlPeriodAndEveryDeclaredNominalValue) {
  const auto keys = profileKeys(NominalModel{});
  ASSERT_GE(keys.size(), 11u);
  EXPECT_EQ(keys[0].first, "simulation.control_period_s");
  bool b2_nominal = false, displacement = false;
  for (const auto& [k, v] : keys) {
    EXPECT_EQ(k.rfind("observer.", 0), std::string::npos) << k;  // tuned, not declared
    EXPECT_EQ(k.find("guard"), std::string::npos) << k;
    b2_nominal = b2_nominal || k == "controller.b2_nominal";
    displacement = displacement || k == "controller.displacement_m3_per_rad";
  }
  EXPECT_TRUE(b2_nominal);
  EXPECT_TRUE(displacement);
  // profile.toml round-trips exactly.
  Scenario tuning = at(1e-3);
  tuning.controller.nominal.b2_nominal = 180.0 + 1.0 / 3.0;
  Scenario back;
  applyScenarioString(back, renderProfileToml(tuning, "t.toml", "p"), "profile.toml");
  EXPECT_EQ(profileKeys(back.controller.nominal), profileKeys(tuning.controller.nominal));
}

TEST(Profiles, PickedByControlRate) {
  TempDir d;
  writeProfile(d.dir, "fast", at(1e-4));
  writeProfile(d.dir, "slow", at(1e-3));
  EXPECT_EQ(tunedProfileFor(at(1e-4), d.dir.string()), "fast");
  EXPECT_EQ(tunedProfileFor(at(1e-3), d.dir.string()), "slow");
}

TEST(Profiles, PickedByDeclaredNominalModel) {
  TempDir d;
  Scenario stiff = at(1e-3);
  Scenario soft = at(1e-3);
  soft.controller.nominal.b2_nominal = 180.0;
  soft.controller.nominal.b2_min = 100.0;
  writeProfile(d.dir, "stiff", stiff);
  writeProfile(d.dir, "soft", soft);
  EXPECT_EQ(tunedProfileFor(stiff, d.dir.string()), "stiff");
  EXPECT_EQ(tunedProfileFor(soft, d.dir.string()), "soft");
  // The observer is tuned, not declared: it does not count.
  soft.controller.nominal.observer.epsilon_s = 0.02;
  EXPECT_EQ(tunedProfileFor(soft, d.dir.string()), "soft");
  // Every declared value counts, compared exactly.
  Scenario other = stiff;
  other.controller.nominal.valve_gain *= 1.0 + 1e-15;
  EXPECT_THROW(tunedProfileFor(other, d.dir.string()), ConfigError);
}

TEST(Profiles, NoMatchIsRefusedNamingTheScenarioItsPeriodAndTheProfiles) {
  TempDir d;
  writeProfile(d.dir, "fast", at(1e-4));
  Scenario soft = at(1e-3);
  soft.controller.nominal.b2_nominal = 9000.0;
  writeProfile(d.dir, "slow", soft);
  try {
    tunedProfileFor(at(1e-3), d.dir.string(), "suite/s9.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("suite/s9.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("0.001"), std::string::npos) << m;
    EXPECT_NE(m.find("fast (control period 1e-04 s)"), std::string::npos) << m;
    EXPECT_NE(m.find("slow (control period 0.001 s, controller.b2_nominal = 9000"),
              std::string::npos)
        << m;
  }
  // A root without profiles (e.g. the old flat layout) is refused too.
  TempDir flat;
  std::ofstream(flat.dir / "pid.toml") << "[controller]\ntype = \"pid\"\n";
  try {
    tunedProfiles(flat.dir.string());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "--tuned");
  }
}

TEST(Profiles, AmbiguityIsRefused) {
  TempDir d;
  writeProfile(d.dir, "a", at(1e-3));
  writeProfile(d.dir, "b", at(1e-3));
  try {
    tunedProfileFor(at(1e-3), d.dir.string(), "x.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("x.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("2 match (a, b)"), std::string::npos) << m;
  }
}

TEST(Profiles, ANamedProfileIsPickedAmongTwoThatMatch) {
  TempDir d;
  writeProfile(d.dir, "a", at(1e-3));
  writeProfile(d.dir, "b", at(1e-3));
  Scenario sc = at(1e-3);
  sc.profile = "b";
  EXPECT_EQ(tunedProfileFor(sc, d.dir.string(), "x.toml"), "b");
  sc.profile = "a";
  EXPECT_EQ(tunedProfileFor(sc, d.dir.string(), "x.toml"), "a");
}

TEST(Profiles, ANamedProfileOfAnotherLoopOrAbsentIsRefused) {
  TempDir d;
  writeProfile(d.dir, "fast", at(1e-4));
  writeProfile(d.dir, "slow", at(1e-3));
  // The message of the refusal of scenario.profile = name.
  const auto refusal = [&d](const std::string& name) {
    Scenario sc = at(1e-3);
    sc.profile = name;
    try {
      tunedProfileFor(sc, d.dir.string(), "x.toml");
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "x.toml: scenario.profile") << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << "no error for " << name;
    return std::string();
  };
  // Exists, but tuned at 10 kHz.
  const std::string other = refusal("fast");
  EXPECT_NE(other.find("simulation.control_period_s = 1e-04, the scenario's 0.001"),
            std::string::npos)
      << other;
  const std::string absent = refusal("medium");
  EXPECT_NE(absent.find("fast, slow"), std::string::npos) << absent;
}

TEST(Profiles, CompareRecordsEachRowsProfile) {
  TempDir d;
  fs::create_directories(d.dir / "suite");
  std::ofstream(d.dir / "suite" / "a_fast.toml") << "[simulation]\ncontrol_period_s = 1e-4\n";
  std::ofstream(d.dir / "suite" / "b_slow.toml") << "[simulation]\ncontrol_period_s = 1e-3\n";
  writeProfile(d.dir / "tuned", "fast", at(1e-4));
  writeProfile(d.dir / "tuned", "slow", at(1e-3));
  // The slow profile's PID differs, so its rows must differ from the defaults'.
  std::ofstream(d.dir / "tuned" / "slow" / "pid.toml")
      << "[controller]\ntype = \"pid\"\n[pid]\nkp = 20.0\n";
  CompareOptions o;
  o.suite_dir = (d.dir / "suite").string();  // tuned beside it
  o.controllers = {ControllerType::kPid, ControllerType::kArc};
  o.overrides = {"simulation.duration_s=0.2", "simulation.window_start_s=0.1"};
  const Comparison c = runComparison(o);
  ASSERT_EQ(c.entries.size(), 4u);
  EXPECT_EQ(c.at(0, 0).profile, "fast");
  EXPECT_TRUE(c.at(0, 0).tuned);
  EXPECT_EQ(c.at(1, 0).profile, "slow");
  EXPECT_FALSE(c.at(1, 1).tuned);  // no arc.toml in the profile: the defaults
  EXPECT_EQ(c.at(1, 1).profile, "slow");
  const std::string csv = renderComparisonCsv(c);
  EXPECT_NE(csv.find("\npid,a_fast,0,tuned,fast,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\npid,b_slow,0,tuned,slow,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\narc,b_slow,0,default,slow,"), std::string::npos) << csv;
  EXPECT_NE(renderComparisonMarkdown(c).find("tuned (slow)"), std::string::npos);
  // No encoder declared: no count of it.
  EXPECT_TRUE(std::isnan(c.at(0, 0).rms_counts));
  EXPECT_NE(csv.find(",,0,0,"), std::string::npos) << csv;  // rms_error_counts empty, unstable, ...
  // A 10-bit encoder: the RMS in counts is the RMS over 2 pi / 1024.
  CompareOptions coarse = o;
  coarse.overrides.push_back("sensors.encoder_bits=10");
  const Comparison e = runComparison(coarse);
  EXPECT_DOUBLE_EQ(e.at(1, 0).rms_counts,
                   e.at(1, 0).summary.rms_error_rad * 1024.0 / (2.0 * std::numbers::pi));
  EXPECT_GT(e.at(1, 0).rms_counts, 0.0);
  CompareOptions plain = o;
  plain.tuned_dir = "";
  EXPECT_NE(runComparison(plain).at(1, 0).summary.rms_error_rad, c.at(1, 0).summary.rms_error_rad);
  // An override that changes the declared model picks by the model as run.
  CompareOptions moved = o;
  moved.overrides.push_back("simulation.control_period_s=5e-4");
  EXPECT_THROW(runComparison(moved), ConfigError);
}
