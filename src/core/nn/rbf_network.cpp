#include "hydroarc/nn/rbf_network.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

// adapt()'s loop has an AVX2 version on x86-64 with GCC or clang (see adaptBaseline).
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__) && !defined(__AVX2__)
#define HYDROARC_RBF_AVX2 1
#else
#define HYDROARC_RBF_AVX2 0
#endif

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

// One Euler step of the projected law on n weights (adapt()): projectRate,
// the finite check and std::clamp (= min(max(next, lo), hi)) written as
// selects, so that the loop has no branch and is vectorised: the same
// operations on every weight, the same bits.
[[gnu::always_inline]] inline void adaptLoop(double* w, const double* phi, int n, double gamma,
                                             double signal, double dt, double lo,
                                             double hi) noexcept {
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double wk = w[k];
    const double raw = gamma * phi[k] * signal;
    const bool blocked = (wk >= hi && raw > 0.0) || (wk <= lo && raw < 0.0);
    const double rate = blocked ? 0.0 : raw;
    const double next = wk + dt * rate;
    const double above_lo = (next < lo) ? lo : next;
    const double clamped = (hi < above_lo) ? hi : above_lo;
    // PX4-style: commit only a finite value (|next| <= max is false for NaN and inf).
    w[k] = (std::fabs(next) <= std::numeric_limits<double>::max()) ? clamped : wk;
  }
}

// The loop compiled for the baseline target (x86-64: SSE2, two weights per
// instruction) and, on x86-64, for AVX2 (four; no FMA: -mavx2 does not enable
// it, so nothing is contracted and each lane does the baseline's operations).
void adaptBaseline(double* w, const double* phi, int n, double gamma, double signal, double dt,
                   double lo, double hi) noexcept {
  adaptLoop(w, phi, n, gamma, signal, dt, lo, hi);
}

#if HYDROARC_RBF_AVX2
[[gnu::target("avx2")]] void adaptAvx2(double* w, const double* phi, int n, double gamma,
                                       double signal, double dt, double lo, double hi) noexcept {
  adaptLoop(w, phi, n, gamma, signal, dt, lo, hi);
}

bool cpuHasAvx2() noexcept {
  __builtin_cpu_init();  // may run before the library's other initialisers
  return __builtin_cpu_supports("avx2") != 0;
}
#else
bool cpuHasAvx2() noexcept {
  return false;
}
#endif

static_assert(std::atomic<RbfLoops>::is_always_lock_free, "adapt() reads it at every sample");
std::atomic<RbfLoops> g_loops{cpuHasAvx2() ? RbfLoops::kAvx2 : RbfLoops::kBaseline};

}  // namespace

RbfLoops rbfLoops() noexcept {
  return g_loops.load(std::memory_order_relaxed);
}

bool setRbfLoops(RbfLoops loops) noexcept {
  if (loops == RbfLoops::kAvx2 && !cpuHasAvx2()) return false;
  g_loops.store(loops, std::memory_order_relaxed);
  return true;
}

void RbfAxisGrid::factors(double x, RbfAxisFactors& f) const noexcept {
  for (int i = 0; i < centres; ++i) {
    const auto ki = static_cast<std::size_t>(i);
    const double e = x - c[ki];
    f.g[ki] = std::exp(-0.5 * e * e * inv_sigma2);
    f.dg[ki] = -e * inv_sigma2 * f.g[ki];
  }
}

bool RbfAxisGrid::sameAs(const RbfAxisGrid& other) const noexcept {
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  if (centres != other.centres || bits(inv_sigma2) != bits(other.inv_sigma2)) return false;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (bits(c[i]) != bits(other.c[i])) return false;
  return true;
}

int RbfFactorCache::addGrid(const RbfAxisGrid& grid) {
  for (int k = 0; k < used_; ++k)
    if (slots_[static_cast<std::size_t>(k)].grid.sameAs(grid)) return k;
  if (used_ == kMaxSlots) throw std::length_error("RbfFactorCache: more than 8 distinct grids");
  slots_[static_cast<std::size_t>(used_)].grid = grid;
  return used_++;
}

const RbfAxisFactors& RbfFactorCache::factors(int slot, double x) noexcept {
  Slot& s = slots_[static_cast<std::size_t>(slot)];
  const auto x_bits = std::bit_cast<std::uint64_t>(x);
  if (!s.valid || s.x_bits != x_bits) {
    s.grid.factors(x, s.f);
    s.x_bits = x_bits;
    s.valid = true;
  }
  return s.f;
}

template <int D>
RbfNetwork<D>::RbfNetwork(const RbfNetworkParams<D>& params) : p_(params) {
  // The same checks as the scenario's (nnarc.<net>.*), with the inputs unnamed.
  checkParams(NamedRbfNetworkParams<D, UnnamedInputs<D>>{p_}, KeyPath{});
  neurons_ = 1;
  for (int d = 0; d < D; ++d) {
    const auto k = static_cast<std::size_t>(d);
    const RbfAxis& a = p_.axes[k];
    n_[k] = a.centres;
    lo_[k] = a.min;
    step_[k] = (a.max - a.min) / static_cast<double>(a.centres - 1);
    sigma_[k] = p_.width_factor * step_[k];
    grid_[k].centres = a.centres;
    grid_[k].inv_sigma2 = 1.0 / (sigma_[k] * sigma_[k]);
    for (int i = 0; i < a.centres; ++i) grid_[k].c[static_cast<std::size_t>(i)] = centre(d, i);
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
RbfOutput<D> RbfNetwork<D>::evaluate(const std::array<double, D>& x) noexcept {
  // Per-axis factors g_d(i) and their x_d-derivatives dg_d(i); only the first
  // n_d of each are written and read (not zeroed: this runs at every sample).
  std::array<RbfAxisFactors, D> f;
  std::array<const RbfAxisFactors*, D> fp;
  for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) {
    grid_[d].factors(x[d], f[d]);
    fp[d] = &f[d];
  }
  return evaluate(fp);
}

template <int D>
RbfOutput<D> RbfNetwork<D>::evaluate(const std::array<const RbfAxisFactors*, D>& f) noexcept {
  std::array<const double*, D> g;
  std::array<const double*, D> dg;
  for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) {
    g[d] = f[d]->g.data();
    dg[d] = f[d]->dg.data();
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
    // j = i0 + n0 * i1. Sum over i0 first: row sums give value and both
    // gradients. Each row is summed over i0 in order, as a loop over i0 per
    // row would, but all rows advance together (independent sums the compiler
    // vectorises across rows): the same operations, the same bits.
    const int n0 = n_[0];
    const int n1 = n_[1];
    for (int i1 = 0; i1 < n1; ++i1) {
      const auto k1 = static_cast<std::size_t>(i1);
      for (int i0 = 0; i0 < n0; ++i0) {
        const auto k0 = static_cast<std::size_t>(i0);
        phi_[static_cast<std::size_t>(i0 + n0 * i1)] = g[0][k0] * g[1][k1];
      }
    }
    std::array<double, kMaxCentresPerAxis> row;
    std::array<double, kMaxCentresPerAxis> drow;
    const double* g0 = g[0];
    const double* dg0 = dg[0];
    int i1 = 0;
    for (; i1 + 1 < n1; i1 += 2) {  // two rows at a time: independent sums
      const double* wa = w_.data() + static_cast<std::ptrdiff_t>(n0) * i1;
      const double* wb = wa + n0;
      double ra = 0.0, rb = 0.0, dra = 0.0, drb = 0.0;
      for (int i0 = 0; i0 < n0; ++i0) {
        ra += wa[i0] * g0[i0];
        rb += wb[i0] * g0[i0];
        dra += wa[i0] * dg0[i0];
        drb += wb[i0] * dg0[i0];
      }
      row[static_cast<std::size_t>(i1)] = ra;
      row[static_cast<std::size_t>(i1 + 1)] = rb;
      drow[static_cast<std::size_t>(i1)] = dra;
      drow[static_cast<std::size_t>(i1 + 1)] = drb;
    }
    if (i1 < n1) {  // the last row of an odd count
      const double* wa = w_.data() + static_cast<std::ptrdiff_t>(n0) * i1;
      double ra = 0.0, dra = 0.0;
      for (int i0 = 0; i0 < n0; ++i0) {
        ra += wa[i0] * g0[i0];
        dra += wa[i0] * dg0[i0];
      }
      row[static_cast<std::size_t>(i1)] = ra;
      drow[static_cast<std::size_t>(i1)] = dra;
    }
    double y = 0.0, dy0 = 0.0, dy1 = 0.0;
    for (int r = 0; r < n1; ++r) {
      const auto k1 = static_cast<std::size_t>(r);
      y += row[k1] * g[1][k1];
      dy0 += drow[k1] * g[1][k1];
      dy1 += row[k1] * dg[1][k1];
    }
    out.value = p_.output_scale * y;
    out.grad[0] = p_.output_scale * dy0;
    out.grad[1] = p_.output_scale * dy1;
  }
  return out;
}

template <int D>
void RbfNetwork<D>::adapt(double signal, double dt) noexcept {
#if HYDROARC_RBF_AVX2
  if (g_loops.load(std::memory_order_relaxed) == RbfLoops::kAvx2) {
    adaptAvx2(w_.data(), phi_.data(), neurons_, p_.gamma, signal, dt, p_.w_min, p_.w_max);
    return;
  }
#endif
  adaptBaseline(w_.data(), phi_.data(), neurons_, p_.gamma, signal, dt, p_.w_min, p_.w_max);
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
