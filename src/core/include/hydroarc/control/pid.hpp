#pragma once
// The industrial default for a valve-controlled cylinder: PID on the angle
// error plus a nominal velocity feed-forward, derivative on a first-order
// filtered error, conditional-integration anti-windup.
//
//   e    = theta_d - theta                                  [rad]
//   u_ff = volts for Q_ff = A K_theta dtheta_d through the nominal orifice law
//   d_k  = (tau d_{k-1} + kd (e_k - e_{k-1})) / (tau + T)   backward Euler of kd s/(tau s + 1)
//   i_k  = i_{k-1} + ki T e_k, unless the previous command was saturated in the
//          direction e pushes (conditional integration); |i| <= u_max always
//   u    = sat(u_ff + kp e_k + i_k + d_k)
// It needs neither the rate observer nor the pressure model: it sees theta and
// p_L (the latter only to invert the orifice law of the feed-forward). Inputs
// pass the shared guarded step first (controller.hpp): on a fault the valve is centred (0 V);
// on the first good sample the derivative restarts, the integrator keeps its
// last good value. T in the laws is the guard's interval (jitter-aware).

#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/control/pid_params.hpp"

namespace hydroarc {

/// Internal signals of the last step, for tests and logging.
struct PidSignals {
  double error = 0.0;             ///< e [rad]
  double u_ff = 0.0;              ///< feed-forward [V]
  double proportional = 0.0;      ///< kp e [V]
  double integral = 0.0;          ///< i [V]
  double derivative = 0.0;        ///< d [V]
  bool integration_held = false;  ///< anti-windup held the integrator this step
};

using PidParams = WithNominal<PidGains>;  ///< nominal model + gains

class PidController final : public Controller {
 public:
  /// Throws ConfigError naming the first value outside its range.
  explicit PidController(const NominalModel& nominal, const PidGains& gains = {});
  explicit PidController(const PidParams& p) : PidController(p.nominal, p) {}

  ControllerEstimates estimates() const override { return ControllerEstimates{}; }

  const PidSignals& signals() const { return sig_; }
  const PidGains& gains() const { return p_; }

 private:
  void doReset(const Measurement& m0) noexcept override;
  void doReinit(const Measurement& m) noexcept override;
  void doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept override;
  double doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept override;

  PidGains p_;
  PidSignals sig_{};
  double integral_ = 0.0;
  double derivative_ = 0.0;
  double e_prev_ = 0.0;
  double u_prev_ = 0.0;  ///< last raw command, for the anti-windup decision
  bool primed_ = false;
};

}  // namespace hydroarc
