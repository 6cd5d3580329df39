#pragma once
// Observer-based neural-network adaptive robust control (NNARC) of the swing
// cylinder: backstepping on the semi-strict-feedback form (paper eqs. 9-10,
// 14-40, typos fixed as in the design notes).
//
// Units: x1 = theta [rad], x2 = omega [rad/s], x3 = p_L / S_c [-], the step-2
// input q is the load flow [m^3/s]. Gains: lambda, k2, k3 in [1/s].

#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/nnarc_params.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/estimation/high_gain_observer.hpp"
#include "hydroarc/nn/rbf_network.hpp"

namespace hydroarc {

/// Internal signals of the last step, for logging and tests.
struct NnarcSignals {
  double z1 = 0.0, s_hat = 0.0, alpha2a = 0.0, alpha2 = 0.0, z3 = 0.0;
  double dalpha2 = 0.0, alpha3a = 0.0, q = 0.0, k2 = 0.0, k3 = 0.0;
  double dalpha2_dx1 = 0.0, dalpha2_dx2 = 0.0, dalpha2_dt = 0.0;
  RateEstimate rate{};
  double f2_hat = 0.0, b2_hat = 0.0, f3_hat = 0.0, b3_hat = 0.0;
};

using NnarcParams = WithNominal<NnarcGains>;  ///< nominal model + gains

class NnarcController : public Controller {
 public:
  /// Throws ConfigError naming the first value outside its range.
  explicit NnarcController(const NominalModel& nominal, const NnarcGains& gains = {});
  explicit NnarcController(const NnarcParams& p) : NnarcController(p.nominal, p) {}

  ControllerEstimates estimates() const override;

  const NnarcSignals& signals() const { return sig_; }
  const NnarcGains& gains() const { return p_; }
  const RbfNetwork<2>& f2Net() const { return f2_; }
  const RbfNetwork<1>& b2Net() const { return b2_; }
  const RbfNetwork<2>& f3Net() const { return f3_; }
  const RbfNetwork<1>& b3Net() const { return b3_; }

  /// alpha2 and its partial derivatives at given inputs, with the current
  /// weights; exposed so tests can check the analytic derivative (eq. 31).
  struct Alpha2 {
    double value, d_x1, d_x2hat, d_t, alpha2a, s_hat, b2_hat, f2_hat, k2;
  };
  Alpha2 alpha2(double x1, double x2hat, const ReferenceSample& r) noexcept;

 protected:
  /// The rate the law uses for x2 (s_hat, alpha2, the network inputs, the x2
  /// term of dalpha2_c): the observer's x2_hat. The upper bound nnarc_state
  /// substitutes the true rate here, and only here.
  virtual double lawRate(const Measurement& m, const RateEstimate& observed) noexcept {
    (void)m;
    return observed.omega_hat;
  }
  void doReset(const Measurement& m0) noexcept override;

 private:
  void doReinit(const Measurement& m) noexcept final;
  void doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept final;
  double doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept final;
  bool doAdapt(double dt_s) noexcept final;

  NnarcGains p_;
  HighGainObserver observer_;
  RbfNetwork<2> f2_;
  RbfNetwork<1> b2_;
  RbfNetwork<2> f3_;
  RbfNetwork<1> b3_;
  // Networks as built (weights fitted to their initial outputs): reset() copies
  // these back, so it allocates nothing.
  RbfNetwork<2> f2_init_;
  RbfNetwork<1> b2_init_;
  RbfNetwork<2> f3_init_;
  RbfNetwork<1> b3_init_;
  // The networks' Gaussian factors, computed once where two of them have the
  // same grid on the same input, and the slots of their axes.
  RbfFactorCache factors_;
  std::array<int, 2> f2_slots_{}, f3_slots_{};
  std::array<int, 1> b2_slots_{}, b3_slots_{};
  NnarcSignals sig_{};
};

}  // namespace hydroarc
