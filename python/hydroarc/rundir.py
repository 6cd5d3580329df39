"""Reading hydroarc result directories, and writing files atomically.

A run directory (``hydroarc run --out DIR``) holds ``timeseries.csv`` (or,
with ``output.format = "hdf5"``, ``timeseries.h5``), ``summary.json`` and
``config.toml``; ``read_columns`` and ``load_traces`` read either format; a comparison directory holds
``comparison.csv``; a campaign directory (``hydroarc campaign --out DIR``) holds
``runs.csv`` (or ``runs.h5``), ``aggregate.csv``, ``spec.toml`` and a
``summary.json`` with a ``campaign`` key (``read_runs``). Everything written here goes to a temporary name in the
destination folder first and is renamed into place only when complete, so a
reader never sees a half-written file.

This module reads time series and comparisons itself and re-exports the names of
its parts: hydroarc._files (file names, kinds of directory, summary.json and
config.toml, atomic writes), hydroarc._traces (decimated traces for plotting) and
hydroarc._runs_table (a campaign's runs table). Import them from here.
"""

from __future__ import annotations

import csv
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from hydroarc._files import (  # noqa: F401
    AGGREGATE, COMPARISON, COMPARISON_METRICS, CONFIG, RUNS, RUNS_H5, SPEC, STATUS_SATURATED,
    SUMMARY, TIMESERIES, TIMESERIES_COLUMNS, TIMESERIES_H5, _h5_column_names, atomic_output,
    is_campaign_dir, is_comparison_dir, is_run_dir, read_config, read_summary, runs_path,
    timeseries_path, write_text_atomic,
)
from hydroarc._runs_table import (  # noqa: F401
    CAMPAIGN_VS_DRAW_METRICS, RUNS_LEADING, RUNS_METRICS, RUNS_TRAILING, CampaignRuns,
    campaign_cdf_stem, campaign_vs_draw_stem, numeric_draws, parse_runs, read_aggregate,
    read_runs, read_runs_h5,
)
from hydroarc._schema import RUN_STATUSES, SUMMARY_FIELDS  # noqa: F401 (re-exported)
from hydroarc._traces import (  # noqa: F401
    DERIVED, STATE_COLUMNS, Traces, load_traces, minmax_indices,
)


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """Every column of a run's time series by name, as float64 arrays in file order.

    ``path`` is a run directory, a timeseries.csv or a timeseries.h5 (h5py needed
    for the latter). Any subset of columns (output.columns) is fine.
    """
    path = Path(path)
    if path.is_dir():
        found = timeseries_path(path)
        if found is None:
            raise FileNotFoundError(f"{path}: neither {TIMESERIES} nor {TIMESERIES_H5}")
        path = found
    if path.suffix == ".h5":
        import h5py  # noqa: PLC0415  (only needed for HDF5 runs)
        with h5py.File(path, "r") as f:
            return {name: np.asarray(f[name][...], dtype=np.float64) for name in _h5_column_names(f)}
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            data = np.loadtxt(f, delimiter=",", ndmin=2, dtype=np.float64)
    if data.shape[0] and data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} fields per row, header has {len(header)}")
    return {name: (data[:, i] if data.shape[0] else np.empty(0)) for i, name in enumerate(header)}


def read_timeseries(path: Path) -> dict[str, np.ndarray]:
    """Columns of a timeseries.csv by name (float64 arrays, one entry per row).

    Raises ValueError if the header lacks a known column or there are no rows.
    """
    path = Path(path)
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        missing = [c for c in TIMESERIES_COLUMNS if c not in header]
        if missing:
            raise ValueError(f"{path}: header lacks column(s) {', '.join(missing)}")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # empty input: reported below
            data = np.loadtxt(f, delimiter=",", ndmin=2, dtype=np.float64)
    if data.shape[0] == 0:
        raise ValueError(f"{path}: no data rows")
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} fields per row, header has {len(header)}")
    return {name: data[:, i] for i, name in enumerate(header)}


def u_max_from_config(config: dict[str, Any]) -> float | None:
    """The controller's saturation limit u_max [V] (the plant's as a fallback)."""
    for section in ("controller", "plant"):
        v = config.get(section, {}).get("u_max_V")
        if isinstance(v, (int, float)) and math.isfinite(v):
            return float(v)
    return None


def _to_float(s: str) -> float:
    s = s.strip()
    if s == "" or s.lower() in ("null", "none", "n/a", "na"):
        return math.nan
    return float(s)


def read_comparison(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    """Header and rows (dicts of strings) of a comparison.csv.

    Raises ValueError if the controller or scenario column is missing.
    """
    path = Path(path)
    with open(path, encoding="utf-8", newline="") as f:
        reader = csv.DictReader(f)
        header = list(reader.fieldnames or [])
        rows = [dict(r) for r in reader]
    for c in ("controller", "scenario"):
        if c not in header:
            raise ValueError(f"{path}: header lacks column '{c}'")
    return header, rows


def comparison_matrix(
    rows: list[dict[str, str]], metric: str
) -> tuple[list[str], list[str], np.ndarray]:
    """(scenarios, controllers, values[scenario, controller]) for one metric.

    Order is that of first appearance; a missing pair or an unparsable value is
    NaN. If a pair appears twice the last row wins (with a warning).
    """
    scenarios: list[str] = []
    controllers: list[str] = []
    for r in rows:
        if r["scenario"] not in scenarios:
            scenarios.append(r["scenario"])
        if r["controller"] not in controllers:
            controllers.append(r["controller"])
    values = np.full((len(scenarios), len(controllers)), np.nan)
    seen: set[tuple[str, str]] = set()
    for r in rows:
        key = (r["scenario"], r["controller"])
        if key in seen:
            warnings.warn(f"comparison.csv: repeated row for scenario {key[0]!r}, "
                          f"controller {key[1]!r}; the last one is used", stacklevel=2)
        seen.add(key)
        try:
            v = _to_float(r.get(metric) or "")
        except ValueError:
            v = math.nan
        values[scenarios.index(key[0]), controllers.index(key[1])] = v
    return scenarios, controllers, values
