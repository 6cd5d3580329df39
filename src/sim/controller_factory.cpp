#include "hydroarc/sim/controller_factory.hpp"

#include <functional>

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
    case ControllerType::kNnarc: {
      NnarcGains g = c.nnarc;
      g.adapt = c.adapt;
      b.controller = std::make_unique<NnarcController>(c.nominal, g);
      break;
    }
    case ControllerType::kDrc: {  // nnarc with its adaptation off
      NnarcGains g = c.nnarc;
      g.adapt = false;
      b.controller = std::make_unique<NnarcController>(c.nominal, g);
      break;
    }
    case ControllerType::kNnarcState: {
      NnarcGains g = c.nnarc;
      g.adapt = c.adapt;
      auto u = std::make_unique<NnarcStateController>(c.nominal, g);
      b.true_rate = u.get();
      b.controller = std::move(u);
      break;
    }
    case ControllerType::kPid:
      b.controller = std::make_unique<PidController>(c.nominal, c.pid);
      break;
    case ControllerType::kArc: {
      ArcGains g = c.arc;
      g.adapt = c.adapt;
      b.controller = std::make_unique<ArcController>(c.nominal, g);
      break;
    }
    case ControllerType::kNnarcDc: {
      NnarcDcGains g = c.nnarc_dc;
      g.adapt = c.adapt;
      b.controller = std::make_unique<NnarcDcController>(c.nominal, g);
      break;
    }
  }
  return b;
}

namespace {

// Whether p lies in the storage of block (std::less: a total order on pointers).
template <class Block>
bool inside(const Block& block, const void* p) {
  const auto* begin = reinterpret_cast<const unsigned char*>(&block);
  const auto* q = static_cast<const unsigned char*>(p);
  std::less<const unsigned char*> lt;
  return !lt(q, begin) && lt(q, begin + sizeof(Block));
}

}  // namespace

bool controllerReadsField(const ControllerConfig& c, ControllerType t, const void* field) {
  using T = ControllerType;
  if (field == &c.adapt)
    return t == T::kNnarc || t == T::kNnarcState || t == T::kArc || t == T::kNnarcDc;
  if (inside(c.nnarc, field)) return t == T::kNnarc || t == T::kDrc || t == T::kNnarcState;
  if (inside(c.pid, field)) return t == T::kPid;
  if (inside(c.arc, field)) return t == T::kArc;
  if (inside(c.nnarc_dc, field)) return t == T::kNnarcDc;
  return true;
}

Recording simulateScenario(const Scenario& sc) {
  BuiltController b = makeController(sc);
  return simulate(sc, *b.controller, b.true_rate);
}

RunSummary simulateSummary(const Scenario& sc, const StopToken& stop) {
  BuiltController b = makeController(sc);
  return simulateSummary(sc, *b.controller, b.true_rate, stop);
}

}  // namespace hydroarc
