#include "hydroarc/control/nnarc_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hydroarc/control/nominal_model.hpp"

namespace hydroarc {

NnarcStateController::NnarcStateController(const NnarcParams& params) : p_(params) {
  // The shared parameters are validated exactly as for nnarc.
  (void)NnarcController(p_);
  observer_ = HighGainObserver(p_.observer, p_.period_s);
  GuardParams g = p_.guard;
  g.period_s = p_.period_s;
  guard_ = MeasurementGuard(g);
  f2_init_ = RbfNetwork<2>(p_.f2);
  b2_init_ = RbfNetwork<1>(p_.b2);
  f3_init_ = RbfNetwork<2>(p_.f3);
  b3_init_ = RbfNetwork<1>(p_.b3);
  reset(Measurement{});
  started_ = false;
}

void NnarcStateController::reset(const Measurement& m0) {
  observer_.reset(std::isfinite(m0.theta_rad) ? m0.theta_rad : 0.0);
  guard_.reset(m0, ReferenceSample{});
  f2_ = f2_init_;
  b2_ = b2_init_;
  f3_ = f3_init_;
  b3_ = b3_init_;
  sig_ = NnarcSignals{};
  has_rate_ = false;
  started_ = true;
}

void NnarcStateController::setTrueRate(double t_s, double omega_rad_s) noexcept {
  rate_t_s_ = t_s;
  rate_ = omega_rad_s;
  has_rate_ = true;
}

NnarcStateController::Alpha2 NnarcStateController::alpha2(double x1, double x2,
                                                          const ReferenceSample& r) noexcept {
  // The same expressions as NnarcController::alpha2 (eqs. 14, 19, 21, 25-29).
  const double lam = p_.lambda;
  const double s = (x2 - r.dtheta) + lam * (x1 - r.theta);
  const double ds_dx1 = lam;
  const double ds_dx2 = 1.0;
  const double ds_dt = -r.ddtheta - lam * r.dtheta;

  const RbfOutput<2> f2o = f2_.evaluate({x1, x2});
  const RbfOutput<1> b2o = b2_.evaluate({x1});
  const bool b2_clamped = !(b2o.value > p_.b2_min);
  const double b2h = b2_clamped ? p_.b2_min : b2o.value;
  const double db2_dx1 = b2_clamped ? 0.0 : b2o.grad[0];

  const double n = r.ddtheta - lam * (x2 - r.dtheta) - f2o.value;
  const double dn_dx1 = -f2o.grad[0];
  const double dn_dx2 = -lam - f2o.grad[1];
  const double dn_dt = r.d3theta + lam * r.ddtheta;
  const double a2a = n / b2h;
  const double inv_b2 = 1.0 / b2h;
  const double da_dx1 = (dn_dx1 - a2a * db2_dx1) * inv_b2;
  const double da_dx2 = dn_dx2 * inv_b2;
  const double da_dt = dn_dt * inv_b2;

  double k2 = p_.k2s1 + p_.k2s2;
  double dk_da = 0.0;
  if (p_.robust_gain == RobustGainMode::kNonlinear) {
    const RobustBounds& b = p_.bounds;
    const double c0 =
        (b.f2_bound * b.f2_bound + (lam * b.rate_error) * (lam * b.rate_error)) / (4.0 * b.eps2);
    const double c1 = b.b2_error * b.b2_error / (4.0 * b.eps2);
    k2 += c0 + c1 * a2a * a2a;
    dk_da = 2.0 * c1 * a2a;
  }
  const double kb = k2 / p_.b2_min;
  const double ds_common = -s / p_.b2_min * dk_da;
  Alpha2 out{};
  out.value = a2a - kb * s;
  out.d_x1 = da_dx1 + (-kb * ds_dx1 + ds_common * da_dx1);
  out.d_x2 = da_dx2 + (-kb * ds_dx2 + ds_common * da_dx2);
  out.d_t = da_dt + (-kb * ds_dt + ds_common * da_dt);
  out.alpha2a = a2a;
  out.s = s;
  out.b2_hat = b2h;
  out.f2_hat = f2o.value;
  out.k2 = k2;
  return out;
}

ValveCommand NnarcStateController::step(const Measurement& m, const ReferenceSample& r) noexcept {
  if (!started_) reset(m);
  // The true rate must belong to this very sample; otherwise refuse (0 V).
  const bool fresh = has_rate_ && rate_t_s_ == m.t_s;
  const double x2 = fresh ? rate_ : std::numeric_limits<double>::quiet_NaN();
  has_rate_ = false;
  ValveCommand cmd;
  // As NnarcController: the run-time guard first.
  const GuardVerdict guard = guard_.check(m, r);
  cmd.status |= guard.status;
  if (guard.reinit) observer_.reset(m.theta_rad);
  if (!guard.control) {
    if (guard.status & kStatusRecovering) sig_.rate = observer_.step(m.theta_rad, guard.dt_s);
    cmd.u_V = 0.0;
    cmd.u_unsat_V = 0.0;
    return cmd;
  }
  const double x1 = m.theta_rad;
  const double x3 = m.p_load_Pa / p_.pressure_scale_Pa;
  // The observer still runs on theta: its dx2_hat is the acceleration estimate.
  const RateEstimate est = observer_.step(x1, guard.dt_s);
  const double dx2 = est.domega_hat;

  // From here on NnarcController::step, with x2 (true) for x2_hat.
  const Alpha2 a2 = alpha2(x1, x2, r);
  const double z3 = x3 - a2.value;
  const double da2 = a2.d_x1 * x2 + a2.d_x2 * dx2 + a2.d_t;

  const RbfOutput<2> f3o = f3_.evaluate({x2, x3});
  const RbfOutput<1> b3o = b3_.evaluate({x1});
  const double b3h = (b3o.value > p_.b3_min) ? b3o.value : p_.b3_min;
  const double a3a = (da2 - f3o.value - a2.b2_hat * a2.s) / b3h;
  double k3 = p_.k3s1 + p_.k3s2;
  if (p_.robust_gain == RobustGainMode::kNonlinear) {  // as NNARC's
    const RobustBounds& b = p_.bounds;
    const double obs = a2.d_x1 * b.rate_error;
    k3 += (b.f3_bound * b.f3_bound + obs * obs + (b.b3_error * a3a) * (b.b3_error * a3a)) /
          (4.0 * b.eps3);
  }
  const double q = a3a - (k3 / p_.b3_min) * z3;

  NominalModel nom;
  nom.supply_pressure_Pa = p_.supply_pressure_Pa;
  nom.valve_gain = p_.valve_gain;
  nom.pressure_floor_Pa = p_.pressure_floor_Pa;
  const double u_raw = flowToVolts(nom, q, m);
  const ValveCommand lim = limitCommand(u_raw, p_.u_max_V);
  cmd.u_V = lim.u_V;
  cmd.u_unsat_V = lim.u_unsat_V;
  cmd.status |= lim.status;
  const bool saturated = (cmd.status & kStatusSaturated) != 0u;

  if (p_.adapt && guard.adapt && !saturated && std::isfinite(u_raw)) {
    const double dt = guard.dt_s;
    f2_.adapt(a2.s, dt);
    b2_.adapt(a2.s * (a2.alpha2a + z3), dt);
    f3_.adapt(z3, dt);
    b3_.adapt(a3a * z3, dt);
  } else {
    cmd.status |= kStatusAdaptationFrozen;
  }

  sig_.z1 = x1 - r.theta;
  sig_.s_hat = a2.s;
  sig_.alpha2a = a2.alpha2a;
  sig_.alpha2 = a2.value;
  sig_.z3 = z3;
  sig_.dalpha2 = da2;
  sig_.dalpha2_dx1 = a2.d_x1;
  sig_.dalpha2_dx2 = a2.d_x2;
  sig_.dalpha2_dt = a2.d_t;
  sig_.alpha3a = a3a;
  sig_.q = q;
  sig_.k2 = a2.k2;
  sig_.k3 = k3;
  sig_.rate = RateEstimate{est.theta_hat, x2, dx2};
  sig_.f2_hat = a2.f2_hat;
  sig_.b2_hat = a2.b2_hat;
  sig_.f3_hat = f3o.value;
  sig_.b3_hat = b3h;
  return cmd;
}

ControllerEstimates NnarcStateController::estimates() const {
  ControllerEstimates e;
  e.omega_hat = sig_.rate.omega_hat;  // the true rate it was given
  e.f2_hat = sig_.f2_hat;
  e.b2_hat = sig_.b2_hat;
  e.f3_hat = sig_.f3_hat;
  e.b3_hat = sig_.b3_hat;
  return e;
}

}  // namespace hydroarc
