// The pybind11 module hydroarc._core, one file per part: the scenario and its
// runs (scenario.cpp), a controller and a plant for a Python loop (loop.cpp),
// campaigns (campaign.cpp) and the module itself (bindings.cpp).
#pragma once

#include <pybind11/pybind11.h>

#include "hydroarc/sim/scenario.hpp"

namespace hydroarc::python {

namespace py = pybind11;

/// Validated: the relations between keys checked (ConfigError).
Scenario finish(Scenario sc);

/// The results schema as a list of dicts, for hydroarc.rundir and tests.
py::list summaryFields();

void bindScenario(py::module_& mod);
void bindLoop(py::module_& mod);
void bindCampaign(py::module_& mod);

}  // namespace hydroarc::python
