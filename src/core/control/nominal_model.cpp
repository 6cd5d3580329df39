#include "hydroarc/control/nominal_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hydroarc {
void requirePositive(const std::string& name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(name + " = " + std::to_string(v) + ", allowed: finite and > 0");
  }
}

void requireNonNegative(const std::string& name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(name + " = " + std::to_string(v) + ", allowed: finite and >= 0");
  }
}

void validateNominal(const NominalModel& n) {
  requirePositive("controller.period_s", n.period_s);
  requirePositive("controller.pressure_scale_Pa", n.pressure_scale_Pa);
  requirePositive("controller.supply_pressure_Pa", n.supply_pressure_Pa);
  requirePositive("controller.valve_gain", n.valve_gain);
  requirePositive("controller.u_max_V", n.u_max_V);
  requirePositive("controller.pressure_floor_Pa", n.pressure_floor_Pa);
  requirePositive("controller.b2_min", n.b2_min);
  requirePositive("controller.b3_min", n.b3_min);
  requirePositive("controller.displacement_m3_per_rad", n.displacement_m3_per_rad);
}

double flowToVolts(const NominalModel& n, double q_m3_s, const Measurement& m) noexcept {
  const double ps =
      (std::isfinite(m.p_supply_Pa) && m.p_supply_Pa > 0.0) ? m.p_supply_Pa : n.supply_pressure_Pa;
  const double sgn = (q_m3_s > 0.0) ? 1.0 : ((q_m3_s < 0.0) ? -1.0 : 0.0);
  const double drop = std::max(ps - sgn * m.p_load_Pa, n.pressure_floor_Pa);
  return q_m3_s / (n.valve_gain * std::sqrt(drop));
}

MeasurementGuard makeGuard(const NominalModel& n) {
  GuardParams g = n.guard;
  g.period_s = n.period_s;
  return MeasurementGuard(g);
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
