#include "hydroarc/nn/rbf_network.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hydroarc {
namespace {

// Solves G v = 1 for the 1-D Gaussian interpolation matrix of one axis.
Eigen::VectorXd unitInterpolationWeights(int n, double step, double sigma) {
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double d = static_cast<double>(i - j) * step;
      g(i, j) = std::exp(-d * d / (2.0 * sigma * sigma));
    }
  }
  return g.ldlt().solve(Eigen::VectorXd::Ones(n));
}

}  // namespace

template <int D>
RbfNetwork<D>::RbfNetwork(const RbfNetworkParams<D>& params) : p_(params) {
  // The same checks as the scenario's (controller.<net>.*), with the inputs unnamed.
  checkParams(NamedRbfNetworkParams<D, UnnamedInputs<D>>{p_}, KeyPath{});
  neurons_ = 1;
  for (int d = 0; d < D; ++d) {
    const auto k = static_cast<std::size_t>(d);
    const RbfAxis& a = p_.axes[k];
    n_[k] = a.centres;
    lo_[k] = a.min;
    step_[k] = (a.max - a.min) / static_cast<double>(a.centres - 1);
    sigma_[k] = p_.width_factor * step_[k];
    neurons_ *= a.centres;
  }
  fitConstant(p_.initial_output);
}

template <int D>
double RbfNetwork<D>::centre(int axis, int i) const {
  const auto k = static_cast<std::size_t>(axis);
  return lo_[k] + static_cast<double>(i) * step_[k];
}

template <int D>
RbfOutput<D> RbfNetwork<D>::evaluate(const std::array<double, D>& x) {
  // Per-axis factors g_d(i) and their x_d-derivatives dg_d(i).
  std::array<std::array<double, kMaxCentresPerAxis>, D> g{};
  std::array<std::array<double, kMaxCentresPerAxis>, D> dg{};
  for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) {
    const double inv_s2 = 1.0 / (sigma_[d] * sigma_[d]);
    for (int i = 0; i < n_[d]; ++i) {
      const auto ki = static_cast<std::size_t>(i);
      const double e = x[d] - (lo_[d] + static_cast<double>(i) * step_[d]);
      g[d][ki] = std::exp(-0.5 * e * e * inv_s2);
      dg[d][ki] = -e * inv_s2 * g[d][ki];
    }
  }
  RbfOutput<D> out;
  if constexpr (D == 1) {
    double y = 0.0, dy = 0.0;
    for (int i = 0; i < n_[0]; ++i) {
      const auto ki = static_cast<std::size_t>(i);
      phi_[ki] = g[0][ki];
      y += w_[ki] * g[0][ki];
      dy += w_[ki] * dg[0][ki];
    }
    out.value = p_.output_scale * y;
    out.grad[0] = p_.output_scale * dy;
  } else {
    // j = i0 + n0 * i1. Sum over i0 first: row sums give value and both gradients.
    double y = 0.0, dy0 = 0.0, dy1 = 0.0;
    const int n0 = n_[0];
    for (int i1 = 0; i1 < n_[1]; ++i1) {
      const auto k1 = static_cast<std::size_t>(i1);
      double row = 0.0, drow = 0.0;
      for (int i0 = 0; i0 < n0; ++i0) {
        const auto k0 = static_cast<std::size_t>(i0);
        const auto j = static_cast<std::size_t>(i0 + n0 * i1);
        phi_[j] = g[0][k0] * g[1][k1];
        row += w_[j] * g[0][k0];
        drow += w_[j] * dg[0][k0];
      }
      y += row * g[1][k1];
      dy0 += drow * g[1][k1];
      dy1 += row * dg[1][k1];
    }
    out.value = p_.output_scale * y;
    out.grad[0] = p_.output_scale * dy0;
    out.grad[1] = p_.output_scale * dy1;
  }
  return out;
}

template <int D>
void RbfNetwork<D>::adapt(double signal, double dt) {
  for (int j = 0; j < neurons_; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double rate = projectRate(w_[k], p_.gamma * phi_[k] * signal, p_.w_min, p_.w_max);
    const double next = w_[k] + dt * rate;
    // PX4-style: commit only a finite value, then keep it inside the bounds.
    if (std::isfinite(next)) w_[k] = std::clamp(next, p_.w_min, p_.w_max);
  }
}

template <int D>
void RbfNetwork<D>::fitConstant(double value) {
  w_.fill(0.0);
  if (value == 0.0) return;
  // The interpolation matrix of a tensor grid is the Kronecker product of the
  // per-axis matrices, so W = (value/scale) * (v_0 (x) v_1).
  std::array<Eigen::VectorXd, D> v;
  for (int d = 0; d < D; ++d) {
    const auto k = static_cast<std::size_t>(d);
    v[k] = unitInterpolationWeights(n_[k], step_[k], sigma_[k]);
  }
  const double c = value / p_.output_scale;
  for (int j = 0; j < neurons_; ++j) {
    int rest = j;
    double wj = c;
    for (int d = 0; d < D; ++d) {
      const auto k = static_cast<std::size_t>(d);
      wj *= v[k](rest % n_[k]);
      rest /= n_[k];
    }
    w_[static_cast<std::size_t>(j)] = std::clamp(wj, p_.w_min, p_.w_max);
  }
}

template class RbfNetwork<1>;
template class RbfNetwork<2>;

}  // namespace hydroarc
