#pragma once
// NNARC's own gains (keys nnarc.*, controller.* before issue 18): the
// backstepping gains, the robust gain's bounds and the four RBF networks. Its
// declared nominal values are the NominalModel every controller shares
// (controller.*).

#include <array>
#include <numbers>
#include <string_view>
#include <utility>

#include "hydroarc/nn/rbf_network.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

enum class RobustGainMode { kConstant, kNonlinear };

template <>
struct ChoiceNames<RobustGainMode> {
  static constexpr std::array<std::pair<RobustGainMode, std::string_view>, 2> values = {
      {{RobustGainMode::kConstant, "constant"}, {RobustGainMode::kNonlinear, "nonlinear"}}};
};

// Bounds behind the paper's nonlinear robust gain (eq. 29) and its step-2
// analogue; used with robust_gain = "nonlinear" only. Keys nnarc.bounds.*.
#define HYDROARC_ROBUST_BOUNDS(X)                                                              \
  X(double, f2_bound, 2000.0, above(0.0), "rad/s^2", "paper",                                  \
    "nonlinear gain: bound of |f2 + D2| on the operating box (h1, h3, h5 of eq. 29)")          \
  X(double, b2_error, 2000.0, above(0.0), "rad/s^2", "paper",                                  \
    "nonlinear gain: bound of |b2 - b2_hat| (h2, h4)")                                         \
  X(double, f3_bound, 5000.0, above(0.0), "1/s", "ours",                                       \
    "nonlinear gain, step 2: bound of |f3 - f3_hat|")                                          \
  X(double, b3_error, 4e7, above(0.0), "1/m^3", "ours",                                        \
    "nonlinear gain, step 2: bound of |b3 - b3_hat|")                                          \
  X(double, rate_error, 0.05, above(0.0), "rad/s", "paper",                                    \
    "nonlinear gain: observer bound |x2 - x2_hat| after its transient (D, h6)")                \
  X(double, eps2, 1e4, above(0.0), "", "paper", "attenuation level epsilon of eq. 29, step 1") \
  X(double, eps3, 1e4, above(0.0), "", "ours", "attenuation level, step 2")

struct RobustBounds {
  HYDROARC_PARAMS(RobustBounds, HYDROARC_ROBUST_BOUNDS)
};

// The networks' inputs and outputs, for their keys nnarc.<net>.*.
struct F2Inputs {
  static constexpr std::array<std::string_view, 2> kInputs = {"x1", "x2"};
  static constexpr std::string_view kUnit = "rad/s^2", kDoc = "f2_hat(x1, x2_hat)";
};
struct B2Inputs {
  static constexpr std::array<std::string_view, 1> kInputs = {"x1"};
  static constexpr std::string_view kUnit = "rad/s^2", kDoc = "b2_hat(x1)";
};
struct F3Inputs {
  static constexpr std::array<std::string_view, 2> kInputs = {"x2", "x3"};
  static constexpr std::string_view kUnit = "1/s", kDoc = "f3_hat(x2_hat, x3)";
};
struct B3Inputs {
  static constexpr std::array<std::string_view, 1> kInputs = {"x1"};
  static constexpr std::string_view kUnit = "1/m^3", kDoc = "b3_hat(x1)";
};

// Input boxes cover the elbow's range of motion (|theta| <= 1 rad), rate
// (|omega| <= pi rad/s) and pressure (|p_L| <= 2 S_c = P_s). Output scales are
// the orders of magnitude of the paper's functions (design notes s. 2), so
// weights are O(1).
inline RbfNetworkParams<2> defaultF2Network() {
  return {.axes = {RbfAxis{.min = -1.0, .max = 1.0, .centres = 9},
                   RbfAxis{.min = -std::numbers::pi, .max = std::numbers::pi, .centres = 9}},
          .output_scale = 1000.0,  // rad/s^2
          .w_min = -10.0,
          .w_max = 10.0,
          .gamma = 2000.0,
          .initial_output = 0.0};
}
inline RbfNetworkParams<1> defaultB2Network() {
  return {.axes = {RbfAxis{.min = -1.0, .max = 1.0, .centres = 9}},
          .output_scale = 1e4,  // rad/s^2 per unit x3
          .w_min = 0.0,
          .w_max = 5.0,
          .gamma = 30.0,
          .initial_output = 8000.0};  // nominal K_T A S_c / I, rounded down
}
// Only 5 centres along x3: a finer pressure grid let the network learn steep x3
// slopes that act as pressure feedback and excite the lightly damped hydraulic
// mode (~920 Hz) in long runs (docs/tuning.md).
inline RbfNetworkParams<2> defaultF3Network() {
  return {.axes = {RbfAxis{.min = -std::numbers::pi, .max = std::numbers::pi, .centres = 9},
                   RbfAxis{.min = -2.0, .max = 2.0, .centres = 5}},
          .output_scale = 1e4,  // 1/s
          .w_min = -10.0,
          .w_max = 10.0,
          .gamma = 30.0,
          .initial_output = 0.0};
}
inline RbfNetworkParams<1> defaultB3Network() {
  return {.axes = {RbfAxis{.min = -1.0, .max = 1.0, .centres = 9}},
          .output_scale = 1e8,  // 1/m^3
          .w_min = 0.0,
          .w_max = 5.0,
          .gamma = 30.0,
          .initial_output = 7.5e7};  // nominal 4 beta_e / (V_t S_c), rounded down
}

// Keys nnarc.* (X: type, name, default, range, unit, source, description).
// Backstepping gains [1/s]: alpha2s = -(k2/b2_min) s_hat, alpha3s = -(k3/b3_min) z3.
#define HYDROARC_NNARC_GAINS(X)                                                           \
  X(bool, kinematic_feedforward, false, anyValue(), "", "ours",                           \
    "NNARC extension (not the paper): add A K_theta x2_hat to the flow command, "         \
    "A K_theta from controller.displacement_m3_per_rad")                                  \
  X(RobustGainMode, robust_gain, RobustGainMode::kConstant, anyValue(), "", "paper",      \
    "k2s2, k3s2: constants, or the nonlinear gain of eq. 29 from nnarc.bounds")           \
  X(double, lambda, 200.0, above(0.0), "1/s", "ours",                                     \
    "sliding-surface slope: s = dz1 + lambda z1 (eq. 14)")                                \
  X(double, k2s1, 300.0, atLeast(0.0), "1/s", "ours",                                     \
    "step-1 feedback gain: alpha2s1 = -(k2s1/b2_min) s_hat")                              \
  X(double, k2s2, 0.0, atLeast(0.0), "1/s", "ours", "step-1 robust gain (constant part)") \
  X(double, k3s1, 3000.0, atLeast(0.0), "1/s", "ours",                                    \
    "step-2 feedback gain: q_s = -(k3s1/b3_min) z3")                                      \
  X(double, k3s2, 0.0, atLeast(0.0), "1/s", "ours", "step-2 robust gain (constant part)")

struct NnarcGains {
  HYDROARC_PARAMS(NnarcGains, HYDROARC_NNARC_GAINS)
  /// Adapt the networks (false: every Gamma acts as 0). Not a key of its own:
  /// the scenario's one switch controller.adapt sets it (makeController).
  bool adapt = true;
  RobustBounds bounds{};
  NamedRbfNetworkParams<2, F2Inputs> f2{defaultF2Network()};  ///< f2_hat(x1, x2_hat) [rad/s^2]
  NamedRbfNetworkParams<1, B2Inputs> b2{defaultB2Network()};  ///< b2_hat(x1)
  NamedRbfNetworkParams<2, F3Inputs> f3{defaultF3Network()};  ///< f3_hat(x2_hat, x3) [1/s]
  NamedRbfNetworkParams<1, B3Inputs> b3{defaultB3Network()};  ///< b3_hat(x1)

  template <class V>
  static void visitMore(V& v) {
    v.block(
        "bounds.", [](auto& s) -> auto& { return s.bounds; });
    visitBacksteppingNetworks(v);
  }
};

inline const KeyPath kNnarcKeys{"nnarc.", ""};

}  // namespace hydroarc
