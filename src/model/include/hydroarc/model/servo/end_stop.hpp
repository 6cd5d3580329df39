#pragma once
// End stops of the joint: a stiff spring-damper that only pushes (a unilateral
// Kelvin-Voigt contact, as Modelica's MassWithStopAndFriction or Hopsan's
// cylinder end stops; the max(0, .) avoids the sticky pull of a plain
// spring-damper leaving contact). Penetration d >= 0 past a stop [rad]:
//   lower: d = theta_lo - theta, torque = +max(0, k d + c dd/dt),
//   upper: d = theta - theta_hi, torque = -max(0, k d + c dd/dt).

#include <algorithm>

#include "hydroarc/params/param.hpp"

namespace hydroarc::servo {

// Keys plant.stops.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_SERVO_STOPS(X)                                                            \
  X(double, lower_rad, -1.0, within(-3.2, 3.2), "rad", "ours",                             \
    "lower end stop theta_lo (also the range over which the chamber volumes are checked)") \
  X(double, upper_rad, 1.0, within(-3.2, 3.2), "rad", "ours", "upper end stop theta_hi")   \
  X(double, stiffness_Nm_per_rad, 0.0, atLeast(0.0, 1e9), "N m/rad", "ours",               \
    "k of the stops' contact (0 = no stop force)")                                         \
  X(double, damping_Nms_per_rad, 0.0, atLeast(0.0, 1e6), "N m s/rad", "ours",              \
    "c of the stops' contact")

struct EndStopParams {
  HYDROARC_PARAMS(EndStopParams, HYDROARC_SERVO_STOPS)
  bool on() const { return stiffness_Nm_per_rad > 0.0; }
};

/// The stops' torque on the joint [N m] at angle theta [rad] and rate w [rad/s].
inline double endStopTorque(const EndStopParams& s, double theta_rad, double w_rad_s) {
  const double k = s.stiffness_Nm_per_rad, c = s.damping_Nms_per_rad;
  const double d_lo = s.lower_rad - theta_rad;
  if (d_lo > 0.0) return std::max(0.0, k * d_lo - c * w_rad_s);
  const double d_hi = theta_rad - s.upper_rad;
  if (d_hi > 0.0) return -std::max(0.0, k * d_hi + c * w_rad_s);
  return 0.0;
}

}  // namespace hydroarc::servo
