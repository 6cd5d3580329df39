// NNARC controller pieces: the exact derivative of alpha2, bounds on the
// estimates, anti-windup, and that the controller only needs measurements.
#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/control/nnarc.hpp"
#include "support.hpp"

using namespace hydroarc;
using hydroarc::test::sineRef;

namespace {

NnarcController trainedController(NnarcParams p) {
  // Give the networks non-trivial weights so every term of alpha2 matters.
  NnarcController c(p);
  c.reset(Measurement{0.0, 0.0, 0.0});
  return c;
}
}  // namespace

TEST(Nnarc, Alpha2DerivativesMatchCentralDifferences) {
  for (RobustGainMode mode : {RobustGainMode::kConstant, RobustGainMode::kNonlinear}) {
    NnarcParams p;
    p.robust_gain = mode;
    p.f2.initial_output = 300.0;
    NnarcController c = trainedController(p);
    // Perturb weights deterministically so the gradients are not trivial.
    auto& f2 = const_cast<RbfNetwork<2>&>(c.f2Net());
    for (int j = 0; j < f2.neurons(); ++j) f2.setWeight(j, 0.3 * std::sin(0.37 * j));
    auto& b2 = const_cast<RbfNetwork<1>&>(c.b2Net());
    for (int j = 0; j < b2.neurons(); ++j) b2.setWeight(j, 0.8 + 0.1 * std::cos(0.9 * j));

    SCOPED_TRACE(testing::Message() << "mode " << static_cast<int>(mode));
    hydroarc::test::expectAlpha2MatchesCentralDifferences(c, 1e-5, 1e-8);
  }
}

TEST(Nnarc, EstimatesStayAboveDeclaredLowerBounds) {
  NnarcParams p;
  p.b2.initial_output = 0.0;  // network says 0: the controller must still use b2_min
  p.b3.initial_output = 0.0;
  NnarcController c(p);
  c.reset(Measurement{0.0, 0.0, 0.0});
  const ValveCommand cmd = c.step(Measurement{0.0, 0.01, 1e5}, sineRef(0.0));
  EXPECT_TRUE(std::isfinite(cmd.u_V));
  EXPECT_DOUBLE_EQ(c.estimates().b2_hat, p.nominal.b2_min);
  EXPECT_DOUBLE_EQ(c.estimates().b3_hat, p.nominal.b3_min);
}

TEST(Nnarc, SaturationFreezesAdaptation) {
  NnarcParams p;
  p.nominal.u_max_V = 1e-3;  // every command saturates
  NnarcController c(p);
  c.reset(Measurement{0.0, 0.0, 0.0});
  const double w_before = c.f2Net().weight(40);
  const ValveCommand cmd = c.step(Measurement{0.0, 0.2, 0.0}, sineRef(0.0));
  EXPECT_TRUE(cmd.status & kStatusSaturated);
  EXPECT_TRUE(cmd.status & kStatusAdaptationFrozen);
  EXPECT_DOUBLE_EQ(std::fabs(cmd.u_V), 1e-3);
  EXPECT_EQ(c.f2Net().weight(40), w_before);

  // Unsaturated, the same error moves the weights.
  p.nominal.u_max_V = 1e3;
  NnarcController c2(p);
  c2.reset(Measurement{0.0, 0.0, 0.0});
  const ValveCommand cmd2 = c2.step(Measurement{0.0, 0.2, 0.0}, sineRef(0.0));
  EXPECT_FALSE(cmd2.status & kStatusAdaptationFrozen);
  EXPECT_NE(c2.f2Net().weight(40), w_before);
}

TEST(Nnarc, AdaptOffKeepsInitialWeights) {
  NnarcParams p;
  p.adapt = false;
  NnarcController c(p);
  c.reset(Measurement{0.0, 0.0, 0.0});
  const double w = c.f2Net().weight(40);
  for (int k = 0; k < 100; ++k) {
    const double t = k * p.nominal.period_s;
    c.step(Measurement{t, 0.1, 1e5}, sineRef(t));
  }
  EXPECT_EQ(c.f2Net().weight(40), w);
}

TEST(Nnarc, FlowToVoltageInvertsTheOrificeLaw) {
  // With all networks and gains neutral the command is q / (K_q K_v sqrt(P_s - sgn(q) p_L)).
  NnarcParams p;
  NnarcController c(p);
  c.reset(Measurement{0.0, 0.0, 0.0});
  const ValveCommand cmd = c.step(Measurement{0.0, 0.05, 2e6}, sineRef(0.0));
  const double q = c.signals().q;
  const double drop =
      q > 0 ? p.nominal.supply_pressure_Pa - 2e6 : p.nominal.supply_pressure_Pa + 2e6;
  EXPECT_NEAR(cmd.u_unsat_V, q / (p.nominal.valve_gain * std::sqrt(drop)), 1e-12);
}

TEST(Nnarc, RejectsNonPositiveBounds) {
  NnarcParams p;
  p.nominal.b2_min = 0.0;
  EXPECT_THROW(NnarcController{p}, std::invalid_argument);
  p = NnarcParams{};
  p.nominal.b3_min = -1.0;
  EXPECT_THROW(NnarcController{p}, std::invalid_argument);
}

TEST(Nnarc, KinematicFeedForwardAddsTheNominalFlow) {
  // The extension adds exactly A K_theta x2_hat to q and nothing else
  // (adaptation off: otherwise a different saturation could freeze one
  // controller's learning and not the other's).
  NnarcParams p;
  p.adapt = false;
  NnarcParams q = p;
  q.kinematic_feedforward = true;
  NnarcController a(p), b(q);
  a.reset(Measurement{0.0, 0.0, 0.0});
  b.reset(Measurement{0.0, 0.0, 0.0});
  for (int k = 0; k < 50; ++k) {  // let the observer build a non-zero rate
    const double t = k * p.nominal.period_s;
    const Measurement m{t, 0.3 * t, 1e5};
    a.step(m, sineRef(t));
    b.step(m, sineRef(t));
    const double rate = b.signals().rate.omega_hat;
    EXPECT_NEAR(b.signals().q - a.signals().q, q.nominal.displacement_m3_per_rad * rate, 1e-15);
    if (k > 10) {
      EXPECT_GT(rate, 0.0);
    }
  }
}

// Each composite signal of a step equals the sum of its documented terms
// (eqs. 14, 19, 31), with every term non-negligible on some sample, so that a
// term dropped from the law shows:
//   s_hat = (x2_hat - dtheta_d) + lambda z1,  z3 = x3 - alpha2,
//   dalpha2_c = d_x1 x2_hat + d_x2hat dx2_hat + d_t,
//   b3_hat alpha3a = dalpha2_c - f3_hat - b2_hat s_hat,  q = alpha3a - (k3/b3_min) z3.
TEST(Nnarc, CompositeSignalsAreTheSumsOfTheirTerms) {
  const NominalModel nom{};
  NnarcController c(nom);
  const double T = nom.period_s;
  c.reset(Measurement{0.0, 0.0, 0.0});
  double biggest[5] = {0, 0, 0, 0, 0};  // each term's largest share of its sum
  for (int k = 0; k < 3000; ++k) {
    const double t = k * T;
    const ReferenceSample r = sineRef(t);
    const Measurement m{t, r.theta_rad + 2e-3 * std::sin(30 * t), 1e6 * std::sin(2 * t)};
    c.step(m, r);
    if (k < 50) continue;  // the observer has converged (~5 eps)
    const NnarcSignals& s = c.signals();
    const double x2h = s.rate.omega_hat, lam = c.gains().lambda;
    const double x3 = m.p_load_Pa / nom.pressure_scale_Pa;
    ASSERT_EQ(s.z1, m.theta_rad - r.theta_rad);
    ASSERT_DOUBLE_EQ(s.s_hat, (x2h - r.dtheta_rad_s) + lam * s.z1);
    ASSERT_DOUBLE_EQ(s.z3, x3 - s.alpha2);
    const double d1 = s.dalpha2_dx1 * x2h, d2 = s.dalpha2_dx2 * s.rate.domega_hat;
    const double d3 = s.dalpha2_dt;
    const double mag = std::fabs(d1) + std::fabs(d2) + std::fabs(d3);
    ASSERT_NEAR(s.dalpha2, d1 + d2 + d3, 1e-13 * mag) << "k = " << k;
    const double c1 = s.dalpha2, c2 = -s.f3_hat, c3 = -s.b2_hat * s.s_hat;
    ASSERT_NEAR(s.alpha3a * s.b3_hat, c1 + c2 + c3,
                1e-12 * (std::fabs(c1) + std::fabs(c2) + std::fabs(c3)));
    ASSERT_NEAR(s.q, s.alpha3a - (s.k3 / nom.b3_min) * s.z3,
                1e-13 * (std::fabs(s.alpha3a) + std::fabs(s.k3 / nom.b3_min * s.z3)));
    const double shares[5] = {std::fabs(d1) / mag, std::fabs(d2) / mag, std::fabs(d3) / mag,
                              std::fabs(c2) / (std::fabs(c1) + std::fabs(c2) + std::fabs(c3)),
                              std::fabs(c3) / (std::fabs(c1) + std::fabs(c2) + std::fabs(c3))};
    for (int i = 0; i < 5; ++i) biggest[i] = std::max(biggest[i], shares[i]);
  }
  for (int i = 0; i < 5; ++i) EXPECT_GT(biggest[i], 0.05) << "term " << i << " never matters";
}
