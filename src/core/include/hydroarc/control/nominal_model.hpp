#pragma once
// The declared nominal model the baseline controllers (pid, arc) are built
// from. The factory fills it from the same controller.* keys NNARC uses, so
// every controller is given exactly the same knowledge of the valve and the
// cylinder: nominal P_s, K_q K_v, S_c, the lower bounds b2_min, b3_min and the
// cylinder's geometric flow per radian A K_theta. Never the plant's truth.

#include <string>

#include "hydroarc/control/measurement_guard.hpp"
#include "hydroarc/interface/types.hpp"

namespace hydroarc {

struct NominalModel {
  double period_s = 1e-4;            ///< control period T [s]
  double pressure_scale_Pa = 5e6;    ///< S_c: x3 = p_L / S_c
  double supply_pressure_Pa = 10e6;  ///< nominal P_s [Pa]
  double valve_gain = 5.27e-8;       ///< nominal K_q K_v [m^3/(s V sqrt(Pa))]
  double u_max_V = 1.5;              ///< command limit [V]
  double pressure_floor_Pa = 0.5e6;  ///< least valve drop used when inverting eq. 8 [Pa]
  double b2_min = 4000.0;            ///< lower bound of b2 = K_T A S_c / I [rad/s^2]
  double b3_min = 4e7;               ///< lower bound of b3 = 4 beta_e / (V_t S_c) [1/m^3]
  /// A K_theta: load flow per unit joint rate [m^3/rad]; paper: 0.00481 * 0.01042.
  double displacement_m3_per_rad = 5.01202e-5;
  /// Run-time input checks, the same as NNARC's (controller.guard.*);
  /// guard.period_s follows period_s.
  GuardParams guard{};
};

/// Throws std::invalid_argument naming the first non-positive or non-finite value.
void validateNominal(const NominalModel& n);
/// The checks behind it, for a controller's own parameters: the message names
/// the key, the value and what is allowed.
void requirePositive(const std::string& name, double v);
void requireNonNegative(const std::string& name, double v);

/// Eq. 8 inverted with K_q K_v nominal: the command [V] that gives the load
/// flow q [m^3/s] at the measured load pressure (drop floored at p_floor). P_s
/// is the measured supply pressure when the power unit reports one (finite,
/// > 0), the nominal one otherwise - NNARC's policy.
double flowToVolts(const NominalModel& n, double q_m3_s, const Measurement& m) noexcept;

/// The guard of a baseline controller: n.guard with the control period.
MeasurementGuard makeGuard(const NominalModel& n);

/// Saturates a raw command to +-u_max and sets the status bits; a non-finite
/// raw command gives 0 V with kStatusNonFiniteCommand.
ValveCommand limitCommand(double u_raw_V, double u_max_V) noexcept;

}  // namespace hydroarc
