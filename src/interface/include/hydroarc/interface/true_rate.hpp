#pragma once
// UPPER-BOUND PATH. The one way the plant's TRUE joint rate can reach a
// controller. The paper's arm has no rate sensor; only the labelled upper
// bound nnarc_state (nnarc_state.hpp) implements this, and the closed loop
// feeds it only when the caller hands it this interface explicitly
// (simulate(..., TrueRateInput*)). Measurement stays angle and pressure for
// every controller.

namespace hydroarc {

class TrueRateInput {
 public:
  virtual ~TrueRateInput() = default;
  /// The plant's true rate omega [rad/s] at sample time t [s]; called before
  /// the step of the same sample.
  virtual void setTrueRate(double t_s, double omega_rad_s) noexcept = 0;
};

}  // namespace hydroarc
