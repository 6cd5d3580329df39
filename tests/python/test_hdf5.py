"""timeseries.h5 (output.format = "hdf5") against timeseries.csv of the same run.

Every column must hold the same bits (the CSV is round-trip exact: float() of
each field gives the double that was written), carry its unit, and the file
must hold the resolved config and the summary as string attributes. The plot
and report read either format. Uses $HYDROARC_BIN (default build/hydroarc).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)

from support import REPO  # noqa: E402  (tests/python on sys.path)
sys.path.insert(0, str(REPO / "python"))

from hydroarc import rundir  # noqa: E402

h5py = pytest.importorskip("h5py")

UNITS = {"t": "s", "theta_ref": "rad", "theta": "rad", "omega": "rad/s", "p_load": "Pa",
         "u": "V", "u_applied": "V", "status": "", "tau_d": "N m"}




def run(out: Path, *sets: str) -> None:
    args = [str(hydroarc_bin()), "run", str(REPO / "configs" / "paper.toml"), "--out", str(out),
            "--set", "simulation.duration_s=0.5", "--set", "simulation.window_start_s=0.2"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True, timeout=120)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("h5")
    # A disturbance and sensor noise, so that no column is trivially constant.
    extra = ("disturbance.noise_std_Nm=50", "sensors.pressure_noise_std_Pa=1e4")
    run(base / "csv", *extra)
    run(base / "h5", *extra, "output.format=hdf5")
    return base / "csv", base / "h5"


def csv_columns(path: Path) -> dict[str, list[float]]:
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    return {name: [r[i] for r in rows] for i, name in enumerate(header)}


def test_every_column_has_the_bits_of_the_csv(runs):
    csv_dir, h5_dir = runs
    csv = csv_columns(csv_dir / "timeseries.csv")
    with h5py.File(h5_dir / "timeseries.h5", "r") as f:
        assert f.attrs["columns"].split(",") == list(csv)
        for name, values in csv.items():
            ds = f[name]
            assert ds.dtype == np.float64 and ds.ndim == 1, name
            assert ds.chunks is not None and ds.maxshape == (None,), name  # chunked, extensible
            got = ds[...]
            want = np.array(values, dtype=np.float64)
            assert got.shape == want.shape, name
            assert got.tobytes() == want.tobytes(), f"column {name} differs"
    assert len(csv["t"]) == 5000


def test_columns_carry_their_units(runs):
    with h5py.File(runs[1] / "timeseries.h5", "r") as f:
        for name, unit in UNITS.items():
            assert f[name].attrs["unit"] == unit, name
        assert all("unit" in f[name].attrs for name in f.keys())


def test_file_holds_config_and_summary(runs):
    csv_dir, h5_dir = runs
    with h5py.File(h5_dir / "timeseries.h5", "r") as f:
        config = f.attrs["config_toml"]
        summary = f.attrs["summary_json"]
    assert isinstance(config, str) and isinstance(summary, str)
    assert config == (h5_dir / "config.toml").read_text()
    assert summary == (h5_dir / "summary.json").read_text()
    assert tomllib.loads(config)["output"]["format"] == "hdf5"
    s, c = json.loads(summary), json.loads((csv_dir / "summary.json").read_text())
    for k in ("rms_error_rad", "max_error_rad", "samples", "u_total_variation_V_per_s"):
        assert s[k] == c[k], k


def test_decimation_and_columns_in_hdf5(tmp_path, runs):
    run(tmp_path / "d", "output.format=hdf5", "output.decimation=7", "output.columns=t,u",
        "disturbance.noise_std_Nm=50", "sensors.pressure_noise_std_Pa=1e4")
    full = csv_columns(runs[0] / "timeseries.csv")
    with h5py.File(tmp_path / "d" / "timeseries.h5", "r") as f:
        assert sorted(f.keys()) == ["t", "u"]
        assert f["u"][...].tobytes() == np.array(full["u"][::7]).tobytes()


def test_reader_returns_the_same_columns_from_either_file(runs):
    a = rundir.read_columns(runs[0])
    b = rundir.read_columns(runs[1])
    assert list(a) == list(b)
    for name in a:
        assert a[name].tobytes() == b[name].tobytes(), name
    assert rundir.timeseries_path(runs[1]).name == "timeseries.h5"


def test_traces_and_plot_from_hdf5(runs):
    a = rundir.load_traces(runs[0] / "timeseries.csv", 500)
    b = rundir.load_traces(runs[1] / "timeseries.h5", 500, chunk_rows=1000)
    c = rundir.load_traces(runs[1] / "timeseries.h5", 500)
    assert a.rows == b.rows == 5000
    for name in ("theta", "e", "u"):
        assert np.array_equal(a[name][1], c[name][1]), name
    env = dict(os.environ, MPLBACKEND="Agg",
               PYTHONPATH=os.pathsep.join([str(REPO / "python"), os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-m", "hydroarc.plot", str(runs[1])], env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for f in ("fig2_tracking.png", "fig3_estimates.png", "report.html"):
        assert (runs[1] / f).stat().st_size > 0
