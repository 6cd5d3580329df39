"""Figures of a campaign directory (``hydroarc campaign --out DIR``).

Per scenario of the campaign, ``campaign_cdf_<scenario>.png/.svg``: the
empirical CDF of the RMS error per controller (log x). Its denominator is the
controller's runs that were not ``failed`` (as aggregate.csv's quantiles): a
diverged run counts as an infinite error, so the curve stops below 1 by the
diverged share and an arrow at the right edge says how many; failed runs (an
invalid drawn plant: no metrics) are counted in the legend. Per drawn
parameter, ``campaign_<metric>_vs_<draw>.png``: the metric (log y) against the
drawn value, one colour per controller, one marker per status, a row of axes
per scenario; diverged runs sit on the top edge, failed runs are counted.

numpy and matplotlib only (no pandas): ``hydroarc plot DIR`` calls plot_campaign.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from hydroarc import rundir
from hydroarc.plot import _STYLE, METRIC_AXES, _new_figure, _save_both, save_figure

#: Size of a CDF figure: 1080 x 660 pixels.
CDF_FIGSIZE_IN = (10.5, 5.5)
#: Width of a metric-vs-draw figure, and the height of each scenario's row.
SCATTER_WIDTH_IN = 9.0
SCATTER_ROW_IN = 3.6
#: Metrics drawn against each drawn parameter.
VS_DRAW_METRICS = rundir.CAMPAIGN_VS_DRAW_METRICS
#: Marker of each status in the metric-vs-draw figures (failed: no metrics, not drawn).
STATUS_MARKERS = {"ok": "o", "chattering": "^", "saturated": "s", "safe_state": "D",
                  "unstable": "X", "diverged": "v"}
UPPER_BOUND = "nnarc_state"


cdf_name = rundir.campaign_cdf_stem
vs_draw_name = rundir.campaign_vs_draw_stem


def controller_label(ctrl: str) -> str:
    # The true-rate controller needs a sensor the arm does not have.
    return f"{ctrl} (upper bound)" if ctrl == UPPER_BOUND else ctrl


def _status_counts(status: np.ndarray) -> dict[str, int]:
    return {s: int(np.count_nonzero(status == s)) for s in rundir.RUN_STATUSES}


def cdf_points(rms: np.ndarray, status: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """The empirical CDF of one controller's RMS errors, as aggregate.csv counts them.

    Failed rows (no metrics) are left out; a diverged row (or any non-finite
    RMS) is +inf. Returns (x, y, n): the sorted finite errors, the CDF after
    each (k / n, n = rows not failed), so y[-1] < 1 when runs diverged."""
    keep = status != "failed"
    vals = np.where(status[keep] == "diverged", math.inf, rms[keep]).astype(np.float64)
    vals = np.where(np.isfinite(vals), vals, math.inf)
    n = int(vals.size)
    x = np.sort(vals[np.isfinite(vals)])
    y = np.arange(1, x.size + 1, dtype=np.float64) / n if n else np.empty(0)
    return x, y, n


def _log_limits(values: np.ndarray, default=(1e-6, 1e-3)) -> tuple[float, float]:
    pos = values[np.isfinite(values) & (values > 0)]
    if not pos.size:
        return default
    lo, hi = float(pos.min()), float(pos.max())
    return 10 ** (math.floor(math.log10(lo) - 0.15)), 10 ** (math.ceil(math.log10(hi) + 0.15))


def cdf_figure(runs: rundir.CampaignRuns, scenario: str, title: str = "") -> Figure:
    """CDF of rms_error_rad per controller for one scenario of the campaign."""
    d = runs.data
    in_scenario = d["scenario"] == scenario
    controllers = runs.names("controller")
    with matplotlib.rc_context(_STYLE):
        fig = _new_figure(CDF_FIGSIZE_IN)
        ax = fig.subplots()
        ax.set_xscale("log")
        lo, hi = _log_limits(d["rms_error_rad"][in_scenario & (d["status"] != "failed")])
        edge = blended_transform_factory(ax.transAxes, ax.transData)
        for j, ctrl in enumerate(controllers):
            m = in_scenario & (d["controller"] == ctrl)
            if not m.any():
                continue
            x, y, n = cdf_points(d["rms_error_rad"][m], d["status"][m])
            counts = _status_counts(d["status"][m])
            notes = [f"n = {n}"]
            if counts["diverged"]:
                notes.append(f"{counts['diverged']} diverged (at +inf)")
            if counts["unstable"]:
                notes.append(f"{counts['unstable']} unstable")
            if counts["chattering"]:
                notes.append(f"{counts['chattering']} chattering")
            if counts["failed"]:
                notes.append(f"{counts['failed']} failed (not in the CDF)")
            label = f"{controller_label(ctrl)}: {', '.join(notes)}"
            color = f"C{j % 10}"
            if x.size:
                xs = np.concatenate([[x[0]], x])
                ys = np.concatenate([[0.0], y])
                (line,) = ax.step(xs, ys, where="post", color=color, label=label,
                                  ls="--" if ctrl == UPPER_BOUND else "-")
            else:  # nothing finite: a legend entry, no curve
                (line,) = ax.plot([], [], color=color, label=label)
            line.set_gid(f"cdf:{ctrl}")
            top = float(y[-1]) if y.size else 0.0
            if n and top < 1.0:  # the diverged share, off to +inf
                if x.size:
                    ax.plot([x[-1], hi], [top, top], color=color, lw=0.9, ls=":")
                ax.annotate(f"{counts['diverged']} → +inf", xy=(1.0, top), xycoords=edge,
                            xytext=(-4, 3), textcoords="offset points", ha="right",
                            va="bottom", fontsize=7.5, color=color)
        ax.set_xlim(lo, hi)
        ax.set_ylim(0.0, 1.04)
        ax.set_xlabel("RMS tracking error in the steady-state window [rad] (log scale)")
        ax.set_ylabel("fraction of runs (not failed) with RMS ≤ x")
        ttl = "Empirical CDF of the RMS error per controller"
        ax.set_title(f"{ttl} — {title or 'campaign'}, scenario '{scenario}'", loc="left")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5, title="controller")
    return fig


def _draw_values(runs: rundir.CampaignRuns, draw: str) -> tuple[np.ndarray, list[str] | None]:
    """x positions of a drawn column: the numbers, or category indices for text."""
    v = runs.data[draw]
    if v.dtype.kind == "f":
        return v, None
    cats = [c for c in runs.names(draw) if c != ""]
    index = {c: i for i, c in enumerate(cats)}
    return np.array([index.get(s, math.nan) for s in v.tolist()], dtype=np.float64), cats


def metric_vs_draw_figure(runs: rundir.CampaignRuns, metric: str, draw: str,
                          title: str = "") -> Figure:
    """One metric (log y) against one drawn parameter, a row of axes per scenario."""
    d = runs.data
    scenarios, controllers = runs.names("scenario"), runs.names("controller")
    x_all, cats = _draw_values(runs, draw)
    _, ylabel, _ = METRIC_AXES.get(metric, (metric, metric, True))
    with matplotlib.rc_context(_STYLE):
        fig = _new_figure((SCATTER_WIDTH_IN, 1.2 + SCATTER_ROW_IN * len(scenarios)))
        axes = np.atleast_1d(fig.subplots(len(scenarios), 1, squeeze=False).ravel())
        ttl = f"{metric} against the drawn {draw}"
        fig.suptitle(f"{ttl} — {title}" if title else ttl, fontweight="bold", fontsize=11)
        for ax, scen in zip(axes, scenarios):
            ins = d["scenario"] == scen
            ax.set_yscale("log")
            ok = ins & (d["status"] != "failed") & (d["status"] != "diverged")
            lo, hi = _log_limits(d[metric][ok])
            top = blended_transform_factory(ax.transData, ax.transAxes)
            jitter = 0.0
            for j, ctrl in enumerate(controllers):
                color = f"C{j % 10}"
                m = ins & (d["controller"] == ctrl)
                if cats is not None and len(controllers) > 1:  # side by side per category
                    jitter = 0.6 * (j / (len(controllers) - 1) - 0.5)
                for status, marker in STATUS_MARKERS.items():
                    s = m & (d["status"] == status)
                    if not s.any():
                        continue
                    xs = x_all[s] + jitter
                    kw = dict(color=color, marker=marker, ls="none", ms=4.5 if status == "ok" else 6,
                              alpha=0.75, gid=f"points:{ctrl}:{status}")
                    if status == "diverged":  # non-finite error: on the top edge
                        ax.plot(xs, np.full(xs.size, 0.985), transform=top, clip_on=False, **kw)
                    else:
                        ax.plot(xs, d[metric][s], **kw)
            ax.set_ylim(lo, hi)
            counts = _status_counts(d["status"][ins])
            note = []
            if counts["diverged"]:
                note.append(f"{counts['diverged']} diverged: on the top edge (non-finite error)")
            if counts["failed"]:
                note.append(f"{counts['failed']} failed (invalid drawn plant, no metrics): "
                            "not shown")
            if note:
                ax.text(0.005, 0.02, "; ".join(note), transform=ax.transAxes, fontsize=7.5,
                        va="bottom", ha="left", color="0.25",
                        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.7", alpha=0.9))
            if cats is not None:
                ax.set_xticks(range(len(cats)), cats)
                ax.set_xlim(-0.6, len(cats) - 0.4)
            ax.set_ylabel(ylabel)
            ax.set_title(f"scenario '{scen}'", loc="left")
        axes[-1].set_xlabel(f"drawn {draw}")
        handles = [Line2D([], [], color=f"C{j % 10}", marker="o", ls="none",
                          label=controller_label(c)) for j, c in enumerate(controllers)]
        handles += [Line2D([], [], color="0.35", marker=mk, ls="none", label=st)
                    for st, mk in STATUS_MARKERS.items()]
        axes[0].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5,
                       title="controller / status")
    return fig


def plot_campaign(directory) -> list[Path]:
    """Writes campaign_cdf_<scenario>.png/.svg per scenario and
    campaign_<metric>_vs_<draw>.png per metric and drawn parameter into DIR."""
    directory = Path(directory)
    runs = rundir.read_runs(directory)
    summary = rundir.read_summary(directory / rundir.SUMMARY)
    title = str(summary.get("campaign", ""))
    out: list[Path] = []
    for scen in runs.names("scenario"):
        out += _save_both(cdf_figure(runs, scen, title), directory, cdf_name(scen))
    for metric in VS_DRAW_METRICS:
        for draw in runs.draws:
            out.append(save_figure(metric_vs_draw_figure(runs, metric, draw, title),
                                   directory / f"{vs_draw_name(metric, draw)}.png"))
    return out

