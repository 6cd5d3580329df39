#pragma once
// Model-based adaptive robust control (ARC) in the style of Yao and Tomizuka
// (Automatica 1997) and Yao, Bu, Reedy and Chiu (IEEE/ASME T-Mech 2000): the
// same high-gain observer and the same backstepping as NNARC (nnarc.hpp), but
// the unknowns are a few physical parameters with linear-in-parameters
// regressors instead of RBF networks, each kept in known bounds by the
// discontinuous projection.
//
// Model (x3 = p_L / S_c, q the load flow [m^3/s], A K_theta known geometry):
//   dx2 = theta1 x3 - theta2 x2 + theta3 + Delta2
//   dx3 = theta4 (q - A K_theta x2) - theta5 x3 + Delta3
// theta1 = b2 = K_T A S_c / I, theta2 = b / I, theta3 = d_n / I (the lumped
// constant disturbance), theta4 = b3 = 4 beta_e / (V_t S_c),
// theta5 = b3 C_m S_c (leakage). Delta2, Delta3 (time-varying disturbance,
// observer error) are left to the robust feedback.
//
// Step 1: s = (x2_hat - dtheta_d) + lambda z1, f2_hat = -theta2 x2_hat + theta3,
//   alpha2a = (ddtheta_d - lambda (x2_hat - dtheta_d) - f2_hat) / theta1,
//   alpha2  = alpha2a - (k2 / b2_min) s.
// Step 2: z3 = x3 - alpha2, dalpha2_c analytic with dx2_hat from the observer,
//   alpha3a = (dalpha2_c + theta5 x3 - theta1 s) / theta4,
//   q = A K_theta x2_hat + alpha3a - (k3 / b3_min) z3, then the orifice law.
// Inputs pass NNARC's run-time guard first (safe state at 0 V on a fault, the
// observer re-initialised on recovery); P_s as NNARC takes it.
// Adaptation (tuning functions, Euler at T, frozen while saturated):
//   dtheta_i = Proj(gamma_i S_i phi_i tau_i), phi tau = s (alpha2a + z3),
//   -x2_hat s, s, alpha3a z3, -x3 z3 for i = 1..5. S_i are the output scales
//   of the matching NNARC networks (1e4, 1e3, 1e3, 1e8, 1e4), so a gamma here
//   means what nnarc.<net>.gamma means there.

#include <array>

#include "hydroarc/control/arc_params.hpp"
#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/estimation/high_gain_observer.hpp"

namespace hydroarc {

/// The divisors' bounds across blocks: arc.b2.initial in [controller.b2_min,
/// arc.b2.max], the same for b3; throws ConfigError.
void checkArcDivisors(const ArcGains& g, const NominalModel& n);

/// Normalising scales S_i of the adaptation laws (see the header comment).
inline constexpr std::array<double, 5> kArcScales = {1e4, 1e3, 1e3, 1e8, 1e4};

struct ArcSignals {
  double z1 = 0.0, s_hat = 0.0, alpha2a = 0.0, alpha2 = 0.0, z3 = 0.0;
  double dalpha2 = 0.0, alpha3a = 0.0, q = 0.0;
  RateEstimate rate{};
};

using ArcParams = WithNominal<ArcGains>;  ///< nominal model + gains

class ArcController final : public Controller {
 public:
  /// Throws ConfigError naming the first value outside its range.
  explicit ArcController(const NominalModel& nominal, const ArcGains& gains = {});
  explicit ArcController(const ArcParams& p) : ArcController(p.nominal, p) {}

  ControllerEstimates estimates() const override;

  /// theta1..theta5 (b2, b/I, d_n/I, b3, b3 C_m S_c), current estimates.
  const std::array<double, 5>& theta() const { return theta_; }
  const ArcSignals& signals() const { return sig_; }
  const ArcGains& gains() const { return p_; }

  struct Alpha2 {
    double value, d_x1, d_x2hat, d_t, alpha2a, s_hat;
  };
  /// alpha2 and its partial derivatives with the current estimates (exposed so
  /// tests can check the analytic derivative against differences).
  Alpha2 alpha2(double x1, double x2hat, const ReferenceSample& r) const noexcept;

 private:
  void doReset(const Measurement& m0) noexcept override;
  void doReinit(const Measurement& m) noexcept override;
  void doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept override;
  double doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept override;
  bool doAdapt(double dt_s) noexcept override;

  ArcGains p_;
  HighGainObserver observer_;
  std::array<double, 5> theta_{};
  std::array<double, 5> lo_{}, hi_{}, gain_{};  ///< bounds and gamma_i S_i
  ArcSignals sig_{};
  std::array<double, 5> tau_{};  ///< tuning functions of the last step
};

}  // namespace hydroarc
