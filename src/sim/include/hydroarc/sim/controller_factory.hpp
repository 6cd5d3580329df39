#pragma once
// Builds the controller named by the scenario's controller.type from the
// scenario's tree: every controller gets the same declared nominal model
// (controller.nominal: nominal values, period, observer, guard) and its own
// block of gains.

#include <memory>

#include "hydroarc/control/controller.hpp"
#include "hydroarc/interface/true_rate.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

struct BuiltController {
  std::unique_ptr<Controller> controller;
  /// Non-null only for the upper bound nnarc_state: the explicit path by which
  /// the closed loop hands it the plant's true rate. Null for every other one.
  TrueRateInput* true_rate = nullptr;
};

/// Throws ConfigError for parameters a controller rejects.
BuiltController makeController(const Scenario& sc);

/// Whether controller t reads the value at `field`, an address inside c (or
/// outside it: then true). Mirrors makeController: every controller reads the
/// nominal model; nnarc, drc and nnarc_state read c.nnarc, pid c.pid, arc
/// c.arc, nnarc_dc c.nnarc_dc; c.adapt every adaptive one (not drc, which is
/// nnarc with it off, nor pid). For the
/// warning of a --set that the chosen controller would never read.
bool controllerReadsField(const ControllerConfig& c, ControllerType t, const void* field);

/// Builds the controller of sc and runs the closed loop with it.
Recording simulateScenario(const Scenario& sc);

/// Builds the controller of sc and runs the closed loop into its summary only:
/// no time series is built or stored, nothing is allocated per sample (only
/// the set-up allocates) and nothing is written. The bits of
/// summarize(simulateScenario(sc), sc.simulation.window_start_s). For the
/// tuner, the comparison and campaigns, which need only the figures of merit.
/// A requested `stop` ends the run early (Interrupted).
RunSummary simulateSummary(const Scenario& sc, const StopToken& stop = {});

}  // namespace hydroarc
