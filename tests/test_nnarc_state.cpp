// nnarc_state, the UPPER BOUND fed the true rate: it refuses to act without a
// true rate for the very sample, its alpha2 derivative is exact, and on the
// paper scenario it does at least as well as the observer-based NNARC.
#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/control/nnarc_state.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "support.hpp"

using namespace hydroarc;
using hydroarc::test::sineRef;

namespace {}  // namespace

TEST(NnarcState, RefusesToActWithoutATrueRateForThisSample) {
  NnarcStateController c{NominalModel{}};
  c.reset(Measurement{});
  // No rate at all.
  ValveCommand u = c.step(Measurement{0.0, 0.01, 1e5}, sineRef(0.0));
  EXPECT_EQ(u.u_V, 0.0);
  EXPECT_TRUE(u.status & kStatusNonFiniteCommand);
  // A rate of another sample is stale.
  c.setTrueRate(0.0, 0.1);
  u = c.step(Measurement{1e-4, 0.01, 1e5}, sineRef(1e-4));
  EXPECT_TRUE(u.status & kStatusNonFiniteCommand);
  // The rate of this sample is used, once.
  c.setTrueRate(2e-4, 0.1);
  u = c.step(Measurement{2e-4, 0.01, 1e5}, sineRef(2e-4));
  EXPECT_FALSE(u.status & kStatusNonFiniteCommand);
  EXPECT_NE(u.u_V, 0.0);
  EXPECT_EQ(c.estimates().omega_hat, 0.1);
  u = c.step(Measurement{3e-4, 0.01, 1e5}, sineRef(3e-4));
  EXPECT_TRUE(u.status & kStatusNonFiniteCommand);
}

TEST(NnarcState, Alpha2DerivativesMatchCentralDifferences) {
  for (RobustGainMode mode : {RobustGainMode::kConstant, RobustGainMode::kNonlinear}) {
    NnarcParams p;
    p.robust_gain = mode;
    p.f2.initial_output = 300.0;
    p.b2.initial_output = 8500.0;
    NnarcStateController c(p);
    c.reset(Measurement{});
    hydroarc::test::expectAlpha2MatchesCentralDifferences(c, 1e-5, 1e-8);
  }
}

TEST(NnarcState, OnlyTheUpperBoundIsGivenTheTrueRate) {
  Scenario sc;
  for (ControllerType t : kAllControllerTypes) {
    sc.controller.type = t;
    const BuiltController b = makeController(sc);
    ASSERT_NE(b.controller, nullptr);
    EXPECT_EQ(b.true_rate != nullptr, isUpperBound(t)) << controllerName(t);
  }
}

TEST(NnarcState, UpperBoundIsNotWorseThanTheObserverOnThePaperScenario) {
  Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  sc.simulation.duration_s = 6.0;
  sc.simulation.window_start_s = 3.0;
  sc.controller.type = ControllerType::kNnarc;
  const RunSummary obs = summarize(simulateScenario(sc), 3.0);
  sc.controller.type = ControllerType::kNnarcState;
  const RunSummary state = summarize(simulateScenario(sc), 3.0);
  EXPECT_EQ(state.non_finite_values, 0);
  EXPECT_LT(state.rms_error_rad, obs.rms_error_rad);
}

TEST(NnarcState, FedTheObserversRateItIsExactlyNnarc) {
  // The only difference to NNARC is where x2 comes from: handed NNARC's own
  // x2_hat, every command and estimate must be bit-identical.
  NnarcParams p;
  NnarcController nn(p);
  NnarcStateController st(p);
  nn.reset(Measurement{});
  st.reset(Measurement{});
  for (int k = 0; k < 5000; ++k) {
    const double t = k * p.nominal.period_s;
    const ReferenceSample r = sineRef(t);
    const Measurement m{t, r.theta_rad + 2e-3 * std::sin(7.0 * t), 8e5 + 2e5 * std::cos(3.0 * t)};
    const ValveCommand a = nn.step(m, r);
    st.setTrueRate(t, nn.signals().rate.omega_hat);
    const ValveCommand b = st.step(m, r);
    ASSERT_EQ(a.u_V, b.u_V) << "k = " << k;
    ASSERT_EQ(a.u_unsat_V, b.u_unsat_V);
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(nn.estimates().f2_hat, st.estimates().f2_hat);
    ASSERT_EQ(nn.estimates().b3_hat, st.estimates().b3_hat);
  }
}
