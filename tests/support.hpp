#pragma once
// Small shared pieces of the C++ tests.

#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/interface/types.hpp"

namespace hydroarc::test {

/// theta_d = a sin(w t) and its three derivatives (a = 0.5 rad, w = 1.3 rad/s
/// unless given): a smooth reference that is not the paper's frequency.
inline ReferenceSample sineRef(double t, double a = 0.5, double w = 1.3) {
  return ReferenceSample{a * std::sin(w * t), a * w * std::cos(w * t), -a * w * w * std::sin(w * t),
                         -a * w * w * w * std::cos(w * t)};
}

/// Checks a controller's analytic d(alpha2)/dx1, /dx2_hat and /dt against
/// central differences of its alpha2() at one fixed, generic point.
template <class C>
void expectAlpha2MatchesCentralDifferences(C& c, double rel_tol, double abs_tol) {
  const double x1 = 0.21, x2 = -0.4, t = 0.7, h = 1e-6;
  const auto a = c.alpha2(x1, x2, sineRef(t));
  const double dx1 =
      (c.alpha2(x1 + h, x2, sineRef(t)).value - c.alpha2(x1 - h, x2, sineRef(t)).value) / (2 * h);
  const double dx2 =
      (c.alpha2(x1, x2 + h, sineRef(t)).value - c.alpha2(x1, x2 - h, sineRef(t)).value) / (2 * h);
  const double dt =
      (c.alpha2(x1, x2, sineRef(t + h)).value - c.alpha2(x1, x2, sineRef(t - h)).value) / (2 * h);
  EXPECT_NEAR(a.d_x1, dx1, rel_tol * std::fabs(dx1) + abs_tol);
  EXPECT_NEAR(a.d_x2hat, dx2, rel_tol * std::fabs(dx2) + abs_tol);
  EXPECT_NEAR(a.d_t, dt, rel_tol * std::fabs(dt) + abs_tol);
}

}  // namespace hydroarc::test
