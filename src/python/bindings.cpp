// Python bindings (pybind11): scenarios, runs as numpy arrays, a controller
// and a plant to step in a Python loop, and campaigns (the engine of
// `hydroarc campaign`; hydroarc.campaign builds the DataFrame in Python).
// Errors in a scenario or a campaign spec raise hydroarc.ConfigError with
// .key, .value and .allowed.
#include "bindings.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <stdexcept>
#include <string>

#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/run_summary.hpp"
#include "hydroarc/version.hpp"

using namespace hydroarc;
using namespace hydroarc::python;

PYBIND11_MODULE(_core, mod) {
  mod.doc() = "hydroarc core: swing-cylinder plant, NNARC controller, closed-loop runs";
  mod.attr("__version__") = kVersion;  // project(VERSION) of CMakeLists.txt
  mod.attr("__commit__") = kCommit;

  static py::exception<ConfigError> config_error(mod, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      // An instance carrying the structured fields, raised as ConfigError.
      py::object inst = py::reinterpret_borrow<py::object>(config_error.ptr())(e.what());
      inst.attr("key") = e.key();
      inst.attr("value") = e.value();
      inst.attr("allowed") = e.allowed();
      PyErr_SetObject(config_error.ptr(), inst.ptr());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  bindScenario(mod);
  bindLoop(mod);
  bindCampaign(mod);

  mod.attr("_program") = programLine();
  mod.def("summary_fields", &summaryFields,
          "The results schema: every field of a run's summary (name, type, unit, label, "
          "in_comparison, in_summary_json, description), in runs.csv's order");
  {
    py::list names;
    for (std::string_view n : kRunStatusNames) names.append(std::string(n));
    mod.attr("RUN_STATUSES") = py::tuple(names);
  }

  mod.attr("STATUS_SATURATED") = static_cast<unsigned>(kStatusSaturated);
  mod.attr("STATUS_SAFE_STATE") = static_cast<unsigned>(kStatusSafeState);
}
