#include "hydroarc/control/nnarc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hydroarc/control/nominal_model.hpp"

namespace hydroarc {

NnarcParams::NnarcParams() {
  constexpr double kPi = 3.14159265358979323846;
  // Input boxes cover the elbow's range of motion (|theta| <= 1 rad), rate
  // (|omega| <= pi rad/s) and pressure (|p_L| <= 2 S_c = P_s). Output scales
  // are the orders of magnitude of the paper's functions (design notes s. 2),
  // so weights are O(1).
  f2.axes = {RbfAxis{-1.0, 1.0, 9}, RbfAxis{-kPi, kPi, 9}};
  f2.output_scale = 1000.0;  // rad/s^2
  f2.w_min = -10.0;
  f2.w_max = 10.0;
  f2.gamma = 2000.0;
  f2.initial_output = 0.0;

  b2.axes = {RbfAxis{-1.0, 1.0, 9}};
  b2.output_scale = 1e4;  // rad/s^2 per unit x3
  b2.w_min = 0.0;
  b2.w_max = 5.0;
  b2.gamma = 30.0;
  b2.initial_output = 8000.0;  // nominal K_T A S_c / I, rounded down

  // Only 5 centres along x3: a finer pressure grid let the network learn steep
  // x3 slopes that act as pressure feedback and excite the lightly damped
  // hydraulic mode (~920 Hz) in long runs (README, "Tuning").
  f3.axes = {RbfAxis{-kPi, kPi, 9}, RbfAxis{-2.0, 2.0, 5}};
  f3.output_scale = 1e4;  // 1/s
  f3.w_min = -10.0;
  f3.w_max = 10.0;
  f3.gamma = 30.0;
  f3.initial_output = 0.0;

  b3.axes = {RbfAxis{-1.0, 1.0, 9}};
  b3.output_scale = 1e8;  // 1/m^3
  b3.w_min = 0.0;
  b3.w_max = 5.0;
  b3.gamma = 30.0;
  b3.initial_output = 7.5e7;  // nominal 4 beta_e / (V_t S_c), rounded down
}

NnarcController::NnarcController(const NnarcParams& params) : p_(params) {
  nominal_.period_s = p_.period_s;
  nominal_.pressure_scale_Pa = p_.pressure_scale_Pa;
  nominal_.supply_pressure_Pa = p_.supply_pressure_Pa;
  nominal_.valve_gain = p_.valve_gain;
  nominal_.u_max_V = p_.u_max_V;
  nominal_.pressure_floor_Pa = p_.pressure_floor_Pa;
  nominal_.b2_min = p_.b2_min;
  nominal_.b3_min = p_.b3_min;
  validateNominal(nominal_);  // the same checks as every baseline's
  requirePositive("controller.lambda", p_.lambda);
  requireNonNegative("controller.k2s1", p_.k2s1);
  requireNonNegative("controller.k2s2", p_.k2s2);
  requireNonNegative("controller.k3s1", p_.k3s1);
  requireNonNegative("controller.k3s2", p_.k3s2);
  observer_ = HighGainObserver(p_.observer, p_.period_s);
  GuardParams g = p_.guard;
  g.period_s = p_.period_s;
  guard_ = MeasurementGuard(g);
  f2_init_ = RbfNetwork<2>(p_.f2);
  b2_init_ = RbfNetwork<1>(p_.b2);
  f3_init_ = RbfNetwork<2>(p_.f3);
  b3_init_ = RbfNetwork<1>(p_.b3);
  f2_ = f2_init_;
  b2_ = b2_init_;
  f3_ = f3_init_;
  b3_ = b3_init_;
}

void NnarcController::reset(const Measurement& m0) {
  observer_.reset(std::isfinite(m0.theta_rad) ? m0.theta_rad : 0.0);
  guard_.reset(m0, ReferenceSample{});
  f2_ = f2_init_;
  b2_ = b2_init_;
  f3_ = f3_init_;
  b3_ = b3_init_;
  sig_ = NnarcSignals{};
  started_ = true;
}

NnarcController::Alpha2 NnarcController::alpha2(double x1, double x2hat,
                                                const ReferenceSample& r) noexcept {
  const double lam = p_.lambda;
  // Eqs. 14, 19: s_hat = (x2_hat - dtheta_d) + lambda (x1 - theta_d).
  const double s = (x2hat - r.dtheta) + lam * (x1 - r.theta);
  const double ds_dx1 = lam;
  const double ds_dx2 = 1.0;
  const double ds_dt = -r.ddtheta - lam * r.dtheta;

  const RbfOutput<2> f2o = f2_.evaluate({x1, x2hat});
  const RbfOutput<1> b2o = b2_.evaluate({x1});
  // b2_hat never goes below its declared positive bound: we divide by it.
  const bool b2_clamped = !(b2o.value > p_.b2_min);
  const double b2h = b2_clamped ? p_.b2_min : b2o.value;
  const double db2_dx1 = b2_clamped ? 0.0 : b2o.grad[0];

  // Eq. 21 (typo fixed): alpha2a = (ddtheta_d - lambda (x2_hat - dtheta_d) - f2_hat) / b2_hat.
  const double n = r.ddtheta - lam * (x2hat - r.dtheta) - f2o.value;
  const double dn_dx1 = -f2o.grad[0];
  const double dn_dx2 = -lam - f2o.grad[1];
  const double dn_dt = r.d3theta + lam * r.ddtheta;
  const double a2a = n / b2h;
  const double inv_b2 = 1.0 / b2h;
  const double da_dx1 = (dn_dx1 - a2a * db2_dx1) * inv_b2;
  const double da_dx2 = dn_dx2 * inv_b2;
  const double da_dt = dn_dt * inv_b2;

  // Robust gain k2 = k2s1 + k2s2 (eqs. 25-29). Nonlinear: k2s2 = c0 + c1 alpha2a^2.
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
  // alpha2s = -(k2/b2_min) s_hat, differentiated through s and (if nonlinear) k2.
  const double a2s = -kb * s;
  const double ds_common = -s / p_.b2_min * dk_da;
  Alpha2 out{};
  out.value = a2a + a2s;
  out.d_x1 = da_dx1 + (-kb * ds_dx1 + ds_common * da_dx1);
  out.d_x2hat = da_dx2 + (-kb * ds_dx2 + ds_common * da_dx2);
  out.d_t = da_dt + (-kb * ds_dt + ds_common * da_dt);
  out.alpha2a = a2a;
  out.s_hat = s;
  out.b2_hat = b2h;
  out.f2_hat = f2o.value;
  out.k2 = k2;
  return out;
}

ValveCommand NnarcController::step(const Measurement& m, const ReferenceSample& r) noexcept {
  return stepImpl(m, r, nullptr);
}

ValveCommand NnarcController::stepImpl(const Measurement& m, const ReferenceSample& r,
                                       const double* true_rate) noexcept {
  if (!started_) reset(m);
  ValveCommand cmd;
  // Run-time checks first: a bad input never reaches the estimators or the law.
  const GuardVerdict guard = guard_.check(m, r);
  cmd.status |= guard.status;
  if (guard.reinit) observer_.reset(m.theta_rad);
  if (!guard.control) {
    // Safe state: valve centred (hydraulic lock). While recovering, the
    // observer already runs on the good samples so that it has converged
    // (~5 eps) when control resumes.
    if (guard.status & kStatusRecovering) sig_.rate = observer_.step(m.theta_rad, guard.dt_s);
    cmd.u_V = 0.0;
    cmd.u_unsat_V = 0.0;
    return cmd;
  }
  const double x1 = m.theta_rad;
  const double x3 = m.p_load_Pa / p_.pressure_scale_Pa;
  const RateEstimate est = observer_.step(x1, guard.dt_s);
  // The upper bound nnarc_state substitutes the true rate here, and only here;
  // dx2_hat (the acceleration estimate) still comes from the observer.
  const double x2h = (true_rate != nullptr) ? *true_rate : est.omega_hat;

  // Step 1: virtual control alpha2 for x3 (eqs. 20-29).
  const Alpha2 a2 = alpha2(x1, x2h, r);
  const double z3 = x3 - a2.value;
  // The computable part of d(alpha2)/dt: x2 replaced by x2_hat, dx2_hat from
  // the observer equations. The remainder d(alpha2)/dx1 (x2 - x2_hat) is left
  // to the robust term.
  const double da2 = a2.d_x1 * x2h + a2.d_x2hat * est.domega_hat + a2.d_t;

  // Step 2: flow command q (eq. 31, cross term b2_hat s_hat as in the design notes).
  const RbfOutput<2> f3o = f3_.evaluate({x2h, x3});
  const RbfOutput<1> b3o = b3_.evaluate({x1});
  const double b3h = (b3o.value > p_.b3_min) ? b3o.value : p_.b3_min;
  const double a3a = (da2 - f3o.value - a2.b2_hat * a2.s_hat) / b3h;
  double k3 = p_.k3s1 + p_.k3s2;
  if (p_.robust_gain == RobustGainMode::kNonlinear) {
    const RobustBounds& b = p_.bounds;
    const double obs = a2.d_x1 * b.rate_error;
    k3 += (b.f3_bound * b.f3_bound + obs * obs + (b.b3_error * a3a) * (b.b3_error * a3a)) /
          (4.0 * b.eps3);
  }
  double q = a3a - (k3 / p_.b3_min) * z3;
  // Optional extension: with dx3 = b3 (q - A K_theta x2) + ..., the nominal
  // kinematic flow cancels most of f3, which the network then no longer has
  // to learn from zero (the f3 network keeps the remainder).
  if (p_.kinematic_feedforward) q += p_.displacement_m3_per_rad * x2h;

  // Flow to voltage (eq. 8 inverted, P_s measured when reported), then the
  // saturation; the same helpers as the baselines use.
  const double u_raw = flowToVolts(nominal_, q, m);
  const ValveCommand lim = limitCommand(u_raw, p_.u_max_V);
  cmd.u_V = lim.u_V;
  cmd.u_unsat_V = lim.u_unsat_V;
  cmd.status |= lim.status;
  const bool saturated = (lim.status & kStatusSaturated) != 0u;

  // Adaptation (eqs. 36-39 with tuning functions, projection inside adapt()).
  // Anti-windup: while the valve is saturated the loop is open, so no weight
  // moves (conditional integration); so does a non-finite step.
  const bool learn = p_.adapt && guard.adapt && !saturated && std::isfinite(u_raw);
  if (learn) {
    const double dt = guard.dt_s;
    f2_.adapt(a2.s_hat, dt);                      // Gamma phi_f2 s_hat
    b2_.adapt(a2.s_hat * (a2.alpha2a + z3), dt);  // Gamma phi_b2 s_hat (alpha2a + z3)
    f3_.adapt(z3, dt);                            // Gamma phi_f3 z3
    b3_.adapt(a3a * z3, dt);                      // Gamma phi_b3 alpha3a z3
  } else {
    cmd.status |= kStatusAdaptationFrozen;
  }

  sig_.z1 = x1 - r.theta;
  sig_.s_hat = a2.s_hat;
  sig_.alpha2a = a2.alpha2a;
  sig_.alpha2 = a2.value;
  sig_.z3 = z3;
  sig_.dalpha2 = da2;
  sig_.dalpha2_dx1 = a2.d_x1;
  sig_.dalpha2_dx2 = a2.d_x2hat;
  sig_.dalpha2_dt = a2.d_t;
  sig_.alpha3a = a3a;
  sig_.q = q;
  sig_.k2 = a2.k2;
  sig_.k3 = k3;
  sig_.rate = RateEstimate{est.theta_hat, x2h, est.domega_hat};
  sig_.f2_hat = a2.f2_hat;
  sig_.b2_hat = a2.b2_hat;
  sig_.f3_hat = f3o.value;
  sig_.b3_hat = b3h;
  return cmd;
}

ControllerEstimates NnarcController::estimates() const {
  ControllerEstimates e;
  e.omega_hat = sig_.rate.omega_hat;
  e.f2_hat = sig_.f2_hat;
  e.b2_hat = sig_.b2_hat;
  e.f3_hat = sig_.f3_hat;
  e.b3_hat = sig_.b3_hat;
  return e;
}

}  // namespace hydroarc
