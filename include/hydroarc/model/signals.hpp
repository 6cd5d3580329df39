#pragma once
// Exogenous signals of a scenario: the reference trajectory (with analytic
// derivatives, which the backstepping controller needs) and the sea disturbance.

#include <cmath>

#include "hydroarc/control/types.hpp"

namespace hydroarc {

/// theta_d(t) = offset + amplitude * sin(frequency * t). The paper says only
/// "sinusoidal"; the design notes choose 0.5 rad at pi/2 rad/s.
struct SineReference {
  double offset_rad = 0.0;
  double amplitude_rad = 0.5;
  double frequency_rad_s = 1.5707963267948966;

  ReferenceSample sample(double t) const {
    const double w = frequency_rad_s;
    const double s = std::sin(w * t);
    const double c = std::cos(w * t);
    ReferenceSample r;
    r.theta = offset_rad + amplitude_rad * s;
    r.dtheta = amplitude_rad * w * c;
    r.ddtheta = -amplitude_rad * w * w * s;
    r.d3theta = -amplitude_rad * w * w * w * c;
    return r;
  }
};

/// Sea disturbance torque of the paper's Sec. V: tau_d = 30 + 10 sin(pi/2 t) N m.
struct SeaDisturbance {
  double offset_Nm = 30.0;
  double amplitude_Nm = 10.0;
  double frequency_rad_s = 1.5707963267948966;

  double torque(double t) const { return offset_Nm + amplitude_Nm * std::sin(frequency_rad_s * t); }
};

}  // namespace hydroarc
