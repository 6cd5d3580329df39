#include "hydroarc/control/nnarc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hydroarc {

NnarcController::NnarcController(const NominalModel& nominal, const NnarcGains& gains)
    : Controller(nominal, /*adaptive=*/true), p_(gains) {
  checkParams(p_, kNnarcKeys);
  observer_ = HighGainObserver(nominal.observer, nominal.period_s);
  f2_init_ = RbfNetwork<2>(p_.f2);
  b2_init_ = RbfNetwork<1>(p_.b2);
  f3_init_ = RbfNetwork<2>(p_.f3);
  b3_init_ = RbfNetwork<1>(p_.b3);
  f2_slots_ = factors_.add(f2_init_);
  b2_slots_ = factors_.add(b2_init_);
  f3_slots_ = factors_.add(f3_init_);
  b3_slots_ = factors_.add(b3_init_);
  f2_ = f2_init_;
  b2_ = b2_init_;
  f3_ = f3_init_;
  b3_ = b3_init_;
}

void NnarcController::doReset(const Measurement& m0) noexcept {
  observer_.reset(std::isfinite(m0.theta_rad) ? m0.theta_rad : 0.0);
  f2_ = f2_init_;
  b2_ = b2_init_;
  f3_ = f3_init_;
  b3_ = b3_init_;
  factors_.clear();
  sig_ = NnarcSignals{};
}

void NnarcController::doReinit(const Measurement& m) noexcept {
  observer_.reset(m.theta_rad);
}

void NnarcController::doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept {
  // While recovering, the observer already runs on the good samples so that it
  // has converged (~5 eps) when control resumes.
  if (recovering) sig_.rate = observer_.step(m.theta_rad, dt_s);
}

NnarcController::Alpha2 NnarcController::alpha2(double x1, double x2hat,
                                                const ReferenceSample& r) noexcept {
  const double lam = p_.lambda;
  // Eqs. 14, 19: s_hat = (x2_hat - dtheta_d) + lambda (x1 - theta_d).
  const double s = (x2hat - r.dtheta_rad_s) + lam * (x1 - r.theta_rad);
  const double ds_dx1 = lam;
  const double ds_dx2 = 1.0;
  const double ds_dt = -r.ddtheta_rad_s2 - lam * r.dtheta_rad_s;

  const RbfOutput<2> f2o = factors_.evaluate(f2_, f2_slots_, {x1, x2hat});
  const RbfOutput<1> b2o = factors_.evaluate(b2_, b2_slots_, {x1});
  // b2_hat never goes below its declared positive bound: we divide by it.
  const bool b2_clamped = !(b2o.value > nominal().b2_min);
  const double b2h = b2_clamped ? nominal().b2_min : b2o.value;
  const double db2_dx1 = b2_clamped ? 0.0 : b2o.grad[0];

  // Eq. 21 (typo fixed): alpha2a = (ddtheta_d - lambda (x2_hat - dtheta_d) - f2_hat) / b2_hat.
  const double n = r.ddtheta_rad_s2 - lam * (x2hat - r.dtheta_rad_s) - f2o.value;
  const double dn_dx1 = -f2o.grad[0];
  const double dn_dx2 = -lam - f2o.grad[1];
  const double dn_dt = r.d3theta_rad_s3 + lam * r.ddtheta_rad_s2;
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
  const double kb = k2 / nominal().b2_min;
  // alpha2s = -(k2/b2_min) s_hat, differentiated through s and (if nonlinear) k2.
  const double a2s = -kb * s;
  const double ds_common = -s / nominal().b2_min * dk_da;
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

double NnarcController::doStep(const Measurement& m, const ReferenceSample& r,
                               double dt_s) noexcept {
  const NominalModel& nom = nominal();
  const double x1 = m.theta_rad;
  const double x3 = m.p_load_Pa / nom.pressure_scale_Pa;
  const RateEstimate est = observer_.step(x1, dt_s);
  // dx2_hat (the acceleration estimate) always comes from the observer.
  const double x2h = lawRate(m, est);

  // Step 1: virtual control alpha2 for x3 (eqs. 20-29).
  const Alpha2 a2 = alpha2(x1, x2h, r);
  const double z3 = x3 - a2.value;
  // The computable part of d(alpha2)/dt: x2 replaced by x2_hat, dx2_hat from
  // the observer equations. The remainder d(alpha2)/dx1 (x2 - x2_hat) is left
  // to the robust term.
  const double da2 = a2.d_x1 * x2h + a2.d_x2hat * est.domega_hat + a2.d_t;

  // Step 2: flow command q (eq. 31, cross term b2_hat s_hat as in the design notes).
  const RbfOutput<2> f3o = factors_.evaluate(f3_, f3_slots_, {x2h, x3});
  const RbfOutput<1> b3o = factors_.evaluate(b3_, b3_slots_, {x1});
  const double b3h = (b3o.value > nom.b3_min) ? b3o.value : nom.b3_min;
  const double a3a = (da2 - f3o.value - a2.b2_hat * a2.s_hat) / b3h;
  double k3 = p_.k3s1 + p_.k3s2;
  if (p_.robust_gain == RobustGainMode::kNonlinear) {
    const RobustBounds& b = p_.bounds;
    const double obs = a2.d_x1 * b.rate_error;
    k3 += (b.f3_bound * b.f3_bound + obs * obs + (b.b3_error * a3a) * (b.b3_error * a3a)) /
          (4.0 * b.eps3);
  }
  double q = a3a - (k3 / nom.b3_min) * z3;
  // Optional extension: with dx3 = b3 (q - A K_theta x2) + ..., the nominal
  // kinematic flow cancels most of f3, which the network then no longer has
  // to learn from zero (the f3 network keeps the remainder).
  if (p_.kinematic_feedforward) q += nom.displacement_m3_per_rad * x2h;

  sig_.z1 = x1 - r.theta_rad;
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
  sig_.rate =
      RateEstimate{.theta_hat = est.theta_hat, .omega_hat = x2h, .domega_hat = est.domega_hat};
  sig_.f2_hat = a2.f2_hat;
  sig_.b2_hat = a2.b2_hat;
  sig_.f3_hat = f3o.value;
  sig_.b3_hat = b3h;
  // Flow to voltage (eq. 8 inverted, P_s measured when reported); the
  // skeleton saturates it.
  return flowToVolts(nom, q, m);
}

// Adaptation (eqs. 36-39 with tuning functions, projection inside adapt()),
// with the phi of this sample's evaluations. The skeleton calls it only while
// the loop is closed (conditional integration).
bool NnarcController::doAdapt(double dt_s) noexcept {
  if (!p_.adapt) return false;
  f2_.adapt(sig_.s_hat, dt_s);                             // Gamma phi_f2 s_hat
  b2_.adapt(sig_.s_hat * (sig_.alpha2a + sig_.z3), dt_s);  // Gamma phi_b2 s_hat (alpha2a + z3)
  f3_.adapt(sig_.z3, dt_s);                                // Gamma phi_f3 z3
  b3_.adapt(sig_.alpha3a * sig_.z3, dt_s);                 // Gamma phi_b3 alpha3a z3
  return true;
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
