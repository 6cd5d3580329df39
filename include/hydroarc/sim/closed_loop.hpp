#pragma once
// Sampled-data closed loop: the plant is integrated with RK4 at plant_step_s,
// the controller is sampled every control_period_s, and its command is held
// (zero-order hold) in between. Plant and controller meet only through
// Measurement and ValveCommand.

#include <array>
#include <functional>
#include <string_view>
#include <vector>

#include "hydroarc/control/controller.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// Columns of the time series, one row per control sample. u is the command
/// held from this sample to the next. f2, d2, b2, f3, b3 are the true terms of
/// eq. 10 (logged, never given to the controller).
enum Column : int {
  kColT,
  kColThetaRef,
  kColTheta,
  kColOmega,
  kColOmegaHat,
  kColPLoad,
  kColU,
  kColUUnsat,
  kColF2,
  kColD2,
  kColF2Hat,
  kColB2,
  kColB2Hat,
  kColF3,
  kColF3Hat,
  kColB3,
  kColB3Hat,
  kColStatus,
  kColumnCount
};

inline constexpr std::array<std::string_view, kColumnCount> kColumnNames = {
    "t",  "theta_ref", "theta", "omega",  "omega_hat", "p_load", "u",  "u_unsat", "f2",
    "d2", "f2_hat",    "b2",    "b2_hat", "f3",        "f3_hat", "b3", "b3_hat",  "status"};

using Row = std::array<double, kColumnCount>;

struct Recording {
  std::vector<Row> rows;
};

/// Receives each row as it is produced (streaming runs of any length).
using RowSink = std::function<void(const Row&)>;

/// Runs the scenario with the given controller (reset from the first
/// measurement). Deterministic: no clocks, no randomness.
Recording simulate(const Scenario& sc, Controller& controller);
/// The same run, handing every row to `sink` instead of storing it.
void simulate(const Scenario& sc, Controller& controller, const RowSink& sink);

/// Number of control samples of the scenario, and plant steps per sample.
long sampleCount(const SimulationParams& sim);
long substepsPerSample(const SimulationParams& sim);

}  // namespace hydroarc
