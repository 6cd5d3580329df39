#pragma once
// A scenario: everything one closed-loop run needs, as one plain tree -
// simulation, reference, disturbance, plant, sensors and controller {type,
// nominal model, one block of gains per controller}. Each value has one home
// here; the keys and their ranges are declared with the structs (the X lists
// and visitParams, params/param.hpp) and composed in scenario_schema.hpp.
// Built from TOML by io/config; consumed by sim/closed_loop and the factory.

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "hydroarc/control/arc_params.hpp"
#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/control/nnarc_dc_params.hpp"
#include "hydroarc/control/nnarc_params.hpp"
#include "hydroarc/control/nominal_model.hpp"
#include "hydroarc/control/pid_params.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/params/param.hpp"
#include "hydroarc/sim/run_summary.hpp"  // kDefaultSaturationLimit

namespace hydroarc {

/// How long to simulate and how finely; the control period is the
/// controller's (ControllerConfig::nominal.period_s, key
/// simulation.control_period_s).
struct SimulationParams {
  double duration_s = 10.0;
  double plant_step_s = 1e-5;   ///< RK4 step; the control period must be a whole multiple of it
  double window_start_s = 5.0;  ///< steady-state window is [window_start_s, duration_s]
  /// The command computed at sample k is applied from sample k + N (0: at once).
  int computation_delay_samples = 0;
  /// A run saturated over more than this fraction of the window's samples
  /// has status saturated (run_summary.hpp).
  double saturation_limit = kDefaultSaturationLimit;
};

/// What `hydroarc run` writes (the time series; the summary always covers every sample).
enum class OutputFormat { kCsv, kHdf5 };

template <>
struct ChoiceNames<OutputFormat> {
  static constexpr std::array<std::pair<OutputFormat, std::string_view>, 2> values = {{
      {OutputFormat::kCsv, "csv"},
      {OutputFormat::kHdf5, "hdf5"},
  }};
};

// X: type, name, default, range, unit, source, description (keys output.*).
#define HYDROARC_OUTPUT(X)                                                                    \
  X(int, decimation, 1, within(1, 2147483647.0), "", "ours",                                  \
    "write every N-th control sample to the time series (1 = all); the metrics of "           \
    "summary.json still use every sample")                                                    \
  X(std::string, columns, "", anyValue(), "", "ours",                                         \
    "columns of the time series, comma-separated names of the full header in that order "     \
    "(e.g. \"t,theta_ref,theta\"; empty = all)")                                              \
  X(OutputFormat, format, OutputFormat::kCsv, anyValue(), "", "ours",                         \
    "time-series file: csv (timeseries.csv) or hdf5 (timeseries.h5: one float64 dataset per " \
    "column with its unit; config and summary as file attributes)")

struct OutputParams {
  HYDROARC_PARAMS(OutputParams, HYDROARC_OUTPUT)
  /// Every name of `columns` is a column of the time series (kColumnNames).
  static void checkRelations(const OutputParams& p, const KeyPath& path);
};

/// [controller] and the gain blocks: which controller runs, what every
/// controller is told about the plant, and each controller's own gains.
struct ControllerConfig {
  ControllerType type = ControllerType::kNnarc;  ///< controller.type
  /// controller.adapt: the one adaptation switch of every adaptive controller
  /// (nnarc, nnarc_state, arc, nnarc_dc); makeController hands it to the
  /// chosen one's gains (drc: always off).
  bool adapt = true;
  NominalModel nominal{};   ///< controller.*, observer.*, guard, simulation.control_period_s
  NnarcGains nnarc{};       ///< nnarc.* (nnarc, drc, nnarc_state)
  PidGains pid{};           ///< pid.*
  ArcGains arc{};           ///< arc.*
  NnarcDcGains nnarc_dc{};  ///< nnarc_dc.*
};

struct Scenario {
  std::string name = "paper";
  std::string profile;  ///< scenario.profile: the tuned profile it names ("" = matched by model)
  SimulationParams simulation{};
  Reference reference{};  ///< reference.type selects sine (paper) or another shape
  SeaDisturbance disturbance{};
  SwingCylinderParams plant{};
  ServoPlantParams servo{};  ///< plant.model and the two-chamber keys (off by default)
  PlantState initial{};
  SensorParams sensors{};  ///< between plant and controller; ideal by default
  ControllerConfig controller{};
  OutputParams output{};  ///< what a run writes, not what it computes

  /// Every key of the scenario (scenario_schema.hpp).
  template <class V>
  static void visitParams(V& v);

  /// The controller's sample time T [s].
  double controlPeriod() const { return controller.nominal.period_s; }
};

/// Bounds on the work of one run: plant steps per control period, and in all.
inline constexpr double kMaxSubstepsPerSample = 1e5;
inline constexpr double kMaxPlantSteps = 1e10;  ///< ~35 min at ~0.2 us per RK4 step

/// Checks every value against its key's range, then the relations between
/// keys: the plant step (a whole fraction of the period, within the bounds
/// above, inside RK4's stable region for the plant's fastest mode), the
/// metrics' window (it holds a sample), the initial pressure, the noise's
/// resolution, ARC's divisors; throws ConfigError naming the key.
void validate(const Scenario& sc);

/// The relations among the controller's own keys only (ARC's divisors), for a
/// controller that runs on a real arm (the C API): none of the simulation's
/// (plant step, metrics window, initial state), which it never uses. The
/// values' ranges are the loader's, key by key. Part of validate().
void validateController(const Scenario& sc);

}  // namespace hydroarc
