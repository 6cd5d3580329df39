#include "hydroarc/control/arc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hydroarc/nn/rbf_network.hpp"  // projectRate (eq. 40)

namespace hydroarc {
namespace {

void requireParameter(const std::string& name, const ArcParameter& a) {
  if (!(std::isfinite(a.min) && std::isfinite(a.max) && a.max > a.min)) {
    throw std::invalid_argument(name + ": need finite min < max, got [" + std::to_string(a.min) +
                                ", " + std::to_string(a.max) + "]");
  }
  if (!(a.initial >= a.min && a.initial <= a.max)) {
    throw std::invalid_argument(name + ".initial = " + std::to_string(a.initial) +
                                ", allowed: within [min, max]");
  }
  requireNonNegative(name + ".gamma", a.gamma);
}

}  // namespace

ArcController::ArcController(const ArcParams& params) : p_(params) {
  validateNominal(p_.nominal);
  requirePositive("arc.lambda", p_.lambda);
  requireNonNegative("arc.k2", p_.k2);
  requireNonNegative("arc.k3", p_.k3);
  // The divisors theta1, theta4 never go below the declared positive bounds.
  p_.b2.min = p_.nominal.b2_min;
  p_.b3.min = p_.nominal.b3_min;
  const std::array<const ArcParameter*, 5> all = {&p_.b2, &p_.damping, &p_.disturbance, &p_.b3,
                                                  &p_.leakage};
  const std::array<const char*, 5> names = {"arc.b2", "arc.damping", "arc.disturbance", "arc.b3",
                                            "arc.leakage"};
  for (std::size_t i = 0; i < all.size(); ++i) {
    requireParameter(names[i], *all[i]);
    lo_[i] = all[i]->min;
    hi_[i] = all[i]->max;
    gain_[i] = all[i]->gamma * kArcScales[i];
  }
  observer_ = HighGainObserver(p_.observer, p_.nominal.period_s);
  guard_ = makeGuard(p_.nominal);
  reset(Measurement{});
  started_ = false;
}

void ArcController::reset(const Measurement& m0) {
  observer_.reset(std::isfinite(m0.theta_rad) ? m0.theta_rad : 0.0);
  guard_.reset(m0, ReferenceSample{});
  theta_ = {p_.b2.initial, p_.damping.initial, p_.disturbance.initial, p_.b3.initial,
            p_.leakage.initial};
  sig_ = ArcSignals{};
  started_ = true;
}

ArcController::Alpha2 ArcController::alpha2(double x1, double x2hat,
                                            const ReferenceSample& r) const noexcept {
  const double lam = p_.lambda;
  const double b2 = theta_[0], damp = theta_[1], dist = theta_[2];
  const double kb = p_.k2 / p_.nominal.b2_min;
  const double s = (x2hat - r.dtheta) + lam * (x1 - r.theta);
  // f2_hat = -theta2 x2_hat + theta3 is linear in x2_hat and free of x1.
  const double f2h = -damp * x2hat + dist;
  const double n = r.ddtheta - lam * (x2hat - r.dtheta) - f2h;
  Alpha2 out{};
  out.alpha2a = n / b2;
  out.s_hat = s;
  out.value = out.alpha2a - kb * s;
  out.d_x1 = -kb * lam;
  out.d_x2hat = (damp - lam) / b2 - kb;
  out.d_t = (r.d3theta + lam * r.ddtheta) / b2 - kb * (-r.ddtheta - lam * r.dtheta);
  return out;
}

ValveCommand ArcController::step(const Measurement& m, const ReferenceSample& r) noexcept {
  if (!started_) reset(m);
  const GuardVerdict g = guard_.check(m, r);
  if (g.reinit) observer_.reset(m.theta_rad);
  if (!g.control) {  // safe state: valve centred; the observer runs while recovering
    if (g.status & kStatusRecovering) sig_.rate = observer_.step(m.theta_rad, g.dt_s);
    ValveCommand safe;
    safe.status = g.status;
    return safe;
  }
  const NominalModel& nom = p_.nominal;
  const double x1 = m.theta_rad;
  const double x3 = m.p_load_Pa / nom.pressure_scale_Pa;
  const RateEstimate est = observer_.step(x1, g.dt_s);
  const double x2h = est.omega_hat;

  const Alpha2 a2 = alpha2(x1, x2h, r);
  const double z3 = x3 - a2.value;
  const double da2 = a2.d_x1 * x2h + a2.d_x2hat * est.domega_hat + a2.d_t;
  const double b3 = theta_[3];
  const double a3a = (da2 + theta_[4] * x3 - theta_[0] * a2.s_hat) / b3;
  const double q = nom.displacement_m3_per_rad * x2h + a3a - (p_.k3 / nom.b3_min) * z3;
  const double u_raw = flowToVolts(nom, q, m);
  ValveCommand cmd = limitCommand(u_raw, nom.u_max_V);
  cmd.status |= g.status;
  const bool saturated = (cmd.status & kStatusSaturated) != 0u;

  // Tuning functions; no parameter moves while the loop is open (saturation),
  // the guard says so, or the step is not finite.
  if (p_.adapt && g.adapt && !saturated && std::isfinite(u_raw)) {
    const std::array<double, 5> tau = {a2.s_hat * (a2.alpha2a + z3), -x2h * a2.s_hat, a2.s_hat,
                                       a3a * z3, -x3 * z3};
    for (std::size_t i = 0; i < tau.size(); ++i) {
      const double rate = projectRate(theta_[i], gain_[i] * tau[i], lo_[i], hi_[i]);
      const double next = theta_[i] + g.dt_s * rate;
      if (std::isfinite(next)) theta_[i] = std::clamp(next, lo_[i], hi_[i]);
    }
  } else {
    cmd.status |= kStatusAdaptationFrozen;
  }

  sig_.z1 = x1 - r.theta;
  sig_.s_hat = a2.s_hat;
  sig_.alpha2a = a2.alpha2a;
  sig_.alpha2 = a2.value;
  sig_.z3 = z3;
  sig_.dalpha2 = da2;
  sig_.alpha3a = a3a;
  sig_.q = q;
  sig_.rate = est;
  return cmd;
}

ControllerEstimates ArcController::estimates() const {
  ControllerEstimates e;
  const double x2h = sig_.rate.omega_hat;
  const double x3 = sig_.z3 + sig_.alpha2;
  e.omega_hat = x2h;
  e.f2_hat = -theta_[1] * x2h + theta_[2];
  e.b2_hat = theta_[0];
  e.f3_hat = -theta_[3] * p_.nominal.displacement_m3_per_rad * x2h - theta_[4] * x3;
  e.b3_hat = theta_[3];
  return e;
}

}  // namespace hydroarc
