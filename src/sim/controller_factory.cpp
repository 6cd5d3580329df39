#include "hydroarc/sim/controller_factory.hpp"

#include "hydroarc/control/arc.hpp"
#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/control/nnarc_dc.hpp"
#include "hydroarc/control/nnarc_state.hpp"
#include "hydroarc/control/pid.hpp"

namespace hydroarc {

BuiltController makeController(const Scenario& sc) {
  const ControllerConfig& c = sc.controller;
  BuiltController b;
  switch (c.type) {
    case ControllerType::kNnarc:
      b.controller = std::make_unique<NnarcController>(c.nominal, c.nnarc);
      break;
    case ControllerType::kDrc: {  // nnarc with its adaptation off
      NnarcGains g = c.nnarc;
      g.adapt = false;
      b.controller = std::make_unique<NnarcController>(c.nominal, g);
      break;
    }
    case ControllerType::kNnarcState: {
      auto u = std::make_unique<NnarcStateController>(c.nominal, c.nnarc);
      b.true_rate = u.get();
      b.controller = std::move(u);
      break;
    }
    case ControllerType::kPid:
      b.controller = std::make_unique<PidController>(c.nominal, c.pid);
      break;
    case ControllerType::kArc:
      b.controller = std::make_unique<ArcController>(c.nominal, c.arc);
      break;
    case ControllerType::kNnarcDc:
      b.controller = std::make_unique<NnarcDcController>(c.nominal, c.nnarc_dc);
      break;
  }
  return b;
}

Recording simulateScenario(const Scenario& sc) {
  BuiltController b = makeController(sc);
  return simulate(sc, *b.controller, b.true_rate);
}

RunSummary simulateSummary(const Scenario& sc) {
  BuiltController b = makeController(sc);
  return simulateSummary(sc, *b.controller, b.true_rate);
}

}  // namespace hydroarc
