#pragma once
// Linear high-gain observer for the unmeasured joint rate (paper eqs. 11-13,
// 16-19; Gong and Yao's filter), in Khalil's equivalent form on y = theta:
//   dx1_hat = x2_hat + (h1/eps) (y - x1_hat)
//   dx2_hat = (h2/eps^2) (y - x1_hat)
// s^2 + h1 s + h2 must be Hurwitz; h1 = 2, h2 = 1 puts both poles at -1/eps.
// Discretised exactly for a measurement held over each control period, so it is
// stable for every period (a forward-Euler step would need T < ~eps).

#include <Eigen/Core>

namespace hydroarc {

struct HighGainObserverParams {
  double epsilon_s = 1e-3;  ///< eps: observer time scale [s]
  double h1 = 2.0;          ///< s^2 + h1 s + h2 Hurwitz
  double h2 = 1.0;
};

struct RateEstimate {
  double theta_hat = 0.0;   ///< x1_hat [rad]
  double omega_hat = 0.0;   ///< x2_hat [rad/s]
  double domega_hat = 0.0;  ///< d(x2_hat)/dt from the observer equations [rad/s^2]
};

class HighGainObserver {
 public:
  HighGainObserver() = default;
  /// Throws std::invalid_argument for eps <= 0, a non-Hurwitz (h1, h2) or T <= 0.
  HighGainObserver(const HighGainObserverParams& params, double period_s);

  /// Starts at x1_hat = y0, x2_hat = 0 (a bumpless start at rest).
  void reset(double y0);
  /// The estimate at the current sample, given this sample's measurement y.
  RateEstimate estimate(double y) const;
  /// Propagates the filter over one period with y held (exact discretisation).
  void update(double y);

  const Eigen::Matrix2d& transition() const { return ad_; }

 private:
  HighGainObserverParams p_{};
  Eigen::Matrix2d ad_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d bd_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
};

}  // namespace hydroarc
