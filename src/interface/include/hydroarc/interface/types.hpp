#pragma once
// The only types that cross the plant/controller boundary. A controller sees a
// Measurement (what the sensors report) and a ReferenceSample (what the planner
// asks for); it answers with a ValveCommand. Nothing else about the plant ever
// reaches it: not the true rate, not the disturbance, not the true parameters.

#include <cstdint>
#include <limits>

namespace hydroarc {

/// What the arm's sensors deliver at one control sample.
struct Measurement {
  double t_s = 0.0;        ///< sample time [s]
  double theta_rad = 0.0;  ///< joint angle from the encoder [rad]
  double p_load_Pa = 0.0;  ///< load pressure p_A - p_B from the transducers [Pa]
  /// Supply pressure from the power unit's transducer [Pa]; NaN = not measured
  /// (the paper's case: the controller then uses its nominal P_s).
  double p_supply_Pa = std::numeric_limits<double>::quiet_NaN();
  /// Chamber pressures from the transducers of the two-chamber plant [Pa abs];
  /// NaN = not measured (every scenario without chamber sensors).
  double p_A_Pa = std::numeric_limits<double>::quiet_NaN();
  double p_B_Pa = std::numeric_limits<double>::quiet_NaN();
};

/// The desired trajectory and its first three time derivatives, analytic.
struct ReferenceSample {
  double theta_rad = 0.0;       ///< theta_d [rad]
  double dtheta_rad_s = 0.0;    ///< d(theta_d)/dt [rad/s]
  double ddtheta_rad_s2 = 0.0;  ///< d^2(theta_d)/dt^2 [rad/s^2]
  double d3theta_rad_s3 = 0.0;  ///< d^3(theta_d)/dt^3 [rad/s^3]
};

/// Status flags of a controller step (bit set).
enum ControlStatus : std::uint32_t {
  kStatusOk = 0u,
  kStatusSaturated = 1u << 0,         ///< the command was clipped to +-u_max
  kStatusAdaptationFrozen = 1u << 1,  ///< no weight was updated this sample
  kStatusNonFiniteCommand = 1u << 2,  ///< the raw command was not finite; output 0 V
  /// Safe state: valve centred (0 V, the ports blocked: hydraulic lock), no
  /// adaptation, until the inputs have been good for recover_samples samples.
  kStatusSafeState = 1u << 3,
  kFaultNonFinite = 1u << 4,    ///< a measurement was NaN or infinite
  kFaultOutOfRange = 1u << 5,   ///< a measurement outside its declared plausible range
  kFaultFrozen = 1u << 6,       ///< a sensor value stuck while it should move
  kFaultTimestamp = 1u << 7,    ///< the sample time did not advance, or jumped too far
  kStatusRecovering = 1u << 8,  ///< inputs good again; waiting out the hysteresis
  kStatusJitter = 1u << 9,      ///< sample interval differs from the period (handled)
  kStatusLowSupply = 1u << 10,  ///< measured supply pressure below its declared minimum
  kFaultReference = 1u << 11,   ///< the reference (theta_d or a derivative) was NaN or infinite
};

/// Every fault bit of ControlStatus (a measurement or the reference was bad).
inline constexpr std::uint32_t kFaultBits =
    kFaultNonFinite | kFaultOutOfRange | kFaultFrozen | kFaultTimestamp | kFaultReference;

/// The controller's answer for one sample: held by the valve driver until the next.
struct ValveCommand {
  double u_V = 0.0;          ///< valve command after saturation [V]
  double u_unsat_V = 0.0;    ///< command before saturation [V]
  std::uint32_t status = 0;  ///< ControlStatus bits
};

}  // namespace hydroarc
