#pragma once
// Classical fixed-step fourth-order Runge-Kutta. The plant is stiff (hydraulic
// mode ~5.8e3 rad/s), so it is integrated with a small fixed step that is
// independent of the control period; the error order is checked in tests.

#include <complex>

namespace hydroarc {

/// RK4's amplification factor R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 for
/// dx/dt = lambda x, z = h lambda: the step is stable where |R(z)| <= 1
/// (the imaginary axis up to |z| = 2.83, the real axis down to -2.79).
inline bool rk4Stable(std::complex<double> z) {
  const std::complex<double> r = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
  return std::abs(r) <= 1.0;
}

/// One RK4 step of dx/dt = f(t, x) from t to t + h. X must support X + X and
/// double * X (Eigen fixed-size vectors do, without allocation).
template <class X, class F>
X rk4Step(const F& f, double t, const X& x, double h) {
  const X k1 = f(t, x);
  const X k2 = f(t + 0.5 * h, X(x + (0.5 * h) * k1));
  const X k3 = f(t + 0.5 * h, X(x + (0.5 * h) * k2));
  const X k4 = f(t + h, X(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace hydroarc
