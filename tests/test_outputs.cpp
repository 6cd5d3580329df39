// Streaming outputs: the metrics accumulator gives the bits of the stored-run
// summary (and of the summary as it was computed before streaming), the
// output.* keys are checked, and the CSV writer gives the bytes of
// renderTimeseriesCsv.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "hydroarc/interface/types.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/io/timeseries_writer.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"

using namespace hydroarc;
namespace fs = std::filesystem;

namespace {

/// summarize() as it was before the accumulator (commit b663614), kept to
/// check that the streaming version gives the same bits.
RunSummary legacySummarize(const Recording& rec, double window_start_s) {
  RunSummary s;
  s.samples = static_cast<long>(rec.rows.size());
  s.window_start_s = window_start_s;
  if (rec.rows.empty()) return s;
  s.window_end_s = rec.rows.back()[kColT];
  double sq = 0.0;
  long in_window = 0;
  long saturated = 0;
  double tv = 0.0;
  const Row* prev = nullptr;
  for (const auto& row : rec.rows) {
    for (int c : {kColTheta, kColOmega, kColPLoad, kColU}) {
      if (!std::isfinite(row[static_cast<std::size_t>(c)])) ++s.non_finite_values;
    }
    s.max_abs_u_V = std::max(s.max_abs_u_V, std::fabs(row[kColU]));
    if (static_cast<unsigned>(row[kColStatus]) & kStatusSaturated) ++saturated;
    if (row[kColT] >= window_start_s) {
      const double e = row[kColTheta] - row[kColThetaRef];
      sq += e * e;
      s.max_error_rad = std::max(s.max_error_rad, std::fabs(e));
      ++in_window;
      if (prev != nullptr && (*prev)[kColT] >= window_start_s)
        tv += std::fabs(row[kColU] - (*prev)[kColU]);
    }
    prev = &row;
  }
  if (in_window > 0) s.rms_error_rad = std::sqrt(sq / static_cast<double>(in_window));
  const double len = s.window_end_s - window_start_s;
  if (len > 0.0) s.u_total_variation_V_per_s = tv / len;
  s.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(rec.rows.size());
  return s;
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expectSameBits(const RunSummary& a, const RunSummary& b) {
  EXPECT_TRUE(sameBits(a.window_start_s, b.window_start_s));
  EXPECT_TRUE(sameBits(a.window_end_s, b.window_end_s));
  EXPECT_TRUE(sameBits(a.rms_error_rad, b.rms_error_rad))
      << a.rms_error_rad << " " << b.rms_error_rad;
  EXPECT_TRUE(sameBits(a.max_error_rad, b.max_error_rad));
  EXPECT_TRUE(sameBits(a.max_abs_u_V, b.max_abs_u_V));
  EXPECT_TRUE(sameBits(a.u_total_variation_V_per_s, b.u_total_variation_V_per_s));
  EXPECT_TRUE(sameBits(a.saturated_fraction, b.saturated_fraction));
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.non_finite_values, b.non_finite_values);
}

Scenario shortRun(const char* file, double duration, double window) {
  Scenario sc = loadScenarioFile(std::string(HYDROARC_SOURCE_DIR "/configs/") + file);
  sc.simulation.duration_s = duration;
  sc.simulation.window_start_s = window;
  return sc;
}

}  // namespace

TEST(Outputs, StreamingSummaryHasTheBitsOfTheStoredOne) {
  for (auto [file, type] : {std::pair{"paper.toml", ControllerType::kNnarc},
                            std::pair{"suite/s2_sensors.toml", ControllerType::kPid},
                            std::pair{"suite/s3_underwater_arm.toml", ControllerType::kArc}}) {
    Scenario sc = shortRun(file, 1.5, 0.7);
    sc.controller.type = type;
    const Recording rec = simulateScenario(sc);
    BuiltController built = makeController(sc);
    SummaryAccumulator acc(sc.simulation.window_start_s);
    long rows = 0;
    simulate(
        sc, *built.controller,
        [&](const Row& r) {
          acc.add(r);
          ++rows;
        },
        built.true_rate);
    const RunSummary streamed = acc.finish();
    SCOPED_TRACE(file);
    EXPECT_EQ(rows, static_cast<long>(rec.rows.size()));
    expectSameBits(streamed, summarize(rec, sc.simulation.window_start_s));
    expectSameBits(streamed, legacySummarize(rec, sc.simulation.window_start_s));
    EXPECT_GT(streamed.u_total_variation_V_per_s, 0.0);  // the window held samples
  }
}

// simulateSummary (no row built or stored) against the summary of the stored
// run, for every suite scenario and every controller, and for runs that
// saturate, adapt under a computation delay and go non-finite.
TEST(Outputs, SummaryRunHasTheBitsOfTheStoredRun) {
  std::vector<Scenario> runs;
  for (const char* file :
       {"paper.toml", "suite/s2_sensors.toml", "suite/s3_underwater_arm.toml",
        "suite/s4_mismatch.toml", "suite/s5_disturbances.toml", "suite/s6_references.toml",
        "suite/s6b_point_to_point.toml", "suite/s6c_chirp.toml"}) {
    for (ControllerType t : kAllControllerTypes) {
      Scenario sc = shortRun(file, 0.8, 0.3);
      sc.controller.type = t;
      sc.name = std::string(file) + " " + std::string(controllerName(t));
      runs.push_back(sc);
    }
  }
  Scenario sat = shortRun("paper.toml", 0.8, 0.3);  // a PID that saturates the valve
  sat.controller.type = ControllerType::kPid;
  applyOverride(sat, "pid.kp=1e4");
  applyOverride(sat, "simulation.computation_delay_samples=3");
  runs.push_back(sat);
  Scenario bad = shortRun("paper.toml", 0.8, 0.3);  // a plant state that goes non-finite
  bad.controller.type = ControllerType::kPid;
  bad.initial.p_load_Pa = std::numeric_limits<double>::infinity();
  runs.push_back(bad);
  for (const Scenario& sc : runs) {
    SCOPED_TRACE(sc.name);
    const RunSummary stored = summarize(simulateScenario(sc), sc.simulation.window_start_s);
    const RunSummary streamed = simulateSummary(sc);
    expectSameBits(streamed, stored);
    EXPECT_TRUE(sameBits(streamed.first_non_finite_t_s, stored.first_non_finite_t_s));
  }
  const RunSummary s_sat = simulateSummary(sat);
  EXPECT_GT(s_sat.saturated_fraction, 0.0);  // the status path was exercised
  const RunSummary s_bad = simulateSummary(bad);
  EXPECT_GT(s_bad.non_finite_values, 0);  // and the non-finite one
  EXPECT_EQ(s_bad.first_non_finite_t_s, 0.0);
}

TEST(Outputs, EmptyAccumulatorIsTheEmptySummary) {
  expectSameBits(SummaryAccumulator(2.0).finish(), legacySummarize(Recording{}, 2.0));
}

TEST(Outputs, ColumnsAreSelectedByName) {
  EXPECT_EQ(selectColumns("").size(), static_cast<std::size_t>(kColumnCount));
  EXPECT_EQ(selectColumns("t, theta_ref ,theta"),
            (std::vector<int>{kColT, kColThetaRef, kColTheta}));
  EXPECT_EQ(selectColumns("tau_d,t"), (std::vector<int>{kColTauD, kColT}));
}

TEST(Outputs, UnknownColumnIsRefusedNamingKeyNameAndAllowed) {
  Scenario sc;
  sc.output.columns = "t,thetta";
  try {
    validate(sc);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "output.columns");
    const std::string what = e.what();
    EXPECT_NE(what.find("\"thetta\" is not a column"), std::string::npos) << what;
    EXPECT_NE(what.find("t theta_ref theta omega"), std::string::npos) << what;
  }
  sc.output.columns = "t,t";
  EXPECT_THROW(validate(sc), ConfigError);
  sc.output.columns = "t,";
  EXPECT_THROW(validate(sc), ConfigError);
}

TEST(Outputs, OutputKeysParseAndRangeCheck) {
  Scenario sc;
  applyOverride(sc, "output.decimation=10");
  applyOverride(sc, "output.format=hdf5");
  applyOverride(sc, "output.columns=t,u");
  EXPECT_EQ(sc.output.decimation, 10);
  EXPECT_EQ(sc.output.format, OutputFormat::kHdf5);
  EXPECT_EQ(sc.output.columns, "t,u");
  validate(sc);
  EXPECT_THROW(applyOverride(sc, "output.format=xlsx"), ConfigError);
  sc.output.decimation = 0;
  EXPECT_THROW(validate(sc), ConfigError);
}

TEST(Outputs, UnitsNameEveryColumn) {
  EXPECT_EQ(kColumnUnits[kColT], "s");
  EXPECT_EQ(kColumnUnits[kColPLoad], "Pa");
  EXPECT_EQ(kColumnUnits[kColTauD], "N m");
}

TEST(Outputs, StreamedCsvHasTheBytesOfTheRenderedOne) {
  // 25 000 rows: several of the writer's 4096-row blocks handed to its thread.
  Scenario sc = shortRun("paper.toml", 2.5, 0.1);
  Recording rec = simulateScenario(sc);
  rec.rows[3][kColU] = -0.0;  // printed as 0
  rec.rows[4][kColU] = std::nan("");
  rec.rows[5][kColU] = -INFINITY;
  const fs::path dir =
      fs::temp_directory_path() / ("hydroarc_outputs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    auto w = makeTimeseriesWriter(OutputFormat::kCsv, dir / "ts.csv", selectColumns(""), 1);
    for (const auto& r : rec.rows) w->write(r);
    w->finish("", "");
  }
  std::ifstream in(dir / "ts.csv", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), renderTimeseriesCsv(rec));
  // Decimation 7 and two columns: rows 0, 7, 14, ...
  {
    auto w = makeTimeseriesWriter(OutputFormat::kCsv, dir / "dec.csv", selectColumns("u,t"), 7);
    for (const auto& r : rec.rows) w->write(r);
    w->finish("", "");
  }
  std::ifstream dec(dir / "dec.csv");
  std::string line;
  std::getline(dec, line);
  EXPECT_EQ(line, "u,t");
  std::size_t n = 0;
  while (std::getline(dec, line)) {
    EXPECT_EQ(line,
              formatDouble(rec.rows[n * 7][kColU]) + "," + formatDouble(rec.rows[n * 7][kColT]));
    ++n;
  }
  EXPECT_EQ(n, (rec.rows.size() + 6) / 7);
  fs::remove_all(dir);
}

TEST(Outputs, EstimateBoundsTheCsvSize) {
  // The paper run's CSV is 39.6 MB; the estimate must be at least that.
  EXPECT_GE(estimateTimeseriesBytes(OutputFormat::kCsv, 100000, 1, kColumnCount), 39554219u);
  EXPECT_LE(estimateTimeseriesBytes(OutputFormat::kCsv, 100000, 1, kColumnCount), 60000000u);
  EXPECT_LT(estimateTimeseriesBytes(OutputFormat::kCsv, 100000, 100, kColumnCount), 600000u);
}

// Metrics never lie: a run with non-finite values is diverged, says from
// when, and reports no error figures (not "max tracking error 0").
TEST(Outputs, ANonFiniteRunIsDivergedWithNullErrors) {
  SummaryAccumulator acc(0.0);
  Row row{};
  for (int k = 0; k < 10; ++k) {
    row[kColT] = k * 1e-4;
    row[kColTheta] = k < 6 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    acc.add(row);
  }
  const RunSummary s = acc.finish();
  EXPECT_TRUE(diverged(s));
  EXPECT_EQ(divergence(s), "non-finite values from t = " + formatDouble(6 * 1e-4) + " s");
  const std::string json = renderSummaryJson(s, RunInfo{});
  EXPECT_NE(json.find("\"status\": \"diverged\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"rms_error_rad\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"max_error_rad\": null"), std::string::npos) << json;
}

TEST(Outputs, AnErrorPastTheBoundIsDiverged) {
  RunSummary s;
  s.max_error_rad = kDivergedErrorRad;
  EXPECT_TRUE(diverged(s));
  EXPECT_NE(divergence(s).find(">= 0.1 rad"), std::string::npos);
  s.max_error_rad = 0.099;
  EXPECT_FALSE(diverged(s));
  EXPECT_EQ(divergence(s), "");
  EXPECT_NE(renderSummaryJson(s, RunInfo{}).find("\"status\": \"ok\""), std::string::npos);
}

// The summary of six hand-made samples against values computed by hand, the
// window starting exactly on a sample (t = 0.5 s): that sample is in it.
TEST(Outputs, SummaryOfAFewSamplesMatchesTheHandComputedValues) {
  SummaryAccumulator acc(0.5);
  const double err[] = {9.0, 5.0, 1.0, -2.0, 3.0, -1.0};  // theta - theta_ref [rad]
  const double u[] = {0.5, -1.5, 1.0, 0.0, -0.5, 2.0};    // [V]
  for (int k = 0; k < 6; ++k) {
    const double t = 0.25 * k;  // exact in binary
    acc.add(SummarySample{.t = t,
                          .theta_ref = 0.125,
                          .theta = 0.125 + err[k],
                          .omega = 0.0,
                          .p_load = 0.0,
                          .u = u[k],
                          .status = (k == 1 || k == 5) ? kStatusSaturated : kStatusOk});
  }
  const RunSummary s = acc.finish();
  EXPECT_EQ(s.samples, 6);
  EXPECT_EQ(s.window_start_s, 0.5);
  EXPECT_EQ(s.window_end_s, 1.25);
  // In the window: errors 1, -2, 3, -1.
  EXPECT_DOUBLE_EQ(s.rms_error_rad, std::sqrt((1.0 + 4.0 + 9.0 + 1.0) / 4.0));
  EXPECT_EQ(s.max_error_rad, 3.0);
  // |1 - 0| + |0 - (-0.5)| + |-0.5 - 2| over 1.25 - 0.5 s (pairs inside the window).
  EXPECT_DOUBLE_EQ(s.u_total_variation_V_per_s, (1.0 + 0.5 + 2.5) / 0.75);
  EXPECT_EQ(s.max_abs_u_V, 2.0);                      // the whole run
  EXPECT_DOUBLE_EQ(s.saturated_fraction, 2.0 / 6.0);  // the whole run
  EXPECT_EQ(s.non_finite_values, 0);
}

// The window's safe-state, fault and saturated counts by hand: samples before
// the window do not count; a run takes the worst status that applies.
TEST(Outputs, SafeStateFaultAndSaturatedCountsOfTheWindowByHand) {
  SummaryAccumulator acc(0.5);
  const std::uint32_t status[] = {
      kStatusSafeState | kFaultNonFinite,  // t = 0: before the window
      kStatusSaturated,                    // t = 0.25: before the window
      kStatusSaturated,                    // t = 0.5: in it
      kStatusSafeState | kFaultFrozen,     // t = 0.75
      kStatusRecovering | kStatusSaturated,
      kFaultReference | kStatusSafeState,  // t = 1.25
  };
  for (int k = 0; k < 6; ++k) {
    acc.add(SummarySample{.t = 0.25 * k,
                          .theta_ref = 0.0,
                          .theta = 1e-4,
                          .omega = 0.0,
                          .p_load = 0.0,
                          .u = 0.0,
                          .status = status[k]});
  }
  const RunSummary s = acc.finish();
  EXPECT_EQ(s.safe_state_samples, 2);
  EXPECT_EQ(s.fault_samples, 2);  // frozen, reference; the non-finite one is before
  EXPECT_DOUBLE_EQ(s.saturated_window_fraction, 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.saturated_fraction, 3.0 / 6.0);  // the whole run
  EXPECT_EQ(classifyRun(s), RunStatus::kSafeState);   // beats saturated
  RunSummary t = s;
  t.safe_state_samples = 0;
  EXPECT_EQ(classifyRun(t), RunStatus::kSaturated);  // 0.5 > the default 0.1
  EXPECT_EQ(classifyRun(t, 0.5), RunStatus::kOk);    // at the limit: not above it
  t.u_total_variation_V_per_s = 25.0;
  EXPECT_EQ(classifyRun(t, 0.5), RunStatus::kChattering);
  EXPECT_EQ(classifyRun(t), RunStatus::kSaturated);  // beats chattering
  t.max_error_rad = 0.1;
  EXPECT_EQ(classifyRun(t), RunStatus::kUnstable);  // beats every one of them
  // summary.json carries the counts and says the status.
  RunInfo info;
  const std::string json = renderSummaryJson(s, info);
  EXPECT_NE(json.find("\"status\": \"safe_state\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"safe_state_samples\": 2,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"fault_samples\": 2,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"saturated_window_fraction\": 0.5,"), std::string::npos) << json;
}
