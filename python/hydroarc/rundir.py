"""Reading hydroarc result directories, and writing files atomically.

A run directory (``hydroarc run --out DIR``) holds ``timeseries.csv`` (or,
with ``output.format = "hdf5"``, ``timeseries.h5``), ``summary.json`` and
``config.toml``; ``read_columns`` and ``load_traces`` read either format; a comparison directory holds
``comparison.csv``; a campaign directory (``hydroarc campaign --out DIR``) holds
``runs.csv`` (or ``runs.h5``), ``aggregate.csv``, ``spec.toml`` and a
``summary.json`` with a ``campaign`` key (``read_runs``). Everything written here goes to a temporary name in the
destination folder first and is renamed into place only when complete, so a
reader never sees a half-written file.
"""

from __future__ import annotations

import contextlib
import csv
import itertools
import json
import math
import os
import secrets
import tomllib
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from hydroarc._schema import RUN_STATUSES, SUMMARY_FIELDS  # noqa: F401 (re-exported)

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


# --------------------------------------------------------------------------- decimated traces

#: Derived traces: tracking error, and the lumped f2 + d2 that the f2 network estimates.
DERIVED = {"e": ("theta", "theta_ref", -1.0), "f2_plus_d2": ("f2", "d2", 1.0)}
#: Columns whose non-finite values mark a diverged run (plant state and command).
STATE_COLUMNS = ("theta", "omega", "p_load", "u")


def minmax_indices(y: np.ndarray, k: int) -> np.ndarray:
    """Indices of the min and the max of each bucket of k samples (last bucket may be
    short), sorted and unique. A bucket holding a NaN yields the NaN's index."""
    n = len(y)
    if k <= 1 or n <= 2:
        return np.arange(n)
    m = (n // k) * k
    parts = []
    if m:
        yb = y[:m].reshape(-1, k)
        base = np.arange(0, m, k)
        parts += [base + yb.argmin(axis=1), base + yb.argmax(axis=1)]
    if m < n:
        tail = y[m:]
        parts.append(np.array([m + int(tail.argmin()), m + int(tail.argmax())]))
    return np.unique(np.concatenate(parts))


@dataclass
class Traces:
    """A time series reduced for plotting: each trace keeps the min and the max of
    every bucket of samples (real samples at their own times), plus the first and
    last samples, so extrema and spikes survive. Counts are over all rows."""

    series: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    rows: int = 0
    bucket: int = 1
    t_first: float = math.nan
    t_last: float = math.nan
    non_finite_rows: int = 0
    first_non_finite_t: float | None = None
    saturated_rows: int = 0

    def __getitem__(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        return self.series[name]

    @property
    def saturated_fraction(self) -> float:
        return self.saturated_rows / self.rows if self.rows else 0.0

    @classmethod
    def from_columns(cls, cols: Mapping[str, np.ndarray], max_points: int) -> "Traces":
        b = _TraceBuilder(list(cols), _bucket_size(len(cols["t"]), max_points))
        b.add({k: np.asarray(v, dtype=np.float64) for k, v in cols.items()})
        return b.finish()


def _bucket_size(rows: int, max_points: int) -> int:
    return max(1, math.ceil(rows / max(1, max_points // 2)))


class _TraceBuilder:
    def __init__(self, header: list[str], k: int) -> None:
        self.k = k
        self.names = [c for c in header if c != "status"] + list(DERIVED)
        self.parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {n: [] for n in self.names}
        self.tr = Traces(bucket=k)

    @np.errstate(invalid="ignore", over="ignore")  # inf - inf in a diverged run: a gap
    def add(self, cols: dict[str, np.ndarray]) -> None:
        t = cols["t"]
        if len(t) == 0:
            return
        for name, (a, b, sign) in DERIVED.items():
            cols[name] = cols[a] + sign * cols[b]
        tr = self.tr
        if tr.rows == 0:
            tr.t_first = float(t[0])
        tr.t_last = float(t[-1])
        bad = ~np.isfinite(np.column_stack([cols[c] for c in STATE_COLUMNS])).all(axis=1)
        if bad.any() and tr.first_non_finite_t is None:
            tr.first_non_finite_t = float(t[np.argmax(bad)])
        tr.non_finite_rows += int(bad.sum())
        status = np.nan_to_num(cols["status"], nan=0.0, posinf=0.0, neginf=0.0).astype(np.int64)
        tr.saturated_rows += int(((status & STATUS_SATURATED) != 0).sum())
        tr.rows += len(t)
        ends = np.array([0, len(t) - 1])
        for name in self.names:
            y = cols[name]
            idx = np.union1d(minmax_indices(y, self.k), ends)
            self.parts[name].append((t[idx], y[idx]))

    def finish(self) -> Traces:
        for name, parts in self.parts.items():
            if parts:
                self.tr.series[name] = (np.concatenate([p[0] for p in parts]),
                                        np.concatenate([p[1] for p in parts]))
        return self.tr


def _count_lines(path: Path) -> int:
    with open(path, "rb") as f:
        return sum(block.count(b"\n") for block in iter(lambda: f.read(1 << 20), b""))


def load_traces(path: Path, max_points: int = 5000, chunk_rows: int = 200_000) -> Traces:
    """Reads timeseries.csv in chunks (bounded memory for runs of any length) and
    reduces every column, and the derived e and f2_plus_d2, to about max_points
    samples each (see Traces).

    Raises ValueError if the header lacks a known column or there are no rows.
    """
    path = Path(path)
    if path.suffix == ".h5":
        return _load_traces_h5(path, max_points, chunk_rows)
    k = _bucket_size(max(_count_lines(path) - 1, 1), max_points)
    chunk_rows = max(k, chunk_rows // k * k)  # whole buckets per chunk
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        missing = [c for c in TIMESERIES_COLUMNS if c not in header]
        if missing:
            raise ValueError(f"{path}: header lacks column(s) {', '.join(missing)}")
        b = _TraceBuilder(header, k)
        while True:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the empty read at the end
                data = np.loadtxt(itertools.islice(f, chunk_rows), delimiter=",", ndmin=2,
                                  dtype=np.float64)
            if data.shape[0] == 0:
                break
            if data.shape[1] != len(header):
                raise ValueError(f"{path}: {data.shape[1]} fields per row, header has {len(header)}")
            b.add({name: data[:, i] for i, name in enumerate(header)})
    tr = b.finish()
    if tr.rows == 0:
        raise ValueError(f"{path}: no data rows")
    return tr


def _load_traces_h5(path: Path, max_points: int, chunk_rows: int) -> Traces:
    """load_traces for a timeseries.h5: the datasets read a chunk of rows at a time."""
    import h5py  # noqa: PLC0415
    with h5py.File(path, "r") as f:
        header = _h5_column_names(f)
        missing = [c for c in TIMESERIES_COLUMNS if c not in header]
        if missing:
            raise ValueError(f"{path}: lacks column(s) {', '.join(missing)}")
        rows = len(f["t"])
        if rows == 0:
            raise ValueError(f"{path}: no data rows")
        k = _bucket_size(rows, max_points)
        chunk_rows = max(k, chunk_rows // k * k)
        b = _TraceBuilder(header, k)
        for start in range(0, rows, chunk_rows):
            b.add({name: np.asarray(f[name][start:start + chunk_rows], dtype=np.float64)
                   for name in header})
    return b.finish()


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


# --------------------------------------------------------------------------- campaigns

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
