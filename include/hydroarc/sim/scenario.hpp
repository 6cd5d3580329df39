#pragma once
// A scenario: everything one closed-loop run needs, resolved and validated.
// Built from a TOML file by io/config; consumed by sim/closed_loop.

#include <string>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"

namespace hydroarc {

struct SimulationParams {
  double duration_s = 10.0;
  double control_period_s = 1e-4;  ///< controller sample time T
  double plant_step_s = 1e-5;      ///< RK4 step; T must be a whole multiple of it
  double window_start_s = 5.0;     ///< steady-state window is [window_start_s, duration_s]
};

struct Scenario {
  std::string name = "paper";
  SimulationParams simulation{};
  SineReference reference{};
  SeaDisturbance disturbance{};
  SwingCylinderParams plant{};
  PlantState initial{};
  NnarcParams controller{};  ///< controller.period_s follows simulation.control_period_s
};

}  // namespace hydroarc
