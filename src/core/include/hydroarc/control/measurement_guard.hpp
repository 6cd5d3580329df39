#pragma once
// Run-time plausibility checks of the controller's inputs, as a small state
// machine (PX4-style failsafe): Normal -> SafeState on any fault, SafeState ->
// Recovering when the inputs are good again, Recovering -> Normal after
// recover_samples consecutive good samples. Fixed size, no heap, no exceptions.

#include <cstdint>

#include "hydroarc/interface/types.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

// Keys controller.guard.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_GUARD_PARAMS(X)                                                           \
  X(double, theta_limit_rad, 3.2, above(0.0), "rad", "ours",                               \
    "an angle reading beyond this is implausible: safe state")                             \
  X(double, p_limit_Pa, 12e6, above(0.0), "Pa", "ours",                                    \
    "a load-pressure reading beyond this is implausible (transducer range): safe state")   \
  X(int, frozen_samples, 200, within(2, 1e7), "", "ours",                                  \
    "identical angle readings, while the reference moves, that mean a frozen encoder")     \
  X(double, frozen_ref_motion_rad, 0.01, above(0.0), "rad", "ours",                        \
    "reference motion during frozen_samples that makes a stuck angle a fault")             \
  X(int, pressure_frozen_samples, 200, within(2, 1e7), "", "ours",                         \
    "identical load-pressure readings that mean a stuck transducer (an analog transducer " \
    "with any noise or motion never repeats exactly for 20 ms)")                           \
  X(double, max_interval_factor, 5.0, above(1.0, 1000.0), "", "ours",                      \
    "a sample interval above this many periods is a clock fault")                          \
  X(int, recover_samples, 50, within(1, 1e7), "", "ours",                                  \
    "good samples, after a fault, before control resumes (hysteresis)")                    \
  X(double, supply_min_Pa, 3e6, above(0.0), "Pa", "ours",                                  \
    "a measured supply pressure below this raises the low-supply flag")

/// The guard's thresholds; the sample period is the controller's own
/// (NominalModel::period_s), handed to the constructor.
struct GuardParams {
  HYDROARC_PARAMS(GuardParams, HYDROARC_GUARD_PARAMS)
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
  MeasurementGuard(const GuardParams& p, double period_s) : p_(p), period_s_(period_s) {}

  /// Back to kNormal with no history: the next sample is the first.
  void reset();
  GuardVerdict check(const Measurement& m, const ReferenceSample& r) noexcept;
  GuardState state() const { return state_; }
  const GuardParams& params() const { return p_; }

 private:
  GuardParams p_{};
  double period_s_ = 1e-4;  ///< nominal sample period T [s]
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
