#pragma once
// Classical fixed-step fourth-order Runge-Kutta. The plant is stiff (hydraulic
// mode ~5.8e3 rad/s), so it is integrated with a small fixed step that is
// independent of the control period; the error order is checked in tests.

namespace hydroarc {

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
