// Campaigns (issue 11): the spec's schema and errors, the distributions
// (statistical checks with fixed seeds and tolerances from the sample size),
// the independence of a sample from every other, and rows that round-trip
// their bits. The journal, statistics, footprint and robust tuning:
// test_campaign_run.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "campaign_support.hpp"
#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace {

using namespace campaign_test;

TEST(CampaignDraws, UniformHasItsMeanAndStaysInBounds) {
  const Draw d =
      drawOf("key = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.01\nhigh = 0.03\n");
  const int n = 20000;
  const std::vector<double> v = sampleMany(d, n);
  for (double x : v) {
    ASSERT_GE(x, 0.01);
    ASSERT_LE(x, 0.03);
  }
  // sigma of the mean = (high - low) / sqrt(12 n); 5 sigma.
  const double tol = 5.0 * 0.02 / std::sqrt(12.0 * n);
  EXPECT_NEAR(mean(v), 0.02, tol);
  // Both halves of the interval are hit about equally (the variance too).
  double var = 0.0;
  for (double x : v) var += (x - 0.02) * (x - 0.02);
  var /= n;
  EXPECT_NEAR(var, 0.02 * 0.02 / 12.0, 0.1 * 0.02 * 0.02 / 12.0);
}

TEST(CampaignDraws, LogUniformIsUniformInLogSpace) {
  const Draw d =
      drawOf("key = \"plant.bulk_modulus_Pa\"\ndist = \"log_uniform\"\nlow = 1e8\nhigh = 1e10\n");
  const int n = 20000;
  std::vector<double> logs;
  for (double x : sampleMany(d, n)) {
    ASSERT_GE(x, 1e8 * (1 - 1e-12));
    ASSERT_LE(x, 1e10 * (1 + 1e-12));
    logs.push_back(std::log10(x));
  }
  EXPECT_NEAR(mean(logs), 9.0, 5.0 * 2.0 / std::sqrt(12.0 * n));
  // A quarter of the decades' span below 10^8.5.
  long below = 0;
  for (double l : logs) below += l < 8.5 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(below) / n, 0.25, 5.0 * std::sqrt(0.25 * 0.75 / n));
}

TEST(CampaignDraws, TruncatedNormalNeverLeavesTheKeysRangeOrItsBounds) {
  // inertia > 0: a normal around 0.005 with std 0.01 puts 31 % of its mass below 0.
  const CampaignPlan p = plan(specText(
      "[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"normal\"\nmean = 0.005\nstd = 0.01\n"
      "[[draw]]\nkey = \"disturbance.amplitude_Nm\"\ndist = \"normal\"\nmean = 10.0\nstd = 5.0\n"
      "low = 8.0\nhigh = 11.0\n",
      2000));
  double lowest = 1.0;
  double sum = 0.0;
  for (long i = 0; i < p.spec.samples; ++i) {
    const std::vector<DrawnValue> v = drawSample(p, i);
    ASSERT_GT(v[0].number, 0.0);
    ASSERT_GE(v[1].number, 8.0);
    ASSERT_LE(v[1].number, 11.0);
    lowest = std::min(lowest, v[0].number);
    sum += v[0].number;
  }
  EXPECT_LT(lowest, 1e-4);  // the truncation is at the range's end, not further in
  // Mean of N(0.005, 0.01) truncated to (0, inf): mu + sigma phi(a) / (1 - Phi(a)), a = -0.5.
  const double a = -0.5;
  const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * M_PI);
  const double tail = 0.5 * std::erfc(a / std::sqrt(2.0));
  const double expected = 0.005 + 0.01 * phi / tail;
  EXPECT_NEAR(sum / static_cast<double>(p.spec.samples), expected, 5.0 * 0.01 / std::sqrt(2000.0));
}

TEST(CampaignDraws, ChoiceFrequenciesAndIntegerBounds) {
  const Draw c =
      drawOf("key = \"sensors.encoder_bits\"\ndist = \"choice\"\nvalues = [12, 14, 17]\n");
  const int n = 30000;
  std::map<int, long> freq;
  for (double x : sampleMany(c, n)) ++freq[static_cast<int>(x)];
  ASSERT_EQ(freq.size(), 3u);
  for (const auto& [idx, count] : freq) {
    EXPECT_NEAR(static_cast<double>(count) / n, 1.0 / 3.0, 5.0 * std::sqrt(2.0 / 9.0 / n)) << idx;
  }
  const Draw g =
      drawOf("key = \"sensors.pressure_noise_seed\"\ndist = \"integer\"\nlow = 3\nhigh = 6\n");
  std::set<double> seen;
  for (double x : sampleMany(g, 2000)) {
    ASSERT_EQ(x, std::floor(x));
    ASSERT_GE(x, 3.0);
    ASSERT_LE(x, 6.0);
    seen.insert(x);
  }
  EXPECT_EQ(seen.size(), 4u);  // both ends included
}

// A choice among strings reaches the scenario (the value as TOML, whichever
// quotes it is written with), and runs.h5's table has it as a string column.
TEST(CampaignDraws, StringChoicesReachTheScenario) {
  const CampaignPlan p =
      plan(specText("[[draw]]\nname = \"shape\"\nkey = \"reference.type\"\ndist = \"choice\"\n"
                    "values = [\"sine\", 'multisine']\n",
                    40));
  std::set<std::string> seen;
  for (long i = 0; i < 40; ++i) {
    const Scenario sc = sampleScenario(p, i, 0, 0);
    const std::string v = keyValue(sc, "reference.type");
    const std::string drawn = drawnText(p.spec.draws[0], drawSample(p, i).at(0));
    EXPECT_EQ(v, std::string(1, '"').append(drawn).append(1, '"')) << i;
    seen.insert(v);
  }
  EXPECT_EQ(seen, (std::set<std::string>{"\"sine\"", "\"multisine\""}));
  std::vector<RunRow> rows(2);
  rows[0].drawn = {"sine"};
  rows[1].drawn = {"multisine"};
  rows[1].status = RunStatus::kOk;
  rows[1].summary.rms_error_rad = 2.5e-6;
  rows[1].summary.samples = 2000;
  const std::vector<TableColumn> t = runsTable(p, rows);
  std::string names;
  for (const TableColumn& c : t) {
    if (!names.empty()) names += ',';
    names += c.name;
  }
  EXPECT_EQ(names, runsCsvHeader(p));  // the CSV's columns, in its order
  const auto& shape = std::get<std::vector<std::string>>(t.at(3).values);
  EXPECT_EQ(shape, (std::vector<std::string>{"sine", "multisine"}));
  const auto& rms = std::get<std::vector<double>>(t.at(5).values);
  EXPECT_TRUE(std::isnan(rms[0]));  // the failed row
  EXPECT_EQ(rms[1], 2.5e-6);
  EXPECT_EQ(std::get<std::vector<double>>(t.at(10).values)[1], 2000.0);  // samples
}

TEST(CampaignDraws, SampleDependsOnlyOnSeedAndIndex) {
  const std::string draws =
      "[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = 1.3\n"
      "relative = true\n[[draw]]\nkey = \"disturbance.amplitude_Nm\"\ndist = \"normal\"\n"
      "mean = 10.0\nstd = 2.0\n";
  const CampaignPlan small = plan(specText(draws, 8));
  const CampaignPlan large = plan(specText(draws, 500));
  // Sample 7 alone, before anything else, and after every other sample of a larger campaign.
  const std::vector<DrawnValue> alone = drawSample(small, 7);
  for (long i = 0; i < 500; ++i) (void)drawSample(large, i);
  const std::vector<DrawnValue> again = drawSample(large, 7);
  ASSERT_EQ(alone.size(), 2u);
  for (std::size_t d = 0; d < 2; ++d) EXPECT_EQ(alone[d].number, again[d].number);
  // Another seed, another sample index: other values.
  EXPECT_NE(drawSample(small, 6)[0].number, alone[0].number);
  const CampaignPlan other = plan(specText(draws, 8), {"campaign.seed=8"});
  EXPECT_NE(drawSample(other, 7)[0].number, alone[0].number);
  // The scenario of sample 7: inertia = base x the drawn factor.
  const Scenario sc = sampleScenario(small, 7, 0, 0);
  EXPECT_EQ(sc.plant.inertia_kgm2, 0.022 * alone[0].number);
  EXPECT_EQ(sc.disturbance.amplitude_Nm, alone[1].number);
}

TEST(CampaignDraws, SeveralKeysOneNumberAffine) {
  const CampaignPlan p = plan(specText(
      "[[draw]]\nname = \"payload_kg\"\nkeys = [\"plant.link_mass_kg\", "
      "\"plant.added_inertia_kgm2\"]\n"
      "dist = \"uniform\"\nlow = 0.0\nhigh = 1.0\nscale = [1.4, 0.1]\noffset = [0.5, 0.02]\n"));
  const double x = drawSample(p, 3)[0].number;
  const Scenario sc = sampleScenario(p, 3, 0, 0);
  EXPECT_EQ(sc.plant.link_mass_kg, 0.5 + 1.4 * x);
  EXPECT_EQ(sc.plant.added_inertia_kgm2, 0.02 + 0.1 * x);
  EXPECT_EQ(runsCsvHeader(p).find("payload_kg") != std::string::npos, true);
}

TEST(CampaignSpec, ErrorsNameTheKey) {
  const std::string u =
      "[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.01\nhigh = 0.03\n";
  EXPECT_EQ(specError(specText(u) + "[extra]\nx = 1\n").key(), "extra");
  EXPECT_EQ(specError("[campaign]\nbase = \"x\"\nsamples = 1\nsampels = 2\n").key(),
            "campaign.sampels");
  EXPECT_EQ(
      specError(
          specText(
              "[[draw]]\nkey = \"plant.inertia\"\ndist = \"uniform\"\nlow = 1.0\nhigh = 2.0\n"))
          .key(),
      "draw.0.key");
  EXPECT_EQ(specError(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = "
                               "2.0\nhigh = 1.0\n"))
                .key(),
            "draw.0.high");
  EXPECT_EQ(
      specError(
          specText(
              "[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"normal\"\nmean = 1.0\nstd = 0.0\n"))
          .key(),
      "draw.0.std");
  EXPECT_EQ(specError(specText(u + "colour = 3\n")).key(), "draw.0.colour");
  // runs.h5 names a dataset by the column: . and .. are not names.
  EXPECT_EQ(specError(specText(u + "name = \".\"\n")).key(), "draw.0.name");
  EXPECT_EQ(specError(specText(u + "name = \"..\"\n")).key(), "draw.0.name");
  EXPECT_EQ(specError(specText(u + "name = \"status\"\n")).key(), "draw.0.name");
  EXPECT_EQ(specError(specText(u + "mean = 3\n")).key(), "draw.0.mean");  // not a uniform's
  EXPECT_EQ(specError(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"gamma\"\n")).key(),
            "draw.0.dist");
  // The whole support outside the key's range (inertia > 0).
  EXPECT_EQ(specError(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = "
                               "-2.0\nhigh = -1.0\n"))
                .key(),
            "draw.0.low");
  // A normal with no mass in the range.
  EXPECT_EQ(specError(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"normal\"\nmean = "
                               "-1.0\nstd = 0.01\n"))
                .key(),
            "draw.0.mean");
  // A choice value the key refuses; a real draw of an integer key.
  EXPECT_EQ(
      specError(
          specText(
              "[[draw]]\nkey = \"sensors.encoder_bits\"\ndist = \"choice\"\nvalues = [12, 40]\n"))
          .key(),
      "draw.0.values");
  EXPECT_EQ(specError(specText("[[draw]]\nkey = \"sensors.encoder_bits\"\ndist = \"uniform\"\nlow "
                               "= 1.0\nhigh = 3.0\n"))
                .key(),
            "draw.0.dist");
  // Relative on a key that is 0 in the base.
  EXPECT_EQ(specError(specText("[[draw]]\nkey = \"plant.link_mass_kg\"\ndist = \"uniform\"\nlow = "
                               "0.5\nhigh = 2.0\nrelative = true\n"))
                .key(),
            "draw.0.relative");
  // A key drawn twice; a controller that does not exist; samples out of range.
  EXPECT_EQ(specError(specText(u + u)).key(), "draw.1.key");
  EXPECT_EQ(specError(specText("", 1, "[\"pidd\"]")).key(), "campaign.controllers");
  EXPECT_EQ(specError(specText("", 0)).key(), "campaign.samples");
  // --set: unknown keys, bad values, a draw that is not there.
  EXPECT_EQ(specError(specText(u), {"campaign.sample=3"}).key(), "campaign.sample");
  EXPECT_EQ(specError(specText(u), {"campaign.samples=-3"}).key(), "campaign.samples");
  EXPECT_EQ(specError(specText(u), {"draw.0.high=0.001"}).key(), "draw.0.high");
  EXPECT_EQ(specError(specText(u), {"draw.1.low=0.001"}).key(), "draw.1.low");
  EXPECT_EQ(specError(specText(u), {"plant.inertia=3"}).key(), "plant.inertia");
  EXPECT_EQ(specError(specText(u), {"plant.inertia_kgm2=-3"}).key(), "plant.inertia_kgm2");
}

TEST(CampaignSpec, SetEditsKeysAndTheResolvedSpecRoundTrips) {
  const std::string u =
      "[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.01\nhigh = 0.03\n"
      "[[draw]]\nkey = \"sensors.encoder_bits\"\ndist = \"choice\"\nvalues = [12, 14]\n";
  const CampaignPlan p =
      plan(specText(u), {"campaign.samples=3", "draw.0.high=0.05", "campaign.controllers=arc",
                         "reference.amplitude_rad=0.3"});
  EXPECT_EQ(p.spec.samples, 3);
  EXPECT_EQ(p.spec.draws[0].high, 0.05);
  ASSERT_EQ(p.controllers.size(), 1u);
  EXPECT_EQ(p.controllers[0], ControllerType::kArc);
  EXPECT_EQ(p.base(0, 0).reference.amplitude_rad, 0.3);
  // spec.toml parses back to the same spec (and hash).
  const CampaignPlan q = planCampaign(parseCampaignSpec(p.spec_toml, "spec.toml", "/"));
  EXPECT_EQ(q.spec_toml, p.spec_toml);
  EXPECT_EQ(q.hash, p.hash);
  const CampaignPlan r = plan(specText(u), {"campaign.samples=4"});
  EXPECT_NE(r.hash, p.hash);
}

TEST(CampaignRows, RoundTripTheirBits) {
  const CampaignPlan p =
      plan(specText("[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.7\nhigh = "
                    "1.3\nrelative = true\n",
                    2, "[\"pid\", \"arc\"]"));
  ASSERT_EQ(p.itemCount(), 4u);
  for (std::size_t i = 0; i < p.itemCount(); ++i) {
    const RunRow r = runItem(p, i);
    EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
    const std::string line = renderRow(p, r);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    const RunRow back = parseRow(p, line);
    EXPECT_EQ(back.summary.rms_error_rad, r.summary.rms_error_rad);
    EXPECT_EQ(back.summary.max_error_rad, r.summary.max_error_rad);
    EXPECT_EQ(back.summary.u_total_variation_V_per_s, r.summary.u_total_variation_V_per_s);
    EXPECT_EQ(renderRow(p, back), line);
  }
  // A failed row: the message, quoted, survives.
  RunRow f;
  f.status = RunStatus::kFailed;
  f.drawn = {""};
  f.message = "config key 'x' = 1, \"two\"\nlines";
  const RunRow g = parseRow(p, renderRow(p, f));
  EXPECT_EQ(g.status, RunStatus::kFailed);
  EXPECT_EQ(g.message, "config key 'x' = 1, \"two\" lines");
}

TEST(CampaignRows, StatusesFollowTheProjectsDefinitions) {
  RunSummary s;
  s.rms_error_rad = 1e-5;
  s.max_error_rad = 2e-5;
  s.u_total_variation_V_per_s = 1.0;
  EXPECT_EQ(classifyRun(s), RunStatus::kOk);
  s.u_total_variation_V_per_s = 25.0;
  EXPECT_EQ(classifyRun(s), RunStatus::kChattering);
  s.max_error_rad = 0.2;
  EXPECT_EQ(classifyRun(s), RunStatus::kUnstable);
  s.non_finite_values = 3;
  EXPECT_EQ(classifyRun(s), RunStatus::kDiverged);
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

using namespace campaign_test;

// Two draws of one sample take numbers from two streams: with the same
// distribution they are uncorrelated (|r| within 5 sigma = 5/sqrt(n)) and never
// equal, and each is uniform on its own (its mean within 5 sigma).
TEST(CampaignDraws, DrawsOfOneSampleAreIndependent) {
  const std::string draws =
      "[[draw]]\nkey = \"plant.inertia_kgm2\"\ndist = \"uniform\"\nlow = 0.5\nhigh = 1.5\n"
      "relative = true\n[[draw]]\nkey = \"plant.viscous_Nms_per_rad\"\ndist = \"uniform\"\n"
      "low = 0.5\nhigh = 1.5\nrelative = true\n";
  const long n = 4000;
  const CampaignPlan p = plan(specText(draws, n));
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  long equal = 0;
  for (long i = 0; i < n; ++i) {
    const std::vector<DrawnValue> v = drawSample(p, i);
    ASSERT_EQ(v.size(), 2u);
    const double x = v[0].number, y = v[1].number;
    equal += x == y ? 1 : 0;
    sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
  }
  const double dn = static_cast<double>(n);
  const double cov = sxy / dn - (sx / dn) * (sy / dn);
  const double r =
      cov / std::sqrt((sxx / dn - sx * sx / (dn * dn)) * (syy / dn - sy * sy / (dn * dn)));
  EXPECT_EQ(equal, 0);
  EXPECT_LT(std::fabs(r), 5.0 / std::sqrt(dn));
  const double sigma_mean = 1.0 / std::sqrt(12.0 * dn);
  EXPECT_NEAR(sx / dn, 1.0, 5.0 * sigma_mean);
  EXPECT_NEAR(sy / dn, 1.0, 5.0 * sigma_mean);
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

using namespace campaign_test;

// A truncated normal whose mass inside the key's range is below 1e-6 is refused,
// one just above is accepted: plant.water_density_kg_m3 allows [0, 2000], so a
// mean 4.9 std above 2000 keeps P(Z < -4.9) = 4.8e-7 inside, 4.6 std keeps 2.1e-6.
TEST(CampaignSpec, ANormalWithAlmostNoMassInsideTheRangeIsRefused) {
  const auto draw = [](double sigmas) {
    return "[[draw]]\nkey = \"plant.water_density_kg_m3\"\ndist = \"normal\"\nmean = " +
           std::to_string(2000.0 + sigmas * 10.0) + "\nstd = 10.0\n";
  };
  const ConfigError e = specError(specText(draw(4.9)));
  EXPECT_EQ(e.key(), "draw.0.mean");
  EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  EXPECT_NO_THROW((void)plan(specText(draw(4.6))));
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

using namespace campaign_test;

// A choice for an integer key takes integers only: 12.5 bits is refused by the
// spec, naming the values, even where the key's own range would allow it.
TEST(CampaignSpec, AChoiceOfAnIntegerKeyTakesIntegersOnly) {
  const ConfigError e = specError(specText(
      "[[draw]]\nkey = \"sensors.encoder_bits\"\ndist = \"choice\"\nvalues = [12, 12.5]\n"));
  EXPECT_EQ(e.key(), "draw.0.values");
  EXPECT_NE(std::string(e.what()).find("12.5"), std::string::npos) << e.what();
  // Said as the reason (the range check after it would refuse 12.5 too, saying less).
  EXPECT_NE(e.allowed().find("integers for the integer key sensors.encoder_bits"),
            std::string::npos)
      << e.what();
  EXPECT_NO_THROW((void)plan(specText(
      "[[draw]]\nkey = \"sensors.encoder_bits\"\ndist = \"choice\"\nvalues = [12, 16]\n")));
}

}  // namespace
}  // namespace hydroarc
