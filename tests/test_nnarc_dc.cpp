// nnarc_dc: the analytic derivative of alpha2 (incl. the weights' rate), the
// priors from the declared nominal model, one anti-windup rule for the
// integral and the networks, the error observer, and the closed loop.
#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/control/nnarc_dc.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "support.hpp"

using namespace hydroarc;
using hydroarc::test::sineRef;

namespace {

// Non-trivial weights so that every term of alpha2 matters.
void perturbWeights(NnarcDcController& c) {
  auto& f2 = const_cast<RbfNetwork<2>&>(c.f2Net());
  for (int j = 0; j < f2.neurons(); ++j) f2.setWeight(j, 0.3 * std::sin(0.37 * j));
  auto& b2 = const_cast<RbfNetwork<1>&>(c.b2Net());
  for (int j = 0; j < b2.neurons(); ++j) b2.setWeight(j, 0.8 + 0.5 * std::cos(0.9 * j));
}

}  // namespace

TEST(NnarcDc, Alpha2DerivativesMatchCentralDifferences) {
  NnarcDcController c{NominalModel{}};
  c.reset(Measurement{0.0, 0.0, 0.0});
  perturbWeights(c);
  const double z1 = 2e-4, z2 = -3e-3, in = 1e-5, t = 0.7;
  const auto a = c.alpha2(z1, z2, in, sineRef(t));
  ASSERT_GT(a.b2_hat, NominalModel{}.b2_min);  // not clamped: db2/dt matters
  const auto val = [&](double e1, double e2, double i, double tt) {
    return c.alpha2(e1, e2, i, sineRef(tt)).value;
  };
  const double h1 = 1e-7, h2 = 1e-6, hi = 1e-8, ht = 1e-6;
  const double d_z1 = (val(z1 + h1, z2, in, t) - val(z1 - h1, z2, in, t)) / (2 * h1);
  const double d_z2 = (val(z1, z2 + h2, in, t) - val(z1, z2 - h2, in, t)) / (2 * h2);
  const double d_in = (val(z1, z2, in + hi, t) - val(z1, z2, in - hi, t)) / (2 * hi);
  const double d_t = (val(z1, z2, in, t + ht) - val(z1, z2, in, t - ht)) / (2 * ht);
  EXPECT_NEAR(a.d_z1, d_z1, 1e-5 * std::fabs(d_z1));
  EXPECT_NEAR(a.d_z2hat, d_z2, 1e-5 * std::fabs(d_z2));
  EXPECT_NEAR(a.d_int, d_in, 1e-5 * std::fabs(d_in));
  EXPECT_NEAR(a.d_t, d_t, 1e-5 * std::fabs(d_t) + 1e-9);
  EXPECT_NE(a.d_t, 0.0);
}

// d(alpha2)/dW dW/dt, the term the paper leaves out: the change of alpha2 over
// one adaptation step, at the step's own error states, divided by the period.
TEST(NnarcDc, WeightRateTermIsTheChangeOfAlpha2OverOneAdaptationStep) {
  NnarcDcParams p;
  p.f2.gamma = 0.5;
  p.b2.gamma = 0.5;
  p.nominal.u_max_V = 100.0;  // no saturation: every step adapts
  NnarcDcController c(p);
  perturbWeights(c);
  const double dt = p.nominal.period_s;
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * dt;
    const ReferenceSample r = sineRef(t);
    // Before the step: the weights that this step's alpha2 uses.
    NnarcDcController before = c;
    const ValveCommand u = c.step(
        Measurement{t, r.theta_rad + 1e-3 * std::sin(7 * t), 2e6 + 1e5 * std::sin(5 * t)}, r);
    if (k < 10 || (u.status & kStatusAdaptationFrozen) != 0u) continue;
    const NnarcDcSignals& s = c.signals();
    const double a0 = before.alpha2(s.z1, s.z2_hat, s.integral, r).value;
    const double a1 = c.alpha2(s.z1, s.z2_hat, s.integral, r).value;
    const double fd = (a1 - a0) / dt;
    EXPECT_NEAR(s.dalpha2_weights, fd, 1e-3 * std::fabs(fd) + 1e-9) << "k = " << k;
    checked += std::fabs(fd) > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(checked, 390);
}

TEST(NnarcDc, PriorsFollowTheDeclaredNominalModel) {
  NominalModel n;
  n.b2_nominal = 2.5e4;
  n.b3_nominal = 3.1e8;
  NnarcDcController c(n);
  c.step(Measurement{0.0, 0.0, 0.0}, sineRef(0.0));
  EXPECT_DOUBLE_EQ(c.estimates().b2_hat, 2.5e4);
  EXPECT_DOUBLE_EQ(c.estimates().b3_hat, 3.1e8);
  EXPECT_DOUBLE_EQ(c.signals().f2_hat, 0.0);
}

TEST(NnarcDc, EstimatesStayAboveDeclaredLowerBounds) {
  NnarcDcParams p;
  p.b2.initial_output = -0.9;  // the network says b2 = 0.1 nominal
  p.b3.initial_output = -0.9;
  p.b2.w_min = -100.0;
  p.b3.w_min = -100.0;
  NnarcDcController c(p);
  const ValveCommand cmd = c.step(Measurement{0.0, 0.01, 1e5}, sineRef(0.0));
  EXPECT_TRUE(std::isfinite(cmd.u_V));
  EXPECT_DOUBLE_EQ(c.estimates().b2_hat, p.nominal.b2_min);
  EXPECT_DOUBLE_EQ(c.estimates().b3_hat, p.nominal.b3_min);
}

TEST(NnarcDc, KinematicFlowIsFedForwardOnTheReferenceRate) {
  NnarcDcController c{NominalModel{}};
  const ReferenceSample r = sineRef(0.3);
  c.step(Measurement{0.0, r.theta_rad, 0.0}, r);
  EXPECT_DOUBLE_EQ(c.signals().q_kinematic,
                   NominalModel{}.displacement_m3_per_rad * r.dtheta_rad_s);
}

// The integral and the weights share the skeleton's anti-windup: both hold
// while the valve is saturated; with adapt = false only the weights hold.
TEST(NnarcDc, IntegralAndWeightsHoldWhileSaturated) {
  NnarcDcParams p;
  p.nominal.u_max_V = 1e-6;  // every command saturates
  NnarcDcController c(p);
  const double w = c.f2Net().weight(40);
  for (int k = 0; k < 50; ++k) {
    const double t = k * p.nominal.period_s;
    const ValveCommand u = c.step(Measurement{t, 0.2, 0.0}, sineRef(t));
    EXPECT_TRUE(u.status & kStatusSaturated);
    EXPECT_TRUE(u.status & kStatusAdaptationFrozen);
  }
  EXPECT_EQ(c.signals().integral, 0.0);
  EXPECT_EQ(c.f2Net().weight(40), w);

  p.nominal.u_max_V = 1e3;  // never saturates
  NnarcDcParams off = p;
  off.adapt = false;
  NnarcDcController on_c(p), off_c(off);
  for (int k = 0; k < 50; ++k) {
    const double t = k * p.nominal.period_s;
    const Measurement m{t, sineRef(t).theta_rad + 1e-4, 1e5};
    on_c.step(m, sineRef(t));
    off_c.step(m, sineRef(t));
  }
  EXPECT_GT(off_c.signals().integral, 0.0);  // the integral runs with adapt off
  EXPECT_EQ(off_c.f2Net().weight(40), w);
  EXPECT_NE(on_c.f2Net().weight(40), w);
}

// Beyond the learning zone's edge e_L (a start-up step, a fault's recovery)
// the learning signals saturate: two errors beyond it teach the networks and
// the integral exactly the same, one inside it teaches them its own amount.
TEST(NnarcDc, LearningSignalsSaturateAtTheZoneEdge) {
  NnarcDcParams p;
  p.nominal.u_max_V = 1e3;  // never saturates
  p.learn_error_rad = 1e-3;
  const auto run = [&](double error) {
    NnarcDcController c(p);
    for (int k = 0; k < 3; ++k) {
      const double t = k * p.nominal.period_s;
      const ValveCommand u = c.step(Measurement{t, sineRef(t).theta_rad + error, 1e5}, sineRef(t));
      EXPECT_FALSE(u.status & kStatusAdaptationFrozen);
    }
    return c;
  };
  const NnarcDcController far1 = run(2e-3), far2 = run(5e-3), near = run(5e-4);
  const double dt = p.nominal.period_s;
  // The integral after the second and third samples (the first only primes it).
  EXPECT_DOUBLE_EQ(far1.signals().integral, 2 * dt * p.learn_error_rad);
  EXPECT_DOUBLE_EQ(far2.signals().integral, far1.signals().integral);
  EXPECT_DOUBLE_EQ(near.signals().integral, 2 * dt * 5e-4);
  EXPECT_EQ(far1.f2Net().weight(40), far2.f2Net().weight(40));
  EXPECT_EQ(far1.b2Net().weight(4), far2.b2Net().weight(4));
  EXPECT_NE(near.f2Net().weight(40), far1.f2Net().weight(40));
  EXPECT_NE(far1.f2Net().weight(40), NnarcDcController(p).f2Net().weight(40));
}

// The observer runs on the tracking error: for an arm that follows the
// reference with a known error e(t) = a sin(w t), z2_hat converges to de/dt.
TEST(NnarcDc, ErrorObserverEstimatesTheRateError) {
  NominalModel n;
  n.observer.epsilon_s = 1e-3;
  NnarcDcController c(n);
  const double a = 1e-3, w = 3.0;
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * n.period_s;
    const ReferenceSample r = sineRef(t);
    // (a varying pressure: a constant one would trip the guard's frozen-sensor check)
    c.step(Measurement{t, r.theta_rad + a * std::sin(w * t), 1e6 * std::sin(2 * t)}, r);
    if (t > 0.05) worst = std::max(worst, std::fabs(c.signals().z2_hat - a * w * std::cos(w * t)));
  }
  // Linear observer, poles at -1/eps: the lag error is ~ 2 eps |e''| = 2 eps a w^2.
  EXPECT_LT(worst, 3.0 * n.observer.epsilon_s * a * w * w);
  EXPECT_GT(worst, 0.0);
}

TEST(NnarcDc, RejectsBadGains) {
  NnarcDcParams p;
  p.lambda = 0.0;
  EXPECT_THROW(NnarcDcController{p}, std::invalid_argument);
  p = NnarcDcParams{};
  p.lambda_i = -1.0;
  EXPECT_THROW(NnarcDcController{p}, std::invalid_argument);
}

// Closed loop, the paper's scenario with nnarc_dc's compiled-in defaults: it
// tracks an order of magnitude better than the paper's controller (1.05e-5).
TEST(NnarcDc, PaperScenarioTracksBelowTwoMicroradians) {
  Scenario sc = loadScenarioFile(std::string(HYDROARC_SOURCE_DIR) + "/configs/paper.toml");
  sc.controller.type = ControllerType::kNnarcDc;
  const Recording rec = simulateScenario(sc);
  const RunSummary s = summarize(rec, sc.simulation.window_start_s);
  EXPECT_FALSE(diverged(s));
  EXPECT_LT(s.rms_error_rad, 2e-6);
  EXPECT_LT(s.u_total_variation_V_per_s, 1.0);
  EXPECT_EQ(s.saturated_fraction, 0.0);
}

// The step-2 cross term is -c b2_hat s / b3_hat in q: halving c adds back half
// of it, and nothing else changes (adaptation off, so the states stay equal).
TEST(NnarcDc, CouplingScalesOnlyTheCrossTerm) {
  NnarcDcParams p;
  p.adapt = false;
  NnarcDcParams half = p;
  half.coupling = 0.5;
  NnarcDcController a(p), b(half);
  for (int k = 0; k < 20; ++k) {
    const double t = k * p.nominal.period_s;
    const Measurement m{t, sineRef(t).theta_rad + 2e-4 * std::sin(40 * t), 2e6};
    a.step(m, sineRef(t));
    b.step(m, sineRef(t));
    const NnarcDcSignals& sa = a.signals();
    EXPECT_DOUBLE_EQ(b.signals().s, sa.s);
    EXPECT_NEAR(b.signals().q - sa.q, 0.5 * sa.b2_hat * sa.s / sa.b3_hat,
                1e-12 * std::fabs(sa.q) + 1e-18);
  }
}

// d(alpha2)/dt as the step forms it is the sum of its documented terms, with
// the partials of alpha2() at the step's own states and pre-step weights and
// dz2_hat from an observer fed the same errors:
//   dalpha2 = d_t + d_z1 z2_hat + d_z2hat dz2_hat + d_int clip(z1) + dalpha2_w,
// and alpha3a, q follow eq. 31 with the kinematic flow on the reference rate.
// Every term is non-negligible on some sample, so a dropped term shows.
TEST(NnarcDc, DAlpha2IsTheSumOfItsDocumentedTerms) {
  NnarcDcParams p;
  p.f2.gamma = 0.5;
  p.b2.gamma = 0.5;
  p.nominal.u_max_V = 100.0;  // no saturation: every step adapts
  NnarcDcController c(p);
  c.reset(Measurement{});
  perturbWeights(c);
  const double T = p.nominal.period_s;
  HighGainObserver obs(p.nominal.observer, T);
  double biggest[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 2000; ++k) {
    const double t = k * T;
    const ReferenceSample r = sineRef(t);
    const Measurement m{t, r.theta_rad + 2e-3 * std::sin(30 * t) + 1e-3,
                        2e6 + 1e5 * std::sin(5 * t)};
    const double z1 = m.theta_rad - r.theta_rad;
    if (k == 0) obs.reset(z1);
    const RateEstimate e = obs.step(z1, T);
    NnarcDcController before = c;
    c.step(m, r);
    const NnarcDcSignals& s = c.signals();
    const auto a = before.alpha2(s.z1, s.z2_hat, s.integral, r);
    ASSERT_EQ(a.value, s.alpha2) << "k = " << k;
    ASSERT_EQ(s.z2_hat, e.omega_hat) << "k = " << k;
    const double zl = std::clamp(z1, -p.learn_error_rad, p.learn_error_rad);
    const double terms[5] = {a.d_t, a.d_z1 * s.z2_hat, a.d_z2hat * e.domega_hat, a.d_int * zl,
                             s.dalpha2_weights};
    double sum = 0.0, mag = 0.0;
    for (double x : terms) sum += x, mag += std::fabs(x);
    ASSERT_NEAR(s.dalpha2, sum, 1e-13 * mag) << "k = " << k;
    if (k > 50)
      for (int i = 0; i < 5; ++i) biggest[i] = std::max(biggest[i], std::fabs(terms[i]) / mag);
    const double cross = p.coupling * s.b2_hat * s.s;
    ASSERT_NEAR(s.alpha3a * s.b3_hat, s.dalpha2 - s.f3_hat - cross,
                1e-12 * (std::fabs(s.dalpha2) + std::fabs(s.f3_hat) + std::fabs(cross)));
    ASSERT_DOUBLE_EQ(s.q_kinematic, p.nominal.displacement_m3_per_rad * r.dtheta_rad_s);
    ASSERT_NEAR(s.q, s.q_kinematic + s.alpha3a - (p.k3 / p.nominal.b3_nominal) * s.z3,
                1e-12 * (std::fabs(s.q_kinematic) + std::fabs(s.alpha3a) +
                         std::fabs(p.k3 / p.nominal.b3_nominal * s.z3)));
  }
  for (int i = 0; i < 5; ++i) EXPECT_GT(biggest[i], 1e-3) << "term " << i << " never matters";
}
