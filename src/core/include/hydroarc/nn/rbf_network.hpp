#pragma once
// Gaussian radial-basis-function network on a tensor grid of centres (paper
// eqs. 1-2) with on-line weights bounded by projection (eq. 40).
//
// Fixed capacity, no heap: storage is sized at compile time for at most
// kMaxCentresPerAxis centres on each of D axes; the grid actually used is set at
// construction. Because the centres form a grid and the widths are per axis,
// phi_j(x) = prod_d exp(-(x_d - c_{d,i_d})^2 / (2 sigma_d^2)) is separable: one
// evaluation costs sum_d n_d exponentials instead of prod_d n_d.

#include <array>
#include <cstddef>
#include <string>

namespace hydroarc {

inline constexpr int kMaxCentresPerAxis = 16;

struct RbfAxis {
  double min = -1.0;  ///< first centre
  double max = 1.0;   ///< last centre
  int centres = 5;    ///< number of centres, 2..kMaxCentresPerAxis
};

template <int D>
struct RbfNetworkParams {
  std::array<RbfAxis, D> axes{};
  /// sigma_d = width_factor * (grid spacing on axis d).
  double width_factor = 1.0;
  /// Network output = output_scale * W^T phi, so weights are O(1) (design notes s. 2).
  double output_scale = 1.0;
  double w_min = -10.0;  ///< projection bounds on every weight (eq. 40)
  double w_max = 10.0;
  double gamma = 1.0;           ///< adaptation gain Gamma (units depend on the law)
  double initial_output = 0.0;  ///< the network starts as this constant (fitted at centres)
};

/// Rate after the projection of eq. 40 (typo fixed: second case is the lower
/// bound): zero if it would push the weight past w_max or below w_min.
inline double projectRate(double w, double rate, double w_min, double w_max) {
  if (w >= w_max && rate > 0.0) return 0.0;
  if (w <= w_min && rate < 0.0) return 0.0;
  return rate;
}

/// Value and input gradient of the network output at the last evaluated point.
template <int D>
struct RbfOutput {
  double value = 0.0;
  std::array<double, D> grad{};
};

template <int D>
class RbfNetwork {
  static_assert(D == 1 || D == 2, "RbfNetwork supports 1 or 2 inputs");

 public:
  static constexpr int kMaxNeurons =
      D == 1 ? kMaxCentresPerAxis : kMaxCentresPerAxis * kMaxCentresPerAxis;

  RbfNetwork() = default;
  /// Throws std::invalid_argument with the offending value on a bad grid.
  explicit RbfNetwork(const RbfNetworkParams<D>& params);

  /// Evaluates output and gradient at x; keeps phi(x) for adapt().
  RbfOutput<D> evaluate(const std::array<double, D>& x);

  /// One Euler step of dW/dt = Proj(gamma * phi * signal) with the phi of the
  /// last evaluate(). A weight is committed only if finite, then kept in
  /// [w_min, w_max] (the discrete step could overshoot the bound).
  void adapt(double signal, double dt);

  /// Sets every weight to make the output the constant `value` at the centres.
  void fitConstant(double value);

  int neurons() const { return neurons_; }
  int centres(int axis) const { return n_[static_cast<std::size_t>(axis)]; }
  double centre(int axis, int i) const;
  double sigma(int axis) const { return sigma_[static_cast<std::size_t>(axis)]; }
  const RbfNetworkParams<D>& params() const { return p_; }
  double weight(int j) const { return w_[static_cast<std::size_t>(j)]; }
  void setWeight(int j, double w) { w_[static_cast<std::size_t>(j)] = w; }
  double phi(int j) const { return phi_[static_cast<std::size_t>(j)]; }

 private:
  RbfNetworkParams<D> p_{};
  std::array<int, D> n_{};
  std::array<double, D> lo_{};
  std::array<double, D> step_{};
  std::array<double, D> sigma_{};
  int neurons_ = 0;
  std::array<double, kMaxNeurons> w_{};
  std::array<double, kMaxNeurons> phi_{};
};

extern template class RbfNetwork<1>;
extern template class RbfNetwork<2>;

}  // namespace hydroarc
