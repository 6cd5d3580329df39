"""Two run or comparison directories side by side (``hydroarc diff A B``).

Command line (PYTHONPATH=python, Debian's /usr/bin/python3)::

    python3 -m hydroarc.diff A B

- Two run directories (``hydroarc run --out``): every field of summary.json side
  by side with the ratio B / A, the keys of config.toml that differ, and the
  first sample where the time series differ (row, time, column, both values).
- Two comparison directories (``hydroarc compare --out``): every (scenario,
  controller) pair's metrics side by side, and the pairs only one of them has.

Values are compared bit for bit (NaN equals NaN); wall_time_s, which no two runs
share, and the version and commit of the build are shown but never count as a
difference. Exit code as diff(1): 0 when
the two agree, 1 when they differ, 2 for bad input (not two directories of one
kind).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from hydroarc import rundir

#: Fields that differ between any two runs, or two builds, and never count as a difference.
UNCOMPARED = ("wall_time_s", "version", "commit")


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _text(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return "-" if v is None else str(v)


def _ratio(a, b) -> str:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if a != 0 and math.isfinite(a) and math.isfinite(b):
            return f"{b / a:.4g}"
    return ""


def _flat(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _table(rows: list[tuple[str, object, object]], out) -> int:
    """Prints field, A, B, B/A and a mark for each difference; returns their count."""
    differ = 0
    print(f"  {'field':<28} {'A':>14} {'B':>14} {'B/A':>9}", file=out)
    for name, a, b in rows:
        mark = ""
        if name not in UNCOMPARED and not _same(a, b):
            differ += 1
            mark = "  *"
        print(f"  {name:<28} {_text(a):>14} {_text(b):>14} {_ratio(a, b):>9}{mark}", file=out)
    return differ


def first_difference(a: dict[str, np.ndarray], b: dict[str, np.ndarray]):
    """(row, column) of the first sample at which two time series differ (NaN
    equals NaN), the first column in A's order; None when they agree. Columns
    only one has, or a different row count, count as a difference at the first
    row past the common part."""
    common = [c for c in a if c in b]
    rows = min(min((len(a[c]) for c in common), default=0), min((len(b[c]) for c in common), default=0))
    best = None
    for c in common:
        x, y = a[c][:rows], b[c][:rows]
        bad = ~((x == y) | (np.isnan(x) & np.isnan(y)))
        if bad.any():
            i = int(np.argmax(bad))
            if best is None or i < best[0]:
                best = (i, c)
    if best is not None:
        return best
    lengths = {len(v) for v in a.values()} | {len(v) for v in b.values()}
    if set(a) != set(b) or len(lengths) > 1:
        return (rows, None)
    return None


def diff_runs(a: Path, b: Path, out) -> int:
    sa, sb = rundir.read_summary(a / rundir.SUMMARY), rundir.read_summary(b / rundir.SUMMARY)
    ca = _flat(rundir.read_config(a / rundir.CONFIG)) if (a / rundir.CONFIG).is_file() else {}
    cb = _flat(rundir.read_config(b / rundir.CONFIG)) if (b / rundir.CONFIG).is_file() else {}
    for name, d, s, c in (("A", a, sa, ca), ("B", b, sb, cb)):
        print(f"{name}: {d} (scenario '{s.get('scenario')}', controller "
              f"'{c.get('controller.type', '?')}')", file=out)
    fa, fb = _flat(sa), _flat(sb)
    names = list(fa) + [k for k in fb if k not in fa]
    differ = _table([(k, fa.get(k), fb.get(k)) for k in names], out)
    keys = [k for k in list(ca) + [k for k in cb if k not in ca] if not _same(ca.get(k), cb.get(k))]
    print(f"config.toml: {len(keys)} key(s) differ", file=out)
    for k in keys:
        print(f"  {k}: {_text(ca.get(k))} -> {_text(cb.get(k))}", file=out)
    differ += len(keys)
    ta, tb = rundir.read_columns(a), rundir.read_columns(b)
    first = first_difference(ta, tb)
    if first is None:
        print("time series: identical", file=out)
    else:
        row, col = first
        t = ta.get("t")
        when = f", t = {t[row]:.9g} s" if t is not None and row < len(t) else ""
        if col is None:
            print(f"time series: equal for {row} rows, then their rows or columns differ "
                  f"(A: {len(next(iter(ta.values()), []))} rows, {len(ta)} columns; "
                  f"B: {len(next(iter(tb.values()), []))} rows, {len(tb)} columns)", file=out)
        else:
            print(f"time series: first difference at row {row}{when}, column {col}: "
                  f"A {ta[col][row]!r}, B {tb[col][row]!r}", file=out)
        differ += 1
    return differ


def diff_comparisons(a: Path, b: Path, out) -> int:
    ha, ra = rundir.read_comparison(a / rundir.COMPARISON)
    hb, rb = rundir.read_comparison(b / rundir.COMPARISON)
    key = lambda r: (r["scenario"], r["controller"])  # noqa: E731
    ia, ib = {key(r): r for r in ra}, {key(r): r for r in rb}
    fields = [c for c in ha if c not in ("scenario", "controller")]
    fields += [c for c in hb if c not in fields and c not in ("scenario", "controller")]
    print(f"A: {a} ({len(ra)} runs)\nB: {b} ({len(rb)} runs)", file=out)
    differ = 0
    for k in list(ia) + [k for k in ib if k not in ia]:
        if k not in ia or k not in ib:
            print(f"{k[0]} / {k[1]}: only in {'B' if k not in ia else 'A'}", file=out)
            differ += 1
            continue
        rows = [(f, _value(ia[k].get(f)), _value(ib[k].get(f))) for f in fields]
        if all(f in UNCOMPARED or _same(x, y) for f, x, y in rows):
            continue
        print(f"{k[0]} / {k[1]}:", file=out)
        differ += _table(rows, out)
    if differ == 0:
        print(f"every one of the {len(ra)} runs agrees", file=out)
    return differ


def _value(s: str | None):
    if s is None:
        return None
    try:
        return float(s)
    except ValueError:
        return s


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="hydroarc diff", description=__doc__.splitlines()[0])
    p.add_argument("a", type=Path)
    p.add_argument("b", type=Path)
    args = p.parse_args(argv)
    kinds = []
    for d in (args.a, args.b):
        if rundir.is_comparison_dir(d):
            kinds.append("comparison")
        elif (d / rundir.SUMMARY).is_file() and rundir.timeseries_path(d) is not None:
            kinds.append("run")
        else:
            print(f"hydroarc diff: error: {d}: not a run directory (summary.json and "
                  f"timeseries.csv or .h5) nor a comparison directory (comparison.csv)",
                  file=sys.stderr)
            return 2
    if kinds[0] != kinds[1]:
        print(f"hydroarc diff: error: {args.a} is a {kinds[0]} directory, {args.b} a "
              f"{kinds[1]} directory: give two of one kind", file=sys.stderr)
        return 2
    try:
        differ = (diff_runs if kinds[0] == "run" else diff_comparisons)(args.a, args.b, sys.stdout)
    except Exception as e:  # noqa: BLE001  (exit 1 means "different": any failure is 2)
        print(f"hydroarc diff: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 2
    print(f"{differ} difference(s)" if differ else "no difference", file=sys.stdout)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
