// hydroarc.Scenario (from files, TOML, dicts; set, get, update), hydroarc.run
// (a whole run as numpy columns and its summary), keys and the results schema.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"

namespace hydroarc::python {

namespace {

// A Python value as the TOML text of a --set override, so the same parser and
// the same validation apply as on the command line.
std::string tomlLiteral(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  // Python's own digits, of any size: one past TOML's 64-bit range is then the
  // loader's ConfigError, not a failed C++ cast.
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return formatTomlFloat(d);
  }
  if (py::isinstance<py::str>(v)) {
    std::string s = v.cast<std::string>();
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  }
  throw py::type_error(key + ": expected bool, int, float or str (or a dict of them), got " +
                       py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
}

void applyDict(Scenario& sc, const py::dict& d, const std::string& prefix) {
  for (const auto& [k, v] : d) {
    const std::string key = prefix.empty() ? py::str(k).cast<std::string>()
                                           : prefix + "." + py::str(k).cast<std::string>();
    if (py::isinstance<py::dict>(v)) {
      applyDict(sc, v.cast<py::dict>(), key);
    } else {
      applyOverride(sc, key + "=" + tomlLiteral(key, v));
    }
  }
}

// summary.json's keys, in its order (the results schema, run_summary.hpp).
py::dict summaryDict(const RunSummary& s, double wall, double saturation_limit) {
  py::dict d;
  d["status"] = std::string(runStatusName(classifyRun(s, saturation_limit)));
  if (diverged(s)) d["diverged"] = divergence(s);
  const double nan = std::numeric_limits<double>::quiet_NaN();  // meaningless when non-finite
  forEachSummaryField(s, [&](const SummaryField& f, auto v) {
    if (!f.in(kInSummaryJson)) return;
    const std::string name(f.name);
    if (s.non_finite_values > 0 && f.in(kNullWhenNonFinite)) {
      d[name.c_str()] = nan;
    } else {
      d[name.c_str()] = v;
    }
  });
  d["window_s"] = py::make_tuple(s.window_start_s, s.window_end_s);
  d["wall_time_s"] = wall;
  return d;
}

}  // namespace

Scenario finish(Scenario sc) {
  validate(sc);
  return sc;
}

// The results schema as a list of dicts, for hydroarc.rundir and tests.
py::list summaryFields() {
  py::list out;
  for (const SummaryField& f : kSummaryFields) {
    py::dict d;
    d["name"] = std::string(f.name);
    d["type"] = f.integer ? "integer" : "real";
    d["unit"] = std::string(f.unit);
    d["label"] = std::string(f.label);
    d["in_comparison"] = f.in(kInComparison);
    d["in_summary_json"] = f.in(kInSummaryJson);
    d["description"] = std::string(f.description);
    out.append(d);
  }
  return out;
}

void bindScenario(py::module_& mod) {
  py::class_<Scenario>(mod, "Scenario", "A validated scenario (defaults: the paper's)")
      .def(py::init([]() { return finish(Scenario{}); }))
      .def_static(
          "from_file", [](const std::string& path) { return finish(loadScenarioFile(path)); },
          py::arg("path"), "Load a scenario TOML file (raises ConfigError)")
      .def_static(
          "from_toml", [](const std::string& text) { return finish(loadScenarioString(text)); },
          py::arg("text"))
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            Scenario sc;
            applyDict(sc, d, "");
            return finish(sc);
          },
          py::arg("values"), "Defaults overridden by a nested or dotted-key dict")
      .def(
          "set",
          [](Scenario& sc, const std::string& key, const py::object& value) {
            applyOverride(sc, key + "=" + tomlLiteral(key, value));
          },
          py::arg("key"), py::arg("value"),
          "Override one key (type and range checked now, as --set; relations between keys "
          "when the scenario is used)")
      .def(
          "get",
          [](const Scenario& sc, const std::string& key) -> py::object {
            return std::visit([](const auto& v) -> py::object { return py::cast(v); },
                              typedKeyValue(sc, key));
          },
          py::arg("key"),
          "The value of one key: float, int, bool or str (a choice by its name); ConfigError "
          "for an unknown key")
      .def(
          "update",
          [](Scenario& sc, const py::dict& d) {
            Scenario next = sc;
            applyDict(next, d, "");
            sc = next;
          },
          py::arg("values"))
      .def("validate", [](const Scenario& sc) { validate(sc); })
      .def("to_toml", [](const Scenario& sc) { return toToml(sc); })
      .def_property_readonly("name", [](const Scenario& sc) { return sc.name; })
      .def("__repr__", [](const Scenario& sc) { return "<hydroarc.Scenario '" + sc.name + "'>"; });

  mod.def(
      "run",
      [](const Scenario& sc_in) {
        const Scenario sc = finish(sc_in);
        // As `hydroarc run` writes its time series: the columns of
        // output.columns, every output.decimation-th row from the first; the
        // summary over every sample.
        const std::vector<int> columns = selectColumns(sc.output.columns);
        const int decimation = sc.output.decimation;
        const long n = (sampleCount(sc) + decimation - 1) / decimation;
        std::vector<double> kept;
        kept.reserve(static_cast<std::size_t>(n) * columns.size());
        SummaryAccumulator acc(sc.simulation.window_start_s);
        long k = 0;
        double wall = 0.0;
        {
          py::gil_scoped_release release;
          BuiltController built = makeController(sc);  // the controller named by controller.type
          const auto t0 = std::chrono::steady_clock::now();
          simulate(
              sc, *built.controller,
              [&](const Row& row) {
                acc.add(row);
                if (k++ % decimation != 0) return;
                for (int c : columns) kept.push_back(row[static_cast<std::size_t>(c)]);
              },
              built.true_rate);
          wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        const RunSummary s = acc.finish();
        const auto rows =
            static_cast<py::ssize_t>(kept.size() / std::max<std::size_t>(columns.size(), 1));
        py::array_t<double> all({rows, static_cast<py::ssize_t>(columns.size())});
        std::memcpy(all.mutable_data(), kept.data(), kept.size() * sizeof(double));
        py::dict cols;
        for (std::size_t j = 0; j < columns.size(); ++j) {
          cols[py::str(std::string(kColumnNames[static_cast<std::size_t>(columns[j])]))] =
              all[py::make_tuple(py::slice(0, rows, 1), static_cast<py::ssize_t>(j))];
        }
        py::dict out;
        out["columns"] = cols;
        out["summary"] = summaryDict(s, wall, sc.simulation.saturation_limit);
        return out;
      },
      py::arg("scenario"),
      "Run a scenario; returns {'columns': {name: numpy array}, 'summary': {...}}: the columns "
      "of output.columns (all by default), every output.decimation-th sample, as hydroarc run "
      "writes them; the summary over every sample");

  mod.def(
      "keys",
      []() {
        py::list out;
        for (const KeyInfo& k : schema()) {
          py::dict d;
          d["key"] = k.key;
          d["type"] = k.type;
          d["default"] = k.default_value;
          d["allowed"] = k.allowed;
          d["unit"] = k.unit;
          d["source"] = k.source;
          d["doc"] = k.doc;
          out.append(d);
        }
        return out;
      },
      "Every scenario key with its type, default, range, unit and source");

  mod.attr("columns") = [] {
    py::list l;
    for (auto n : kColumnNames) l.append(std::string(n));
    return l;
  }();
}

}  // namespace hydroarc::python
