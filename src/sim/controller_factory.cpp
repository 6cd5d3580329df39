#include "hydroarc/sim/controller_factory.hpp"

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/control/nnarc_state.hpp"

namespace hydroarc {

NominalModel nominalModel(const Scenario& sc) {
  NominalModel n;
  n.period_s = sc.simulation.control_period_s;
  n.pressure_scale_Pa = sc.controller.pressure_scale_Pa;
  n.supply_pressure_Pa = sc.controller.supply_pressure_Pa;
  n.valve_gain = sc.controller.valve_gain;
  n.u_max_V = sc.controller.u_max_V;
  n.pressure_floor_Pa = sc.controller.pressure_floor_Pa;
  n.b2_min = sc.controller.b2_min;
  n.b3_min = sc.controller.b3_min;
  n.displacement_m3_per_rad = sc.displacement_m3_per_rad;
  n.guard = sc.controller.guard;  // the same run-time checks as NNARC
  return n;
}

PidParams pidParams(const Scenario& sc) {
  PidParams p = sc.pid;
  p.nominal = nominalModel(sc);
  return p;
}

ArcParams arcParams(const Scenario& sc) {
  ArcParams p = sc.arc;
  p.nominal = nominalModel(sc);
  p.observer = sc.controller.observer;  // the same observer as NNARC
  return p;
}

NnarcParams nnarcParams(const Scenario& sc) {
  NnarcParams p = sc.controller;
  p.period_s = sc.simulation.control_period_s;
  p.displacement_m3_per_rad = sc.displacement_m3_per_rad;  // the same A K_theta as pid, arc
  if (sc.controller_type == ControllerType::kDrc) p.adapt = false;
  return p;
}

BuiltController makeController(const Scenario& sc) {
  BuiltController b;
  switch (sc.controller_type) {
    case ControllerType::kNnarc:
    case ControllerType::kDrc:
      b.controller = std::make_unique<NnarcController>(nnarcParams(sc));
      break;
    case ControllerType::kNnarcState: {
      auto c = std::make_unique<NnarcStateController>(nnarcParams(sc));
      b.true_rate = c.get();
      b.controller = std::move(c);
      break;
    }
    case ControllerType::kPid:
      b.controller = std::make_unique<PidController>(pidParams(sc));
      break;
    case ControllerType::kArc:
      b.controller = std::make_unique<ArcController>(arcParams(sc));
      break;
  }
  return b;
}

Recording simulateScenario(const Scenario& sc) {
  BuiltController b = makeController(sc);
  return simulate(sc, *b.controller, b.true_rate);
}

}  // namespace hydroarc
