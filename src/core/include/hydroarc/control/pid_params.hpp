#pragma once
// PID's own gains (keys pid.*); its nominal values are the shared NominalModel.

#include "hydroarc/params/param.hpp"

namespace hydroarc {

// X: type, name, default, range, unit, source, description.
#define HYDROARC_PID_GAINS(X)                                                \
  X(double, kp, 100.0, atLeast(0.0), "V/rad", "ours",                        \
    "PID proportional gain on e = theta_d - theta")                          \
  X(double, ki, 2000.0, atLeast(0.0), "V/(rad s)", "ours",                   \
    "PID integral gain (conditional-integration anti-windup, |i| <= u_max)") \
  X(double, kd, 0.05, atLeast(0.0), "V s/rad", "ours",                       \
    "PID derivative gain on the filtered error, kd s/(tau s + 1)")           \
  X(double, derivative_filter_s, 1e-3, atLeast(0.0, 1.0), "s", "ours",       \
    "time constant tau of the derivative filter")                            \
  X(bool, feedforward, true, anyValue(), "", "ours",                         \
    "nominal velocity feed-forward: Q = A K_theta dtheta_d through the orifice law")

struct PidGains {
  HYDROARC_PARAMS(PidGains, HYDROARC_PID_GAINS)
};

inline const KeyPath kPidKeys{"pid.", ""};

}  // namespace hydroarc
