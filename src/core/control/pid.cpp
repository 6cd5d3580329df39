#include "hydroarc/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hydroarc {

PidController::PidController(const NominalModel& nominal, const PidGains& gains)
    : Controller(nominal, /*adaptive=*/false), p_(gains) {
  checkParams(p_, kPidKeys);
}

void PidController::doReset(const Measurement& /*m0*/) noexcept {
  integral_ = 0.0;
  derivative_ = 0.0;
  e_prev_ = 0.0;
  u_prev_ = 0.0;
  primed_ = false;
  sig_ = PidSignals{};
}

// First good sample after a fault: no derivative kick; the integrator keeps
// its last good value.
void PidController::doReinit(const Measurement& /*m*/) noexcept {
  primed_ = false;
  derivative_ = 0.0;
}

void PidController::doSafeSample(const Measurement& /*m*/, double /*dt_s*/,
                                 bool /*recovering*/) noexcept {
  u_prev_ = 0.0;  // the valve is centred
}

double PidController::doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept {
  const double T = dt_s;
  const double umax = nominal().u_max_V;
  const double e = r.theta_rad - m.theta_rad;

  // Derivative of the filtered error; the first sample has no previous error
  // (bumpless: d = 0).
  const double de = primed_ ? e - e_prev_ : 0.0;
  const double d_next =
      (p_.derivative_filter_s * derivative_ + p_.kd * de) / (p_.derivative_filter_s + T);

  // Conditional integration: hold the integrator while the last command was at
  // the limit and this error would drive it further into the limit.
  const bool at_limit = !(std::fabs(u_prev_) < umax);
  const bool same_dir = (e > 0.0 && u_prev_ > 0.0) || (e < 0.0 && u_prev_ < 0.0);
  const bool hold = at_limit && same_dir;
  if (!hold) {
    const double i_next = integral_ + p_.ki * T * e;
    // Commit only a finite value, then keep it within the command range.
    if (std::isfinite(i_next)) integral_ = std::clamp(i_next, -umax, umax);
  }
  if (std::isfinite(d_next)) derivative_ = d_next;

  const double u_ff =
      p_.feedforward ? flowToVolts(nominal(), nominal().displacement_m3_per_rad * r.dtheta_rad_s, m)
                     : 0.0;
  const double u_raw = u_ff + p_.kp * e + integral_ + derivative_;

  if (std::isfinite(e)) {
    e_prev_ = e;
    primed_ = true;
  }
  u_prev_ = std::isfinite(u_raw) ? u_raw : 0.0;
  sig_.error = e;
  sig_.u_ff = u_ff;
  sig_.proportional = p_.kp * e;
  sig_.integral = integral_;
  sig_.derivative = derivative_;
  sig_.integration_held = hold;
  return u_raw;
}

}  // namespace hydroarc
