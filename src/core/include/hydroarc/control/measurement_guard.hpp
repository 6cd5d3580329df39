#pragma once
// Run-time plausibility checks of the controller's inputs, as a small state
// machine (PX4-style failsafe): Normal -> SafeState on any fault, SafeState ->
// Recovering when the inputs are good again, Recovering -> Normal after
// recover_samples consecutive good samples. Fixed size, no heap, no exceptions.

#include <cstdint>

#include "hydroarc/interface/types.hpp"

namespace hydroarc {

struct GuardParams {
  double period_s = 1e-4;        ///< nominal sample period T
  double theta_limit_rad = 3.2;  ///< |theta| beyond this is implausible
  double p_limit_Pa = 12e6;      ///< |p_L| beyond this is implausible (transducer range)
  /// Angle bit-identical for this many samples while the reference moved by
  /// more than frozen_ref_motion_rad: the encoder is frozen.
  int frozen_samples = 200;
  double frozen_ref_motion_rad = 0.01;
  /// Load pressure bit-identical for this many samples (an analog transducer
  /// with any noise or motion never repeats exactly for 20 ms).
  int pressure_frozen_samples = 200;
  double max_interval_factor = 5.0;  ///< a sample later than this many periods is a fault
  int recover_samples = 50;          ///< good samples before control resumes (hysteresis)
  double supply_min_Pa = 3e6;        ///< measured supply below this flags kStatusLowSupply
};

enum class GuardState : std::uint8_t { kNormal, kSafe, kRecovering };

struct GuardVerdict {
  bool control = true;  ///< compute and output a command
  bool adapt = true;    ///< weights may move this sample
  bool reinit = false;  ///< first good sample after a fault: re-initialise estimators
  double dt_s = 0.0;    ///< interval since the last good sample (period on the first)
  std::uint32_t status = 0;
};

class MeasurementGuard {
 public:
  MeasurementGuard() = default;
  explicit MeasurementGuard(const GuardParams& p) : p_(p) {}

  void reset(const Measurement& m0, const ReferenceSample& r0);
  GuardVerdict check(const Measurement& m, const ReferenceSample& r) noexcept;
  GuardState state() const { return state_; }
  const GuardParams& params() const { return p_; }

 private:
  GuardParams p_{};
  GuardState state_ = GuardState::kNormal;
  bool have_last_ = false;
  double last_t_ = 0.0;
  double last_theta_ = 0.0;
  double last_p_ = 0.0;
  double frozen_ref_start_ = 0.0;  ///< theta_d when the angle last changed
  int same_theta_ = 0;
  int same_p_ = 0;
  int good_run_ = 0;
};

}  // namespace hydroarc
