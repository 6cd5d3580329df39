"""Bar charts of a comparison directory (``hydroarc compare --out DIR``): one chart per
metric of comparison.csv, a group per scenario, a bar per controller.

Drawn by ``hydroarc plot DIR`` (hydroarc.plot); written as comparison_<metric>.png.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from hydroarc import rundir
from hydroarc.plot import _STYLE, METRIC_AXES, _new_figure, save_figure

#: Size of each comparison bar chart: 1080 x 540 pixels.
COMPARISON_FIGSIZE_IN = (9.0, 4.5)
#: Width of the axes [in] left for the groups, once the legend on the right has its room,
#: and the width of a tick-label character [in] at the style's font size (9.5 pt).
_AXES_WIDTH_IN = 6.8
_CHAR_IN = 0.075
#: Wrapped labels of at most this many lines; longer ones are rotated instead.
_MAX_LABEL_LINES = 3


def _wrap(name: str, width: int) -> str:
    """name on lines of at most width characters, broken after '_', '-' or at spaces only
    (the pieces joined again give back the name); a piece longer than width stays whole."""
    pieces = re.findall(r"[^_\- ]+[_\- ]?|[_\- ]", name)
    lines: list[str] = []
    for p in pieces:
        if lines and len(lines[-1].rstrip() + p.rstrip()) <= width:
            lines[-1] += p
        else:
            lines.append(p)
    return "\n".join(line.rstrip(" ") for line in lines)


def scenario_labels(scenarios: list[str]) -> tuple[list[str], float]:
    """Tick labels of the scenario groups and their rotation [deg]: each name wrapped to
    the width of its group; if a name still does not fit in a few lines, the names are
    rotated (whole, not wrapped) so that neighbours cannot overlap."""
    width = max(int(_AXES_WIDTH_IN / max(len(scenarios), 1) / _CHAR_IN) - 1, 4)
    wrapped = [_wrap(s, width) for s in scenarios]
    fits = all(max(len(line) for line in w.split("\n")) <= width
               and w.count("\n") < _MAX_LABEL_LINES for w in wrapped)
    return (wrapped, 0.0) if fits else (list(scenarios), 35.0)


def comparison_figure(rows: list[dict[str, str]], metric: str) -> Figure:
    """Grouped bars of one metric: a group per scenario, a bar per controller."""
    scenarios, controllers, values = rundir.comparison_matrix(rows, metric)
    title, label, log = METRIC_AXES.get(metric, (metric, metric, False))
    with matplotlib.rc_context(_STYLE):
        fig = _new_figure(COMPARISON_FIGSIZE_IN)
        ax = fig.subplots()
        ns, nc = len(scenarios), max(len(controllers), 1)
        width = 0.8 / nc
        x = np.arange(ns)
        drawable = np.isfinite(values) & ((values > 0) if log else True)
        if log:
            ax.set_yscale("log")
        pos = values[drawable]
        if log and pos.size:
            bottom = 10 ** math.floor(math.log10(pos.min()) - 0.3)
            top = 10 ** math.ceil(math.log10(pos.max()) + 0.5)
        else:
            bottom, top = 0.0, (1.1 * float(np.nanmax(np.abs(values))) if drawable.any() else 1.0)
            if top == 0.0:
                top = 1.0
        for j, ctrl in enumerate(controllers):
            xs = x - 0.4 + width * (j + 0.5)
            h = np.where(drawable[:, j], values[:, j], np.nan)
            base = bottom if log else 0.0
            ax.bar(xs, h - base if log else h, width * 0.92, bottom=base,
                   color=f"C{j % 10}", edgecolor="black", linewidth=0.5,
                   # The true-rate controller needs a sensor the arm does not have.
                   label=f"{ctrl} (upper bound)" if ctrl == "nnarc_state" else ctrl)
            for xi, v, ok in zip(xs, values[:, j], drawable[:, j]):
                if ok:
                    ax.annotate(f"{v:.3g}", (xi, v), xytext=(0, 2), textcoords="offset points",
                                ha="center", va="bottom", fontsize=7, rotation=90 if nc > 3 else 0)
                else:
                    txt = "n/a" if not math.isfinite(v) else f"{v:.3g}"
                    ax.annotate(txt, (xi, bottom if log else 0.0), xytext=(0, 2),
                                textcoords="offset points", ha="center", va="bottom",
                                fontsize=7, color="0.35", rotation=90)
        ax.set_ylim(bottom, top * (4 if log else 1.1))
        ax.set_xlim(-0.5, ns - 0.5)
        labels, rotation = scenario_labels(scenarios)
        ax.set_xticks(x, labels, rotation=rotation, ha="right" if rotation else "center",
                      rotation_mode="anchor" if rotation else "default",
                      linespacing=1.0)
        ax.set_xlabel("scenario")
        ax.set_ylabel(label)
        ax.grid(axis="x", visible=False)
        ax.set_title(title + (" (log scale)" if log else ""), loc="left")
        ax.legend(title="controller", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    return fig


def comparison_metrics(header: list[str]) -> list[str]:
    return [m for m in rundir.COMPARISON_METRICS if m in header]


def plot_comparison(comparison_dir) -> list[Path]:
    """Writes comparison_<metric>.png for each metric of comparison.csv.

    Returns [] if comparison_dir holds no comparison.csv.
    """
    comparison_dir = Path(comparison_dir)
    path = comparison_dir / rundir.COMPARISON
    if not path.is_file():
        return []
    header, rows = rundir.read_comparison(path)
    out = []
    for metric in comparison_metrics(header):
        out.append(save_figure(comparison_figure(rows, metric),
                               comparison_dir / f"comparison_{metric}.png"))
    return out
