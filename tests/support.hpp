#pragma once
// Small shared pieces of the C++ tests.

#include <cmath>

#include "hydroarc/control/types.hpp"

namespace hydroarc::test {

/// theta_d = a sin(w t) and its three derivatives (a = 0.5 rad, w = 1.3 rad/s
/// unless given): a smooth reference that is not the paper's frequency.
inline ReferenceSample sineRef(double t, double a = 0.5, double w = 1.3) {
  return ReferenceSample{a * std::sin(w * t), a * w * std::cos(w * t), -a * w * w * std::sin(w * t),
                         -a * w * w * w * std::cos(w * t)};
}

}  // namespace hydroarc::test
