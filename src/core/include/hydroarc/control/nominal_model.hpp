#pragma once
// The declared knowledge every controller is built from, the same for all of
// them: the nominal valve and cylinder values, the control period, the rate
// observer and the run-time input checks. Never the plant's truth: a user of
// another arm writes their own nominal values here (keys controller.*,
// observer.*, controller.guard.* and simulation.control_period_s).

#include <string>

#include "hydroarc/control/measurement_guard.hpp"
#include "hydroarc/estimation/high_gain_observer.hpp"
#include "hydroarc/interface/types.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

// Keys controller.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_NOMINAL_MODEL(X)                                                                \
  X(double, pressure_scale_Pa, 5e6, above(0.0), "Pa", "paper", "S_c: x3 = p_L / S_c")            \
  X(double, supply_pressure_Pa, 10e6, above(0.0), "Pa", "paper",                                 \
    "nominal P_s used to turn flow into volts (eq. 8) when the supply is not measured")          \
  X(double, valve_gain, 5.27e-8, above(0.0), "m^3/(s V sqrt(Pa))", "notes",                      \
    "nominal K_q K_v used to turn flow into volts")                                              \
  X(double, u_max_V, 1.5, above(0.0), "V", "paper", "command limit the controller saturates to") \
  X(double, pressure_floor_Pa, 0.5e6, above(0.0), "Pa", "ours",                                  \
    "least valve pressure drop used when inverting eq. 8")                                       \
  X(double, b2_min, 4000.0, above(0.0), "rad/s^2", "notes",                                      \
    "declared lower bound of b2 = K_T A S_c / I (b2_hat >= b2_min)")                             \
  X(double, b3_min, 4e7, above(0.0), "1/m^3", "notes",                                           \
    "declared lower bound of b3 = 4 beta_e / (V_t S_c) (b3_hat >= b3_min)")                      \
  X(double, b2_nominal, 8527.0, above(0.0), "rad/s^2", "paper",                                  \
    "declared nominal b2 = K_T A S_c / I (paper: 0.0078 * 0.00481 * 5e6 / 0.022); nnarc_dc's "   \
    "b2 prior and the tuner's starting gains")                                                   \
  X(double, b3_nominal, 7.883e7, above(0.0), "1/m^3", "paper",                                   \
    "declared nominal b3 = 4 beta_e / (V_t S_c) (paper: 4 * 7e8 / (7.104e-6 * 5e6)); "           \
    "nnarc_dc's b3 prior and the tuner's starting gains")                                        \
  X(double, displacement_m3_per_rad, 5.01202e-5, above(0.0), "m^3/rad", "paper",                 \
    "nominal A K_theta (flow per unit joint rate; paper: 0.00481 * 0.01042) of pid's "           \
    "feed-forward, arc and nnarc's kinematic_feedforward")

struct NominalModel {
  HYDROARC_PARAMS(NominalModel, HYDROARC_NOMINAL_MODEL)
  /// Control period T [s]: the controller's clock, at which the closed loop
  /// samples it. Key simulation.control_period_s.
  double period_s = 1e-4;
  HighGainObserverParams observer{};  ///< observer.* (pid does not use it)
  GuardParams guard{};                ///< controller.guard.*

  /// The nominal values cannot lie below the declared lower bounds.
  static void checkRelations(const NominalModel& n, const KeyPath& path) {
    if (!(n.b2_nominal >= n.b2_min)) {
      relationError(path.key("b2_nominal"), n.b2_nominal,
                    ">= " + path.key("b2_min") + " = " + formatDouble(n.b2_min));
    }
    if (!(n.b3_nominal >= n.b3_min)) {
      relationError(path.key("b3_nominal"), n.b3_nominal,
                    ">= " + path.key("b3_min") + " = " + formatDouble(n.b3_min));
    }
  }

  template <class V>
  static void visitMore(V& v) {
    v.rootField(
        ParamInfo{"simulation.control_period_s", above(0.0, 0.1), "s", "notes",
                  "controller sample time T (zero-order hold between samples)"},
        [](auto& s) -> auto& { return s.period_s; });
    v.rootBlock(
        "observer.", [](auto& s) -> auto& { return s.observer; });
    v.block(
        "guard.", [](auto& s) -> auto& { return s.guard; });
  }
};

/// All a controller is built from, in one object for library users: the
/// shared nominal model and the controller's own gains (PidParams =
/// WithNominal<PidGains>, ...).
template <class Gains>
struct WithNominal : Gains {
  NominalModel nominal{};
};

/// Where the nominal model's keys are: controller.*, observer.* from the root.
inline const KeyPath kNominalKeys{"controller.", ""};

/// Eq. 8 inverted with K_q K_v nominal: the command [V] that gives the load
/// flow q [m^3/s] at the measured load pressure (drop floored at p_floor). P_s
/// is the measured supply pressure when the power unit reports one (finite,
/// > 0), the nominal one otherwise.
double flowToVolts(const NominalModel& n, double q_m3_s, const Measurement& m) noexcept;

/// Saturates a raw command to +-u_max and sets the status bits; a non-finite
/// raw command gives 0 V with kStatusNonFiniteCommand.
ValveCommand limitCommand(double u_raw_V, double u_max_V) noexcept;

}  // namespace hydroarc
