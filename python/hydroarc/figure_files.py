"""The house style of hydroarc's figures, and saving them: atomically (a reader
never sees half a file), reproducibly (an SVG without a date, with fixed ids) and
fast (one constrained layout per figure for its PNG and SVG; issue 17's plot time).
"""

from __future__ import annotations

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

