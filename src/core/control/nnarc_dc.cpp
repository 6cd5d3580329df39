#include "hydroarc/control/nnarc_dc.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

namespace {

/// d(output)/dt of a network whose weights move by dW/dt = Proj(Gamma phi
/// signal) (eq. 40), per unit output_scale: sum_j phi_j dw_j/dt, with the phi
/// of its last evaluation. This is the rate adapt() applies (before it clamps
/// an overshooting weight), so d(alpha2)/dW dW/dt is computed, not left out.
template <int D>
double outputRate(const RbfNetwork<D>& net, double signal) noexcept {
  const RbfNetworkParams<D>& p = net.params();
  double rate = 0.0;
  for (int j = 0; j < net.neurons(); ++j) {
    const double phi = net.phi(j);
    rate += phi * projectRate(net.weight(j), p.gamma * phi * signal, p.w_min, p.w_max);
  }
  return p.output_scale * rate;
}

}  // namespace

NnarcDcController::NnarcDcController(const NominalModel& nominal, const NnarcDcGains& gains)
    : Controller(nominal, /*adaptive=*/true), p_(gains) {
  checkParams(p_, kNnarcDcKeys);
  observer_ = HighGainObserver(nominal.observer, nominal.period_s);
  f2_init_ = RbfNetwork<2>(p_.f2);
  b2_init_ = RbfNetwork<1>(p_.b2);
  f3_init_ = RbfNetwork<2>(p_.f3);
  b3_init_ = RbfNetwork<1>(p_.b3);
  f2_slots_ = factors_.add(f2_init_);
  b2_slots_ = factors_.add(b2_init_);
  f3_slots_ = factors_.add(f3_init_);
  b3_slots_ = factors_.add(b3_init_);
  doReset(Measurement{});
}

void NnarcDcController::doReset(const Measurement& /*m0*/) noexcept {
  // The observer starts on the first sample's tracking error (the reference
  // is not known here), with z2_hat = 0.
  observer_primed_ = false;
  integral_ = 0.0;
  z1_learn_ = 0.0;
  f2_ = f2_init_;
  b2_ = b2_init_;
  f3_ = f3_init_;
  b3_ = b3_init_;
  factors_.clear();
  sig_f2_ = sig_b2_ = sig_f3_ = sig_b3_ = 0.0;
  sig_ = NnarcDcSignals{};
}

// After a fault the error observer restarts on the first good sample's error.
// The integral and the weights are kept: they hold what was learnt, and the
// integral did not move while the valve was centred (no doAdapt).
void NnarcDcController::doReinit(const Measurement& /*m*/) noexcept {
  observer_primed_ = false;
}

// The error observer needs the reference, which a safe sample does not get;
// it restarts at control resumption instead (doReinit).
void NnarcDcController::doSafeSample(const Measurement& /*m*/, double /*dt_s*/,
                                     bool /*recovering*/) noexcept {}

NnarcDcController::Alpha2 NnarcDcController::alpha2(double z1, double z2hat, double integral,
                                                    const ReferenceSample& r) noexcept {
  const NominalModel& nom = nominal();
  const double lam = p_.lambda, lam_i = p_.lambda_i;
  const double kb = p_.k2 / nom.b2_nominal;
  // s = z2_hat + lambda z1 + lambda_i int z1 (eq. 14 with integral action).
  const double s = z2hat + lam * z1 + lam_i * integral;

  // Desired compensation: the networks see the reference, so their outputs
  // move with time only (d/dt through dtheta_d, ddtheta_d).
  const RbfOutput<2> f2o = factors_.evaluate(f2_, f2_slots_, {r.theta_rad, r.dtheta_rad_s});
  const RbfOutput<1> b2o = factors_.evaluate(b2_, b2_slots_, {r.theta_rad});
  const double f2h = nom.b2_nominal * f2o.value;
  const double df2_dt =
      nom.b2_nominal * (f2o.grad[0] * r.dtheta_rad_s + f2o.grad[1] * r.ddtheta_rad_s2);
  const double b2_raw = nom.b2_nominal * (1.0 + b2o.value);
  // b2_hat never goes below its declared positive bound: we divide by it.
  const bool clamped = !(b2_raw > nom.b2_min);
  const double b2h = clamped ? nom.b2_min : b2_raw;
  const double db2_dt = clamped ? 0.0 : nom.b2_nominal * b2o.grad[0] * r.dtheta_rad_s;

  // Step 1 (eq. 21 in error form): with x3 = alpha2 + z3,
  //   ds/dt = (f2 - f2_hat) + (b2 - b2_hat) x3 + b2_hat z3 - b2_hat (k2/b2_nominal) s
  //           + lambda (z2 - z2_hat) + d2.
  const double n = r.ddtheta_rad_s2 - f2h - lam * z2hat - lam_i * z1;
  const double dn_dt = r.d3theta_rad_s3 - df2_dt;
  Alpha2 out{};
  out.value = n / b2h - kb * s;
  out.d_z1 = -lam_i / b2h - kb * lam;
  out.d_z2hat = -lam / b2h - kb;
  out.d_int = -kb * lam_i;
  out.d_t = dn_dt / b2h - n * db2_dt / (b2h * b2h);
  out.d_f2hat = -1.0 / b2h;
  out.d_b2hat = clamped ? 0.0 : -n / (b2h * b2h);
  out.s = s;
  out.f2_hat = f2h;
  out.b2_hat = b2h;
  return out;
}

double NnarcDcController::doStep(const Measurement& m, const ReferenceSample& r,
                                 double dt_s) noexcept {
  const NominalModel& nom = nominal();
  const double z1 = m.theta_rad - r.theta_rad;
  if (!observer_primed_) {
    observer_.reset(z1);
    observer_primed_ = true;
  }
  // The observer of eqs. 11-13 on the tracking error: z1'' is small where the
  // loop tracks, so its lag error is small too (the paper's observer has to
  // follow the whole acceleration theta'').
  const RateEstimate est = observer_.step(z1, dt_s);
  const double z2h = est.omega_hat;
  const double x3 = m.p_load_Pa / nom.pressure_scale_Pa;

  const Alpha2 a2 = alpha2(z1, z2h, integral_, r);
  const double z3 = x3 - a2.value;

  // The learning signals saturate at the edge of the learning zone: s at
  // +-lambda e_L, z1 at +-e_L (e_L = learn_error_rad). Near the reference they
  // are the Lyapunov signals; after a start-up step or a fault, where s is a
  // thousand times larger, the weights and the integral still move the right
  // way, but at a bounded rate (docs/nnarc_dc.md, item 7).
  const double e_l = p_.learn_error_rad;
  const double s_learn = std::clamp(a2.s, -p_.lambda * e_l, p_.lambda * e_l);
  z1_learn_ = std::clamp(z1, -e_l, e_l);
  // Adaptation signals (sensitivity of each estimate to its weights times the
  // Lyapunov signal): f2: s, b2: s x3, f3: z3 / c, b3: alpha3a z3 / c.
  const double c_f3 = nom.b3_nominal * nom.displacement_m3_per_rad;
  sig_f2_ = nom.b2_nominal * p_.f2.output_scale * s_learn;
  sig_b2_ = nom.b2_nominal * p_.b2.output_scale * s_learn * x3;

  // d(alpha2)/dt, computable part: z1' = z2 replaced by z2_hat, dz2_hat from
  // the observer's equations, d(int z1)/dt = z1 (clipped), and the weights' own
  // rate (the term the paper leaves out). The remainder d_z1 (z2 - z2_hat) is
  // left to the feedback gains, as in the paper.
  double dalpha2_w = 0.0;
  if (p_.adapt) {
    dalpha2_w = a2.d_f2hat * nom.b2_nominal * outputRate(f2_, sig_f2_) +
                a2.d_b2hat * nom.b2_nominal * outputRate(b2_, sig_b2_);
  }
  const double da2 =
      a2.d_t + a2.d_z1 * z2h + a2.d_z2hat * est.domega_hat + a2.d_int * z1_learn_ + dalpha2_w;

  // Step 2 (eq. 31 with the kinematic flow fed forward on the reference rate):
  //   dz3/dt = f3r + b3 q' - d(alpha2)/dt,  f3r = f3 + b3 A K_theta dtheta_d.
  const RbfOutput<2> f3o = factors_.evaluate(f3_, f3_slots_, {r.dtheta_rad_s, x3});
  const RbfOutput<1> b3o = factors_.evaluate(b3_, b3_slots_, {r.theta_rad});
  const double f3h = c_f3 * f3o.value;
  const double b3_raw = nom.b3_nominal * (1.0 + b3o.value);
  const double b3h = (b3_raw > nom.b3_min) ? b3_raw : nom.b3_min;
  const double a3a = (da2 - f3h - p_.coupling * a2.b2_hat * a2.s) / b3h;
  const double q_kin = nom.displacement_m3_per_rad * r.dtheta_rad_s;
  const double q = q_kin + a3a - (p_.k3 / nom.b3_nominal) * z3;
  // z3 enters V with the weight 1/c.
  sig_f3_ = c_f3 * p_.f3.output_scale * z3 / p_.coupling;
  sig_b3_ = nom.b3_nominal * p_.b3.output_scale * a3a * z3 / p_.coupling;

  sig_.z1 = z1;
  sig_.z2_hat = z2h;
  sig_.integral = integral_;
  sig_.s = a2.s;
  sig_.alpha2 = a2.value;
  sig_.z3 = z3;
  sig_.dalpha2 = da2;
  sig_.dalpha2_weights = dalpha2_w;
  sig_.alpha3a = a3a;
  sig_.q = q;
  sig_.q_kinematic = q_kin;
  sig_.omega_hat = r.dtheta_rad_s + z2h;
  sig_.x3 = x3;
  sig_.f2_hat = a2.f2_hat;
  sig_.b2_hat = a2.b2_hat;
  sig_.f3_hat = f3h;
  sig_.b3_hat = b3h;
  // Flow to voltage (eq. 8 inverted, P_s measured when reported); the
  // skeleton saturates it.
  return flowToVolts(nom, q, m);
}

// The skeleton calls this only while the loop is closed (valve not saturated,
// guard allowing): the integral and the weights share this one anti-windup
// rule, and the same saturated learning signals.
bool NnarcDcController::doAdapt(double dt_s) noexcept {
  integral_ += z1_learn_ * dt_s;
  if (!p_.adapt) return false;
  f2_.adapt(sig_f2_, dt_s);
  b2_.adapt(sig_b2_, dt_s);
  f3_.adapt(sig_f3_, dt_s);
  b3_.adapt(sig_b3_, dt_s);
  return true;
}

ControllerEstimates NnarcDcController::estimates() const {
  ControllerEstimates e;
  e.omega_hat = sig_.omega_hat;
  e.f2_hat = sig_.f2_hat;
  e.b2_hat = sig_.b2_hat;
  // The whole f3 of eq. 10 (dx3 = f3 + b3 q), comparable with the logged truth:
  // the learnt remainder minus the kinematic flow's share b3_hat A K_theta dtheta_d.
  e.f3_hat = sig_.f3_hat - sig_.b3_hat * sig_.q_kinematic;
  e.b3_hat = sig_.b3_hat;
  return e;
}

}  // namespace hydroarc
