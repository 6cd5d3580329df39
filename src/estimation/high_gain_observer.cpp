#include "hydroarc/estimation/high_gain_observer.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace hydroarc {

HighGainObserver::HighGainObserver(const HighGainObserverParams& params, double period_s)
    : p_(params) {
  if (!(p_.epsilon_s > 0.0) || !std::isfinite(p_.epsilon_s)) {
    throw std::invalid_argument("observer epsilon_s = " + std::to_string(p_.epsilon_s) +
                                ", allowed > 0");
  }
  if (!(p_.h1 > 0.0 && p_.h2 > 0.0)) {
    throw std::invalid_argument("observer h1, h2 must be > 0 for s^2 + h1 s + h2 to be Hurwitz");
  }
  if (!(period_s > 0.0)) throw std::invalid_argument("observer period must be > 0");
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
  RateEstimate r;
  r.theta_hat = x_(0);
  r.omega_hat = x_(1);
  r.domega_hat = p_.h2 / (p_.epsilon_s * p_.epsilon_s) * (y - x_(0));
  return r;
}

}  // namespace hydroarc
