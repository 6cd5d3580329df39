#include "hydroarc/control/arc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hydroarc/nn/rbf_network.hpp"  // projectRate (eq. 40)

namespace hydroarc {

void checkArcDivisors(const ArcGains& g, const NominalModel& n) {
  const auto check = [](const std::string& name, const ArcDivisor& a, double lower,
                        const std::string& lower_key) {
    const std::string k = "arc." + name + ".";
    if (!(a.max > lower)) {
      relationError(k + "max", a.max, "> " + lower_key + " = " + formatDouble(lower));
    }
    if (!(a.initial >= lower && a.initial <= a.max)) {
      relationError(k + "initial", a.initial,
                    "in [" + lower_key + ", arc." + name + ".max] = [" + formatDouble(lower) +
                        ", " + formatDouble(a.max) + "]");
    }
  };
  check("b2", g.b2, n.b2_min, "controller.b2_min");
  check("b3", g.b3, n.b3_min, "controller.b3_min");
}

ArcController::ArcController(const NominalModel& nominal, const ArcGains& gains)
    : Controller(nominal, /*adaptive=*/true), p_(gains) {
  checkParams(p_, kArcKeys);
  checkArcDivisors(p_, nominal);
  // The divisors theta1, theta4 never go below the declared positive bounds.
  lo_ = {nominal.b2_min, p_.damping.min, p_.disturbance.min, nominal.b3_min, p_.leakage.min};
  hi_ = {p_.b2.max, p_.damping.max, p_.disturbance.max, p_.b3.max, p_.leakage.max};
  const std::array<double, 5> gamma = {p_.b2.gamma, p_.damping.gamma, p_.disturbance.gamma,
                                       p_.b3.gamma, p_.leakage.gamma};
  for (std::size_t i = 0; i < gamma.size(); ++i) gain_[i] = gamma[i] * kArcScales[i];
  observer_ = HighGainObserver(nominal.observer, nominal.period_s);
  doReset(Measurement{});
}

void ArcController::doReset(const Measurement& m0) noexcept {
  observer_.reset(std::isfinite(m0.theta_rad) ? m0.theta_rad : 0.0);
  theta_ = {p_.b2.initial, p_.damping.initial, p_.disturbance.initial, p_.b3.initial,
            p_.leakage.initial};
  sig_ = ArcSignals{};
}

void ArcController::doReinit(const Measurement& m) noexcept {
  observer_.reset(m.theta_rad);
}

void ArcController::doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept {
  if (recovering) sig_.rate = observer_.step(m.theta_rad, dt_s);
}

ArcController::Alpha2 ArcController::alpha2(double x1, double x2hat,
                                            const ReferenceSample& r) const noexcept {
  const double lam = p_.lambda;
  const double b2 = theta_[0], damp = theta_[1], dist = theta_[2];
  const double kb = p_.k2 / nominal().b2_min;
  const double s = (x2hat - r.dtheta_rad_s) + lam * (x1 - r.theta_rad);
  // f2_hat = -theta2 x2_hat + theta3 is linear in x2_hat and free of x1.
  const double f2h = -damp * x2hat + dist;
  const double n = r.ddtheta_rad_s2 - lam * (x2hat - r.dtheta_rad_s) - f2h;
  Alpha2 out{};
  out.alpha2a = n / b2;
  out.s_hat = s;
  out.value = out.alpha2a - kb * s;
  out.d_x1 = -kb * lam;
  out.d_x2hat = (damp - lam) / b2 - kb;
  out.d_t = (r.d3theta_rad_s3 + lam * r.ddtheta_rad_s2) / b2 -
            kb * (-r.ddtheta_rad_s2 - lam * r.dtheta_rad_s);
  return out;
}

double ArcController::doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept {
  const NominalModel& nom = nominal();
  const double x1 = m.theta_rad;
  const double x3 = m.p_load_Pa / nom.pressure_scale_Pa;
  const RateEstimate est = observer_.step(x1, dt_s);
  const double x2h = est.omega_hat;

  const Alpha2 a2 = alpha2(x1, x2h, r);
  const double z3 = x3 - a2.value;
  const double da2 = a2.d_x1 * x2h + a2.d_x2hat * est.domega_hat + a2.d_t;
  const double b3 = theta_[3];
  const double a3a = (da2 + theta_[4] * x3 - theta_[0] * a2.s_hat) / b3;
  const double q = nom.displacement_m3_per_rad * x2h + a3a - (p_.k3 / nom.b3_min) * z3;

  // Tuning functions, for doAdapt.
  tau_ = {a2.s_hat * (a2.alpha2a + z3), -x2h * a2.s_hat, a2.s_hat, a3a * z3, -x3 * z3};
  sig_.z1 = x1 - r.theta_rad;
  sig_.s_hat = a2.s_hat;
  sig_.alpha2a = a2.alpha2a;
  sig_.alpha2 = a2.value;
  sig_.z3 = z3;
  sig_.dalpha2 = da2;
  sig_.alpha3a = a3a;
  sig_.q = q;
  sig_.rate = est;
  return flowToVolts(nom, q, m);
}

// Discontinuous projection (eq. 40's rule on each parameter), Euler at the
// interval; the skeleton calls it only while the loop is closed.
bool ArcController::doAdapt(double dt_s) noexcept {
  if (!p_.adapt) return false;
  for (std::size_t i = 0; i < tau_.size(); ++i) {
    const double rate = projectRate(theta_[i], gain_[i] * tau_[i], lo_[i], hi_[i]);
    const double next = theta_[i] + dt_s * rate;
    if (std::isfinite(next)) theta_[i] = std::clamp(next, lo_[i], hi_[i]);
  }
  return true;
}

ControllerEstimates ArcController::estimates() const {
  ControllerEstimates e;
  const double x2h = sig_.rate.omega_hat;
  const double x3 = sig_.z3 + sig_.alpha2;
  e.omega_hat = x2h;
  e.f2_hat = -theta_[1] * x2h + theta_[2];
  e.b2_hat = theta_[0];
  e.f3_hat = -theta_[3] * nominal().displacement_m3_per_rad * x2h - theta_[4] * x3;
  e.b3_hat = theta_[3];
  return e;
}

}  // namespace hydroarc
