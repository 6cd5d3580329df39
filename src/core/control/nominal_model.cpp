#include "hydroarc/control/nominal_model.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

double flowToVolts(const NominalModel& n, double q_m3_s, const Measurement& m) noexcept {
  const double ps =
      (std::isfinite(m.p_supply_Pa) && m.p_supply_Pa > 0.0) ? m.p_supply_Pa : n.supply_pressure_Pa;
  const double sgn = (q_m3_s > 0.0) ? 1.0 : ((q_m3_s < 0.0) ? -1.0 : 0.0);
  const double drop = std::max(ps - sgn * m.p_load_Pa, n.pressure_floor_Pa);
  return q_m3_s / (n.valve_gain * std::sqrt(drop));
}

ValveCommand limitCommand(double u_raw_V, double u_max_V) noexcept {
  ValveCommand cmd;
  cmd.u_unsat_V = u_raw_V;
  if (!std::isfinite(u_raw_V)) {
    cmd.u_V = 0.0;
    cmd.status |= kStatusNonFiniteCommand;
  } else {
    // std::clamp would let NaN through; it cannot reach here.
    cmd.u_V = std::clamp(u_raw_V, -u_max_V, u_max_V);
  }
  if (!(std::fabs(u_raw_V) < u_max_V)) cmd.status |= kStatusSaturated;
  return cmd;
}

}  // namespace hydroarc
