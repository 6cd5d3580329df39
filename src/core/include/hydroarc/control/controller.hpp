#pragma once
// The controller interface of the closed loop. Everything a controller learns
// about the plant arrives through step(); see types.hpp for the boundary.

#include <limits>

#include "hydroarc/interface/types.hpp"

namespace hydroarc {

/// What a controller currently believes; NaN where it has no such estimate.
struct ControllerEstimates {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double omega_hat = kNone;  ///< joint rate [rad/s]
  double f2_hat = kNone;     ///< [rad/s^2] (absorbs tau_d/I as well, eq. 22)
  double b2_hat = kNone;     ///< [rad/s^2 per unit x3]
  double f3_hat = kNone;     ///< [1/s]
  double b3_hat = kNone;     ///< [1/m^3]
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Re-initialises every internal state from the first measurement.
  virtual void reset(const Measurement& m0) = 0;
  /// One control sample. Real-time: no heap, no exceptions, no I/O.
  virtual ValveCommand step(const Measurement& m, const ReferenceSample& r) noexcept = 0;
  virtual ControllerEstimates estimates() const = 0;
};

}  // namespace hydroarc
