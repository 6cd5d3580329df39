// RBF network (eqs. 1-2) and projection (eq. 40) against hand calculations.
#include <gtest/gtest.h>

#include <cmath>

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
