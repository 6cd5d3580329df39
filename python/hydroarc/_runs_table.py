"""A campaign's runs table (runs.csv or runs.h5) and its aggregate.csv, column by
column (hydroarc.rundir re-exports every name here); the file names of a
campaign's figures.
"""

from __future__ import annotations

import csv
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hydroarc._files import RUNS, RUNS_H5, SPEC, read_config, runs_path
from hydroarc._schema import SUMMARY_FIELDS

#: Columns of runs.csv before the drawn ones (runsCsvHeader, src/app/campaign/engine.cpp).
RUNS_LEADING = ("sample", "scenario", "controller")
#: Columns after the drawn ones: the status, every field of the results schema, the message.
RUNS_METRICS = tuple(f["name"] for f in SUMMARY_FIELDS)
RUNS_TRAILING = ("status",) + RUNS_METRICS + ("message",)
#: Statuses of a run (RunStatus, run_summary.hpp), best first: RUN_STATUSES of _schema.

#: Metrics drawn against each drawn parameter by hydroarc.campaign_plot.
CAMPAIGN_VS_DRAW_METRICS = ("rms_error_rad",)


def campaign_cdf_stem(scenario: str) -> str:
    """File stem of a campaign's RMS CDF figure for one scenario (.png and .svg)."""
    return f"campaign_cdf_{scenario}"


def campaign_vs_draw_stem(metric: str, draw: str) -> str:
    """File stem of a campaign's figure of a metric against a drawn parameter (.png)."""
    return f"campaign_{metric}_vs_{draw}"


@dataclass
class CampaignRuns:
    """The runs table of a campaign, column by column.

    ``data[name]``: ``sample`` int64; ``scenario``, ``controller``, ``status``,
    ``message`` and string-choice draws object arrays of str; numeric draws and
    every metric float64 (NaN in a failed row). ``columns`` is runs.csv's order,
    ``draws`` the drawn columns, ``spec`` the parsed spec.toml ({} without one)."""

    columns: list[str]
    data: dict[str, np.ndarray]
    draws: list[str]
    spec: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.data["sample"]) if "sample" in self.data else 0

    def names(self, column: str) -> list[str]:
        """The distinct values of a string column in order of first appearance."""
        return list(dict.fromkeys(self.data[column].tolist()))


def numeric_draws(spec: Mapping[str, Any]) -> dict[str, bool]:
    """Draw column -> whether its values are numbers: every distribution but a
    choice, and a choice among numbers only (booleans and strings: text)."""
    out: dict[str, bool] = {}
    for d in spec.get("draw", []) if isinstance(spec, Mapping) else []:
        if not isinstance(d, Mapping):
            continue
        name = d.get("name") or d.get("key")
        if not isinstance(name, str):
            continue
        if d.get("dist") == "choice":
            vals = d.get("values", [])
            out[name] = bool(vals) and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals)
        else:
            out[name] = True
    return out


def _split_header(columns: list[str], where: str) -> list[str]:
    """The drawn columns of a runs table. Its metric columns are the results schema's, or,
    in a table written before fields were added to it, a leading part of them
    (_missing_metrics tells which are absent)."""
    n0 = len(RUNS_LEADING)
    tail = _metric_tail(columns)
    if len(columns) < n0 + 2 or tuple(columns[:n0]) != RUNS_LEADING or tail is None:
        raise ValueError(f"{where}: not a campaign's runs table (columns "
                         f"{','.join(RUNS_LEADING)},<draws>,{','.join(RUNS_TRAILING)} expected)")
    return columns[n0:len(columns) - tail]


def _metric_tail(columns: list[str]) -> int | None:
    """How many trailing columns are status, metrics and message, or None."""
    for k in range(len(RUNS_METRICS), 0, -1):
        trailing = ("status",) + RUNS_METRICS[:k] + ("message",)
        if tuple(columns[-len(trailing):]) == trailing:
            return len(trailing)
    return None


def _missing_metrics(columns: list[str]) -> tuple[str, ...]:
    """The schema's fields an older runs table lacks (read as NaN)."""
    return tuple(m for m in RUNS_METRICS if m not in columns)


def _with_missing_metrics(columns: list[str], data: dict[str, np.ndarray]) -> list[str]:
    """Adds the fields an older table lacks as NaN columns, before message."""
    missing = _missing_metrics(columns)
    if not missing:
        return columns
    n = len(next(iter(data.values()))) if data else 0
    for m in missing:
        data[m] = np.full(n, math.nan)
    return columns[:-1] + list(missing) + columns[-1:]


def _floats(values: list[str], where: str, column: str) -> np.ndarray:
    """Fields as float64: "" (a failed row) is NaN; float() of the shortest
    round-trip text written by the engine gives back the same double."""
    try:
        return np.array([float(v) if v != "" else math.nan for v in values], dtype=np.float64)
    except ValueError as e:
        raise ValueError(f"{where}: column {column}: {e}") from None


def _is_number(v: str) -> bool:
    try:
        float(v)
    except ValueError:
        return False
    return True


def parse_runs(header: str, lines, spec: Mapping[str, Any] | str | None = None,
               where: str = RUNS) -> CampaignRuns:
    """A runs table from runs.csv's header line and row lines (the engine's text).

    spec: the campaign's spec (parsed spec.toml, or its text) telling which
    draws are numbers; without it, a drawn column is numeric when each of its
    fields is a number or empty."""
    if isinstance(spec, str):
        spec = tomllib.loads(spec)
    spec = dict(spec or {})
    columns = header.rstrip("\r\n").split(",")
    draws = _split_header(columns, where)
    fields: list[list[str]] = [[] for _ in columns]
    for i, row in enumerate(csv.reader(line.rstrip("\r\n") for line in lines)):
        if not row:
            continue
        if len(row) != len(columns):
            raise ValueError(f"{where}: row {i + 1} has {len(row)} fields, header {len(columns)}")
        for col, v in zip(fields, row):
            col.append(v)
    numeric = numeric_draws(spec)
    data: dict[str, np.ndarray] = {}
    for name, vals in zip(columns, fields):
        if name == "sample":
            try:
                data[name] = np.array([int(v) for v in vals], dtype=np.int64)
            except ValueError as e:
                raise ValueError(f"{where}: column sample: {e}") from None
        elif name in RUNS_METRICS or (name in draws and numeric.get(
                name, all(v == "" or _is_number(v) for v in vals))):
            data[name] = _floats(vals, where, name)
        else:
            data[name] = np.array(vals, dtype=object)
    return CampaignRuns(_with_missing_metrics(columns, data), data, draws, spec)


def _h5_strings(ds) -> np.ndarray:
    import h5py  # noqa: PLC0415
    if h5py.check_string_dtype(ds.dtype) is not None:
        return np.array(ds.asstr()[...].tolist(), dtype=object)
    raw = ds[...]
    return np.array([v.decode("utf-8") if isinstance(v, bytes) else str(v) for v in raw.tolist()],
                    dtype=object)


def _h5_attr_text(f, name: str) -> str | None:
    v = f.attrs.get(name)
    if isinstance(v, bytes):
        v = v.decode("utf-8")
    return None if v is None else str(v)


def read_runs_h5(path: Path) -> CampaignRuns:
    """runs.h5: attributes ``columns`` (runs.csv's header), ``spec_toml``,
    ``summary_json``; one 1-D dataset per column (sample int64; strings
    variable-length UTF-8; numeric draws and metrics float64)."""
    import h5py  # noqa: PLC0415  (only needed for HDF5 campaigns)
    path = Path(path)
    with h5py.File(path, "r") as f:
        header = _h5_attr_text(f, "columns")
        if not header:
            raise ValueError(f"{path}: no 'columns' attribute")
        columns = header.split(",")
        draws = _split_header(columns, str(path))
        spec_text = _h5_attr_text(f, "spec_toml")
        spec = tomllib.loads(spec_text) if spec_text else {}
        missing = [c for c in columns if c not in f]
        if missing:
            raise ValueError(f"{path}: no dataset for column(s) {', '.join(missing)}")
        data: dict[str, np.ndarray] = {}
        for name in columns:
            ds = f[name]
            if ds.ndim != 1:
                raise ValueError(f"{path}: dataset {name} is not 1-D")
            if name == "sample":
                data[name] = np.asarray(ds[...], dtype=np.int64)
            elif ds.dtype.kind in "fiu":
                data[name] = np.asarray(ds[...], dtype=np.float64)
            else:
                data[name] = _h5_strings(ds)
        lengths = {len(v) for v in data.values()}
        if len(lengths) > 1:
            raise ValueError(f"{path}: datasets of different lengths {sorted(lengths)}")
    return CampaignRuns(_with_missing_metrics(columns, data), data, draws, spec)


def read_runs(d: Path) -> CampaignRuns:
    """The runs table of a campaign directory (runs.csv, else runs.h5), or of
    such a file. Raises FileNotFoundError when there is neither."""
    d = Path(d)
    path = runs_path(d) if d.is_dir() else d
    if path is None or not path.is_file():
        raise FileNotFoundError(f"{d}: neither {RUNS} nor {RUNS_H5}")
    if path.suffix == ".h5":
        return read_runs_h5(path)
    spec_path = path.parent / SPEC
    spec = read_config(spec_path) if spec_path.is_file() else None
    with open(path, encoding="utf-8", newline="") as f:
        header = f.readline()
        return parse_runs(header, f, spec, str(path))


def read_aggregate(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    """Header and rows (dicts of strings) of a campaign's aggregate.csv."""
    with open(path, encoding="utf-8", newline="") as f:
        reader = csv.DictReader(f)
        return list(reader.fieldnames or []), [dict(r) for r in reader]
