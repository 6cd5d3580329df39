// RBF network (eqs. 1-2) and projection (eq. 40) against hand calculations.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "hydroarc/nn/rbf_network.hpp"

using namespace hydroarc;

namespace {
RbfNetworkParams<1> line3() {
  RbfNetworkParams<1> p;
  p.axes = {RbfAxis{-1.0, 1.0, 3}};  // centres -1, 0, 1; spacing 1; sigma 1
  p.output_scale = 2.0;
  p.w_min = -1.0;
  p.w_max = 1.0;
  p.gamma = 1.0;
  return p;
}
}  // namespace

TEST(Rbf, OneDimensionalOutputMatchesHandCalculation) {
  RbfNetwork<1> net(line3());
  net.setWeight(0, 0.5);
  net.setWeight(1, -0.25);
  net.setWeight(2, 1.0);
  const double x = 0.3;
  // phi_j = exp(-(x - c_j)^2 / 2), y = 2 * sum w_j phi_j.
  const double p0 = std::exp(-(1.3 * 1.3) / 2), p1 = std::exp(-(0.3 * 0.3) / 2),
               p2 = std::exp(-(0.7 * 0.7) / 2);
  const double y = 2.0 * (0.5 * p0 - 0.25 * p1 + 1.0 * p2);
  const double dy = 2.0 * (0.5 * p0 * -1.3 - 0.25 * p1 * -0.3 + 1.0 * p2 * 0.7);
  const auto out = net.evaluate({x});
  EXPECT_NEAR(out.value, y, 1e-15);
  EXPECT_NEAR(out.grad[0], dy, 1e-15);
  EXPECT_NEAR(net.phi(1), p1, 1e-16);
}

TEST(Rbf, TwoDimensionalNeuronIsProductOfAxes) {
  RbfNetworkParams<2> p;
  p.axes = {RbfAxis{0.0, 1.0, 2}, RbfAxis{-2.0, 2.0, 3}};  // sigma 1 and 2
  p.output_scale = 1.0;
  RbfNetwork<2> net(p);
  ASSERT_EQ(net.neurons(), 6);
  // Only neuron j = i0 + 2*i1 = 1 + 2*2 = 5 (centre (1, 2)) has a weight.
  net.setWeight(5, 3.0);
  const double x0 = 0.25, x1 = 0.5;
  const double g = std::exp(-(0.75 * 0.75) / 2.0 - (1.5 * 1.5) / (2.0 * 4.0));
  const auto out = net.evaluate({x0, x1});
  EXPECT_NEAR(out.value, 3.0 * g, 1e-15);
  EXPECT_NEAR(out.grad[0], 3.0 * g * 0.75, 1e-14);
  EXPECT_NEAR(out.grad[1], 3.0 * g * 1.5 / 4.0, 1e-14);
}

TEST(Rbf, GradientMatchesCentralDifference) {
  RbfNetworkParams<2> p;
  p.axes = {RbfAxis{-1.0, 1.0, 7}, RbfAxis{-3.0, 3.0, 9}};
  p.output_scale = 100.0;
  RbfNetwork<2> net(p);
  for (int j = 0; j < net.neurons(); ++j) net.setWeight(j, std::sin(1.7 * j));
  const double x0 = 0.123, x1 = -0.77, h = 1e-6;
  const auto out = net.evaluate({x0, x1});
  const double d0 = (net.evaluate({x0 + h, x1}).value - net.evaluate({x0 - h, x1}).value) / (2 * h);
  const double d1 = (net.evaluate({x0, x1 + h}).value - net.evaluate({x0, x1 - h}).value) / (2 * h);
  EXPECT_NEAR(out.grad[0], d0, 1e-6 * std::fabs(d0) + 1e-7);
  EXPECT_NEAR(out.grad[1], d1, 1e-6 * std::fabs(d1) + 1e-7);
}

TEST(Rbf, FitConstantIsExactAtCentres) {
  RbfNetworkParams<2> p;
  p.axes = {RbfAxis{-1.0, 1.0, 9}, RbfAxis{-3.0, 3.0, 5}};
  p.output_scale = 1e4;
  p.w_min = -100;
  p.w_max = 100;
  p.initial_output = 8000.0;
  RbfNetwork<2> net(p);
  for (int i0 = 0; i0 < 9; ++i0) {
    for (int i1 = 0; i1 < 5; ++i1) {
      EXPECT_NEAR(net.evaluate({net.centre(0, i0), net.centre(1, i1)}).value, 8000.0, 1e-8);
    }
  }
  // Between centres the Gaussian interpolant ripples by well under 1 %.
  EXPECT_NEAR(net.evaluate({0.06, 0.4}).value, 8000.0, 80.0);
}

TEST(Projection, ZeroesRatesThatLeaveTheBox) {
  EXPECT_EQ(projectRate(1.0, 0.5, -1.0, 1.0), 0.0);    // at upper bound, pushing up
  EXPECT_EQ(projectRate(1.0, -0.5, -1.0, 1.0), -0.5);  // at upper bound, moving in
  EXPECT_EQ(projectRate(-1.0, -0.5, -1.0, 1.0), 0.0);  // at lower bound, pushing down
  EXPECT_EQ(projectRate(-1.0, 0.5, -1.0, 1.0), 0.5);   // at lower bound, moving in
  EXPECT_EQ(projectRate(0.0, 0.5, -1.0, 1.0), 0.5);    // interior
}

TEST(Projection, AdaptationNeverLeavesBoundsAndRejectsNonFinite) {
  RbfNetwork<1> net(line3());
  net.evaluate({0.0});
  for (int k = 0; k < 1000; ++k) net.adapt(+10.0, 0.01);  // drives every weight up
  for (int j = 0; j < 3; ++j) EXPECT_LE(net.weight(j), 1.0);
  EXPECT_DOUBLE_EQ(net.weight(1), 1.0);
  for (int k = 0; k < 1000; ++k) net.adapt(-10.0, 0.01);
  for (int j = 0; j < 3; ++j) EXPECT_GE(net.weight(j), -1.0);
  EXPECT_DOUBLE_EQ(net.weight(1), -1.0);
  const double before = net.weight(1);
  net.adapt(std::nan(""), 0.01);
  EXPECT_EQ(net.weight(1), before);
  net.adapt(INFINITY, 0.01);
  EXPECT_TRUE(std::isfinite(net.weight(1)));
}

TEST(Rbf, RejectsBadGrid) {
  RbfNetworkParams<1> p = line3();
  p.axes[0].centres = 1;
  EXPECT_THROW(RbfNetwork<1>{p}, std::invalid_argument);
  p.axes[0].centres = kMaxCentresPerAxis + 1;
  EXPECT_THROW(RbfNetwork<1>{p}, std::invalid_argument);
  p.axes[0] = RbfAxis{1.0, 1.0, 3};
  EXPECT_THROW(RbfNetwork<1>{p}, std::invalid_argument);
}

namespace {

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// evaluate() and adapt() as they were written before they were vectorised
// (commit 5360ebc), on a copy of a network's weights: the reference of the
// test below.
template <int D>
struct LegacyRbf {
  const RbfNetwork<D>& net;
  std::vector<double> w, phi;
  explicit LegacyRbf(const RbfNetwork<D>& n)
      : net(n), w(static_cast<std::size_t>(n.neurons())), phi(w.size()) {
    for (int j = 0; j < n.neurons(); ++j) w[static_cast<std::size_t>(j)] = n.weight(j);
  }
  RbfOutput<D> evaluate(const std::array<double, D>& x) {
    std::array<std::array<double, kMaxCentresPerAxis>, D> g{}, dg{};
    for (int d = 0; d < D; ++d) {
      const auto kd = static_cast<std::size_t>(d);
      const double inv_s2 = 1.0 / (net.sigma(d) * net.sigma(d));
      for (int i = 0; i < net.centres(d); ++i) {
        const auto ki = static_cast<std::size_t>(i);
        const double e = x[kd] - net.centre(d, i);
        g[kd][ki] = std::exp(-0.5 * e * e * inv_s2);
        dg[kd][ki] = -e * inv_s2 * g[kd][ki];
      }
    }
    const double scale = net.params().output_scale;
    RbfOutput<D> out;
    if constexpr (D == 1) {
      double y = 0.0, dy = 0.0;
      for (int i = 0; i < net.centres(0); ++i) {
        const auto ki = static_cast<std::size_t>(i);
        phi[ki] = g[0][ki];
        y += w[ki] * g[0][ki];
        dy += w[ki] * dg[0][ki];
      }
      out.value = scale * y;
      out.grad[0] = scale * dy;
    } else {
      double y = 0.0, dy0 = 0.0, dy1 = 0.0;
      const int n0 = net.centres(0);
      for (int i1 = 0; i1 < net.centres(1); ++i1) {
        const auto k1 = static_cast<std::size_t>(i1);
        double row = 0.0, drow = 0.0;
        for (int i0 = 0; i0 < n0; ++i0) {
          const auto k0 = static_cast<std::size_t>(i0);
          const auto j = static_cast<std::size_t>(i0 + n0 * i1);
          phi[j] = g[0][k0] * g[1][k1];
          row += w[j] * g[0][k0];
          drow += w[j] * dg[0][k0];
        }
        y += row * g[1][k1];
        dy0 += drow * g[1][k1];
        dy1 += row * dg[1][k1];
      }
      out.value = scale * y;
      out.grad[0] = scale * dy0;
      out.grad[1] = scale * dy1;
    }
    return out;
  }
  void adapt(double signal, double dt) {
    const RbfNetworkParams<D>& p = net.params();
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double rate = projectRate(w[k], p.gamma * phi[k] * signal, p.w_min, p.w_max);
      const double next = w[k] + dt * rate;
      if (std::isfinite(next)) w[k] = std::clamp(next, p.w_min, p.w_max);
    }
  }
};

// Runs a network and its legacy twin side by side on inputs inside and
// outside the grid and signals that push weights onto and past their bounds
// (and a NaN and an infinite one); counts samples where any bit differs.
template <int D>
long differingSteps(const RbfNetworkParams<D>& p) {
  RbfNetwork<D> net(p);
  for (int j = 0; j < net.neurons(); ++j) net.setWeight(j, 0.37 * std::sin(1.7 * j) * p.w_max);
  LegacyRbf<D> ref(net);
  long differing = 0;
  for (int k = 0; k < 3000; ++k) {
    std::array<double, D> x{};
    for (int d = 0; d < D; ++d)
      x[static_cast<std::size_t>(d)] = 1.6 * std::sin(0.013 * k * (d + 1) + d) * p.axes[0].max;
    const RbfOutput<D> a = net.evaluate(x);
    const RbfOutput<D> b = ref.evaluate(x);
    bool same = sameBits(a.value, b.value);
    for (int d = 0; d < D; ++d)
      same = same &&
             sameBits(a.grad[static_cast<std::size_t>(d)], b.grad[static_cast<std::size_t>(d)]);
    double signal = 40.0 * std::sin(0.004 * k) * (1.0 + (k % 7));
    if (k == 1000) signal = std::nan("");
    if (k == 1500) signal = std::numeric_limits<double>::infinity();
    net.adapt(signal, 1e-2);
    ref.adapt(signal, 1e-2);
    for (int j = 0; j < net.neurons(); ++j) {
      const auto kj = static_cast<std::size_t>(j);
      same = same && sameBits(net.phi(j), ref.phi[kj]) && sameBits(net.weight(j), ref.w[kj]);
    }
    if (!same) ++differing;
  }
  // The signals did reach the bounds (the projection and the clamp were used).
  int at_bound = 0;
  for (int j = 0; j < net.neurons(); ++j)
    at_bound += (net.weight(j) == p.w_min || net.weight(j) == p.w_max) ? 1 : 0;
  EXPECT_GT(at_bound, 0);
  return differing;
}

}  // namespace

namespace {

// differingSteps on 1-D and 2-D networks: 0 everywhere.
void expectTheLegacyBits() {
  RbfNetworkParams<1> p1;
  p1.axes = {RbfAxis{-1.0, 1.0, 9}};
  p1.w_min = 0.0;
  p1.w_max = 5.0;
  p1.gamma = 30.0;
  EXPECT_EQ(differingSteps(p1), 0);
  p1.axes = {RbfAxis{-2.0, 3.0, 16}};
  p1.width_factor = 0.7;
  EXPECT_EQ(differingSteps(p1), 0);
  RbfNetworkParams<2> p2;  // the paper's f2 and f3 grids, and uneven ones
  for (const auto& axes : {std::array<RbfAxis, 2>{RbfAxis{-1.0, 1.0, 9}, RbfAxis{-3.1, 3.1, 9}},
                           std::array<RbfAxis, 2>{RbfAxis{-3.1, 3.1, 9}, RbfAxis{-2.0, 2.0, 5}},
                           std::array<RbfAxis, 2>{RbfAxis{-1.0, 1.0, 2}, RbfAxis{-1.0, 1.0, 16}},
                           std::array<RbfAxis, 2>{RbfAxis{-1.0, 1.0, 16}, RbfAxis{-1.0, 1.0, 3}}}) {
    p2.axes = axes;
    p2.output_scale = 50.0;
    p2.gamma = 20.0;
    EXPECT_EQ(differingSteps(p2), 0);
  }
}

}  // namespace

TEST(Rbf, EvaluateAndAdaptHaveTheBitsOfTheLoopsTheyReplaced) {
  expectTheLegacyBits();
}

// adapt()'s loop compiled for the baseline x86-64 and for AVX2 (run when the
// CPU has it): each against the legacy loops.
TEST(Rbf, BaselineAndAvx2AdaptLoopsHaveTheLegacyBits) {
  const RbfLoops chosen = rbfLoops();
  ASSERT_TRUE(setRbfLoops(RbfLoops::kBaseline));
  EXPECT_EQ(rbfLoops(), RbfLoops::kBaseline);
  expectTheLegacyBits();
  const bool avx2 = setRbfLoops(RbfLoops::kAvx2);
  if (avx2) {
    EXPECT_EQ(rbfLoops(), RbfLoops::kAvx2);
    expectTheLegacyBits();
  }
  setRbfLoops(chosen);
  if (!avx2) GTEST_SKIP() << "no AVX2 here: the baseline loop alone was checked";
}

namespace {

template <int D>
bool sameOutput(const RbfOutput<D>& a, const RbfOutput<D>& b) {
  bool same = sameBits(a.value, b.value);
  for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d)
    same = same && sameBits(a.grad[d], b.grad[d]);
  return same;
}

template <int D>
bool samePhi(const RbfNetwork<D>& net, const LegacyRbf<D>& ref) {
  bool same = true;
  for (int j = 0; j < net.neurons(); ++j)
    same = same && sameBits(net.phi(j), ref.phi[static_cast<std::size_t>(j)]);
  return same;
}

template <int D>
RbfNetworkParams<D> gridded(const std::array<RbfAxis, D>& axes, double width_factor) {
  RbfNetworkParams<D> p;
  p.axes = axes;
  p.width_factor = width_factor;
  p.output_scale = 30.0;
  return p;
}

}  // namespace

// Networks evaluated through one RbfFactorCache, as nnarc and nnarc_dc do,
// against the loops of the networks evaluated one by one (LegacyRbf, above):
// the paper's four grids (f2 and f3 share their x2 grid, f2, b2 and b3 their
// x1 grid), a fifth network whose x1 grid differs from theirs in the width
// alone (and only in its last bit), inputs that move, repeat, are -0 and +0,
// NaN and infinite.
TEST(Rbf, SharedFactorsHaveTheBitsOfEachNetworksOwnEvaluation) {
  const RbfAxis x1{-1.0, 1.0, 9}, x2{-3.1415926535897931, 3.1415926535897931, 9}, x3{-2.0, 2.0, 5};
  const double narrower = std::nextafter(1.0, 0.0);
  std::array<RbfNetwork<2>, 2> nets2{RbfNetwork<2>(gridded<2>({x1, x2}, 1.0)),    // f2
                                     RbfNetwork<2>(gridded<2>({x2, x3}, 1.0))};   // f3
  std::array<RbfNetwork<1>, 3> nets1{RbfNetwork<1>(gridded<1>({x1}, 1.0)),        // b2
                                     RbfNetwork<1>(gridded<1>({x1}, 1.0)),        // b3
                                     RbfNetwork<1>(gridded<1>({x1}, narrower))};  // not shared
  for (auto& n : nets2)
    for (int j = 0; j < n.neurons(); ++j) n.setWeight(j, 0.4 * std::sin(0.9 * j + 1.0));
  for (auto& n : nets1)
    for (int j = 0; j < n.neurons(); ++j) n.setWeight(j, 0.3 * std::cos(1.3 * j));

  RbfFactorCache cache;
  const std::array<int, 2> f2 = cache.add(nets2[0]), f3 = cache.add(nets2[1]);
  const std::array<int, 1> b2 = cache.add(nets1[0]), b3 = cache.add(nets1[1]),
                           other = cache.add(nets1[2]);
  // The grids were recognised as the same, and the narrower one as another.
  EXPECT_EQ(f3[0], f2[1]);
  EXPECT_EQ(b2[0], f2[0]);
  EXPECT_EQ(b3[0], f2[0]);
  EXPECT_NE(other[0], f2[0]);
  EXPECT_NE(f3[1], f2[0]);
  EXPECT_NE(f3[1], f2[1]);

  std::vector<LegacyRbf<2>> ref2{LegacyRbf<2>(nets2[0]), LegacyRbf<2>(nets2[1])};
  std::vector<LegacyRbf<1>> ref1{LegacyRbf<1>(nets1[0]), LegacyRbf<1>(nets1[1]),
                                 LegacyRbf<1>(nets1[2])};
  long differing = 0;
  for (int k = 0; k < 2000; ++k) {
    double a = 1.3 * std::sin(0.011 * k), b = 3.5 * std::cos(0.007 * k), c = 0.0;
    if (k % 5 == 0) a = (k % 10 == 0) ? 0.0 : -0.0;  // the centre at 0, both zeros
    if (k == 700) a = std::nan("");
    if (k == 900) b = -std::numeric_limits<double>::infinity();
    if (k % 3 == 1) c = -1.9 + 0.001 * k;  // otherwise x3 repeats from sample to sample
    bool same = true;
    // The order of nnarc's step: f2(x1, x2), b2(x1), f3(x2, x3), b3(x1), then
    // the network that shares nothing.
    same = same && sameOutput(cache.evaluate(nets2[0], f2, {a, b}), ref2[0].evaluate({a, b}));
    same = same && sameOutput(cache.evaluate(nets1[0], b2, {a}), ref1[0].evaluate({a}));
    same = same && sameOutput(cache.evaluate(nets2[1], f3, {b, c}), ref2[1].evaluate({b, c}));
    same = same && sameOutput(cache.evaluate(nets1[1], b3, {a}), ref1[1].evaluate({a}));
    same = same && sameOutput(cache.evaluate(nets1[2], other, {a}), ref1[2].evaluate({a}));
    // A network on a shared grid with another input than the others' (b3 on x2's
    // value, clipped into its box).
    const double b_in = std::clamp(b, -1.0, 1.0);
    same = same && sameOutput(cache.evaluate(nets1[1], b3, {b_in}), ref1[1].evaluate({b_in}));
    same = same && samePhi(nets2[0], ref2[0]) && samePhi(nets2[1], ref2[1]) &&
           samePhi(nets1[0], ref1[0]) && samePhi(nets1[1], ref1[1]) && samePhi(nets1[2], ref1[2]);
    if (!same) ++differing;
    if (k == 1000) cache.clear();
  }
  EXPECT_EQ(differing, 0);
}

// The factor cache holds kMaxSlots distinct grids (the four networks use at
// most five); one more is refused at set-up, not written past the array.
TEST(Rbf, FactorCacheRefusesAGridBeyondItsSlots) {
  RbfFactorCache cache;
  for (int k = 0; k < RbfFactorCache::kMaxSlots; ++k) {
    RbfNetworkParams<1> p = line3();
    p.axes[0].max = 1.0 + k;  // a distinct grid each
    EXPECT_EQ(cache.add(RbfNetwork<1>(p))[0], k);
  }
  RbfNetworkParams<1> same = line3();
  same.axes[0].max = 1.0;
  EXPECT_EQ(cache.add(RbfNetwork<1>(same))[0], 0);  // a known grid shares its slot
  RbfNetworkParams<1> extra = line3();
  extra.axes[0].max = 100.0;
  EXPECT_THROW(cache.add(RbfNetwork<1>(extra)), std::length_error);
}
