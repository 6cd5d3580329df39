"""Reading a run's time series for its figures (hydroarc.rundir.load_traces: the
columns the figures need, min-max decimation, u_max): on a synthetic
timeseries.csv, no binary. The traces of a real run: test_plot.py.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from support import REPO  # noqa: E402  (tests/python on sys.path)
sys.path.insert(0, str(REPO / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import plot, rundir  # noqa: E402

#: Columns the engine writes after the known ones (output.columns may add them).
EXTRA = ("theta_meas", "p_load_meas", "u_applied", "tau_d")


def synthetic_run(d: Path, rows: int = 30_000) -> Path:
    """A run directory with a timeseries.csv of every known column plus EXTRA: smooth
    signals, one spike per column at its own row, saturation on a stretch."""
    d.mkdir(parents=True, exist_ok=True)
    names = rundir.TIMESERIES_COLUMNS + EXTRA
    t = np.arange(rows) * 1e-4
    rng = np.random.default_rng(7)
    cols = {}
    for i, name in enumerate(names):
        y = np.sin(t * (i + 1)) + 0.01 * rng.standard_normal(rows)
        y[(97 * i + 13) % rows] += 50.0 * (1 if i % 2 else -1)  # a spike: must survive
        cols[name] = y
    cols["t"] = t
    cols["status"] = np.where((t > 1.0) & (t < 1.2), 1.0, 0.0)
    data = np.column_stack([cols[n] for n in names])
    with open(d / rundir.TIMESERIES, "w", encoding="utf-8") as f:
        f.write(",".join(names) + "\n")
        np.savetxt(f, data, delimiter=",", fmt="%.17g")
    (d / rundir.SUMMARY).write_text('{"scenario": "synthetic", "window_s": [1.5, 3.0]}')
    return d


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    return synthetic_run(tmp_path_factory.mktemp("traces") / "run")


@pytest.mark.parametrize("chunk_rows", [200_000, 4_001])
def test_the_figures_columns_only_same_traces(run, chunk_rows):
    """columns=: only those traces, each equal to the one read from every column;
    the counts are over every row either way."""
    path = run / rundir.TIMESERIES
    every = rundir.load_traces(path, plot.MAX_POINTS, chunk_rows=chunk_rows)
    wanted = plot.FIG2_TRACES + plot.FIG3_TRACES
    some = rundir.load_traces(path, plot.MAX_POINTS, chunk_rows=chunk_rows, columns=wanted)
    assert set(some.series) == set(wanted)
    assert set(every.series) >= set(wanted) | set(EXTRA)
    for name in wanted:
        assert np.array_equal(some[name][0], every[name][0]), name
        assert np.array_equal(some[name][1], every[name][1]), name
    for attr in ("rows", "bucket", "t_first", "t_last", "non_finite_rows", "saturated_rows"):
        assert getattr(some, attr) == getattr(every, attr), attr
    assert some.rows == 30_000 and some.saturated_rows == 2_000 - 1


def test_fast_path_and_chunks_keep_every_extremum(run):
    full = rundir.read_columns(run)
    one = rundir.load_traces(run / rundir.TIMESERIES, plot.MAX_POINTS)  # a single read
    chunked = rundir.load_traces(run / rundir.TIMESERIES, plot.MAX_POINTS, chunk_rows=3_000)
    assert one.bucket == chunked.bucket == 12
    for tr in (one, chunked):
        for name in rundir.TIMESERIES_COLUMNS[1:-1] + EXTRA:
            t, y = tr[name]
            assert y.min() == full[name].min() and y.max() == full[name].max(), name
            assert t[0] == full["t"][0] and t[-1] == full["t"][-1], name
            assert np.all(np.diff(t) > 0), name
    assert np.array_equal(one["theta"][1][:100], chunked["theta"][1][:100])


def test_a_row_of_another_width_is_refused(tmp_path):
    names = ",".join(rundir.TIMESERIES_COLUMNS)
    row = ",".join("0" for _ in rundir.TIMESERIES_COLUMNS)
    (tmp_path / rundir.TIMESERIES).write_text(f"{names}\n{row},0\n")
    with pytest.raises(ValueError, match="fields per row"):
        rundir.load_traces(tmp_path / rundir.TIMESERIES)
    (tmp_path / rundir.TIMESERIES).write_text(f"{names}\n")
    with pytest.raises(ValueError, match="no data rows"):
        rundir.load_traces(tmp_path / rundir.TIMESERIES)


def test_minmax_decimation_keeps_extrema():
    rng = np.random.default_rng(1)
    n = 100_000
    t = np.arange(n) * 1e-4
    y = rng.normal(0.0, 1e-5, n)
    y[12_345], y[67_891] = 5e-3, -7e-3
    td, yd = plot.minmax_decimate(t, y)
    assert len(yd) <= plot.MAX_POINTS + 100
    assert yd.max() == y.max() and yd.min() == y.min()
    assert np.all(np.diff(td) > 0)
    assert td[0] == t[0] and td[-1] == t[-1]
    assert np.isin(td, t).all()
    short_t, short_y = plot.minmax_decimate(t[:100], y[:100])
    assert len(short_y) == 100


def test_u_max_from_config():
    assert rundir.u_max_from_config({"controller": {"u_max_V": 1.5}, "plant": {"u_max_V": 2}}) == 1.5
    assert rundir.u_max_from_config({"plant": {"u_max_V": 2}}) == 2.0
    assert rundir.u_max_from_config({}) is None
