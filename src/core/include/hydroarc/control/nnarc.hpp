#pragma once
// Observer-based neural-network adaptive robust control (NNARC) of the swing
// cylinder: backstepping on the semi-strict-feedback form (paper eqs. 9-10,
// 14-40, typos fixed as in the design notes).
//
// Units: x1 = theta [rad], x2 = omega [rad/s], x3 = p_L / S_c [-], the step-2
// input q is the load flow [m^3/s]. Gains: lambda, k2, k3 in [1/s].

#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/measurement_guard.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/estimation/high_gain_observer.hpp"
#include "hydroarc/nn/rbf_network.hpp"

namespace hydroarc {

enum class RobustGainMode { kConstant, kNonlinear };

/// Bounds behind the paper's nonlinear robust gain (eq. 29) and its step-2
/// analogue; only used with RobustGainMode::kNonlinear.
struct RobustBounds {
  double f2_bound = 2000.0;  ///< |f2 + D2| bound on the operating box [rad/s^2]
  double b2_error = 2000.0;  ///< |b2 - b2_hat| bound [rad/s^2]
  double f3_bound = 5000.0;  ///< |f3 - f3_hat| bound [1/s]
  double b3_error = 4e7;     ///< |b3 - b3_hat| bound [1/m^3]
  double rate_error = 0.05;  ///< |x2 - x2_hat| bound after the observer transient [rad/s]
  double eps2 = 1e4;         ///< attenuation levels epsilon_i of eq. 29, step 1
  double eps3 = 1e4;         ///< same, step 2
};

struct NnarcParams {
  double period_s = 1e-4;  ///< control period T [s]

  // Declared nominal values (the controller's knowledge, not the plant's truth).
  double pressure_scale_Pa = 5e6;    ///< S_c: x3 = p_L / S_c
  double supply_pressure_Pa = 10e6;  ///< nominal P_s, for flow-to-voltage
  double valve_gain = 5.27e-8;       ///< nominal K_q K_v [m^3/(s V sqrt(Pa))]
  double u_max_V = 1.5;              ///< command limit
  double pressure_floor_Pa = 0.5e6;  ///< least drop used when inverting eq. 8
  double b2_min = 4000.0;            ///< lower bound of b2 [rad/s^2], > 0
  double b3_min = 4e7;               ///< lower bound of b3 [1/m^3], > 0

  // Backstepping gains [1/s]: alpha2s = -(k2/b2_min) s_hat, alpha3s = -(k3/b3_min) z3.
  double lambda = 200.0;
  double k2s1 = 300.0;
  double k2s2 = 0.0;
  double k3s1 = 3000.0;
  double k3s2 = 0.0;
  RobustGainMode robust_gain = RobustGainMode::kConstant;
  RobustBounds bounds{};

  bool adapt = true;  ///< false: every network keeps its initial weights
  /// Not in the paper: add the nominal kinematic flow A K_theta x2_hat to q, as
  /// pid's and arc's feed-forward does, so f3 only learns the remainder.
  bool kinematic_feedforward = false;
  double displacement_m3_per_rad = 5.01202e-5;  ///< nominal A K_theta [m^3/rad]

  HighGainObserverParams observer{};
  GuardParams guard{};       ///< run-time input checks (guard.period_s follows period_s)
  RbfNetworkParams<2> f2{};  ///< f2_hat(x1, x2_hat) [rad/s^2]
  RbfNetworkParams<1> b2{};  ///< b2_hat(x1)
  RbfNetworkParams<2> f3{};  ///< f3_hat(x2_hat, x3) [1/s]
  RbfNetworkParams<1> b3{};  ///< b3_hat(x1)

  NnarcParams();  // fills the network defaults
};

/// Internal signals of the last step, for logging and tests.
struct NnarcSignals {
  double z1 = 0.0, s_hat = 0.0, alpha2a = 0.0, alpha2 = 0.0, z3 = 0.0;
  double dalpha2 = 0.0, alpha3a = 0.0, q = 0.0, k2 = 0.0, k3 = 0.0;
  double dalpha2_dx1 = 0.0, dalpha2_dx2 = 0.0, dalpha2_dt = 0.0;
  RateEstimate rate{};
  double f2_hat = 0.0, b2_hat = 0.0, f3_hat = 0.0, b3_hat = 0.0;
};

class NnarcController final : public Controller {
 public:
  /// Throws std::invalid_argument naming the bad parameter.
  explicit NnarcController(const NnarcParams& params);

  void reset(const Measurement& m0) override;
  ValveCommand step(const Measurement& m, const ReferenceSample& r) noexcept override;
  ControllerEstimates estimates() const override;

  const NnarcSignals& signals() const { return sig_; }
  const NnarcParams& params() const { return p_; }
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

 private:
  friend class NnarcStateController;  // the upper bound: step with the true rate
  ValveCommand stepImpl(const Measurement& m, const ReferenceSample& r,
                        const double* true_rate) noexcept;

  NnarcParams p_;
  NominalModel nominal_;  ///< the declared values flowToVolts() needs
  HighGainObserver observer_;
  MeasurementGuard guard_;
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
  NnarcSignals sig_{};
  bool started_ = false;
};

}  // namespace hydroarc
