#pragma once
// nnarc_dc's own gains (keys nnarc_dc.*): the backstepping gains, the integral
// weight and four RBF networks that learn corrections to the DECLARED nominal
// model, so their priors and projection bounds follow whatever arm the user
// declares (controller.b2_nominal, b3_nominal, displacement_m3_per_rad):
//   f2_hat = b2_nominal  * N_f2(theta_d, dtheta_d)        [rad/s^2]
//   b2_hat = b2_nominal  * (1 + N_b2(theta_d))            [rad/s^2 per unit x3]
//   f3_hat = b3_nominal A K_theta * N_f3(dtheta_d, x3)    [1/s]
//   b3_hat = b3_nominal  * (1 + N_b3(theta_d))            [1/m^3]
// with N = output_scale * W^T phi dimensionless, every weight starting at 0.

#include <array>
#include <numbers>
#include <string_view>

#include "hydroarc/nn/rbf_network.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

// Inputs and output units of the networks, for their keys nnarc_dc.<net>.*.
struct DcF2Inputs {
  static constexpr std::array<std::string_view, 2> kInputs = {"theta_d", "dtheta_d"};
  static constexpr std::string_view kUnit = "x controller.b2_nominal",
                                    kDoc = "f2_hat / b2_nominal (theta_d, dtheta_d)";
};
struct DcB2Inputs {
  static constexpr std::array<std::string_view, 1> kInputs = {"theta_d"};
  static constexpr std::string_view kUnit = "x controller.b2_nominal",
                                    kDoc = "b2_hat / b2_nominal - 1 (theta_d)";
};
struct DcF3Inputs {
  static constexpr std::array<std::string_view, 2> kInputs = {"dtheta_d", "x3"};
  static constexpr std::string_view kUnit = "x b3_nominal A K_theta 1 rad/s",
                                    kDoc = "f3_hat / (b3_nominal A K_theta) (dtheta_d, x3)";
};
struct DcB3Inputs {
  static constexpr std::array<std::string_view, 1> kInputs = {"theta_d"};
  static constexpr std::string_view kUnit = "x controller.b3_nominal",
                                    kDoc = "b3_hat / b3_nominal - 1 (theta_d)";
};

// Input boxes as nnarc's (|theta| <= 1 rad, |omega| <= pi rad/s, |x3| <= 2).
// Output scales: f2 up to +-1 b2_nominal (the paper's f2 is ~0.1 b2 at 1 rad/s),
// b2_hat and b3_hat within [0.5, 3] x nominal (also >= the declared minima), f3's
// remainder (leakage, the flow of the rate error) up to +-1 rad/s of kinematic flow.
// The four share the output scale (weights O(1)), the rate and the zero start;
// they differ in their input boxes and weight bounds.
template <std::size_t D>
RbfNetworkParams<D> dcNetwork(std::array<RbfAxis, D> axes, double w_min, double w_max) {
  return {.axes = axes,
          .output_scale = 0.1,
          .w_min = w_min,
          .w_max = w_max,
          .gamma = 1.0,
          .initial_output = 0.0};
}
// Axes: angle [rad], rate [rad/s], x3 = p_L / P_n [-].
inline constexpr RbfAxis kDcAngleAxis{.min = -1.0, .max = 1.0, .centres = 9};
inline constexpr RbfAxis kDcRateAxis{
    .min = -std::numbers::pi, .max = std::numbers::pi, .centres = 9};
inline constexpr RbfAxis kDcX3Axis{.min = -2.0, .max = 2.0, .centres = 5};

inline RbfNetworkParams<2> defaultDcF2Network() {
  return dcNetwork<2>({kDcAngleAxis, kDcRateAxis}, -10.0, 10.0);
}
inline RbfNetworkParams<1> defaultDcB2Network() {
  return dcNetwork<1>({kDcAngleAxis}, -5.0, 20.0);
}
inline RbfNetworkParams<2> defaultDcF3Network() {
  return dcNetwork<2>({kDcRateAxis, kDcX3Axis}, -10.0, 10.0);
}
inline RbfNetworkParams<1> defaultDcB3Network() {
  return dcNetwork<1>({kDcAngleAxis}, -5.0, 20.0);
}

// Keys nnarc_dc.* (X: type, name, default, range, unit, source, description).
// s = z2_hat + lambda z1 + lambda_i int z1;  alpha2s = -(k2/b2_nominal) s;
// q_s = -(k3/b3_nominal) z3 (README, "nnarc_dc").
#define HYDROARC_NNARC_DC_GAINS(X)                                                            \
  X(double, lambda, 200.0, above(0.0), "1/s", "ours",                                         \
    "sliding-surface slope on the tracking error: s = z2_hat + lambda z1 + lambda_i int z1")  \
  X(double, lambda_i, 2000.0, atLeast(0.0), "1/s^2", "ours",                                  \
    "integral weight in s (0 = no integral action); the integral holds while the valve is "   \
    "saturated or the guard freezes learning, as the adaptation does")                        \
  X(double, learn_error_rad, 0.005, above(0.0), "rad", "ours",                                \
    "edge e_L of the learning zone: the networks learn from s saturated at +-lambda e_L and " \
    "the integral integrates z1 saturated at +-e_L (bounded learning after a start-up step)") \
  X(double, coupling, 1.0, above(0.0), "", "ours",                                            \
    "weight c of the step-2 cross term -c b2_hat s (V = s^2/2 + z3^2/(2c), stable for any "   \
    "c > 0); 1 = the paper's; smaller = less rate feedback through the valve")                \
  X(double, k2, 300.0, atLeast(0.0), "1/s", "ours",                                           \
    "step-1 feedback: alpha2s = -(k2/b2_nominal) s")                                          \
  X(double, k3, 1000.0, atLeast(0.0), "1/s", "ours", "step-2 feedback: q_s = -(k3/b3_nominal) z3")

struct NnarcDcGains {
  HYDROARC_PARAMS(NnarcDcGains, HYDROARC_NNARC_DC_GAINS)
  /// Adapt the networks (false: they keep their start; the integral still
  /// runs). Set from controller.adapt (makeController), not a key of its own.
  bool adapt = true;
  NamedRbfNetworkParams<2, DcF2Inputs> f2{defaultDcF2Network()};
  NamedRbfNetworkParams<1, DcB2Inputs> b2{defaultDcB2Network()};
  NamedRbfNetworkParams<2, DcF3Inputs> f3{defaultDcF3Network()};
  NamedRbfNetworkParams<1, DcB3Inputs> b3{defaultDcB3Network()};

  template <class V>
  static void visitMore(V& v) {
    visitBacksteppingNetworks(v);
  }
};

inline const KeyPath kNnarcDcKeys{"nnarc_dc.", ""};

}  // namespace hydroarc
