#include "hydroarc/control/nnarc_state.hpp"

namespace hydroarc {

void NnarcStateController::reset(const Measurement& m0) {
  nnarc_.reset(m0);
  has_rate_ = false;
}

void NnarcStateController::setTrueRate(double t_s, double omega_rad_s) noexcept {
  rate_t_s_ = t_s;
  rate_ = omega_rad_s;
  has_rate_ = true;
}

ValveCommand NnarcStateController::step(const Measurement& m, const ReferenceSample& r) noexcept {
  // Only a rate handed in for this very sample is used, and only once: the
  // upper bound never silently falls back to the observer.
  if (!has_rate_ || rate_t_s_ != m.t_s) {
    has_rate_ = false;
    ValveCommand cmd;
    cmd.status = kStatusNonFiniteCommand;
    return cmd;
  }
  has_rate_ = false;
  return nnarc_.stepImpl(m, r, &rate_);
}

}  // namespace hydroarc
