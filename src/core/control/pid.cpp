#include "hydroarc/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hydroarc {

PidController::PidController(const PidParams& params) : p_(params) {
  validateNominal(p_.nominal);
  requireNonNegative("pid.kp", p_.kp);
  requireNonNegative("pid.ki", p_.ki);
  requireNonNegative("pid.kd", p_.kd);
  requireNonNegative("pid.derivative_filter_s", p_.derivative_filter_s);
  guard_ = makeGuard(p_.nominal);
}

void PidController::reset(const Measurement& m0) {
  guard_.reset(m0, ReferenceSample{});
  integral_ = 0.0;
  derivative_ = 0.0;
  e_prev_ = 0.0;
  u_prev_ = 0.0;
  primed_ = false;
  sig_ = PidSignals{};
  started_ = true;
}

ValveCommand PidController::step(const Measurement& m, const ReferenceSample& r) noexcept {
  if (!started_) reset(m);
  const GuardVerdict g = guard_.check(m, r);
  if (g.reinit) {  // first good sample after a fault: no derivative kick
    primed_ = false;
    derivative_ = 0.0;
  }
  if (!g.control) {  // safe state: valve centred
    ValveCommand safe;
    safe.status = g.status;
    u_prev_ = 0.0;
    return safe;
  }
  const double T = g.dt_s;
  const double umax = p_.nominal.u_max_V;
  const double e = r.theta - m.theta_rad;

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
      p_.feedforward ? flowToVolts(p_.nominal, p_.nominal.displacement_m3_per_rad * r.dtheta, m)
                     : 0.0;
  const double u_raw = u_ff + p_.kp * e + integral_ + derivative_;
  ValveCommand cmd = limitCommand(u_raw, umax);
  cmd.status |= g.status;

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
  return cmd;
}

}  // namespace hydroarc
