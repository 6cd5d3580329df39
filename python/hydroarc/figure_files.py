"""The house style of hydroarc's figures, and saving them: atomically (a reader
never sees half a file), reproducibly (an SVG without a date, with fixed ids) and
fast (one constrained layout per figure for its PNG and SVG, figures drawn side by
side in forked processes; issue 17's plot time).
"""

from __future__ import annotations

import os
import pickle
import threading
from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hydroarc import rundir

DPI = 120

_STYLE = {
    "font.size": 9.5,
    "axes.titlesize": 10,
    "axes.titleweight": "bold",
    "axes.labelsize": 9.5,
    "legend.fontsize": 8.5,
    "legend.framealpha": 0.9,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.3,
    "axes.formatter.use_mathtext": False,  # mathtext tick labels cost ~2 s a run (issue 17)
}


def _new_figure(figsize) -> Figure:
    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)  # Agg, whatever backend pyplot may be using
    return fig


def save_figure(fig: Figure, path: Path) -> Path:
    """Saves fig to path (format from the suffix), atomically."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower()
    metadata = {"Date": None} if fmt == "svg" else None
    # reproducible SVG: no date, fixed salt for the element ids
    with rundir.atomic_output(path) as f, matplotlib.rc_context(
        {"svg.hashsalt": "hydroarc", "svg.fonttype": "none"}  # text as text: no glyph paths
    ):
        fig.savefig(f, format=fmt, dpi=DPI, metadata=metadata)
    return path


def _save_both(fig: Figure, directory: Path, stem: str) -> list[Path]:
    """PNG, then SVG with the PNG's layout: constrained layout runs once, not twice
    (it is most of a figure's time)."""
    png = save_figure(fig, directory / f"{stem}.png")
    fig.set_layout_engine("none")
    return [png, save_figure(fig, directory / f"{stem}.svg")]


#: 1: draw a run's figures one after the other in this process; 2: side by side
#: whenever it is safe; unset: side by side when a core is free (_can_fork).
JOBS_ENV = "HYDROARC_PLOT_JOBS"


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _can_fork() -> bool:
    """fork exists, this process has no other thread (forking one is unsafe) and
    HYDROARC_PLOT_JOBS is not 1; unless it is 2, also: this process may use two
    cores and one is free (the load average at most cores - 1: on a busy machine a
    second process only competes for the same core)."""
    jobs = os.environ.get(JOBS_ENV, "").strip()
    if not hasattr(os, "fork") or jobs == "1" or threading.active_count() > 1:
        return False
    if jobs == "2":
        return True
    cores = _cores()
    try:
        return cores > 1 and os.getloadavg()[0] <= cores - 1
    except OSError:
        return cores > 1


def run_side_by_side(tasks: Sequence[Callable[[], list[Path]]]) -> list[Path]:
    """The paths the tasks write, in task order; each task but the first runs in a
    forked child (matplotlib is single-threaded: one figure per core), the first
    here. A task's exception is raised here, after every child has ended (the first
    one's, if several fail). One after the other where forking would not help or
    is unsafe (see _can_fork), or with HYDROARC_PLOT_JOBS=1."""
    if len(tasks) < 2 or not _can_fork():
        return [p for task in tasks for p in task()]
    children = [_fork(task) for task in tasks[1:]]
    results: list[tuple[str, object]] = []
    try:
        results.append(("ok", tasks[0]()))
    except BaseException as e:  # noqa: BLE001  (raised below, once the children are reaped)
        results.append(("error", e))
    results += [_reap(pid, fd) for pid, fd in children]
    for kind, value in results:
        if kind == "error":
            raise value  # type: ignore[misc]
    return [p for _, paths in results for p in paths]  # type: ignore[union-attr]


def _fork(task: Callable[[], list[Path]]) -> tuple[int, int]:
    r, w = os.pipe()
    pid = os.fork()
    if pid:
        os.close(w)
        return pid, r
    os.close(r)  # the child: run the task, send back its paths or its exception, leave
    code = 0
    try:
        try:
            data = pickle.dumps(("ok", task()))
        except BaseException as e:  # noqa: BLE001
            code = 1
            try:
                data = pickle.dumps(("error", e))
            except Exception:  # noqa: BLE001  (an exception that does not pickle)
                data = pickle.dumps(("error", RuntimeError(f"{type(e).__name__}: {e}")))
        with os.fdopen(w, "wb") as f:
            f.write(data)
    finally:
        os._exit(code)  # no atexit handlers, no flush of the parent's buffers


def _reap(pid: int, fd: int) -> tuple[str, object]:
    with os.fdopen(fd, "rb") as f:
        data = f.read()
    _, status = os.waitpid(pid, 0)
    try:
        return pickle.loads(data)
    except Exception:  # noqa: BLE001  (the child died before it could answer)
        return "error", RuntimeError(f"figure process {pid} ended without a result "
                                     f"(wait status {status})")
