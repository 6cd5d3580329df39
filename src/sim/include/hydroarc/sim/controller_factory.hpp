#pragma once
// Builds the controller named by the scenario's controller.type, from the
// scenario's keys only. Every controller's period follows
// simulation.control_period_s, and every baseline gets the same declared
// nominal values (controller.* and observer.*) as NNARC.

#include <memory>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/pid.hpp"
#include "hydroarc/interface/true_rate.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

struct BuiltController {
  std::unique_ptr<Controller> controller;
  /// Non-null only for the upper bound nnarc_state: the explicit path by which
  /// the closed loop hands it the plant's true rate. Null for every other one.
  TrueRateInput* true_rate = nullptr;
};

/// Throws std::invalid_argument for parameters a controller rejects.
BuiltController makeController(const Scenario& sc);

/// The declared nominal model every baseline uses (from controller.*).
NominalModel nominalModel(const Scenario& sc);
PidParams pidParams(const Scenario& sc);
ArcParams arcParams(const Scenario& sc);
NnarcParams nnarcParams(const Scenario& sc);  ///< drc: adapt = false

/// Builds the controller of sc and runs the closed loop with it.
Recording simulateScenario(const Scenario& sc);

}  // namespace hydroarc
