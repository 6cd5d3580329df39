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
#include "hydroarc/interface/true_rate.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// Columns of the time series, one row per control sample. u is the command
/// the controller computed at this sample; u_applied the one the valve holds
/// from this sample to the next (equal unless simulation.computation_delay_samples
/// > 0). theta, omega, p_load are the true plant state; theta_meas, p_load_meas
/// what the sensors reported to the controller; tau_d the true disturbance torque.
/// f2, d2, b2, f3, b3 are the true terms of eq. 10 (logged, never given to the
/// controller). New columns go at the end, so that existing positions stay.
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
  kColThetaMeas,
  kColPLoadMeas,
  kColUApplied,
  kColTauD,
  kColumnCount
};

inline constexpr std::array<std::string_view, kColumnCount> kColumnNames = {
    "t",      "theta_ref", "theta",      "omega",       "omega_hat", "p_load", "u",      "u_unsat",
    "f2",     "d2",        "f2_hat",     "b2",          "b2_hat",    "f3",     "f3_hat", "b3",
    "b3_hat", "status",    "theta_meas", "p_load_meas", "u_applied", "tau_d"};

/// Unit of each column (the "unit" attribute of timeseries.h5). The eq. 10 terms
/// are in the controller's scaled units (x3 = p_L / S_c, model/swing_cylinder.hpp);
/// status is a bit set (interface/types.hpp), "" = dimensionless.
inline constexpr std::array<std::string_view, kColumnCount> kColumnUnits = {"s",
                                                                            "rad",
                                                                            "rad",
                                                                            "rad/s",
                                                                            "rad/s",
                                                                            "Pa",
                                                                            "V",
                                                                            "V",
                                                                            "rad/s^2",
                                                                            "rad/s^2",
                                                                            "rad/s^2",
                                                                            "rad/s^2 per unit x3",
                                                                            "rad/s^2 per unit x3",
                                                                            "1/s",
                                                                            "1/s",
                                                                            "1/m^3",
                                                                            "1/m^3",
                                                                            "",
                                                                            "rad",
                                                                            "Pa",
                                                                            "V",
                                                                            "N m"};

/// The columns named by `spec` (output.columns: comma-separated names of
/// kColumnNames, blanks around names ignored), as indices in the order given;
/// an empty spec gives every column. Throws ConfigError naming output.columns,
/// the bad name and the allowed names for an unknown or repeated name.
std::vector<int> selectColumns(std::string_view spec);

using Row = std::array<double, kColumnCount>;

struct Recording {
  std::vector<Row> rows;
};

/// Receives each row as it is produced (streaming runs of any length).
using RowSink = std::function<void(const Row&)>;

/// Runs the scenario with the given controller (reset from the first
/// measurement). Deterministic: no clocks; the sensor and disturbance noise
/// come from seeded generators of our own (model/random.hpp).
/// UPPER BOUND ONLY: a non-null `true_rate` is handed the plant's true rate
/// before every step (for nnarc_state, see control/true_rate.hpp). Every other
/// controller runs with nullptr and sees Measurement alone.
Recording simulate(const Scenario& sc, Controller& controller, TrueRateInput* true_rate = nullptr);
/// The same run, handing every row to `sink` instead of storing it.
void simulate(const Scenario& sc, Controller& controller, const RowSink& sink,
              TrueRateInput* true_rate = nullptr);

/// Number of control samples of the scenario, and plant steps per sample.
long sampleCount(const Scenario& sc);
long substepsPerSample(const Scenario& sc);

}  // namespace hydroarc
