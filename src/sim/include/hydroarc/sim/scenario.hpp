#pragma once
// A scenario: everything one closed-loop run needs, resolved and validated.
// Built from a TOML file by io/config; consumed by sim/closed_loop.

#include <string>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/control/pid.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"

namespace hydroarc {

struct SimulationParams {
  double duration_s = 10.0;
  double control_period_s = 1e-4;  ///< controller sample time T
  double plant_step_s = 1e-5;      ///< RK4 step; T must be a whole multiple of it
  double window_start_s = 5.0;     ///< steady-state window is [window_start_s, duration_s]
  /// The command computed at sample k is applied from sample k + N (0: at once).
  int computation_delay_samples = 0;
};

struct Scenario {
  std::string name = "paper";
  SimulationParams simulation{};
  Reference reference{};  ///< reference.type selects sine (paper) or another shape
  SeaDisturbance disturbance{};
  SwingCylinderParams plant{};
  PlantState initial{};
  SensorParams sensors{};    ///< between plant and controller; ideal by default
  NnarcParams controller{};  ///< controller.period_s follows simulation.control_period_s
  /// controller.type: which controller runs (eval/controller_factory builds it).
  ControllerType controller_type = ControllerType::kNnarc;
  /// controller.displacement_m3_per_rad: nominal A K_theta for pid and arc.
  double displacement_m3_per_rad = 5.01202e-5;
  /// [pid] and [arc] gains; their nominal values and observer are filled by
  /// the factory from controller.* and observer.*, not from here.
  PidParams pid{};
  ArcParams arc{};
};

}  // namespace hydroarc
