"""A run's time series reduced for plotting (hydroarc.rundir re-exports every
name here): min-max decimation that keeps extrema and spikes, read from
timeseries.csv or timeseries.h5 in bounded memory.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hydroarc._files import STATUS_SATURATED, TIMESERIES_COLUMNS, _h5_column_names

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
    def __init__(self, header: list[str], k: int, names: Collection[str] | None = None) -> None:
        self.k = k
        every = [c for c in header if c != "status"] + list(DERIVED)
        self.names = every if names is None else [c for c in every if c in frozenset(names)]
        self.parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {n: [] for n in self.names}
        self.tr = Traces(bucket=k)

    @np.errstate(invalid="ignore", over="ignore")  # inf - inf in a diverged run: a gap
    def add(self, cols: dict[str, np.ndarray]) -> None:
        t = cols["t"]
        if len(t) == 0:
            return
        for name, (a, b, sign) in DERIVED.items():
            if name in self.parts:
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


def _needed_columns(header: list[str], names: Collection[str] | None) -> list[str]:
    """The columns load_traces reads for the traces ``names`` (None: every column):
    those, the inputs of the derived ones, t, status and the state columns."""
    if names is None:
        return header
    want = {"t", "status", *STATE_COLUMNS, *names}
    for name, (a, b, _) in DERIVED.items():
        if name in want:
            want |= {a, b}
    return [c for c in header if c in want]


def _check_header(path: Path, header: list[str]) -> None:
    missing = [c for c in TIMESERIES_COLUMNS if c not in header]
    if missing:
        raise ValueError(f"{path}: header lacks column(s) {', '.join(missing)}")


def load_traces(path: Path, max_points: int = 5000, chunk_rows: int = 200_000,
                columns: Collection[str] | None = None) -> Traces:
    """Reads timeseries.csv (in one go up to chunk_rows rows, else in chunks of that
    many: bounded memory for runs of any length) and reduces every column, and the
    derived e and f2_plus_d2, to about max_points samples each (see Traces).

    columns: the traces wanted (names of columns or derived traces); None, every
    one. Only the columns those need are parsed (with t, status and the state
    columns, for the counts): parsing is most of the reading time.

    Raises ValueError if the header lacks a known column or there are no rows.
    """
    path = Path(path)
    if path.suffix == ".h5":
        return _load_traces_h5(path, max_points, chunk_rows, columns)
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        _check_header(path, header)
        first = f.readline()
    if first.strip() and len(first.split(",")) != len(header):
        raise ValueError(f"{path}: {len(first.split(','))} fields per row, header has {len(header)}")
    read = _needed_columns(header, columns)
    usecols = [header.index(c) for c in read]

    def parse(lines, max_rows=None) -> np.ndarray:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # an empty read
            return np.loadtxt(lines, delimiter=",", skiprows=0 if max_rows is None else 1,
                              usecols=usecols, ndmin=2, dtype=np.float64, max_rows=max_rows,
                              encoding="utf-8")

    # At most chunk_rows rows: one read of the whole file (the fast path; the row
    # count, hence the bucket size, from the data). Longer: counted, then read in
    # chunks of whole buckets, the rows read so far used for as many as they hold.
    data = parse(path, max_rows=chunk_rows + 1)
    if data.shape[0] <= chunk_rows:
        b = _TraceBuilder(header, _bucket_size(max(data.shape[0], 1), max_points), columns)
        b.add({name: data[:, i] for i, name in enumerate(read)})
    else:
        k = _bucket_size(max(_count_lines(path) - 1, 1), max_points)
        chunk_rows = max(k, chunk_rows // k * k)
        b = _TraceBuilder(header, k, columns)
        used = data.shape[0] // chunk_rows * chunk_rows
        b.add({name: data[:used, i] for i, name in enumerate(read)})
        del data
        with open(path, encoding="utf-8") as f:
            lines = itertools.islice(f, 1 + used, None)  # after the header and those rows
            while (data := parse(itertools.islice(lines, chunk_rows))).shape[0]:
                b.add({name: data[:, i] for i, name in enumerate(read)})
    tr = b.finish()
    if tr.rows == 0:
        raise ValueError(f"{path}: no data rows")
    return tr


def _load_traces_h5(path: Path, max_points: int, chunk_rows: int,
                    columns: Collection[str] | None = None) -> Traces:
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
        b = _TraceBuilder(header, k, columns)
        read = _needed_columns(header, columns)
        for start in range(0, rows, chunk_rows):
            b.add({name: np.asarray(f[name][start:start + chunk_rows], dtype=np.float64)
                   for name in read})
    return b.finish()
