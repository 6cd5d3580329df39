"""The Python bindings (hydroarc._core) and the C API through ctypes.

Run by CTest with PYTHONPATH=<build>/python, HYDROARC_BIN and HYDROARC_CAPI set;
skipped when the compiled core is not importable (plain source-tree use).
"""

import ctypes
import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
hydroarc = pytest.importorskip("hydroarc._core") and __import__("hydroarc")

SHORT = {"simulation.duration_s": 1.0, "simulation.window_start_s": 0.5}


def binary() -> Path:
    return Path(os.environ.get("HYDROARC_BIN", ROOT / "build" / "hydroarc"))


def read_csv(path: Path) -> dict:
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(x) for x in line.split(",")] for line in f]
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(header)}


def test_run_matches_the_cli_bit_for_bit(tmp_path):
    sc = hydroarc.Scenario.from_file(str(ROOT / "configs" / "paper.toml"))
    sc.update(SHORT)
    res = hydroarc.run(sc)
    out = tmp_path / "cli"
    subprocess.run(
        [str(binary()), "run", str(ROOT / "configs" / "paper.toml"), "--out", str(out),
         "--set", "simulation.duration_s=1", "--set", "simulation.window_start_s=0.5"],
        check=True, capture_output=True)
    cli = read_csv(out / "timeseries.csv")
    assert list(cli) == list(hydroarc.columns)
    for name in hydroarc.columns:
        a, b = res["columns"][name], cli[name]
        assert a.shape == b.shape == (10000,)
        # Shortest round-trip text parses back to the same double: exact equality.
        assert np.array_equal(a, b, equal_nan=True), name
    import json
    summary = json.loads((out / "summary.json").read_text())
    for k in ("rms_error_rad", "max_error_rad", "max_abs_u_V", "saturated_fraction"):
        assert res["summary"][k] == summary[k], k


def test_dict_and_set_overrides_agree():
    a = hydroarc.Scenario.from_dict({"simulation": {"duration_s": 0.5, "window_start_s": 0.1},
                                     "controller": {"adapt": False}})
    b = hydroarc.Scenario()
    b.set("simulation.duration_s", 0.5)
    b.set("simulation.window_start_s", 0.1)
    b.set("controller.adapt", False)
    assert a.to_toml() == b.to_toml()
    ra, rb = hydroarc.run(a), hydroarc.run(b)
    assert np.array_equal(ra["columns"]["u"], rb["columns"]["u"])


def test_python_loop_equals_the_built_in_loop():
    sc = hydroarc.Scenario.from_dict({"simulation": {"duration_s": 0.2, "window_start_s": 0.1}})
    ref = hydroarc.run(sc)["columns"]
    ctrl, plant = hydroarc.Controller(sc), hydroarc.Plant(sc)
    ctrl.reset(plant.measure())
    us = []
    for _ in range(2000):
        u, status = ctrl.step(plant.measure(), plant.reference())
        us.append(u)
        plant.advance(u)
    assert np.array_equal(np.array(us), ref["u"])
    est = ctrl.estimates()
    # One naming rule: every key carries its unit.
    assert sorted(est) == ["b2_hat_rad_s2", "b3_hat_per_m3", "f2_hat_rad_s2", "f3_hat_per_s",
                           "omega_hat_rad_s"]
    assert math.isfinite(est["b2_hat_rad_s2"])
    assert sorted(plant.reference()) == ["d3theta_rad_s3", "ddtheta_rad_s2", "dtheta_rad_s",
                                         "theta_rad"]


@pytest.mark.parametrize("key,value", [
    ("plant.inertia", 1.0),             # unknown key
    ("plant.inertia_kgm2", -0.022),     # out of range
    ("plant.inertia_kgm2", "heavy"),    # wrong type
    ("observer.epsilon_s", float("nan")),  # non-finite
    ("controller.adapt", 1),            # bool expected
])
def test_bad_keys_raise_config_error_naming_the_key(key, value):
    sc = hydroarc.Scenario()
    before = sc.to_toml()
    with pytest.raises(hydroarc.ConfigError) as info:
        sc.set(key, value)
    assert info.value.key == key
    assert key in str(info.value)
    assert info.value.allowed
    assert sc.to_toml() == before  # a failed set changes nothing
    with pytest.raises(ValueError):  # ConfigError is a ValueError
        hydroarc.Scenario.from_dict({key: value})


def test_old_nnarc_gain_names_are_refused_naming_the_new():
    # NNARC's gains moved from controller.* to nnarc.* (issue 18).
    sc = hydroarc.Scenario()
    for set_it in (lambda: sc.set("controller.lambda", 150.0),
                   lambda: hydroarc.Scenario.from_dict({"controller": {"f2": {"gamma": 3.0}}})):
        with pytest.raises(hydroarc.ConfigError) as info:
            set_it()
        assert "no such key: renamed to nnarc." in str(info.value)
    sc.set("nnarc.lambda", 150.0)
    assert sc.get("nnarc.lambda") == 150.0


def test_bad_file_raises():
    with pytest.raises(hydroarc.ConfigError):
        hydroarc.Scenario.from_file("/nonexistent.toml")
    with pytest.raises(hydroarc.ConfigError) as info:
        hydroarc.Scenario.from_toml("[simulation]\nplant_step_s = 3e-5\n")
    assert info.value.key == "simulation.plant_step_s"


def test_keys_lists_the_schema():
    keys = {k["key"]: k for k in hydroarc.keys()}
    assert keys["plant.inertia_kgm2"]["unit"] == "kg m^2"
    assert keys["controller.adapt"]["type"] == "bool"


def test_readme_example_runs_as_printed(tmp_path):
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- python-example -->\s*```python\n(.*?)```", text, re.S)
    assert m, "README has no python example block"
    code = m.group(1)
    assert len(code.strip().splitlines()) <= 12
    env = dict(os.environ)
    proc = subprocess.run(["/usr/bin/python3", "-c", code], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "RMS" in proc.stdout


def test_c_api_through_ctypes():
    path = os.environ.get("HYDROARC_CAPI")
    if not path:
        pytest.skip("HYDROARC_CAPI not set")
    lib = ctypes.CDLL(path)

    class Meas(ctypes.Structure):
        _fields_ = [("t_s", ctypes.c_double), ("theta_rad", ctypes.c_double),
                    ("p_load_Pa", ctypes.c_double), ("p_supply_Pa", ctypes.c_double),
                    ("p_A_Pa", ctypes.c_double), ("p_B_Pa", ctypes.c_double),
                    ("chambers", ctypes.c_uint32)]

    class Ref(ctypes.Structure):
        _fields_ = [(n, ctypes.c_double) for n in ("theta", "dtheta", "ddtheta", "d3theta")]

    class Cmd(ctypes.Structure):
        _fields_ = [("u_V", ctypes.c_double), ("u_unsat_V", ctypes.c_double),
                    ("status", ctypes.c_uint32)]

    lib.hydroarc_controller_create.restype = ctypes.c_void_p
    lib.hydroarc_controller_create.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t]
    lib.hydroarc_controller_step.argtypes = [ctypes.c_void_p, ctypes.POINTER(Meas),
                                             ctypes.POINTER(Ref), ctypes.POINTER(Cmd)]
    lib.hydroarc_controller_reset.argtypes = [ctypes.c_void_p, ctypes.POINTER(Meas)]
    lib.hydroarc_controller_destroy.argtypes = [ctypes.c_void_p]
    err = ctypes.create_string_buffer(256)
    assert lib.hydroarc_controller_create(b"[plant]\nfoo = 1\n", err, 256) is None
    assert b"plant.foo" in err.value
    c = lib.hydroarc_controller_create(b"", err, 256)
    assert c
    # Same commands as the pybind11 controller on the same inputs.
    sc = hydroarc.Scenario()
    py_ctrl, plant = hydroarc.Controller(sc), hydroarc.Plant(sc)
    m0 = plant.measure()
    py_ctrl.reset(m0)
    lib.hydroarc_controller_reset(c, ctypes.byref(Meas(m0["t_s"], m0["theta_rad"],
                                                       m0["p_load_Pa"], float("nan"))))
    for _ in range(500):
        m, r = plant.measure(), plant.reference()
        cmd = Cmd()
        lib.hydroarc_controller_step(c, ctypes.byref(Meas(m["t_s"], m["theta_rad"], m["p_load_Pa"],
                                                          float("nan"))),
                                     ctypes.byref(Ref(r["theta_rad"], r["dtheta_rad_s"],
                                                      r["ddtheta_rad_s2"], r["d3theta_rad_s3"])),
                                     ctypes.byref(cmd))
        u, _ = py_ctrl.step(m, r)
        assert cmd.u_V == u
        plant.advance(u)
    lib.hydroarc_controller_destroy(c)


def test_controller_type_is_honoured():
    sc = hydroarc.Scenario.from_dict({"simulation": {"duration_s": 0.3, "window_start_s": 0.1}})
    nn = hydroarc.run(sc)["columns"]["u"]
    sc.set("controller.type", "pid")
    pid = hydroarc.run(sc)["columns"]["u"]
    assert not np.array_equal(nn, pid)
    ctrl, plant = hydroarc.Controller(sc), hydroarc.Plant(sc)
    assert not ctrl.is_upper_bound
    ctrl.reset(plant.measure())
    us = []
    for _ in range(3000):
        u, _ = ctrl.step(plant.measure(), plant.reference())
        us.append(u)
        plant.advance(u)
    assert np.array_equal(np.array(us), pid)
    with pytest.raises(ValueError):
        ctrl.set_true_rate(0.0, 0.0)
    sc.set("controller.type", "nnarc_state")
    ub = hydroarc.Controller(sc)
    assert ub.is_upper_bound


def test_version_is_the_projects():
    cmake = (Path(__file__).resolve().parents[2] / "CMakeLists.txt").read_text()
    version = re.search(r"project\(hydroarc VERSION ([0-9.]+)", cmake).group(1)
    assert hydroarc.__version__ == version


def test_wrong_values_raise_config_error_and_wrong_types_type_error():
    sc = hydroarc.Scenario()
    key = "simulation.computation_delay_samples"
    with pytest.raises(hydroarc.ConfigError) as e:
        sc.set(key, 10**30)  # past TOML's 64-bit integers: a range error, not a failed cast
    assert e.value.key == key
    with pytest.raises(hydroarc.ConfigError):
        sc.set(key, 2.5)
    for wrong in ([1], None, {1, 2}):
        with pytest.raises(TypeError):
            sc.set(key, wrong)
    c = hydroarc.Controller(sc)
    old = {"theta": 0.0, "dtheta": 0.0, "ddtheta": 0.0, "d3theta": 0.0}
    with pytest.raises(KeyError, match="'theta' is now 'theta_rad'"):
        c.step({"t_s": 0.0, "theta_rad": 0.0, "p_load_Pa": 0.0}, old)
    ref = {"theta_rad": 0.0, "dtheta_rad_s": 0.0, "ddtheta_rad_s2": 0.0, "d3theta_rad_s3": 0.0}
    with pytest.raises(TypeError):
        c.step({"t_s": "0", "theta_rad": 0.0, "p_load_Pa": 0.0}, ref)
    with pytest.raises(KeyError):
        c.step({"t_s": 0.0, "theta_rad": 0.0}, ref)


def test_a_directory_is_not_a_scenario_file(tmp_path):
    with pytest.raises(hydroarc.ConfigError) as e:
        hydroarc.Scenario.from_file(str(tmp_path))
    assert "directory" in str(e.value)


def test_get_returns_each_key_typed():
    sc = hydroarc.Scenario()
    sc.set("plant.inertia_kgm2", 0.03)
    assert sc.get("plant.inertia_kgm2") == 0.03 and isinstance(sc.get("plant.inertia_kgm2"), float)
    assert sc.get("simulation.computation_delay_samples") == 0
    assert isinstance(sc.get("simulation.computation_delay_samples"), int)
    assert sc.get("controller.adapt") is True
    assert sc.get("controller.type") == "nnarc"  # a choice by its name
    assert sc.get("scenario.name") == "paper"
    with pytest.raises(hydroarc.ConfigError) as e:
        sc.get("plant.inertia")
    assert e.value.key == "plant.inertia"


def test_run_honours_output_decimation_and_columns():
    base = {"simulation": {"duration_s": 0.2, "window_start_s": 0.1}}
    full = hydroarc.run(hydroarc.Scenario.from_dict(base))
    sc = hydroarc.Scenario.from_dict({**base, "output": {"decimation": 7, "columns": "u, t"}})
    part = hydroarc.run(sc)
    assert list(part["columns"]) == ["u", "t"]  # the order of output.columns
    assert np.array_equal(part["columns"]["t"], full["columns"]["t"][::7])
    assert np.array_equal(part["columns"]["u"], full["columns"]["u"][::7])
    # The summary is over every sample, whatever is kept.
    a, b = dict(full["summary"]), dict(part["summary"])
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b
