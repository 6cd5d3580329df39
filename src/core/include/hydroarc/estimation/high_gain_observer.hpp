#pragma once
// Linear high-gain observer for the unmeasured joint rate (paper eqs. 11-13,
// 16-19; Gong and Yao's filter), in Khalil's equivalent form on y = theta:
//   dx1_hat = x2_hat + (h1/eps) (y - x1_hat)
//   dx2_hat = (h2/eps^2) (y - x1_hat)
// s^2 + h1 s + h2 must be Hurwitz; h1 = 2, h2 = 1 puts both poles at -1/eps.
// Discretised exactly for a measurement that moves linearly between samples
// (first-order hold, causal: the interval [t_{k-1}, t_k] is integrated once y_k
// has arrived). It is stable for every period (forward Euler needs T < ~eps),
// and, unlike a zero-order hold, it adds no T/2 delay: with eps^2 y'' as small
// as the continuous error y - x1_hat is, a half-sample lag would dominate
// dx2_hat = (h2/eps^2)(y - x1_hat), which the controller uses in d(alpha2)/dt.

#include <Eigen/Core>

#include "hydroarc/params/param.hpp"

namespace hydroarc {

// Keys observer.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_OBSERVER_PARAMS(X)                                                       \
  X(double, epsilon_s, 1e-3, above(0.0, 1.0), "s", "notes",                               \
    "high-gain observer time scale eps (poles at -1/eps with h1=2, h2=1)")                \
  X(double, h1, 2.0, above(0.0, 1e3), "", "notes", "observer polynomial s^2 + h1 s + h2") \
  X(double, h2, 1.0, above(0.0, 1e3), "", "notes", "observer polynomial s^2 + h1 s + h2")

struct HighGainObserverParams {
  HYDROARC_PARAMS(HighGainObserverParams, HYDROARC_OBSERVER_PARAMS)
};

struct RateEstimate {
  double theta_hat = 0.0;   ///< x1_hat [rad]
  double omega_hat = 0.0;   ///< x2_hat [rad/s]
  double domega_hat = 0.0;  ///< d(x2_hat)/dt from the observer equations [rad/s^2]
};

class HighGainObserver {
 public:
  HighGainObserver() = default;
  /// Throws ConfigError (a std::invalid_argument) for a value outside its
  /// observer.* range (eps, h1, h2 > 0: Hurwitz) or T <= 0.
  HighGainObserver(const HighGainObserverParams& params, double period_s);

  /// Starts at x1_hat = y0, x2_hat = 0 (a bumpless start at rest).
  void reset(double y0);
  /// Integrates the filter from the previous sample to this one (y linear in
  /// between) and returns the estimate at this sample. The first call after
  /// reset() only returns the initial estimate.
  RateEstimate step(double y);
  /// The same for an interval dt that may differ from the period (sample-time
  /// jitter): the exact transition when dt == period, otherwise RK4 sub-steps of
  /// at most eps/4 on the same first-order-hold input (no heap).
  RateEstimate step(double y, double dt);

  const Eigen::Matrix2d& transition() const { return ad_; }

 private:
  HighGainObserverParams p_{};
  double period_s_ = 0.0;
  RateEstimate estimateAt(double y) const;
  Eigen::Matrix2d ad_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d b0_ = Eigen::Vector2d::Zero();  ///< input at the interval start
  Eigen::Vector2d b1_ = Eigen::Vector2d::Zero();  ///< input increment over the interval
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  double y_prev_ = 0.0;
  bool primed_ = false;
};

}  // namespace hydroarc
