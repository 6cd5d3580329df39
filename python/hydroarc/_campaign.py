"""Campaigns from Python: ``hydroarc.campaign`` and ``hydroarc.read_campaign``.

Both return the runs table as a pandas DataFrame with runs.csv's columns, in
its order: ``sample`` int64; ``scenario``, ``controller``, ``status`` and
``message`` str; each drawn column float64 (a choice among strings or booleans:
str); every metric float64, NaN in a failed row. pandas is imported only here,
when one of them is called (Debian's python3-pandas).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from hydroarc import rundir


def _frame(runs: rundir.CampaignRuns):
    import pandas as pd  # noqa: PLC0415  (only the DataFrame functions need it)

    return pd.DataFrame({c: runs.data[c] for c in runs.columns}, columns=runs.columns)


def read_campaign(directory):
    """The runs table of a campaign directory (DIR/runs.csv, else DIR/runs.h5)
    as a DataFrame. Pure Python: works without the compiled core (h5py only
    for runs.h5). Raises FileNotFoundError when DIR holds neither."""
    return _frame(rundir.read_runs(Path(directory)))


def campaign(spec, out=None, *, threads: int = 0, set: Iterable[str] = (), resume: bool = False,
             quiet: bool = True):
    """Runs a campaign spec (docs/campaigns.md) and returns its runs table.

    spec: the spec TOML's path, loaded and checked as by ``hydroarc campaign``;
    set: ``key=value`` overrides as its ``--set`` (a bad spec or override raises
    hydroarc.ConfigError naming the key, before anything runs).
    out: the campaign directory, written as the command line writes it (a
    journal beside it, one directory published at the end; ``resume=True``
    finishes a stopped campaign, or returns a published one as it is); the
    DataFrame is then read from DIR/runs.csv. Without out, the runs are made in
    memory and nothing is written. threads: 0 = all cores. quiet=False shows
    the progress on stderr and, with out, the command line's end-of-run lines
    (summary line and aggregate table) on sys.stdout; warnings and how to
    resume go to sys.stderr whatever quiet. The GIL is
    released while the runs go; Ctrl-C stops taking new runs (with out, the
    finished ones stay in the journal for resume=True) and raises
    KeyboardInterrupt.
    """
    try:
        from hydroarc import _core  # noqa: PLC0415
    except ImportError as e:
        raise ImportError(f"hydroarc.campaign needs the compiled core (build/python on "
                          f"PYTHONPATH after `make`): {e}") from e
    if isinstance(set, (str, bytes)):
        raise TypeError("set: a list of 'key=value' strings, not one string")
    sets = []
    for s in set:
        if not isinstance(s, str):
            raise TypeError(f"set: expected 'key=value' strings, got {type(s).__name__}")
        sets.append(s)
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise ValueError(f"threads: an integer >= 0 (0 = all cores), got {threads!r}")
    if resume and out is None:
        raise ValueError("resume=True needs out=DIR (the directory of the stopped campaign)")
    r = _core._campaign(os.fspath(spec), None if out is None else os.fspath(out), threads, sets,
                        bool(resume), bool(quiet))
    if r["rows"] is None:
        return read_campaign(out)
    return _frame(rundir.parse_runs(r["header"], r["rows"], r["spec_toml"], "campaign"))
