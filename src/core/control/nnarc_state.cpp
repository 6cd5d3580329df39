#include "hydroarc/control/nnarc_state.hpp"

#include <limits>

namespace hydroarc {

void NnarcStateController::doReset(const Measurement& m0) noexcept {
  NnarcController::doReset(m0);
  has_rate_ = false;  // a rate handed in before the reset is not this run's
}

void NnarcStateController::setTrueRate(double t_s, double omega_rad_s) noexcept {
  rate_t_s_ = t_s;
  rate_ = omega_rad_s;
  has_rate_ = true;
}

double NnarcStateController::lawRate(const Measurement& m,
                                     const RateEstimate& /*observed*/) noexcept {
  // Only a rate handed in for this very sample is used, and only once.
  const bool fresh = has_rate_ && rate_t_s_ == m.t_s;
  has_rate_ = false;
  return fresh ? rate_ : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace hydroarc
