// Parametric ARC baseline: the analytic derivative of alpha2, projection onto
// the declared bounds, anti-windup, and convergence of each estimate to the
// known value of the plant under persistent excitation.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "support.hpp"

using namespace hydroarc;
using hydroarc::test::sineRef;

namespace {

// Two tones starting at rest: theta_d = sum a_i (1 - cos(w_i t)).
ReferenceSample twoTone(double t) {
  const std::array<double, 2> a = {0.3, 0.15}, w = {2.0, 5.3};
  ReferenceSample r{};
  for (std::size_t i = 0; i < 2; ++i) {
    const double c = std::cos(w[i] * t), s = std::sin(w[i] * t);
    r.theta_rad += a[i] * (1.0 - c);
    r.dtheta_rad_s += a[i] * w[i] * s;
    r.ddtheta_rad_s2 += a[i] * w[i] * w[i] * c;
    r.d3theta_rad_s3 -= a[i] * w[i] * w[i] * w[i] * s;
  }
  return r;
}

// The swing cylinder with known values (paper values, plus a leak so that
// theta5 is not zero) under a constant load, closed with the ARC; returns the
// mean of each estimate over [t_avg, duration].
std::array<double, 5> runArc(const ArcParams& ap, const SwingCylinderParams& pp, double load_Nm,
                             double duration_s, double t_avg) {
  const SwingCylinder plant(pp);
  ArcController c(ap);
  const double T = ap.nominal.period_s;
  const int m = 10;
  const double h = T / m;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  const auto f = [&](double, const Eigen::Vector4d& v, double u) {
    const PlantState d = plant.derivative(PlantState{v(0), v(1), v(2), v(3)}, u, load_Nm);
    return Eigen::Vector4d(d.theta_rad, d.omega_rad_s, d.p_load_Pa, d.spool_V);
  };
  std::array<double, 5> mean{};
  long count = 0;
  const long n = std::lround(duration_s / T);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    const Measurement meas{t, x(0), x(2)};
    if (k == 0) c.reset(meas);
    const double u = c.step(meas, twoTone(t)).u_V;
    if (t >= t_avg) {
      for (std::size_t i = 0; i < 5; ++i) mean[i] += c.theta()[i];
      ++count;
    }
    for (int j = 0; j < m; ++j) {
      x = rk4Step([&](double tt, const Eigen::Vector4d& v) { return f(tt, v, u); }, t + j * h, x,
                  h);
    }
  }
  for (double& v : mean) v /= static_cast<double>(count);
  return mean;
}
}  // namespace

TEST(Arc, Alpha2DerivativesMatchCentralDifferences) {
  ArcParams p;
  p.damping.initial = 850.0;
  p.disturbance.initial = 1200.0;
  ArcController c(p);
  c.reset(Measurement{});
  hydroarc::test::expectAlpha2MatchesCentralDifferences(c, 1e-6, 1e-9);
}

TEST(Arc, EachEstimateConvergesToTheKnownValueUnderPersistentExcitation) {
  SwingCylinderParams pp;
  pp.leakage_m3_per_sPa = 1e-12;
  const double load = 30.0;  // N m, constant: theta3 = load / I exactly
  const double sc = 5e6;
  const double b3 = 4.0 * pp.bulk_modulus_Pa / (pp.total_volume_m3 * sc);
  const std::array<double, 5> truth = {pp.torque_arm_m * pp.ram_area_m2 * sc / pp.inertia_kgm2,
                                       pp.viscous_Nms_per_rad / pp.inertia_kgm2,
                                       load / pp.inertia_kgm2, b3, b3 * pp.leakage_m3_per_sPa * sc};
  // Each law on its own: one parameter starts wrong and adapts, the others sit
  // at their true values. (Together, b2's regressor alpha2a ~ (theta_d'' +
  // theta2 x2 - theta3)/theta1 is nearly collinear with theta2's and theta3's
  // at these accelerations, and b3's, ~ x3'/b3, is tiny: README, "Comparison".)
  const std::array<double, 5> start = {6000.0, 0.0, 0.0, 0.6 * b3, 0.0};
  const std::array<double, 5> gamma = {300.0, 2000.0, 2000.0, 3e8, 300.0};
  const std::array<double, 5> left = {0.1, 0.1, 0.1, 0.3, 0.2};  // allowed remaining error
  for (std::size_t i = 0; i < 5; ++i) {
    ArcParams ap;
    const std::array<double*, 5> init = {&ap.b2.initial, &ap.damping.initial,
                                         &ap.disturbance.initial, &ap.b3.initial,
                                         &ap.leakage.initial};
    const std::array<double*, 5> gain = {&ap.b2.gamma, &ap.damping.gamma, &ap.disturbance.gamma,
                                         &ap.b3.gamma, &ap.leakage.gamma};
    for (std::size_t j = 0; j < 5; ++j) {
      *init[j] = (i == j) ? start[j] : truth[j];
      *gain[j] = (i == j) ? gamma[j] : 0.0;
    }
    const std::array<double, 5> mean = runArc(ap, pp, load, 12.0, 8.0);
    const double e0 = std::fabs(start[i] - truth[i]);
    EXPECT_LT(std::fabs(mean[i] - truth[i]), left[i] * e0)
        << "parameter " << i << ": start " << start[i] << ", mean " << mean[i] << ", true "
        << truth[i];
    for (std::size_t j = 0; j < 5; ++j) {
      if (j != i) {
        EXPECT_NEAR(mean[j], truth[j], 1e-9 * truth[j]);  // gamma 0: untouched
      }
    }
  }
}

TEST(Arc, ProjectionKeepsEveryEstimateInItsBounds) {
  ArcParams p;
  for (double* gamma :
       {&p.b2.gamma, &p.damping.gamma, &p.disturbance.gamma, &p.b3.gamma, &p.leakage.gamma})
    *gamma = 1e6;
  p.nominal.u_max_V = 1e6;  // never saturate: adaptation always on
  ArcController c(p);
  c.reset(Measurement{});
  for (int k = 0; k < 2000; ++k) {
    const double t = k * p.nominal.period_s;
    c.step(Measurement{t, 0.3 * std::sin(40.0 * t), 3e6 * std::cos(30.0 * t)}, sineRef(t));
    const auto& th = c.theta();
    ASSERT_GE(th[0], p.nominal.b2_min);
    ASSERT_LE(th[0], p.b2.max);
    ASSERT_GE(th[1], p.damping.min);
    ASSERT_LE(th[1], p.damping.max);
    ASSERT_GE(th[2], p.disturbance.min);
    ASSERT_LE(th[2], p.disturbance.max);
    ASSERT_GE(th[3], p.nominal.b3_min);
    ASSERT_LE(th[3], p.b3.max);
    ASSERT_GE(th[4], p.leakage.min);
    ASSERT_LE(th[4], p.leakage.max);
  }
}

TEST(Arc, SaturationFreezesAdaptation) {
  ArcParams p;
  p.nominal.u_max_V = 1e-3;
  ArcController c(p);
  c.reset(Measurement{});
  const auto before = c.theta();
  const ValveCommand cmd = c.step(Measurement{0.0, 0.2, 0.0}, sineRef(0.0));
  EXPECT_TRUE(cmd.status & kStatusSaturated);
  EXPECT_TRUE(cmd.status & kStatusAdaptationFrozen);
  EXPECT_EQ(c.theta(), before);
  p.nominal.u_max_V = 1e3;
  ArcController c2(p);
  c2.reset(Measurement{});
  const ValveCommand cmd2 = c2.step(Measurement{0.0, 0.2, 0.0}, sineRef(0.0));
  EXPECT_FALSE(cmd2.status & kStatusAdaptationFrozen);
  EXPECT_NE(c2.theta(), before);
}

TEST(Arc, RejectsInconsistentParameters) {
  ArcParams p;
  p.damping.initial = -1.0;  // below its lower bound 0
  EXPECT_THROW(ArcController{p}, std::invalid_argument);
  p = ArcParams{};
  p.b2.initial = 3000.0;  // below b2_min = 4000
  EXPECT_THROW(ArcController{p}, std::invalid_argument);
  p = ArcParams{};
  p.lambda = 0.0;
  EXPECT_THROW(ArcController{p}, std::invalid_argument);
}

// Step 2 with every estimate non-zero (the leakage theta5 and the disturbance
// theta3 start away from 0; adaptation off, so they stay there), against the
// header's equations: b3 alpha3a = dalpha2_c + theta5 x3 - theta1 s,
// q = A K_theta x2_hat + alpha3a - (k3/b3_min) z3, and the estimates
// f2_hat = -theta2 x2_hat + theta3, f3_hat = -theta4 A K_theta x2_hat - theta5 x3.
TEST(Arc, StepTwoAndTheEstimatesFollowTheHeadersEquations) {
  ArcParams p;
  p.adapt = false;
  p.leakage.initial = 3000.0;
  p.disturbance.initial = 500.0;
  ArcController c(p);
  const double T = p.nominal.period_s;
  c.reset(Measurement{0.0, 0.0, 0.0});
  double leak_share = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * T;
    const ReferenceSample r = test::sineRef(t);
    const Measurement m{t, r.theta_rad + 1e-3 * std::sin(40 * t), 3e6 + 1e6 * std::sin(9 * t)};
    c.step(m, r);
    const ArcSignals& s = c.signals();
    const std::array<double, 5>& th = c.theta();
    ASSERT_EQ(th[4], 3000.0);
    const double x3 = m.p_load_Pa / p.nominal.pressure_scale_Pa;
    const double x2h = s.rate.omega_hat, akt = p.nominal.displacement_m3_per_rad;
    const double terms[3] = {s.dalpha2, th[4] * x3, -th[0] * s.s_hat};
    const double mag = std::fabs(terms[0]) + std::fabs(terms[1]) + std::fabs(terms[2]);
    ASSERT_NEAR(th[3] * s.alpha3a, terms[0] + terms[1] + terms[2], 1e-12 * mag) << k;
    leak_share = std::max(leak_share, std::fabs(terms[1]) / mag);
    const double fb = (p.k3 / p.nominal.b3_min) * s.z3;
    ASSERT_NEAR(s.q, akt * x2h + s.alpha3a - fb,
                1e-12 * (std::fabs(akt * x2h) + std::fabs(s.alpha3a) + std::fabs(fb)));
    const ControllerEstimates e = c.estimates();
    ASSERT_DOUBLE_EQ(e.f2_hat, -th[1] * x2h + th[2]);
    ASSERT_DOUBLE_EQ(e.f3_hat, -th[3] * akt * x2h - th[4] * (s.z3 + s.alpha2));
    ASSERT_NEAR(s.z3 + s.alpha2, x3, 1e-15 * std::fabs(x3) + 1e-15);
  }
  EXPECT_GT(leak_share, 0.01);  // the leakage term matters on some samples
}
