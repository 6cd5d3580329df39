// hydroarc_mex: one MEX gateway for MATLAB (mex) and Octave (mkoctfile --mex),
// written against mex.h's documented C API only. The first argument names the
// command (docs/matlab.md lists them):
//   h = hydroarc_mex('controller_create', 'configs/paper.toml', {'controller.adapt', false})
//   [u, status] = hydroarc_mex('step', h, m, r)
// mexErrMsgIdAndTxt does not return (MATLAB unwinds with its own mechanism),
// so every command runs in runCommand(), which catches every C++ exception and copies
// its message into a static buffer; mexFunction raises it only after that
// has returned and every C++ object of the call is destroyed.
#include <mex.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/version.hpp"
#include "mex_args.hpp"
#include "mex_registry.hpp"

namespace {

using namespace hydroarc;
using namespace hydroarc::mex;

// The objects of this load of the MEX file. Made on the first call (drawing
// the nonce) and freed by mexAtExit (`clear hydroarc_mex`, `clear functions`,
// MATLAB's `clear mex`, exit);
// a call after that starts a new registry with a new nonce, so the old
// handles are stale even if the file was not unloaded.
std::unique_ptr<Registry>& registrySlot() {
  static std::unique_ptr<Registry> r;
  return r;
}

void freeEverything() {
  registrySlot().reset();
}

Registry& registry() {
  std::unique_ptr<Registry>& r = registrySlot();
  if (!r) {
    r = std::make_unique<Registry>();
    mexAtExit(freeEverything);
  }
  return *r;
}

struct Call {
  std::string cmd;
  int nlhs;
  mxArray** plhs;
  int nargs;  // arguments after the command
  const mxArray* const* args;

  std::string what(const char* arg) const { return cmd + ": " + arg; }
  void arity(int lo, int hi, const char* usage) const {
    if (nargs < lo || nargs > hi) {
      throw ArgError(cmd + ": expected hydroarc_mex('" + cmd + "'" + usage + "), got " +
                     std::to_string(nargs) + " argument" + (nargs == 1 ? "" : "s") +
                     " after the command");
    }
  }
  void outputs(int most) const {
    if (nlhs > most) {
      throw ArgError(cmd + ": at most " + std::to_string(most) + " output" +
                     (most == 1 ? "" : "s") + ", " + std::to_string(nlhs) + " requested");
    }
  }
  Handle handle(int i, const char* name) const { return handleArg(args[i], what(name)); }
};

void controllerCreate(const Call& c) {
  c.outputs(1);
  const Scenario sc = scenarioArgs(c.args, c.nargs, c.cmd);
  // As in the C API: the upper bound needs the true joint rate, which a step
  // with a measurement alone cannot give it ('run' runs it).
  if (isUpperBound(sc.controller.type)) {
    throw ConfigError("controller.type",
                      "\"" + std::string(controllerName(sc.controller.type)) + "\"",
                      "a deployable controller here; the upper bound needs the true joint rate, "
                      "which 'step' does not take (hydroarc_mex('run', ...) runs it)");
  }
  auto obj = std::make_unique<ControllerObject>();
  obj->built = makeController(sc);
  obj->period_s = sc.controlPeriod();
  c.plhs[0] = handleArray(registry().add(std::move(obj)));
}

void plantCreate(const Call& c) {
  c.outputs(1);
  const Scenario sc = scenarioArgs(c.args, c.nargs, c.cmd);
  c.plhs[0] = handleArray(
      registry().add(std::make_unique<PlantObject>(PlantObject{sc, PlantSimulator(sc)})));
}

void destroy(const Call& c) {
  c.arity(1, 1, ", H");
  c.outputs(0);
  registry().destroy(c.handle(0, "H"), c.what("H"));
}

void reset(const Call& c) {
  c.arity(2, 2, ", C, M0");
  c.outputs(0);
  ControllerObject& o = registry().controller(c.handle(0, "C"), c.what("C"));
  o.built.controller->reset(measurementArg(c.args[1], c.what("M0")));
}

void step(const Call& c) {
  c.arity(3, 3, ", C, M, R");
  c.outputs(3);
  ControllerObject& o = registry().controller(c.handle(0, "C"), c.what("C"));
  const Measurement m = measurementArg(c.args[1], c.what("M"));
  const ReferenceSample r = referenceArg(c.args[2], c.what("R"));
  const ValveCommand cmd = o.built.controller->step(m, r);
  c.plhs[0] = mxCreateDoubleScalar(cmd.u_V);
  if (c.nlhs > 1) c.plhs[1] = mxCreateDoubleScalar(static_cast<double>(cmd.status));
  if (c.nlhs > 2) c.plhs[2] = mxCreateDoubleScalar(cmd.u_unsat_V);
}

void estimates(const Call& c) {
  c.arity(1, 1, ", C");
  c.outputs(1);
  c.plhs[0] = estimatesOut(
      registry().controller(c.handle(0, "C"), c.what("C")).built.controller->estimates());
}

void period(const Call& c) {
  c.arity(1, 1, ", H");
  c.outputs(1);
  const Handle h = c.handle(0, "H");
  Registry& reg = registry();
  const double t = reg.kindOf(h, c.what("H")) == Kind::kController
                       ? reg.controller(h, c.what("H")).period_s
                       : reg.plant(h, c.what("H")).scenario.controlPeriod();
  c.plhs[0] = mxCreateDoubleScalar(t);
}

PlantObject& plantOf(const Call& c) {
  return registry().plant(c.handle(0, "P"), c.what("P"));
}

// measure, reference and state: one reading of the plant, as a struct or a vector.
template <class Read, class Out>
void plantReading(const Call& c, Read read, Out out) {
  c.arity(1, 2, ", P [, 'struct'|'vector']");
  c.outputs(1);
  const bool vec = vectorForm(c.args, c.nargs, 1, c.cmd);
  c.plhs[0] = out(read(plantOf(c).sim), vec);
}

void measure(const Call& c) {
  plantReading(
      c, [](const auto& sim) { return sim.measure(); }, measurementOut);
}

void reference(const Call& c) {
  plantReading(
      c, [](const auto& sim) { return sim.reference(); }, referenceOut);
}

void state(const Call& c) {
  plantReading(
      c, [](const auto& sim) { return sim.state(); }, stateOut);
}

void plantTime(const Call& c) {
  c.arity(1, 1, ", P");
  c.outputs(1);
  c.plhs[0] = mxCreateDoubleScalar(plantOf(c).sim.time());
}

void advance(const Call& c) {
  c.arity(2, 2, ", P, U");
  c.outputs(1);
  PlantObject& p = plantOf(c);
  const double u = scalarArg(c.args[1], c.what("U"));
  // As the C API: a valve driver holds no NaN; the plant is not advanced.
  if (!std::isfinite(u)) {
    throw std::invalid_argument("U = " + formatDouble(u) + ": allowed a finite command [V]");
  }
  c.plhs[0] = mxCreateDoubleScalar(p.sim.advance(u));
}

void info(const Call& c) {
  c.arity(1, 1, ", P");
  c.outputs(1);
  const Scenario& sc = plantOf(c).scenario;
  const char* names[] = {"name",       "controller_type", "control_period_s", "samples",
                         "duration_s", "window_start_s",  "saturation_limit"};
  mxArray* s = mxCreateStructMatrix(1, 1, 7, names);
  mxSetFieldByNumber(s, 0, 0, mxCreateString(sc.name.c_str()));
  mxSetFieldByNumber(s, 0, 1,
                     mxCreateString(std::string(controllerName(sc.controller.type)).c_str()));
  mxSetFieldByNumber(s, 0, 2, mxCreateDoubleScalar(sc.controlPeriod()));
  mxSetFieldByNumber(s, 0, 3, mxCreateDoubleScalar(static_cast<double>(sampleCount(sc))));
  mxSetFieldByNumber(s, 0, 4, mxCreateDoubleScalar(sc.simulation.duration_s));
  mxSetFieldByNumber(s, 0, 5, mxCreateDoubleScalar(sc.simulation.window_start_s));
  mxSetFieldByNumber(s, 0, 6, mxCreateDoubleScalar(sc.simulation.saturation_limit));
  c.plhs[0] = s;
}

void metrics(const Call& c) {
  c.arity(2, 3, ", COLUMNS, P | WINDOW_START_S [, SATURATION_LIMIT]");
  c.outputs(1);
  double window = 0.0;
  double limit = kDefaultSaturationLimit;
  if (mxIsUint64(c.args[1])) {  // a plant handle: its scenario's window and limit
    if (c.nargs > 2) throw ArgError(c.cmd + ": SATURATION_LIMIT comes from the plant P");
    const Scenario& sc = registry().plant(c.handle(1, "P"), c.what("P")).scenario;
    window = sc.simulation.window_start_s;
    limit = sc.simulation.saturation_limit;
  } else {
    window = scalarArg(c.args[1], c.what("WINDOW_START_S"));
    if (c.nargs > 2) limit = scalarArg(c.args[2], c.what("SATURATION_LIMIT"));
  }
  c.plhs[0] = summaryOut(summaryOfColumns(c.args[0], window, c.what("COLUMNS")), limit, nullptr);
}

void run(const Call& c) {
  c.outputs(1);
  const Scenario sc = scenarioArgs(c.args, c.nargs, c.cmd);
  const auto t0 = std::chrono::steady_clock::now();
  const Recording rec = simulateScenario(sc);  // controller.type's controller, as `hydroarc run`
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RunSummary s = summarize(rec, sc.simulation.window_start_s);
  const char* names[] = {"columns", "summary"};
  mxArray* out = mxCreateStructMatrix(1, 1, 2, names);
  mxSetFieldByNumber(out, 0, 0, columnsOut(rec));
  mxSetFieldByNumber(out, 0, 1, summaryOut(s, sc.simulation.saturation_limit, &wall));
  c.plhs[0] = out;
}

void keys(const Call& c) {
  c.arity(0, 0, "");
  c.outputs(1);
  c.plhs[0] = keysOut();
}

void version(const Call& c) {
  c.arity(0, 0, "");
  c.outputs(1);
  c.plhs[0] = mxCreateString(kVersion);
}

void live(const Call& c) {
  c.arity(0, 0, "");
  c.outputs(1);
  const Registry* r = registrySlot().get();
  c.plhs[0] = mxCreateDoubleScalar(r == nullptr ? 0.0 : static_cast<double>(r->liveCount()));
}

struct Command {
  const char* name;
  void (*fn)(const Call&);
};
constexpr Command kCommands[] = {
    {"controller_create", controllerCreate},
    {"plant_create", plantCreate},
    {"destroy", destroy},
    {"reset", reset},
    {"step", step},
    {"estimates", estimates},
    {"period", period},
    {"measure", measure},
    {"reference", reference},
    {"state", state},
    {"time", plantTime},
    {"advance", advance},
    {"info", info},
    {"metrics", metrics},
    {"run", run},
    {"keys", keys},
    {"version", version},
    {"live", live},
};

std::string commandList() {
  std::string s;
  for (const Command& k : kCommands) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

// The message and identifier of a failed call, raised after runCommand()
// returned. No "hydroarc_mex: " prefix: Octave adds the function's name
// itself, MATLAB says "Error using hydroarc_mex".
char g_id[64];
char g_message[8192];

void fail(const char* id, const std::string& msg) {
  std::snprintf(g_id, sizeof g_id, "%s", id);
  std::snprintf(g_message, sizeof g_message, "%s", msg.c_str());
}

// Every C++ object of a call lives in here; returns false with g_id and
// g_message set when the call failed.
bool runCommand(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) noexcept {
  std::string cmd = "(no command)";
  try {
    if (nrhs < 1) throw ArgError("the first argument names the command: " + commandList());
    cmd = stringArg(prhs[0], "the command (first argument)");
    for (const Command& k : kCommands) {
      if (cmd == k.name) {
        k.fn(Call{cmd, nlhs, plhs, nrhs - 1, prhs + 1});
        return true;
      }
    }
    throw ArgError("'" + cmd + "': no such command; allowed: " + commandList());
  } catch (const ConfigError& e) {
    fail("hydroarc:config", cmd + ": " + e.what());
  } catch (const HandleError& e) {
    fail("hydroarc:handle", e.what());
  } catch (const ArgError& e) {
    fail("hydroarc:args", e.what());
  } catch (const std::invalid_argument& e) {
    fail("hydroarc:value", cmd + ": " + e.what());
  } catch (const std::bad_alloc&) {
    fail("hydroarc:memory", cmd + ": out of memory");
  } catch (const std::exception& e) {
    fail("hydroarc:error", cmd + ": " + e.what());
  } catch (...) {
    fail("hydroarc:error", cmd + ": unknown error");
  }
  return false;
}

}  // namespace

// The one symbol the module exports (CMake builds the rest with hidden
// visibility; MATLAB's mex exports it by its own means).
#if defined(__GNUC__)
#define HYDROARC_MEX_EXPORT __attribute__((visibility("default")))
#else
#define HYDROARC_MEX_EXPORT
#endif
extern "C" HYDROARC_MEX_EXPORT void mexFunction(int nlhs, mxArray* plhs[], int nrhs,
                                                const mxArray* prhs[]) {
  if (!runCommand(nlhs, plhs, nrhs, prhs)) mexErrMsgIdAndTxt(g_id, "%s", g_message);
}
