// Scenario files and --set: every kind of bad input is an error naming the
// key, the value and what is allowed; good input round-trips exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "config_support.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/scenario_schema.hpp"  // Scenario::visitParams, walked on its own below

using namespace hydroarc;

using namespace hydroarc::config_test;

TEST(Config, PaperFileLoadsWithPaperValues) {
  const Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  EXPECT_EQ(sc.name, "paper");
  EXPECT_DOUBLE_EQ(sc.plant.inertia_kgm2, 0.022);
  EXPECT_DOUBLE_EQ(sc.plant.supply_pressure_Pa, 10e6);
  EXPECT_DOUBLE_EQ(sc.disturbance.offset_Nm, 30.0);
  EXPECT_DOUBLE_EQ(sc.controller.nominal.observer.epsilon_s, 1e-3);
  EXPECT_TRUE(sc.controller.adapt);
}

TEST(Config, UnknownKeyIsRejected) {
  expectError("[plant]\ninertia = 0.03\n", "plant.inertia", "0.03");
  expectError("[nonsense]\nx = 1\n", "nonsense.x", "1");
}

TEST(Config, WrongTypeIsRejected) {
  expectError("[plant]\ninertia_kgm2 = \"heavy\"\n", "plant.inertia_kgm2", "heavy");
  expectError("[controller]\nadapt = 1\n", "controller.adapt", "1");
  expectError("[nnarc.f2]\nx1_centres = 4.5\n", "nnarc.f2.x1_centres", "4.5");
  expectError("[plant]\ninertia_kgm2 = [1, 2]\n", "plant.inertia_kgm2", "array");
  expectError("[nnarc]\nrobust_gain = \"adaptive\"\n", "nnarc.robust_gain", "adaptive");
}

TEST(Config, NonFiniteIsRejected) {
  expectError("[plant]\ninertia_kgm2 = nan\n", "plant.inertia_kgm2", "nan");
  expectError("[disturbance]\noffset_Nm = inf\n", "disturbance.offset_Nm", "inf");
}

TEST(Config, OutOfRangeIsRejected) {
  expectError("[plant]\ninertia_kgm2 = -0.022\n", "plant.inertia_kgm2", "-0.022");
  expectError("[observer]\nepsilon_s = 0\n", "observer.epsilon_s", "0");
  expectError("[nnarc.f3]\nx3_centres = 40\n", "nnarc.f3.x3_centres", "40");
  expectError("[simulation]\ncontrol_period_s = 1.0\n", "simulation.control_period_s", "1");
}

TEST(Config, RelationsBetweenKeysAreChecked) {
  expectError("[simulation]\nplant_step_s = 3e-5\n", "simulation.plant_step_s", "3e-05");
  expectError("[simulation]\nwindow_start_s = 20\n", "simulation.window_start_s", "20");
  expectError("[nnarc.b2]\nx1_min = 1.0\nx1_max = -1.0\n", "nnarc.b2.x1_max", "-1");
  expectError("[plant]\ninitial_pressure_Pa = 2e7\n", "plant.initial_pressure_Pa", "2e+07");
}

TEST(Config, UnparsableTomlNamesTheFile) {
  try {
    loadScenarioString("[plant\ninertia_kgm2 = 1", "broken.toml");
    FAIL();
  } catch (const ConfigError& e) {
    // file:line:column, then the TOML parser's own words.
    EXPECT_EQ(e.key().rfind("broken.toml:1:", 0), 0u) << e.key();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(e.key() + ": not valid TOML: ", 0), 0u) << what;
    EXPECT_GT(what.size(), e.key().size() + 20) << "the parser's message is missing: " << what;
  }
  EXPECT_THROW(loadScenarioFile("/nonexistent/file.toml"), ConfigError);
}

TEST(Config, OverridesUseTheSameValidation) {
  Scenario sc;
  applyOverride(sc, "controller.adapt=false");
  EXPECT_FALSE(sc.controller.adapt);
  applyOverride(sc, "plant.inertia_kgm2 = 0.03");
  EXPECT_DOUBLE_EQ(sc.plant.inertia_kgm2, 0.03);
  applyOverride(sc, "nnarc.robust_gain=nonlinear");
  EXPECT_EQ(sc.controller.nnarc.robust_gain, RobustGainMode::kNonlinear);
  applyOverride(sc, "scenario.name=my run");
  EXPECT_EQ(sc.name, "my run");
  // Quoted values are TOML strings, basic or literal (a campaign writes 'x').
  applyOverride(sc, "reference.type='multisine'");
  EXPECT_EQ(sc.reference.type, ReferenceType::kMultiSine);
  applyOverride(sc, "scenario.name=\"a \\\"b\\\"\"");
  EXPECT_EQ(sc.name, "a \"b\"");
  applyOverride(sc, "reference.type='chirp'");
  EXPECT_EQ(sc.reference.type, ReferenceType::kChirp);
  applyOverride(sc, "reference.type=\"sine\"");
  EXPECT_EQ(sc.reference.type, ReferenceType::kSine);
  applyOverride(sc, "scenario.name=it's");  // unquoted: the raw text
  EXPECT_EQ(sc.name, "it's");
  expectOverrideError("scenario.name='it''s'", "scenario.name");  // quoted, but not TOML
  expectOverrideError("reference.type='septic'", "reference.type");
  expectOverrideError("plant.inertia_kgm2=-1", "plant.inertia_kgm2");
  expectOverrideError("plant.inertia_kgm2=abc", "plant.inertia_kgm2");
  expectOverrideError("plant.inertia_kgm2=nan", "plant.inertia_kgm2");
  expectOverrideError("plant.inertia=1", "plant.inertia");
  expectOverrideError("controller.adapt=yes", "controller.adapt");
  expectOverrideError("noequals", "--set");
  expectOverrideError("=3", "--set");
}

TEST(Config, ResolvedTomlRoundTripsExactly) {
  Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  applyOverride(sc, "plant.inertia_kgm2=0.0123456789012345");
  applyOverride(sc, "nnarc.robust_gain=nonlinear");
  const std::string once = toToml(sc);
  const Scenario back = loadScenarioString(once);
  EXPECT_EQ(toToml(back), once);
  EXPECT_EQ(back.plant.inertia_kgm2, 0.0123456789012345);
}

TEST(Config, SchemaDocumentsEveryKey) {
  const auto keys = schema();
  EXPECT_GT(keys.size(), 60u);
  for (const auto& k : keys) {
    EXPECT_FALSE(k.doc.empty()) << k.key;
    EXPECT_FALSE(k.source.empty()) << k.key;
    EXPECT_FALSE(k.default_value.empty()) << k.key;
  }
}

// Inputs that passed validation once and gave nonsense with exit code 0.
TEST(Config, ADirectoryOrSpecialFileIsNotAScenario) {
  for (const char* path : {"/tmp", "/dev/null"}) {
    try {
      loadScenarioFile(path);
      ADD_FAILURE() << path << " loaded as a scenario";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "CONFIG");
      EXPECT_NE(e.value().find(path), std::string::npos);
    }
    Scenario sc;
    EXPECT_THROW(applyScenarioFile(sc, path), ConfigError);  // --with
  }
}

TEST(Config, AWindowWithNoSampleIsRefused) {
  // Samples at k T for k < duration / T: the last is at 0.9999 s.
  expectError("[simulation]\nduration_s = 1.0\nwindow_start_s = 0.99995\n",
              "simulation.window_start_s", "0.99995");
  EXPECT_NO_THROW(loadScenarioString("[simulation]\nduration_s = 1.0\nwindow_start_s = 0.9999\n"));
}

TEST(Config, LongKeysAndValuesAreCutInMessages) {
  Scenario sc;
  const std::string key(10'000'000, 'k');
  try {
    applyOverride(sc, key + "=1");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_LT(std::string(e.what()).size(), 600u);
    EXPECT_NE(std::string(e.what()).find("(10000000 characters)"), std::string::npos);
  }
}

// Every key, set to a value other than its default, survives config.toml
// exactly: the resolved file re-runs bit for bit whatever was changed.
TEST(Config, EveryKeyRoundTripsThroughTheResolvedToml) {
  for (const KeyInfo& k : schema()) {
    std::vector<std::string> values;
    if (k.type == "real") {
      // An awkward double inside the allowed range (parsed from the default).
      const double d = std::stod(k.default_value);
      values = {formatTomlFloat(d == 0.0 ? 0.1234567890123 : d * 1.000000123456789)};
    } else if (k.type == "integer") {
      values = {std::to_string(std::stol(k.default_value) + 1)};
    } else if (k.type == "bool") {
      values = {k.default_value == "true" ? "false" : "true"};
    } else if (k.type == "string") {
      values = {"\"a \\\"quoted\\\" name, with \\\\ and \\u00e9\""};
    } else {  // choice: every allowed value
      std::string a = k.allowed;
      for (auto q = a.find('"'); q != std::string::npos; q = a.find('"', q)) {
        const auto e = a.find('"', q + 1);
        values.push_back(a.substr(q, e - q + 1));
        q = e + 1;
      }
    }
    for (const std::string& v : values) {
      Scenario sc;
      try {
        applyOverride(sc, k.key + "=" + v);
      } catch (const ConfigError& e) {
        continue;  // outside its range (e.g. an upper bound): not this test's business
      }
      const std::string once = toToml(sc);
      Scenario back;
      applyScenarioString(back, once, "resolved");
      EXPECT_EQ(toToml(back), once) << k.key << " = " << v;
      EXPECT_EQ(keyValue(back, k.key), keyValue(sc, k.key)) << k.key;
    }
  }
}

namespace {
// The key of validate()'s ConfigError for sc, or "" when sc is accepted.
std::string refusedKey(const Scenario& sc) {
  try {
    validate(sc);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "";
}
}  // namespace

// Each relation between keys refused on its own, at its boundary: the bound
// itself accepted (where the relation allows it), the next value past it
// refused, naming its key.
TEST(Config, EachRelationIsRefusedJustPastItsBound) {
  const Scenario base{};
  ASSERT_EQ(refusedKey(base), "");
  const double T = base.controlPeriod();
  {  // the plant step divides the period: within 1e-9 of the ratio, not 5e-9
    Scenario sc = base;
    sc.simulation.plant_step_s = T / 10.0 * (1.0 + 5e-10);
    EXPECT_EQ(refusedKey(sc), "");
    sc.simulation.plant_step_s = T / 10.0 * (1.0 + 5e-9);
    EXPECT_EQ(refusedKey(sc), "simulation.plant_step_s");
  }
  {  // at least one control period of simulated time
    Scenario sc = base;
    sc.simulation.window_start_s = 0.0;
    sc.simulation.duration_s = T;
    EXPECT_EQ(refusedKey(sc), "");
    sc.simulation.duration_s = std::nextafter(T, 0.0);
    EXPECT_EQ(refusedKey(sc), "simulation.duration_s");
  }
  {  // the window holds the last sample, (n - 1) T
    Scenario sc = base;
    const double last = (std::round(sc.simulation.duration_s / T) - 1.0) * T;
    sc.simulation.window_start_s = last;
    EXPECT_EQ(refusedKey(sc), "");
    sc.simulation.window_start_s = std::nextafter(last, 1e9);
    EXPECT_EQ(refusedKey(sc), "simulation.window_start_s");
  }
  for (const double sign : {1.0, -1.0}) {  // |p_L(0)| < P_s
    Scenario sc = base;
    sc.initial.p_load_Pa = sign * std::nextafter(sc.plant.supply_pressure_Pa, 0.0);
    EXPECT_EQ(refusedKey(sc), "");
    sc.initial.p_load_Pa = sign * sc.plant.supply_pressure_Pa;
    EXPECT_EQ(refusedKey(sc), "plant.initial_pressure_Pa");
  }
  {  // noise resolved: cutoff x step <= 0.5, checked only when the noise is on
    Scenario sc = base;
    sc.disturbance.noise_cutoff_rad_s = 4.0;
    sc.disturbance.noise_step_s = 0.125;  // 0.5 exactly
    sc.disturbance.noise_std_Nm = 1.0;
    EXPECT_EQ(refusedKey(sc), "");
    sc.disturbance.noise_step_s = std::nextafter(0.125, 1.0);
    EXPECT_EQ(refusedKey(sc), "disturbance.noise_step_s");
    sc.disturbance.noise_std_Nm = 0.0;
    EXPECT_EQ(refusedKey(sc), "");
  }
  {  // arc's divisors above the declared lower bounds
    Scenario sc = base;
    sc.controller.arc.b2.max = sc.controller.nominal.b2_min;
    EXPECT_EQ(refusedKey(sc), "arc.b2.max");
    sc = base;
    sc.controller.arc.b3.initial = std::nextafter(sc.controller.nominal.b3_min, 0.0);
    EXPECT_EQ(refusedKey(sc), "arc.b3.initial");
    sc.controller.arc.b3.initial = sc.controller.nominal.b3_min;
    EXPECT_EQ(refusedKey(sc), "");
  }
}

// An integer past int's range is refused by the loader by its own range, never
// wrapped into the range by the conversion to int (2^32 + 5 would become 5).
TEST(Config, AnIntegerBeyondIntIsRefusedNotWrapped) {
  expectError("[nnarc.f3]\nx3_centres = 4294967301\n", "nnarc.f3.x3_centres", "4294967301");
  expectOverrideError("nnarc.f3.x3_centres=4294967301", "nnarc.f3.x3_centres");
}

// A string or choice key given a number, a boolean or a table is refused by its
// own type check, naming the key.
TEST(Config, AStringKeyTakesOnlyAString) {
  expectError("[scenario]\nname = 5\n", "scenario.name", "5");
  expectError("[scenario]\nname = true\n", "scenario.name", "true");
  expectError("[controller]\ntype = 3\n", "controller.type", "3");
}

namespace {
// The schema's keys in the order the blocks declare them, walked on its own
// (not through config.cpp's registry, whose sort this checks).
template <class S>
struct DeclarationOrder {
  const S& s;
  std::string prefix;
  std::vector<std::string>& out;
  template <class Get>
  void field(const ParamInfo& info, Get) {
    out.push_back(prefix + info.name);
  }
  template <class Get>
  void rootField(const ParamInfo& info, Get) {
    out.push_back(info.name);
  }
  template <class Get>
  void block(std::string_view p, Get get);
  template <class Get>
  void rootBlock(std::string_view p, Get get);
};
template <class S>
void walk(const S& s, std::string prefix, std::vector<std::string>& out) {
  DeclarationOrder<S> v{s, std::move(prefix), out};
  S::visitParams(v);
}
template <class S>
template <class Get>
void DeclarationOrder<S>::block(std::string_view p, Get get) {
  walk(get(s), prefix + std::string(p), out);
}
template <class S>
template <class Get>
void DeclarationOrder<S>::rootBlock(std::string_view p, Get get) {
  walk(get(s), std::string(p), out);
}
std::string tableOf(const std::string& key) {
  return key.substr(0, key.rfind('.'));
}
}  // namespace

TEST(Config, TheResolvedTomlKeepsEachTablesKeysInDeclarationOrder) {
  const Scenario sc;
  std::vector<std::string> declared;
  walk(sc, "", declared);
  // config.toml: "[table]" lines and "name = value" lines, read back as keys.
  std::vector<std::string> written;
  std::istringstream in(toToml(sc));
  std::string line, table;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      table = line.substr(1, line.size() - 2);
      continue;
    }
    written.push_back(table + "." + line.substr(0, line.find(" = ")));
  }
  ASSERT_EQ(written.size(), declared.size());
  // Tables in the order they first appear, each table's keys in declaration order.
  std::vector<std::string> tables;
  for (const auto& k : declared) {
    if (std::find(tables.begin(), tables.end(), tableOf(k)) == tables.end()) {
      tables.push_back(tableOf(k));
    }
  }
  std::vector<std::string> expected;
  for (const auto& t : tables) {
    for (const auto& k : declared) {
      if (tableOf(k) == t) expected.push_back(k);
    }
  }
  EXPECT_EQ(written, expected);
}

TEST(Config, AMissingFileIsRefusedAsMissing) {
  const std::string path = ::testing::TempDir() + "/hydroarc_no_such_scenario.toml";
  try {
    loadScenarioFile(path);
    FAIL() << path;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "CONFIG");
    EXPECT_NE(e.value().find(path), std::string::npos) << e.what();
    EXPECT_NE(e.allowed().find("no such file"), std::string::npos) << e.what();
  }
}
