#include "hydroarc/control/measurement_guard.hpp"

#include <cmath>

namespace hydroarc {

void MeasurementGuard::reset() {
  state_ = GuardState::kNormal;
  have_last_ = false;
  same_theta_ = 0;
  same_p_ = 0;
  good_run_ = 0;
  frozen_ref_start_ = 0.0;
}

GuardVerdict MeasurementGuard::check(const Measurement& m, const ReferenceSample& r) noexcept {
  GuardVerdict v;
  std::uint32_t fault = 0;
  // Chamber transducers, when present, are checked each on its own: one NaN
  // or infinite reading is a fault even if the other is good.
  const bool chambers = !std::isnan(m.p_A_Pa) || !std::isnan(m.p_B_Pa);
  if (!std::isfinite(m.t_s) || !std::isfinite(m.theta_rad) || !std::isfinite(m.p_load_Pa) ||
      (chambers && (!std::isfinite(m.p_A_Pa) || !std::isfinite(m.p_B_Pa)))) {
    fault |= kFaultNonFinite;
  } else if (!std::isfinite(r.theta_rad) || !std::isfinite(r.dtheta_rad_s) ||
             !std::isfinite(r.ddtheta_rad_s2) || !std::isfinite(r.d3theta_rad_s3)) {
    // A broken planner is a fault like a broken sensor: the law would turn it
    // into a non-finite command and the adaptation into garbage weights.
    fault |= kFaultReference;
  } else if (std::fabs(m.theta_rad) > p_.theta_limit_rad ||
             std::fabs(m.p_load_Pa) > p_.p_limit_Pa) {
    fault |= kFaultOutOfRange;
  }
  double dt = period_s_;
  if (fault == 0 && have_last_) {
    dt = m.t_s - last_t_;
    if (!(dt > 0.0) || dt > p_.max_interval_factor * period_s_) fault |= kFaultTimestamp;
  }
  // The frozen-encoder check measures the reference's motion from the first
  // sample on (not from whatever reset() was given).
  if (!have_last_ && std::isfinite(r.theta_rad)) frozen_ref_start_ = r.theta_rad;
  if (fault == 0 && have_last_) {
    // Stuck values: counted on bit-identical readings.
    if (m.theta_rad == last_theta_) {
      ++same_theta_;
    } else {
      same_theta_ = 0;
      frozen_ref_start_ = r.theta_rad;
    }
    same_p_ = (m.p_load_Pa == last_p_) ? same_p_ + 1 : 0;
    const bool theta_frozen = same_theta_ >= p_.frozen_samples &&
                              std::fabs(r.theta_rad - frozen_ref_start_) > p_.frozen_ref_motion_rad;
    const bool p_frozen = same_p_ >= p_.pressure_frozen_samples;
    if (theta_frozen || p_frozen) fault |= kFaultFrozen;
  }
  // The clock is re-based on every finite time stamp, so a stall or a jump is
  // one fault, not a fault for ever after.
  if (std::isfinite(m.t_s)) last_t_ = m.t_s;
  if ((fault & (kFaultNonFinite | kFaultOutOfRange)) == 0) {
    last_theta_ = m.theta_rad;
    last_p_ = m.p_load_Pa;
    have_last_ = true;
  }
  if (std::isfinite(m.p_supply_Pa) && m.p_supply_Pa < p_.supply_min_Pa) {
    v.status |= kStatusLowSupply;
  }
  // Time stamps carry rounding: within 1 ppm the interval is the period itself.
  if (fault == 0 && std::fabs(dt - period_s_) > 1e-6 * period_s_) {
    v.status |= kStatusJitter;
  } else {
    dt = period_s_;
  }
  v.dt_s = dt;

  if (fault != 0) {
    state_ = GuardState::kSafe;
    good_run_ = 0;
    v.status |= fault | kStatusSafeState | kStatusAdaptationFrozen;
    v.control = false;
    v.adapt = false;
    return v;
  }
  if (state_ == GuardState::kSafe) {
    state_ = GuardState::kRecovering;
    good_run_ = 0;
    v.reinit = true;
  }
  if (state_ == GuardState::kRecovering) {
    if (++good_run_ >= p_.recover_samples) {
      state_ = GuardState::kNormal;
    } else {
      // Estimators run on the good data, the valve stays centred.
      v.status |= kStatusRecovering | kStatusSafeState | kStatusAdaptationFrozen;
      v.control = false;
      v.adapt = false;
      return v;
    }
  }
  if (v.status & kStatusLowSupply) v.adapt = false;  // the plant just changed: do not learn it
  return v;
}

}  // namespace hydroarc
