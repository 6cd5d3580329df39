#pragma once
// The controller interface of the closed loop, and the guarded step every
// controller shares (the shape of Drake's IntegratorBase::Step calling
// DoStep). Everything a controller learns about the plant arrives through
// step(); see interface/types.hpp for the boundary.
//
// step() is written once, here, and is not virtual:
//   0. with chamber transducers (Measurement::p_A_Pa or p_B_Pa not NaN) the
//      load pressure every later step sees is p_A - p_B formed from them;
//      without them the measurement is used as it came;
//   1. the first call resets from the first measurement;
//   2. the measurement guard checks the inputs (measurement_guard.hpp); on the
//      first good sample after a fault the controller re-initialises its
//      estimators (doReinit);
//   3. in the safe state the valve is centred (0 V, hydraulic lock) and the
//      controller only sees the sample (doSafeSample: observers keep running
//      while the inputs recover);
//   4. otherwise the law gives the raw command (doStep), which is limited to
//      +-u_max (a non-finite command gives 0 V);
//   5. an adaptive controller learns (doAdapt) only when the guard allows it,
//      the valve is not saturated (conditional integration: the loop is open
//      at the limit) and the command is finite; otherwise the sample carries
//      kStatusAdaptationFrozen.
// Real-time: fixed sizes, no heap, no exceptions, no I/O, no locks.

#include <limits>

#include "hydroarc/control/measurement_guard.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/interface/types.hpp"

namespace hydroarc {

/// What a controller currently believes; NaN where it has no such estimate.
struct ControllerEstimates {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double omega_hat = kNone;  ///< joint rate [rad/s]
  double f2_hat = kNone;     ///< [rad/s^2] (absorbs tau_d/I as well, eq. 22)
  double b2_hat = kNone;     ///< [rad/s^2 per unit x3]
  double f3_hat = kNone;     ///< [1/s]
  double b3_hat = kNone;     ///< [1/m^3]
};

class Controller {
 public:
  virtual ~Controller() = default;
  Controller(const Controller&) = default;
  Controller& operator=(const Controller&) = default;

  /// Re-initialises every internal state from the first measurement.
  void reset(const Measurement& m0) noexcept;
  /// One control sample (the steps above).
  ValveCommand step(const Measurement& m, const ReferenceSample& r) noexcept;
  virtual ControllerEstimates estimates() const = 0;

  const NominalModel& nominal() const { return nominal_; }
  GuardState guardState() const { return guard_.state(); }

 protected:
  /// Throws ConfigError naming the first nominal value outside its range.
  /// `adaptive`: the controller learns on line (its frozen samples are flagged).
  Controller(const NominalModel& nominal, bool adaptive);

  virtual void doReset(const Measurement& m0) noexcept = 0;
  /// First good sample after a fault.
  virtual void doReinit(const Measurement& m) noexcept = 0;
  /// A sample in the safe state; `recovering`: the inputs are good again.
  virtual void doSafeSample(const Measurement& m, double dt_s, bool recovering) noexcept = 0;
  /// The control law: the raw command [V] for a sample the guard passed;
  /// dt_s is the interval since the last good sample (jitter-aware).
  virtual double doStep(const Measurement& m, const ReferenceSample& r, double dt_s) noexcept = 0;
  /// One adaptation step with the signals of the last doStep; false when the
  /// controller's adaptation is switched off (nothing moved).
  virtual bool doAdapt(double dt_s) noexcept;

 private:
  NominalModel nominal_;
  MeasurementGuard guard_;
  bool adaptive_ = false;
  bool started_ = false;
};

}  // namespace hydroarc
