// hydroarc.Controller and hydroarc.Plant: the scenario's controller and plant
// to step in a Python loop. One naming rule for every dict: a key carries its
// unit (t_s, theta_rad, dtheta_rad_s, p_A_Pa, omega_hat_rad_s, u_V), as the
// summary's fields and the scenario's keys do.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/plant_simulator.hpp"

namespace hydroarc::python {

namespace {

py::dict measurementDict(const Measurement& m) {
  py::dict d;
  d["t_s"] = m.t_s;
  d["theta_rad"] = m.theta_rad;
  d["p_load_Pa"] = m.p_load_Pa;
  d["p_supply_Pa"] = m.p_supply_Pa;
  d["p_A_Pa"] = m.p_A_Pa;  // NaN without chamber sensors
  d["p_B_Pa"] = m.p_B_Pa;
  return d;
}

py::dict referenceDict(const ReferenceSample& r) {
  py::dict d;
  d["theta_rad"] = r.theta_rad;
  d["dtheta_rad_s"] = r.dtheta_rad_s;
  d["ddtheta_rad_s2"] = r.ddtheta_rad_s2;
  d["d3theta_rad_s3"] = r.d3theta_rad_s3;
  return d;
}

// A number from a dict of floats: a missing key is a KeyError, a wrong type a
// TypeError, as Python users expect (not pybind11's RuntimeError of a cast).
double numberAt(const py::dict& d, const char* key) {
  if (!d.contains(key)) {
    // The names before every key carried its unit (theta, dtheta...): say the new one.
    const std::string k = key;
    const std::string old = k.substr(0, k.find('_'));
    if (old != k && d.contains(old.c_str())) {
      throw py::key_error(k + " ('" + old + "' is now '" + k + "': every key carries its unit)");
    }
    throw py::key_error(key);
  }
  const py::handle v = d[key];
  if (!(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) ||
      py::isinstance<py::bool_>(v)) {
    throw py::type_error(std::string(key) + ": expected a number, got " +
                         py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
  }
  return v.cast<double>();
}

Measurement measurementFrom(const py::dict& d) {
  Measurement m;
  m.t_s = numberAt(d, "t_s");
  m.theta_rad = numberAt(d, "theta_rad");
  m.p_load_Pa = numberAt(d, "p_load_Pa");
  if (d.contains("p_supply_Pa")) m.p_supply_Pa = numberAt(d, "p_supply_Pa");
  if (d.contains("p_A_Pa")) m.p_A_Pa = numberAt(d, "p_A_Pa");
  if (d.contains("p_B_Pa")) m.p_B_Pa = numberAt(d, "p_B_Pa");
  return m;
}

}  // namespace

void bindLoop(py::module_& mod) {
  py::class_<BuiltController>(
      mod, "Controller", "The scenario's controller (controller.type), to step in your own loop")
      .def(py::init([](const Scenario& sc) { return makeController(finish(sc)); }),
           py::arg("scenario"))
      .def("reset",
           [](BuiltController& c, const py::dict& m0) { c.controller->reset(measurementFrom(m0)); })
      .def(
          "step",
          [](BuiltController& c, const py::dict& m, const py::dict& r) {
            const ReferenceSample ref{.theta_rad = numberAt(r, "theta_rad"),
                                      .dtheta_rad_s = numberAt(r, "dtheta_rad_s"),
                                      .ddtheta_rad_s2 = numberAt(r, "ddtheta_rad_s2"),
                                      .d3theta_rad_s3 = numberAt(r, "d3theta_rad_s3")};
            const ValveCommand cmd = c.controller->step(measurementFrom(m), ref);
            return py::make_tuple(cmd.u_V, cmd.status);
          },
          py::arg("measurement"), py::arg("reference"), "One sample: returns (u_V, status bits)")
      .def_property_readonly("is_upper_bound",
                             [](const BuiltController& c) { return c.true_rate != nullptr; })
      .def(
          "set_true_rate",
          [](BuiltController& c, double t_s, double omega) {
            if (c.true_rate == nullptr) {
              throw std::invalid_argument(
                  "set_true_rate: only the upper bound nnarc_state takes the true rate");
            }
            c.true_rate->setTrueRate(t_s, omega);
          },
          py::arg("t_s"), py::arg("omega_rad_s"),
          "UPPER BOUND ONLY (nnarc_state): the plant's true rate for the next step")
      .def("estimates", [](const BuiltController& c) {
        const ControllerEstimates e = c.controller->estimates();
        py::dict d;
        d["omega_hat_rad_s"] = e.omega_hat;
        d["f2_hat_rad_s2"] = e.f2_hat;
        d["b2_hat_rad_s2"] = e.b2_hat;  // per unit x3
        d["f3_hat_per_s"] = e.f3_hat;
        d["b3_hat_per_m3"] = e.b3_hat;
        return d;
      });

  py::class_<PlantSimulator>(mod, "Plant", "The scenario's simulated swing cylinder")
      .def(py::init([](const Scenario& sc) { return PlantSimulator(finish(sc)); }),
           py::arg("scenario"))
      .def("measure", [](const PlantSimulator& p) { return measurementDict(p.measure()); })
      .def("reference", [](const PlantSimulator& p) { return referenceDict(p.reference()); })
      .def("advance", &PlantSimulator::advance, py::arg("u_V"), "Hold u_V for one period")
      .def_property_readonly("time", &PlantSimulator::time)
      .def_property_readonly("true_rate",
                             [](const PlantSimulator& p) { return p.state().omega_rad_s; });
}

}  // namespace hydroarc::python
