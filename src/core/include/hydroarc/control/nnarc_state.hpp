#pragma once
// UPPER BOUND, NOT A DEPLOYABLE CONTROLLER: NNARC with the TRUE joint rate in
// place of the high-gain observer. It needs a rate sensor the paper's arm does
// not have; it exists to measure what the observer costs.
//
// It is NnarcController with exactly one substitution: wherever NNARC uses
// the observer's rate x2_hat (s_hat, alpha2, the f2 and f3 network inputs, the
// x2 term of dalpha2_c), it uses the true rate omega, handed in through
// TrueRateInput. Everything else is NNARC's: the gains, networks, adaptation
// laws and nominal values (NnarcParams), and the acceleration estimate
// dx2_hat in dalpha2_c = dalpha2/dx1 x2 + dalpha2/dx2 dx2_hat + dalpha2/dt,
// which still comes from the same high-gain observer on theta (there is no
// accelerometer either). Fed the observer's own x2_hat it reproduces NNARC bit
// for bit (a test checks this), so the difference between the two is what the
// observer's rate estimate costs, and nothing else.
// Without a true rate for the current sample the law gets NaN for x2: the
// command is 0 V with kStatusNonFiniteCommand and nothing is learned; it never
// silently falls back to anything.

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/interface/true_rate.hpp"

namespace hydroarc {

class NnarcStateController final : public NnarcController, public TrueRateInput {
 public:
  /// The same parameters as NNARC (the observer gives dx2_hat only).
  using NnarcController::NnarcController;

  void setTrueRate(double t_s, double omega_rad_s) noexcept override;

 private:
  void doReset(const Measurement& m0) noexcept override;
  double lawRate(const Measurement& m, const RateEstimate& observed) noexcept override;

  double rate_t_s_ = 0.0;
  double rate_ = 0.0;
  bool has_rate_ = false;
};

}  // namespace hydroarc
