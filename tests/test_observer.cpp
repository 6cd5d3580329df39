// High-gain observer (eqs. 11-13, 16-19) against analytic behaviour.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "hydroarc/estimation/high_gain_observer.hpp"

using namespace hydroarc;

namespace {
// Max |omega_hat - dy/dt| over t in [t0, t1] for y = sin(2 t).
double sineRateError(double eps, double T) {
  HighGainObserver obs(HighGainObserverParams{eps, 2.0, 1.0}, T);
  obs.reset(0.0);
  double worst = 0.0;
  for (long k = 0; static_cast<double>(k) * T < 3.0; ++k) {
    const double t = static_cast<double>(k) * T;
    const double y = std::sin(2.0 * t);
    const RateEstimate e = obs.step(y);
    if (t > 1.0) worst = std::max(worst, std::fabs(e.omega_hat - 2.0 * std::cos(2.0 * t)));
  }
  return worst;
}
}  // namespace

TEST(HighGainObserver, RampAccelerationGivesTheAnalyticLag) {
  // y = t^2 (acceleration a = 2): in steady state the continuous observer lags
  // by x2 - x2_hat = a h1 eps / h2, and y - x1_hat = a eps^2 / h2. The
  // first-order hold is exact for a linear y and adds only O(T^2) here.
  const double eps = 1e-3, T = 1e-4, a = 2.0;
  HighGainObserver obs(HighGainObserverParams{eps, 2.0, 1.0}, T);
  obs.reset(0.0);
  RateEstimate e{};
  double t = 0.0;
  for (long k = 0; k <= 1000; ++k) {
    t = static_cast<double>(k) * T;
    e = obs.step(t * t);
  }
  const double lag = 2.0 * t - e.omega_hat;
  EXPECT_NEAR(lag, a * 2.0 * eps, 1e-3 * a * eps);
  EXPECT_NEAR(e.domega_hat, a, 1e-3 * a);  // dx2_hat = (h2/eps^2)(y - x1_hat) = y''
}

TEST(HighGainObserver, ErrorShrinksWithEpsilon) {
  const double T = 1e-5;
  const double e1 = sineRateError(4e-3, T);
  const double e2 = sineRateError(2e-3, T);
  const double e3 = sineRateError(1e-3, T);
  EXPECT_LT(e2, 0.6 * e1);
  EXPECT_LT(e3, 0.6 * e2);
  // Leading term: 2 eps * max|y''| = 2 eps * 4.
  EXPECT_NEAR(e3, 8.0 * 1e-3, 0.2 * 8.0 * 1e-3);
}

TEST(HighGainObserver, ExactDiscretisationStableForLongPeriods) {
  // Forward Euler would diverge at T = 10 eps; the exact transition has both
  // eigenvalues at exp(-T/eps) for h1 = 2, h2 = 1.
  const double eps = 1e-4, T = 1e-3;
  HighGainObserver obs(HighGainObserverParams{eps, 2.0, 1.0}, T);
  const Eigen::Vector2cd ev = obs.transition().eigenvalues();
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(std::abs(ev(i)), std::exp(-T / eps), 1e-6);
}

TEST(HighGainObserver, RejectsBadParameters) {
  EXPECT_THROW(HighGainObserver(HighGainObserverParams{0.0, 2.0, 1.0}, 1e-4),
               std::invalid_argument);
  EXPECT_THROW(HighGainObserver(HighGainObserverParams{1e-3, -1.0, 1.0}, 1e-4),
               std::invalid_argument);
  EXPECT_THROW(HighGainObserver(HighGainObserverParams{1e-3, 2.0, 1.0}, 0.0),
               std::invalid_argument);
}

// The irregular-interval path (step(y, dt): RK4 substeps on the linearly
// interpolated input) against the exact first-order-hold discretisation of the
// same observer built for that interval. Non-default h1, h2 (poles -1/eps and
// -2/eps) so that gains swapped or mis-scaled change the answer.
TEST(HighGainObserver, IrregularIntervalFollowsTheExactDiscretisation) {
  const double eps = 1e-3, T = 1e-4;
  const HighGainObserverParams p{eps, 3.0, 2.0};
  for (const double dt : {0.4 * T, 1.5 * T, 3.0 * T}) {
    HighGainObserver irregular(p, T), exact(p, dt);
    irregular.reset(0.0);
    exact.reset(0.0);
    RateEstimate a{}, b{};
    double worst = 0.0, scale = 0.0, worst_theta = 0.0;
    for (long k = 0; k < static_cast<long>(0.05 / dt); ++k) {
      const double t = static_cast<double>(k) * dt;
      const double y = std::sin(20.0 * t) + 0.3 * t * t;
      a = irregular.step(y, dt);
      b = exact.step(y);
      worst = std::max(worst, std::fabs(a.omega_hat - b.omega_hat));
      scale = std::max(scale, std::fabs(b.omega_hat));
      worst_theta = std::max(worst_theta, std::fabs(a.theta_hat - b.theta_hat));
    }
    // Measured: at most 3e-5 of the rate's scale, 6e-7 rad, 8e-5 relative on
    // dx2_hat (RK4 with one substep of z = 2 dt / eps); a gain swapped or
    // mis-scaled gives errors of order one.
    EXPECT_LT(worst, 1e-4 * scale) << "dt = " << dt;
    EXPECT_LT(worst_theta, 2e-6) << "dt = " << dt;
    EXPECT_NEAR(a.domega_hat, b.domega_hat, 3e-4 * std::fabs(b.domega_hat)) << "dt = " << dt;
  }
}

// On a ramp of acceleration a, the continuous observer's steady lag is
// x2 - x2_hat = a h1 eps / h2 and y - x1_hat = a eps^2 / h2, whatever the
// sampling: intervals alternating between 0.6 T and 1.4 T (the irregular path
// on every sample) give them to within the linear interpolation of t^2.
TEST(HighGainObserver, IrregularIntervalsKeepTheAnalyticRampLag) {
  const double eps = 1e-3, T = 1e-4, a = 2.0, h1 = 3.0, h2 = 2.0;
  HighGainObserver obs(HighGainObserverParams{eps, h1, h2}, T);
  obs.reset(0.0);
  double t = 0.0;
  RateEstimate e{};
  for (long k = 0; t < 0.03; ++k) {
    t += (k % 2 == 0) ? 0.6 * T : 1.4 * T;
    e = obs.step(0.5 * a * t * t, (k % 2 == 0) ? 0.6 * T : 1.4 * T);
  }
  EXPECT_NEAR(a * t - e.omega_hat, a * h1 * eps / h2, 1e-3 * a * h1 * eps / h2);
  EXPECT_NEAR(0.5 * a * t * t - e.theta_hat, a * eps * eps / h2, 1e-2 * a * eps * eps / h2);
  EXPECT_NEAR(e.domega_hat, a, 1e-2 * a);  // (h2/eps^2)(y - x1_hat) = y''
}
