// C linkage around the C++ core. No exception crosses this boundary.
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/hydroarc.h"
#include "hydroarc/interface/types.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/version.hpp"

// The C header's status bits are the C++ ControlStatus bits, one for one.
static_assert(HYDROARC_STATUS_SATURATED == hydroarc::kStatusSaturated);
static_assert(HYDROARC_STATUS_ADAPTATION_FROZEN == hydroarc::kStatusAdaptationFrozen);
static_assert(HYDROARC_STATUS_NONFINITE_COMMAND == hydroarc::kStatusNonFiniteCommand);
static_assert(HYDROARC_STATUS_SAFE_STATE == hydroarc::kStatusSafeState);
static_assert(HYDROARC_FAULT_NONFINITE == hydroarc::kFaultNonFinite);
static_assert(HYDROARC_FAULT_OUT_OF_RANGE == hydroarc::kFaultOutOfRange);
static_assert(HYDROARC_FAULT_FROZEN == hydroarc::kFaultFrozen);
static_assert(HYDROARC_FAULT_TIMESTAMP == hydroarc::kFaultTimestamp);
static_assert(HYDROARC_STATUS_RECOVERING == hydroarc::kStatusRecovering);
static_assert(HYDROARC_STATUS_JITTER == hydroarc::kStatusJitter);
static_assert(HYDROARC_STATUS_LOW_SUPPLY == hydroarc::kStatusLowSupply);
static_assert(HYDROARC_FAULT_REFERENCE == hydroarc::kFaultReference);

struct hydroarc_controller {
  std::unique_ptr<hydroarc::Controller> impl;  ///< the scenario's controller.type
  double period_s;
};
struct hydroarc_plant {
  hydroarc::PlantSimulator impl;
};

namespace {

void writeError(char* err, size_t n, const std::string& msg) {
  if (err == nullptr || n == 0) return;
  std::snprintf(err, n, "%s", msg.c_str());
}

template <class Make>
auto guarded(char* err, size_t n, Make make) -> decltype(make()) {
  try {
    writeError(err, n, "");
    return make();
  } catch (const std::exception& e) {
    writeError(err, n, e.what());
  } catch (...) {
    writeError(err, n, "unknown error");
  }
  return nullptr;
}

hydroarc::Scenario scenarioFromText(const char* text) {
  if (text == nullptr) throw std::invalid_argument("toml_text is NULL");
  return hydroarc::loadScenarioString(text, "<toml_text>");
}

// A controller's configuration: each key checked against its range and the
// controller's own relations, none of the simulation's (a controller-only file
// needs no metrics window or plant step that fits).
hydroarc::Scenario controllerScenarioFromText(const char* text) {
  if (text == nullptr) throw std::invalid_argument("toml_text is NULL");
  hydroarc::Scenario sc;
  hydroarc::applyScenarioString(sc, text, "<toml_text>");
  hydroarc::validateController(sc);
  return sc;
}

// Any deployable controller.type; the upper bound needs the plant's true rate,
// which a real arm does not have, so it is refused here.
hydroarc_controller* makeHandle(const hydroarc::Scenario& sc) {
  if (hydroarc::isUpperBound(sc.controller.type)) {
    throw std::invalid_argument(
        "controller.type = \"" + std::string(hydroarc::controllerName(sc.controller.type)) +
        "\" is an upper bound that needs the true joint rate; not available in the C API");
  }
  hydroarc::BuiltController b = hydroarc::makeController(sc);
  return new hydroarc_controller{std::move(b.controller), sc.controlPeriod()};
}

// A chamber pressure the caller did not mark as measured is NaN ("absent")
// for the controller, whatever the field holds.
hydroarc::Measurement toCpp(const hydroarc_measurement& m) {
  constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
  return hydroarc::Measurement{
      .t_s = m.t_s,
      .theta_rad = m.theta_rad,
      .p_load_Pa = m.p_load_Pa,
      .p_supply_Pa = m.p_supply_Pa,
      .p_A_Pa = (m.chambers & HYDROARC_HAS_P_A) != 0u ? m.p_A_Pa : kAbsent,
      .p_B_Pa = (m.chambers & HYDROARC_HAS_P_B) != 0u ? m.p_B_Pa : kAbsent};
}

}  // namespace

extern "C" {

hydroarc_controller* hydroarc_controller_create(const char* toml_text, char* err, size_t n) {
  return guarded(err, n, [&] { return makeHandle(controllerScenarioFromText(toml_text)); });
}

hydroarc_controller* hydroarc_controller_create_from_file(const char* path, char* err, size_t n) {
  return guarded(err, n, [&]() -> hydroarc_controller* {
    if (path == nullptr) throw std::invalid_argument("path is NULL");
    hydroarc::Scenario sc;
    hydroarc::applyScenarioFile(sc, path);
    hydroarc::validateController(sc);
    return makeHandle(sc);
  });
}

int hydroarc_controller_reset(hydroarc_controller* c, const hydroarc_measurement* m0) {
  if (c == nullptr || m0 == nullptr) return -1;
  c->impl->reset(toCpp(*m0));
  return 0;
}

int hydroarc_controller_step(hydroarc_controller* c, const hydroarc_measurement* m,
                             const hydroarc_reference* r, hydroarc_command* out) {
  if (c == nullptr || m == nullptr || r == nullptr || out == nullptr) return -1;
  const hydroarc::ValveCommand cmd =
      c->impl->step(toCpp(*m), hydroarc::ReferenceSample{.theta_rad = r->theta,
                                                         .dtheta_rad_s = r->dtheta,
                                                         .ddtheta_rad_s2 = r->ddtheta,
                                                         .d3theta_rad_s3 = r->d3theta});
  out->u_V = cmd.u_V;
  out->u_unsat_V = cmd.u_unsat_V;
  out->status = cmd.status;
  return 0;
}

int hydroarc_controller_estimates(const hydroarc_controller* c, hydroarc_estimates* out) {
  if (c == nullptr || out == nullptr) return -1;
  const hydroarc::ControllerEstimates e = c->impl->estimates();
  *out = hydroarc_estimates{.omega_hat = e.omega_hat,
                            .f2_hat = e.f2_hat,
                            .b2_hat = e.b2_hat,
                            .f3_hat = e.f3_hat,
                            .b3_hat = e.b3_hat};
  return 0;
}

double hydroarc_controller_period(const hydroarc_controller* c) {
  return c == nullptr ? 0.0 : c->period_s;
}

void hydroarc_controller_destroy(hydroarc_controller* c) {
  delete c;
}

hydroarc_plant* hydroarc_plant_create(const char* toml_text, char* err, size_t n) {
  return guarded(err, n, [&] {
    return new hydroarc_plant{hydroarc::PlantSimulator(scenarioFromText(toml_text))};
  });
}

int hydroarc_plant_measure(const hydroarc_plant* p, hydroarc_measurement* out) {
  if (p == nullptr || out == nullptr) return -1;
  const hydroarc::Measurement m = p->impl.measure();
  *out = hydroarc_measurement{.t_s = m.t_s,
                              .theta_rad = m.theta_rad,
                              .p_load_Pa = m.p_load_Pa,
                              .p_supply_Pa = m.p_supply_Pa,
                              .p_A_Pa = m.p_A_Pa,
                              .p_B_Pa = m.p_B_Pa,
                              .chambers = (std::isnan(m.p_A_Pa) ? 0u : HYDROARC_HAS_P_A) |
                                          (std::isnan(m.p_B_Pa) ? 0u : HYDROARC_HAS_P_B)};
  return 0;
}

int hydroarc_plant_reference(const hydroarc_plant* p, hydroarc_reference* out) {
  if (p == nullptr || out == nullptr) return -1;
  const hydroarc::ReferenceSample r = p->impl.reference();
  *out = hydroarc_reference{.theta = r.theta_rad,
                            .dtheta = r.dtheta_rad_s,
                            .ddtheta = r.ddtheta_rad_s2,
                            .d3theta = r.d3theta_rad_s3};
  return 0;
}

int hydroarc_plant_advance(hydroarc_plant* p, double u_V) {
  if (p == nullptr || !std::isfinite(u_V)) return -1;  // a valve driver holds no NaN
  p->impl.advance(u_V);
  return 0;
}

double hydroarc_plant_true_rate(const hydroarc_plant* p) {
  return p == nullptr ? 0.0 : p->impl.state().omega_rad_s;
}

void hydroarc_plant_destroy(hydroarc_plant* p) {
  delete p;
}

int hydroarc_c_abi(void) {
  return HYDROARC_C_ABI;
}

const char* hydroarc_version(void) {
  return HYDROARC_VERSION;
}

}  // extern "C"
