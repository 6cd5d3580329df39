#include "hydroarc/sim/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/sim/scenario_schema.hpp"

namespace hydroarc {
namespace {

bool isWholeMultiple(double big, double small) {
  const double r = big / small;
  return std::fabs(r - std::round(r)) <= 1e-9 * std::max(1.0, r) && std::round(r) >= 1.0;
}

}  // namespace

void validate(const Scenario& sc) {
  checkParams(sc, KeyPath{});  // every key against its range
  const SimulationParams& s = sc.simulation;
  const double period = sc.controlPeriod();
  if (!isWholeMultiple(period, s.plant_step_s)) {
    throw ConfigError("simulation.plant_step_s", formatDouble(s.plant_step_s),
                      "a step that divides simulation.control_period_s = " + formatDouble(period) +
                          " a whole number of times");
  }
  if (!(s.duration_s >= period)) {
    throw ConfigError("simulation.duration_s", formatDouble(s.duration_s),
                      ">= simulation.control_period_s = " + formatDouble(period));
  }
  if (!(s.window_start_s < s.duration_s)) {
    throw ConfigError("simulation.window_start_s", formatDouble(s.window_start_s),
                      "< simulation.duration_s = " + formatDouble(s.duration_s));
  }
  if (std::fabs(sc.initial.p_load_Pa) >= sc.plant.supply_pressure_Pa) {
    throw ConfigError(
        "plant.initial_pressure_Pa", formatDouble(sc.initial.p_load_Pa),
        "|p| < plant.supply_pressure_Pa = " + formatDouble(sc.plant.supply_pressure_Pa));
  }
  const SeaDisturbance& d = sc.disturbance;
  if (d.noise_std_Nm > 0.0 && !(d.noise_cutoff_rad_s * d.noise_step_s <= 0.5)) {
    throw ConfigError(
        "disturbance.noise_step_s", formatDouble(d.noise_step_s),
        "<= 0.5 / disturbance.noise_cutoff_rad_s = " + formatDouble(0.5 / d.noise_cutoff_rad_s) +
            " s (the noise must be resolved)");
  }
  checkArcDivisors(sc.controller.arc, sc.controller.nominal);
}

}  // namespace hydroarc
