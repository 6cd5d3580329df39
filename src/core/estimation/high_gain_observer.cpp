#include "hydroarc/estimation/high_gain_observer.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace hydroarc {

HighGainObserver::HighGainObserver(const HighGainObserverParams& params, double period_s)
    : p_(params), period_s_(period_s) {
  checkParams(p_, KeyPath{"observer.", ""});
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw ConfigError("simulation.control_period_s", formatDouble(period_s), "a finite number > 0");
  }
  const double e = p_.epsilon_s;
  Eigen::Matrix2d a;
  a << -p_.h1 / e, 1.0, -p_.h2 / (e * e), 0.0;
  const Eigen::Vector2d b(p_.h1 / e, p_.h2 / (e * e));
  // First-order hold: y(t) = y_{k-1} + (y_k - y_{k-1}) (t - t_{k-1})/T. The
  // augmented system [x; y; dy] with d(dy) = 0 gives, from one exponential,
  // x_k = Ad x_{k-1} + G0 y_{k-1} + G1 (y_k - y_{k-1}) / T.
  Eigen::Matrix4d f = Eigen::Matrix4d::Zero();
  f.block<2, 2>(0, 0) = a;
  f.block<2, 1>(0, 2) = b;
  f(2, 3) = 1.0;
  const Eigen::Matrix4d phi = (f * period_s).exp();
  ad_ = phi.block<2, 2>(0, 0);
  b0_ = phi.block<2, 1>(0, 2);
  b1_ = phi.block<2, 1>(0, 3) / period_s;
}

void HighGainObserver::reset(double y0) {
  x_ = Eigen::Vector2d(y0, 0.0);
  y_prev_ = y0;
  primed_ = false;
}

RateEstimate HighGainObserver::step(double y) {
  if (primed_) x_ = ad_ * x_ + b0_ * y_prev_ + b1_ * (y - y_prev_);
  primed_ = true;
  y_prev_ = y;
  return estimateAt(y);
}

RateEstimate HighGainObserver::step(double y, double dt) {
  if (!primed_ || !(dt > 0.0) || std::fabs(dt - period_s_) <= 1e-9 * period_s_) return step(y);
  const double e = p_.epsilon_s;
  const double k1 = p_.h1 / e, k2 = p_.h2 / (e * e);
  const auto f = [&](double tau, const Eigen::Vector2d& x) {
    const double yy = y_prev_ + (y - y_prev_) * (tau / dt);
    return Eigen::Vector2d(x(1) + k1 * (yy - x(0)), k2 * (yy - x(0)));
  };
  constexpr int kMaxSub = 64;
  int n = static_cast<int>(std::ceil(dt / (0.25 * e)));
  n = n < 1 ? 1 : (n > kMaxSub ? kMaxSub : n);
  const double h = dt / static_cast<double>(n);
  for (int i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) * h;
    const Eigen::Vector2d a1 = f(tau, x_);
    const Eigen::Vector2d a2 = f(tau + 0.5 * h, x_ + 0.5 * h * a1);
    const Eigen::Vector2d a3 = f(tau + 0.5 * h, x_ + 0.5 * h * a2);
    const Eigen::Vector2d a4 = f(tau + h, x_ + h * a3);
    x_ += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
  y_prev_ = y;
  return estimateAt(y);
}

RateEstimate HighGainObserver::estimateAt(double y) const {
  RateEstimate r;
  r.theta_hat = x_(0);
  r.omega_hat = x_(1);
  r.domega_hat = p_.h2 / (p_.epsilon_s * p_.epsilon_s) * (y - x_(0));
  return r;
}

}  // namespace hydroarc
