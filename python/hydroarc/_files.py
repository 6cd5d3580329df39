"""The files of hydroarc's result directories: their names, which kind a
directory is, the small files (summary.json, config.toml), and writing atomically.

Part of hydroarc.rundir (which re-exports every name here). Everything written
here goes to a temporary name in the destination folder first and is renamed into
place only when complete, so a reader never sees a half-written file.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any, BinaryIO

TIMESERIES = "timeseries.csv"
TIMESERIES_H5 = "timeseries.h5"
SUMMARY = "summary.json"
CONFIG = "config.toml"
COMPARISON = "comparison.csv"
RUNS = "runs.csv"
RUNS_H5 = "runs.h5"
AGGREGATE = "aggregate.csv"
SPEC = "spec.toml"

#: Columns of timeseries.csv (kColumnNames in src/sim/include/hydroarc/sim/closed_loop.hpp).
TIMESERIES_COLUMNS = (
    "t", "theta_ref", "theta", "omega", "omega_hat", "p_load", "u", "u_unsat",
    "f2", "d2", "f2_hat", "b2", "b2_hat", "f3", "f3_hat", "b3", "b3_hat", "status",
)

#: Bit of the status column: the command was clipped at +-u_max.
STATUS_SATURATED = 1

#: Metric columns of comparison.csv that are plotted, in display order: a choice of
#: figures among the schema's comparison fields (tests/python/test_schema.py checks that
#: each is one).
COMPARISON_METRICS = (
    "rms_error_rad", "max_error_rad", "max_abs_u_V", "u_total_variation_V_per_s",
    "saturated_fraction",
)


def timeseries_path(d: Path) -> Path | None:
    """The time series of a run directory: timeseries.csv, else timeseries.h5, else None."""
    for name in (TIMESERIES, TIMESERIES_H5):
        if (Path(d) / name).is_file():
            return Path(d) / name
    return None


def is_run_dir(d: Path) -> bool:
    return timeseries_path(d) is not None


def _h5_column_names(f) -> list[str]:
    """Column order of a timeseries.h5: its "columns" attribute (the CSV header)."""
    cols = f.attrs.get("columns")
    if isinstance(cols, bytes):
        cols = cols.decode("utf-8")
    return str(cols).split(",") if cols else sorted(f.keys())


def is_comparison_dir(d: Path) -> bool:
    return (Path(d) / COMPARISON).is_file()


def read_summary(path: Path) -> dict[str, Any]:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_config(path: Path) -> dict[str, Any]:
    with open(path, "rb") as f:
        return tomllib.load(f)


def runs_path(d: Path) -> Path | None:
    """The runs table of a campaign directory: runs.csv, else runs.h5, else None."""
    for name in (RUNS, RUNS_H5):
        if (Path(d) / name).is_file():
            return Path(d) / name
    return None


def is_campaign_dir(d: Path) -> bool:
    """A summary.json with a "campaign" key, and runs.csv or runs.h5."""
    d = Path(d)
    if runs_path(d) is None or not (d / SUMMARY).is_file():
        return False
    try:
        summary = read_summary(d / SUMMARY)
    except (OSError, ValueError):
        return False
    return isinstance(summary, dict) and "campaign" in summary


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
