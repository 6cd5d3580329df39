#pragma once
// nnarc_dc: desired-compensation NNARC with integral action (ours, after Yao's
// desired compensation ARC, Yao 1997 / Yao and Tomizuka 1997). The paper's
// backstepping (eqs. 14-40) with four changes, derived in docs/nnarc_dc.md:
//  1. the rate observer runs on the tracking error e = theta - theta_d, so it
//     estimates only the rate ERROR z2 (the reference's rate and acceleration
//     are known exactly; the paper's observer lags the whole motion);
//  2. desired compensation: the networks' inputs are the reference (theta_d,
//     dtheta_d), and the measured x3 for f3, never the estimated rate;
//  3. the kinematic flow A K_theta dtheta_d of the declared displacement is fed
//     forward; the f3 network learns only the remainder;
//  4. s = z2_hat + lambda z1 + lambda_i int z1, the integral held whenever the
//     adaptation is (saturated valve, guard), so one anti-windup rule covers both.
// The networks learn corrections relative to the declared nominal b2, b3
// (nnarc_dc_params.hpp); d(alpha2)/dt is analytic, including the weights' rate.
//
// Units: z1 [rad], z2 [rad/s], x3 = p_L / S_c [-], q [m^3/s], gains [1/s].

#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/nnarc_dc_params.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/estimation/high_gain_observer.hpp"
#include "hydroarc/nn/rbf_network.hpp"

namespace hydroarc {

/// Internal signals of the last step, for logging and tests.
struct NnarcDcSignals {
  double z1 = 0.0, z2_hat = 0.0, integral = 0.0, s = 0.0, alpha2 = 0.0, z3 = 0.0;
  double dalpha2 = 0.0, dalpha2_weights = 0.0, alpha3a = 0.0, q = 0.0, q_kinematic = 0.0;
  double omega_hat = 0.0, x3 = 0.0;
  double f2_hat = 0.0, b2_hat = 0.0, f3_hat = 0.0, b3_hat = 0.0;  ///< f3_hat: the remainder
};

using NnarcDcParams = WithNominal<NnarcDcGains>;  ///< nominal model + gains

class NnarcDcController : public Controller {
 public:
  /// Throws ConfigError naming the first value outside its range.
  explicit NnarcDcController(const NominalModel& nominal, const NnarcDcGains& gains = {});
  explicit NnarcDcController(const NnarcDcParams& p) : NnarcDcController(p.nominal, p) {}

  ControllerEstimates estimates() const override;

  const NnarcDcSignals& signals() const { return sig_; }
  const NnarcDcGains& gains() const { return p_; }
  const RbfNetwork<2>& f2Net() const { return f2_; }
  const RbfNetwork<1>& b2Net() const { return b2_; }
  const RbfNetwork<2>& f3Net() const { return f3_; }
  const RbfNetwork<1>& b3Net() const { return b3_; }

  /// alpha2 and its partial derivatives at given error states, with the
  /// current weights (exposed so tests can check them against differences).
  struct Alpha2 {
    double value;    ///< alpha2 [-]
    double d_z1;     ///< d alpha2 / d z1 [1/rad]
    double d_z2hat;  ///< d alpha2 / d z2_hat [s/rad]
    double d_int;    ///< d alpha2 / d int z1 [1/(rad s)]
    double d_t;      ///< along the reference at fixed error states and weights [1/s]
    double d_f2hat;  ///< d alpha2 / d f2_hat (for the weights' rate)
    double d_b2hat;  ///< d alpha2 / d b2_hat (0 while b2_hat sits at b2_min)
    double s, f2_hat, b2_hat;
  };
  Alpha2 alpha2(double z1, double z2hat, double integral, const ReferenceSample& r) noexcept;

 private:
  void doReset(const Measurement& m0) noexcept final;
  void doReinit(const Measurement& m) noexcept final;
  void doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept final;
  double doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept final;
  bool doAdapt(double dt_s) noexcept final;

  NnarcDcGains p_;
  HighGainObserver observer_;  ///< on the tracking error z1
  bool observer_primed_ = false;
  double integral_ = 0.0;  ///< int z1 dt [rad s]
  double z1_learn_ = 0.0;  ///< the last step's z1, saturated at +-learn_error_rad [rad]
  RbfNetwork<2> f2_;
  RbfNetwork<1> b2_;
  RbfNetwork<2> f3_;
  RbfNetwork<1> b3_;
  RbfNetwork<2> f2_init_;
  RbfNetwork<1> b2_init_;
  RbfNetwork<2> f3_init_;
  RbfNetwork<1> b3_init_;
  // The networks' Gaussian factors, computed once where two of them have the
  // same grid on the same input, and the slots of their axes.
  RbfFactorCache factors_;
  std::array<int, 2> f2_slots_{}, f3_slots_{};
  std::array<int, 1> b2_slots_{}, b3_slots_{};
  // The adaptation signals of the last step (sensitivity x Lyapunov signal).
  double sig_f2_ = 0.0, sig_b2_ = 0.0, sig_f3_ = 0.0, sig_b3_ = 0.0;
  NnarcDcSignals sig_{};
};

}  // namespace hydroarc
