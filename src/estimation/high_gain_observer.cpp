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
  // x[k+1] = e^{aT} x[k] + a^{-1} (e^{aT} - I) b y[k]  (zero-order hold on y).
  ad_ = (a * period_s).exp();
  bd_ = a.inverse() * (ad_ - Eigen::Matrix2d::Identity()) * b;
}

void HighGainObserver::reset(double y0) { x_ = Eigen::Vector2d(y0, 0.0); }

RateEstimate HighGainObserver::estimate(double y) const {
  RateEstimate r;
  r.theta_hat = x_(0);
  r.omega_hat = x_(1);
  r.domega_hat = p_.h2 / (p_.epsilon_s * p_.epsilon_s) * (y - x_(0));
  return r;
}

void HighGainObserver::update(double y) { x_ = ad_ * x_ + bd_ * y; }

}  // namespace hydroarc
