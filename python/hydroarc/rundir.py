"""Reading hydroarc result directories, and writing files atomically.

A run directory (``hydroarc run --out DIR``) holds ``timeseries.csv``,
``summary.json`` and ``config.toml``; a comparison directory holds
``comparison.csv``. Everything written here goes to a temporary name in the
destination folder first and is renamed into place only when complete, so a
reader never sees a half-written file.
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import secrets
import tomllib
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

TIMESERIES = "timeseries.csv"
SUMMARY = "summary.json"
CONFIG = "config.toml"
COMPARISON = "comparison.csv"

#: Columns of timeseries.csv (kColumnNames in include/hydroarc/sim/closed_loop.hpp).
TIMESERIES_COLUMNS = (
    "t", "theta_ref", "theta", "omega", "omega_hat", "p_load", "u", "u_unsat",
    "f2", "d2", "f2_hat", "b2", "b2_hat", "f3", "f3_hat", "b3", "b3_hat", "status",
)

#: Bit of the status column: the command was clipped at +-u_max.
STATUS_SATURATED = 1

#: Metric columns of comparison.csv, in display order.
COMPARISON_METRICS = (
    "rms_error_rad", "max_error_rad", "max_abs_u_V", "u_total_variation_V_per_s",
    "saturated_fraction",
)


def is_run_dir(d: Path) -> bool:
    return (Path(d) / TIMESERIES).is_file()


def is_comparison_dir(d: Path) -> bool:
    return (Path(d) / COMPARISON).is_file()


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


def read_summary(path: Path) -> dict[str, Any]:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_config(path: Path) -> dict[str, Any]:
    with open(path, "rb") as f:
        return tomllib.load(f)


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


@contextlib.contextmanager
def atomic_output(path: Path) -> Iterator[BinaryIO]:
    """Open ``path`` for binary writing, atomically.

    Writes to a hidden temporary file in the same folder, and renames it onto
    ``path`` (os.replace) only if the block finishes without an exception;
    otherwise the temporary is removed and ``path`` is left as it was.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    f = open(tmp, "xb")  # permissions from the umask, like any other output file
    try:
        with f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text_atomic(path: Path, text: str) -> Path:
    with atomic_output(path) as f:
        f.write(text.encode("utf-8"))
    return Path(path)
