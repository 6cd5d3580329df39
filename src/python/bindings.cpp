// Python bindings (pybind11): scenarios, runs as numpy arrays, a controller
// and a plant to step in a Python loop, and campaigns (the engine of
// `hydroarc campaign`; hydroarc.campaign builds the DataFrame in Python).
// Errors in a scenario or a campaign spec raise hydroarc.ConfigError with
// .key, .value and .allowed.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/campaign/spec.hpp"
#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/version.hpp"

namespace py = pybind11;
using namespace hydroarc;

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

Scenario finish(Scenario sc) {
  validate(sc);
  return sc;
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
  d["theta"] = r.theta_rad;
  d["dtheta"] = r.dtheta_rad_s;
  d["ddtheta"] = r.ddtheta_rad_s2;
  d["d3theta"] = r.d3theta_rad_s3;
  return d;
}

// A number from a dict of floats: a missing key is a KeyError, a wrong type a
// TypeError, as Python users expect (not pybind11's RuntimeError of a cast).
double numberAt(const py::dict& d, const char* key) {
  if (!d.contains(key)) throw py::key_error(key);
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

// Ctrl-C while the GIL is released: Python only records the signal. Each item
// taken checks it (with the GIL, on the main thread; microseconds against a
// run's tenth of a second); once raised, no more items are taken, the items in
// flight finish, and the KeyboardInterrupt is raised again after the run.
class SignalCheck {
 public:
  SignalCheck() = default;
  SignalCheck(const SignalCheck&) = delete;
  SignalCheck& operator=(const SignalCheck&) = delete;
  /// With the GIL held (it is a local of a bound function): a recorded
  /// exception that was not raised is released.
  ~SignalCheck() {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(trace_);
  }
  bool stop() {
    if (stopped_.load()) return true;
    py::gil_scoped_acquire gil;
    if (stopped_.load()) return true;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Fetch(&type_, &value_, &trace_);
      stopped_ = true;
    }
    return stopped_.load();
  }
  bool stopped() const { return stopped_.load(); }
  /// With the GIL held: raises the recorded exception (if any).
  void rethrow() {
    if (!stopped_.load()) return;
    PyErr_Restore(type_, value_, trace_);
    type_ = value_ = trace_ = nullptr;
    throw py::error_already_set();
  }

 private:
  std::atomic<bool> stopped_{false};
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* trace_ = nullptr;
};

// hydroarc.campaign's engine: the spec loaded and checked as by `hydroarc
// campaign` (loadCampaignSpec with the --set overrides, planCampaign), then
// either the CLI's directory run (lock, journal, resume, one published
// directory) or, without `out`, the items in memory on `threads` threads.
// Returns {"header", "rows" (the row lines of runs.csv, in item order, or
// None when out is given: read DIR/runs.csv), "spec_toml", "published"}.
py::dict campaignRun(const std::string& spec_path, const std::optional<std::string>& out,
                     unsigned threads, const std::vector<std::string>& sets, bool resume,
                     bool quiet) {
  std::optional<CampaignPlan> plan_store;
  {
    py::gil_scoped_release release;  // the bases load and validate in C++ only
    plan_store.emplace(planCampaign(loadCampaignSpec(spec_path, sets)));
  }
  const CampaignPlan& plan = *plan_store;
  py::dict result;
  result["header"] = runsCsvHeader(plan);
  result["spec_toml"] = plan.spec_toml;
  SignalCheck signal;
  if (out) {
    CampaignOptions opt;
    opt.out_dir = *out;
    opt.threads = threads;
    opt.resume = resume;
    opt.quiet = quiet;
    opt.program = programLine();
    std::optional<CampaignRun> run;
    {
      py::gil_scoped_release release;
      run.emplace(plan, opt);
      if (!run->alreadyPublished()) {
        runItems(
            plan, threads, run->pending().size(),
            [&]() -> std::optional<std::size_t> {
              if (signal.stop()) return std::nullopt;
              return run->next();
            },
            [&](std::size_t i, const std::string& row) { run->record(i, row); });
        if (signal.stopped() && !run->complete()) {
          run->cancelProgress();
        } else {
          run->publish();
        }
      }
    }
    if (signal.stopped() && !run->alreadyPublished() && !run->complete()) {
      py::print("hydroarc.campaign: interrupted:", run->journal().finished(), "of",
                plan.itemCount(), "rows are in the journal", run->journal().path().string(),
                "; the same call with resume=True finishes it",
                py::arg("file") = py::module_::import("sys").attr("stderr"));
      signal.rethrow();
    }
    if (!quiet && !run->alreadyPublished()) {
      py::print(campaignReport(plan, run->results()), py::arg("end") = "");
    }
    if (signal.stopped()) {  // Ctrl-C after the last run: published, then raised
      py::print("hydroarc.campaign: interrupted after the last run; the campaign is published in",
                *out, py::arg("file") = py::module_::import("sys").attr("stderr"));
      signal.rethrow();
    }
    result["rows"] = py::none();
    result["published"] = true;
    return result;
  }
  checkCampaignFits(plan, {});
  std::vector<std::string> rows(plan.itemCount());
  {
    py::gil_scoped_release release;
    std::atomic<std::size_t> next{0};
    runItems(
        plan, threads, rows.size(),
        [&]() -> std::optional<std::size_t> {
          if (signal.stop()) return std::nullopt;
          const std::size_t i = next.fetch_add(1);
          if (i >= rows.size()) return std::nullopt;
          return i;
        },
        [&](std::size_t i, const std::string& row) { rows[i] = row; });  // one writer per i
  }
  signal.rethrow();  // interrupted: nothing kept
  py::list lines;
  for (const std::string& r : rows) lines.append(py::str(r));
  result["rows"] = lines;
  result["published"] = false;
  return result;
}

}  // namespace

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
        Recording rec;
        double wall = 0.0;
        {
          py::gil_scoped_release release;
          const auto t0 = std::chrono::steady_clock::now();
          rec = simulateScenario(sc);  // the controller named by controller.type
          wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        const RunSummary s = summarize(rec, sc.simulation.window_start_s);
        const auto n = static_cast<py::ssize_t>(rec.rows.size());
        py::array_t<double> all({n, static_cast<py::ssize_t>(kColumnCount)});
        std::memcpy(all.mutable_data(), rec.rows.data(), rec.rows.size() * sizeof(Row));
        py::dict cols;
        for (int c2 = 0; c2 < kColumnCount; ++c2) {
          cols[py::str(std::string(kColumnNames[static_cast<std::size_t>(c2)]))] =
              all[py::make_tuple(py::slice(0, n, 1), c2)];
        }
        py::dict out;
        out["columns"] = cols;
        out["summary"] = summaryDict(s, wall, sc.simulation.saturation_limit);
        return out;
      },
      py::arg("scenario"),
      "Run a scenario; returns {'columns': {name: numpy array}, 'summary': {...}}");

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

  py::class_<BuiltController>(
      mod, "Controller", "The scenario's controller (controller.type), to step in your own loop")
      .def(py::init([](const Scenario& sc) { return makeController(finish(sc)); }),
           py::arg("scenario"))
      .def("reset",
           [](BuiltController& c, const py::dict& m0) { c.controller->reset(measurementFrom(m0)); })
      .def(
          "step",
          [](BuiltController& c, const py::dict& m, const py::dict& r) {
            const ReferenceSample ref{.theta_rad = numberAt(r, "theta"),
                                      .dtheta_rad_s = numberAt(r, "dtheta"),
                                      .ddtheta_rad_s2 = numberAt(r, "ddtheta"),
                                      .d3theta_rad_s3 = numberAt(r, "d3theta")};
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
        d["omega_hat"] = e.omega_hat;
        d["f2_hat"] = e.f2_hat;
        d["b2_hat"] = e.b2_hat;
        d["f3_hat"] = e.f3_hat;
        d["b3_hat"] = e.b3_hat;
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

  mod.def("_campaign", &campaignRun, py::arg("spec"), py::arg("out"), py::arg("threads"),
          py::arg("set"), py::arg("resume"), py::arg("quiet"),
          "Engine of hydroarc.campaign (use that): runs a campaign spec; returns the runs.csv "
          "header, the row lines (in memory) or None (published in out), and the resolved spec");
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
