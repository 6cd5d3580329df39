// Renamed keys are refused naming their new home, never ignored (issue 18):
// NNARC's gains moved from controller.* to nnarc.* (and the earlier
// nnarc_dc.adapt, arc.adapt -> controller.adapt). Every path that meets an
// unknown key says so: a scenario file (tables, sub-tables, dotted keys), --set,
// the key lookups, a campaign's draws, its --set and its campaign.set.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace {

const std::string kSrc = HYDROARC_SOURCE_DIR;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The ConfigError of f (fails the test if none).
template <class F>
ConfigError errorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "", "");
}

void expectRenamed(const ConfigError& e, const std::string& key, const std::string& now) {
  EXPECT_EQ(e.key(), key);
  EXPECT_TRUE(has(e.what(), "no such key: renamed to " + now + " (")) << e.what();
}

TEST(RenamedKeys, EveryNnarcGainIsRefusedUnderItsOldName) {
  std::size_t moved = 0;
  for (const KeyInfo& k : schema()) {
    if (k.key.rfind("nnarc.", 0) != 0) continue;
    ++moved;
    const std::string old = "controller." + k.key.substr(6);
    Scenario sc;
    expectRenamed(errorOf([&] { applyOverride(sc, old + "=" + k.default_value); }), old, k.key);
    expectRenamed(errorOf([&] { (void)keyDomain(old); }), old, k.key);
    expectRenamed(errorOf([&] { (void)keyValue(sc, old); }), old, k.key);
    expectRenamed(errorOf([&] { (void)typedKeyValue(sc, old); }), old, k.key);
    expectRenamed(errorOf([&] { (void)controllersReadingKey(old); }), old, k.key);
    EXPECT_EQ(renamedKey(old).rfind("renamed to " + k.key + " (", 0), 0u) << old;
  }
  // 7 gains, 7 bounds, 4 networks (2 inputs: 12 keys; 1 input: 9).
  EXPECT_EQ(moved, 7u + 7u + 12u + 9u + 12u + 9u);
}

TEST(RenamedKeys, ScenarioFilesInEveryFormAreRefused) {
  const auto load = [](const std::string& toml) {
    return [toml] { (void)loadScenarioString(toml, "old.toml"); };
  };
  expectRenamed(errorOf(load("[controller]\nlambda = 1.0\n")), "controller.lambda", "nnarc.lambda");
  expectRenamed(errorOf(load("[controller]\ntype = \"drc\"\nk2s1 = 2.0\n")), "controller.k2s1",
                "nnarc.k2s1");
  expectRenamed(errorOf(load("[controller.f2]\ngamma = 1.0\n")), "controller.f2.gamma",
                "nnarc.f2.gamma");
  expectRenamed(errorOf(load("[controller.bounds]\neps2 = 1.0\n")), "controller.bounds.eps2",
                "nnarc.bounds.eps2");
  expectRenamed(errorOf(load("controller.b3.initial_output = 1e8\n")),
                "controller.b3.initial_output", "nnarc.b3.initial_output");
  expectRenamed(errorOf(load("[controller]\nf3 = { gamma = 2.0 }\n")), "controller.f3.gamma",
                "nnarc.f3.gamma");
  // A tuned file of the earlier layout ([controller] with the gains).
  expectRenamed(errorOf(load("[controller]\ntype = \"nnarc\"\nrobust_gain = \"nonlinear\"\n")),
                "controller.robust_gain", "nnarc.robust_gain");
  // The new names load; what stays under controller.* still does.
  const Scenario sc = loadScenarioString(
      "[controller]\ntype = \"drc\"\nb2_min = 3000.0\nguard.recover_samples = 7\n[nnarc]\nlambda = "
      "150.0\n[nnarc.f2]\ngamma = 5.0\n");
  EXPECT_EQ(sc.controller.nnarc.lambda, 150.0);
  EXPECT_EQ(sc.controller.nnarc.f2.gamma, 5.0);
  EXPECT_EQ(sc.controller.nominal.b2_min, 3000.0);
  EXPECT_EQ(sc.controller.nominal.guard.recover_samples, 7);
}

TEST(RenamedKeys, OtherUnknownKeysKeepTheirMessage) {
  const ConfigError e = errorOf([] { (void)loadScenarioString("[controller]\nlamda = 1.0\n"); });
  EXPECT_TRUE(has(e.what(), "no such key (run 'hydroarc keys' for the list)")) << e.what();
  EXPECT_EQ(renamedKey("controller.b2_min"), "");  // a key, not renamed
  EXPECT_EQ(renamedKey("controller.f2"), "");      // not a key: a prefix of keys
  EXPECT_EQ(renamedKey("controller.f2", true).rfind("renamed to nnarc.f2 (", 0), 0u);
  EXPECT_EQ(renamedKey("controller.bounds.", true).rfind("renamed to nnarc.bounds. (", 0), 0u);
  EXPECT_EQ(renamedKey("controller.pressure", true), "");  // controller.pressure_scale_Pa stays
  EXPECT_EQ(renamedKey("nnarc_dc.adapt").rfind("renamed to controller.adapt (", 0), 0u);
}

TEST(RenamedKeys, CampaignDrawsAndSetsAreRefused) {
  const std::string head = "[campaign]\nname = \"t\"\nbase = \"" + kSrc +
                           "/configs/paper.toml\"\ntuned = \"\"\ncontrollers = [\"nnarc\"]\n"
                           "samples = 2\nseed = 7\n";
  const std::string draw = "dist = \"uniform\"\nlow = 100.0\nhigh = 300.0\n";
  const auto parse = [&](const std::string& text, std::vector<std::string> sets = {}) {
    return [text, sets, &head] { (void)parseCampaignSpec(head + text, "c.toml", kSrc, sets); };
  };
  expectRenamed(errorOf(parse("[[draw]]\nkey = \"controller.lambda\"\n" + draw)), "draw.0.key",
                "nnarc.lambda");
  expectRenamed(
      errorOf(parse("[[draw]]\nkeys = [\"controller.k2s1\", \"controller.k3s1\"]\n" + draw)),
      "draw.0.keys", "nnarc.k2s1");
  expectRenamed(errorOf(parse("[[draw]]\nkey = \"arc.adapt\"\ndist = \"choice\"\nvalues = "
                              "[true, false]\n")),
                "draw.0.key", "controller.adapt");
  expectRenamed(errorOf(parse("", {"controller.f2.gamma=3"})), "controller.f2.gamma",
                "nnarc.f2.gamma");
  const ConfigError set = errorOf(parse("set = [\"controller.lambda=3\"]\n"));
  EXPECT_EQ(set.key(), "campaign.set");
  EXPECT_TRUE(has(set.what(), "no such key: renamed to nnarc.lambda (")) << set.what();
  // An unknown key that was never renamed: the message it had.
  const ConfigError other = errorOf(parse("[[draw]]\nkey = \"nnarc.lamda\"\n" + draw));
  EXPECT_TRUE(has(other.what(), "allowed a scenario key")) << other.what();
  // The new name is a drawable key.
  EXPECT_NO_THROW(
      (void)parseCampaignSpec(head + "[[draw]]\nkey = \"nnarc.lambda\"\n" + draw, "c.toml", kSrc));
}

TEST(RenamedKeys, OnlyNnarcDrcAndNnarcStateReadTheMovedGains) {
  // The new prefix says whose gains they are: no other controller reads them,
  // and every key left under controller.* is read by all (adapt by the
  // adaptive ones).
  using T = ControllerType;
  const std::vector<T> nnarc_family{T::kNnarc, T::kDrc, T::kNnarcState};
  for (const KeyInfo& k : schema()) {
    const std::vector<T> readers = controllersReadingKey(k.key);
    if (k.key.rfind("nnarc.", 0) == 0) {
      EXPECT_EQ(readers, nnarc_family) << k.key;
    } else if (k.key.rfind("controller.", 0) == 0 && k.key != "controller.adapt") {
      EXPECT_EQ(readers.size(), kAllControllerTypes.size()) << k.key;
    }
  }
}

}  // namespace
}  // namespace hydroarc
