"""Figures of hydroarc runs (the paper's Figs. 2 and 3); the command line for every kind.

Command line (PYTHONPATH=python, Debian's /usr/bin/python3)::

    python3 -m hydroarc.plot DIR

DIR is a run directory (``hydroarc run --out DIR``: timeseries.csv or .h5,
summary.json, config.toml), a comparison directory (comparison.csv; bar charts in
hydroarc.compare_plot) or a
campaign directory (``hydroarc campaign --out DIR``: summary.json with a
"campaign" key and runs.csv or runs.h5; figures in hydroarc.campaign_plot).
The figures and report.html are written into DIR. Exit code 2 if DIR holds
none of them.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import ScalarFormatter

from hydroarc import rundir
from hydroarc.figure_files import _STYLE, DPI, _new_figure, _save_both, save_figure  # noqa: F401

#: Size and resolution of the run figures: 1080 x 960 pixels.
RUN_FIGSIZE_IN = (9.0, 8.0)
#: Points kept per plotted trace (min and max of each bucket, so no peak is lost).
MAX_POINTS = 5000

#: The traces the two run figures draw (load_traces parses only the columns they need).
FIG2_TRACES = ("theta_ref", "theta", "e", "u", "u_unsat")
FIG3_TRACES = ("f2_plus_d2", "f2_hat", "b2", "b2_hat", "f3", "f3_hat", "b3", "b3_hat")

FIG2_NAME = "fig2_tracking"
FIG3_NAME = "fig3_estimates"

#: Comparison metrics: (title, axis label, log scale).
METRIC_AXES: dict[str, tuple[str, str, bool]] = {
    "rms_error_rad": ("RMS tracking error in the steady-state window", "RMS error [rad]", True),
    "max_error_rad": ("Max |tracking error| in the steady-state window", "max |error| [rad]", True),
    "max_abs_u_V": ("Max |valve command| over the run", "max |u| [V]", False),
    # Log too: chattering runs reach hundreds of V/s, smooth ones 0.2-3 V/s.
    "u_total_variation_V_per_s": ("Total variation of u per second in the window (chattering)",
                                  "total variation [V/s]", True),
    "saturated_fraction": ("Fraction of samples with saturated u", "saturated fraction [-]", False),
}


# --------------------------------------------------------------------------- helpers


def minmax_decimate(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS):
    """At most ~max_points samples of (t, y) keeping each bucket's min and max.

    The kept samples are real samples (their own times), in time order, and the
    first and last samples are always kept; so the global extrema, and any
    spike, survive. A NaN in a bucket is kept (it shows as a gap).
    """
    n = len(y)
    if n <= max_points:
        return t, y
    k = math.ceil(n / (max_points // 2))
    idx = np.union1d(rundir.minmax_indices(y, k), [0, n - 1])
    return t[idx], y[idx]


def _sci(ax, axis: str = "y") -> None:
    fmt = ScalarFormatter(useMathText=False)
    fmt.set_powerlimits((-2, 3))
    (ax.yaxis if axis == "y" else ax.xaxis).set_major_formatter(fmt)


def _fmt(v: Any, spec: str = ".3g") -> str:
    if isinstance(v, (int, float)) and math.isfinite(v):
        return format(v, spec)
    return "n/a"


def _scenario_name(run_dir: Path, summary: dict, config: dict) -> str:
    name = summary.get("scenario") or config.get("scenario", {}).get("name")
    return str(name) if name else run_dir.name


def _window(summary: dict) -> tuple[float, float] | None:
    w = summary.get("window_s")
    if isinstance(w, list) and len(w) == 2 and all(isinstance(x, (int, float)) for x in w):
        return float(w[0]), float(w[1])
    return None


# --------------------------------------------------------------------------- run figures


def _as_traces(data) -> rundir.Traces:
    if isinstance(data, rundir.Traces):
        return data
    return rundir.Traces.from_columns(data, MAX_POINTS)


def tracking_figure(data, summary: dict, config: dict, scenario: str = "") -> Figure:
    """Fig. 2: theta_d and theta; tracking error; valve command u with +-u_max.

    data: a rundir.Traces (see rundir.load_traces) or a dict of full columns."""
    tr = _as_traces(data)
    u_max = rundir.u_max_from_config(config)
    window = _window(summary)
    settle = _settle_time(tr, window)

    with matplotlib.rc_context(_STYLE):
        fig = _new_figure(RUN_FIGSIZE_IN)
        ax_pos, ax_err, ax_u = fig.subplots(3, 1, sharex=True,
                                            gridspec_kw={"height_ratios": [1.1, 1.0, 1.0]})
        title = "Position tracking and control input"
        fig.suptitle(f"{title} — scenario '{scenario}'" if scenario else title,
                     fontweight="bold", fontsize=11.5)

        # (a) position
        ax_pos.plot(*tr["theta_ref"], color="C1", lw=2.4, alpha=0.9, label=r"$\theta_d$ (reference)")
        ax_pos.plot(*tr["theta"], color="C0", lw=1.2, ls="--", label=r"$\theta$ (plant)")
        ax_pos.set_ylabel(r"angle $\theta$ [rad]")
        if tr.non_finite_rows:
            ax_pos.text(0.99, 0.04, f"non-finite values in {tr.non_finite_rows} samples, "
                                    f"from t = {tr.first_non_finite_t:.4g} s (gaps)",
                        transform=ax_pos.transAxes, ha="right", va="bottom", fontsize=8.5,
                        color="C3", bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="C3"))
        ax_pos.set_title("(a) angular position", loc="left")
        _legend_above(ax_pos, ncol=2)

        # (b) tracking error, on its own scale
        ax_err.plot(*tr["e"], color="C0", lw=1.1,
                    label=r"$e = \theta - \theta_d$ (min/max per plotted point)")
        ax_err.axhline(0.0, color="0.3", lw=0.7)
        ax_err.set_ylabel(r"error $e$ [rad]")
        ax_err.set_title(r"(b) tracking error $e = \theta - \theta_d$", loc="left")
        _sci(ax_err)
        if window is not None:
            rms, emax = summary.get("rms_error_rad"), summary.get("max_error_rad")
            ax_err.axvspan(*window, color="C2", alpha=0.13, lw=0,
                           label=f"steady-state window [{window[0]:g}, {window[1]:g}] s: "
                                 f"RMS {_fmt(rms)} rad, max {_fmt(emax)} rad")
        _limit_error_axis(ax_err, *tr["e"], settle)
        _legend_above(ax_err, ncol=1)

        # (c) valve command
        tu, u = tr["u"]
        lim = _finite_absmax(u, default=1.0)
        if u_max is not None:
            lim = max(lim, u_max)
        if lim == 0.0:
            lim = 1.0
        if tr.saturated_rows:
            tuu, uu = tr["u_unsat"]
            big = _finite_absmax(uu, default=0.0)
            lim = max(lim, min(big, 2.0 * lim))  # the unsaturated command may be off scale
            ax_u.plot(tuu, uu, color="0.6", lw=0.9, label=r"$u$ before saturation")
        ax_u.plot(tu, u, color="C0", lw=1.3,
                  label=rf"$u$ ({100 * tr.saturated_fraction:.3g} % of samples saturated)")
        if u_max is not None:
            for s in (1, -1):
                ax_u.axhline(s * u_max, color="C3", ls="--", lw=1.2,
                             label=rf"$\pm u_{{max}}$ = $\pm${u_max:g} V" if s > 0 else None)
        n_entries = len(ax_u.get_legend_handles_labels()[0])
        ax_u.set_ylim(-1.12 * lim, 1.12 * lim)
        ax_u.set_ylabel(r"valve command $u$ [V]")
        ax_u.set_xlabel(r"time $t$ [s]")
        ax_u.set_title("(c) valve command", loc="left")
        _legend_above(ax_u, ncol=n_entries)
        _set_time_axis(ax_u, tr)
    return fig


def _finite_absmax(y: np.ndarray, default: float) -> float:
    f = np.abs(y[np.isfinite(y)])
    return float(f.max()) if f.size else default


def _legend_above(ax, ncol: int) -> None:
    """Legend in the title row, right-aligned, so it never hides data."""
    ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=ncol, borderaxespad=0.2,
              frameon=False, handlelength=2.4)


def _set_time_axis(ax, tr: rundir.Traces) -> None:
    """Time limits with a small margin, so a spike at t = 0 is not hidden by the spine."""
    t0, t1 = tr.t_first, tr.t_last
    pad = 0.008 * (t1 - t0) if t1 > t0 else 1e-3
    ax.set_xlim(t0 - pad, t1 + pad)


def _settle_time(tr: rundir.Traces, window=None) -> float:
    """End of the start-up transient for axis scaling: 5 % of the run (or the window start)."""
    settle = tr.t_first + 0.05 * (tr.t_last - tr.t_first)
    return min(settle, window[0]) if window is not None else settle


def _off_scale_note(ax, text: str) -> None:
    ax.text(0.995, 0.965, text, transform=ax.transAxes, ha="right", va="top", fontsize=8,
            bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.7", alpha=0.9), zorder=5)


def _limit_error_axis(ax, t: np.ndarray, err: np.ndarray, settle: float) -> None:
    """Scales the error axis to the settled error; notes an off-scale start-up peak."""
    finite = np.isfinite(err)
    if not finite.any():
        return
    late = finite & (t >= settle)
    full = float(np.max(np.abs(err[finite])))
    settled = float(np.max(np.abs(err[late]))) if late.any() else full
    if settled > 0 and full > 2.0 * settled:
        ax.set_ylim(-1.6 * settled, 1.6 * settled)
        i = int(np.nanargmax(np.abs(np.where(finite, err, 0.0))))
        _off_scale_note(ax, f"off scale: start-up transient, peak |e| = {full:.3g} rad "
                            f"at t = {t[i]:.3g} s")
    elif full > 0:
        ax.set_ylim(-1.25 * full, 1.25 * full)


def estimates_figure(data, scenario: str = "") -> Figure:
    """Fig. 3: the four RBF network estimates against the true functions.

    data: a rundir.Traces (see rundir.load_traces) or a dict of full columns."""
    tr = _as_traces(data)
    panels = [
        (r"(a) $\hat f_2$ vs. $f_2 + d_2$", "f2_plus_d2", r"$f_2 + d_2$ (true; $d_2 = \tau_d/I$)",
         "f2_hat", r"$\hat f_2$ (network; estimates $f_2 + d_2$)", r"$f_2 + d_2$ [rad/s$^2$]", "rad/s²"),
        (r"(b) $\hat b_2$ vs. $b_2$", "b2", r"$b_2$ (true)", "b2_hat", r"$\hat b_2$ (network)",
         r"$b_2$ [rad/s$^2$ per unit $x_3$]", "rad/s² per unit x3"),
        (r"(c) $\hat f_3$ vs. $f_3$", "f3", r"$f_3$ (true)", "f3_hat", r"$\hat f_3$ (network)",
         r"$f_3$ [1/s]", "1/s"),
        (r"(d) $\hat b_3$ vs. $b_3$", "b3", r"$b_3$ (true)", "b3_hat", r"$\hat b_3$ (network)",
         r"$b_3$ [1/m$^3$]", "1/m³"),
    ]
    settle = _settle_time(tr)
    with matplotlib.rc_context(_STYLE):
        fig = _new_figure(RUN_FIGSIZE_IN)
        axes = fig.subplots(2, 2, sharex=True).ravel()
        title = "Function estimates of the RBF networks vs. true functions"
        fig.suptitle(f"{title} — scenario '{scenario}'" if scenario else title,
                     fontweight="bold", fontsize=11.5)
        for ax, (ttl, true, tl, est, el, yl, unit) in zip(axes, panels):
            ax.plot(*tr[true], color="C0", lw=1.8, label=tl)
            ax.plot(*tr[est], color="C1", lw=1.2, ls="--", label=el)
            ax.set_title(ttl, loc="left")
            ax.set_ylabel(yl)
            _sci(ax)
            _limit_estimate_axis(ax, tr[true], tr[est], settle, unit)
            ax.legend(loc="lower right", fontsize=8)
        for ax in axes[2:]:
            ax.set_xlabel(r"time $t$ [s]")
        _set_time_axis(axes[0], tr)
    return fig


def _range(*series: np.ndarray) -> tuple[float, float] | None:
    vals = np.concatenate([s[np.isfinite(s)] for s in series])
    return (float(vals.min()), float(vals.max())) if vals.size else None


def _limit_estimate_axis(ax, true, est, settle: float, unit: str) -> None:
    """Y range of the settled part, with room for the legend below the data.

    true, est: (t, y) pairs. If the start-up transient goes off that scale, the
    full range is added to the legend (an entry without a line)."""
    (tt, yt), (te, ye) = true, est
    full = _range(yt, ye)
    settled = _range(yt[tt >= settle], ye[te >= settle]) or full
    if full is None:
        return
    lo, hi = settled
    span = hi - lo
    if span <= 1e-9 * max(abs(lo), abs(hi), 1e-300):
        span = max(abs(hi), 1.0) * 0.02
    ylo, yhi = lo - 0.45 * span, hi + 0.1 * span
    ax.set_ylim(ylo, yhi)
    if full[0] < ylo or full[1] > yhi:
        ax.plot([], [], " ", label="full range (start-up transient\noff scale): "
                                   f"[{full[0]:.3g}, {full[1]:.3g}] {unit}")


def load_run_traces(run_dir) -> rundir.Traces:
    """The traces of a run directory the two figures draw (the columns they need only)."""
    run_dir = Path(run_dir)
    return rundir.load_traces(rundir.timeseries_path(run_dir) or run_dir / rundir.TIMESERIES,
                              MAX_POINTS, columns=FIG2_TRACES + FIG3_TRACES)


def plot_run(run_dir, traces: rundir.Traces | None = None) -> list[Path]:
    """Writes fig2_tracking.{png,svg} and fig3_estimates.{png,svg} into run_dir.

    traces: load_run_traces(run_dir) if already read."""
    run_dir = Path(run_dir)
    tr = traces if traces is not None else load_run_traces(run_dir)
    summary = rundir.read_summary(run_dir / rundir.SUMMARY) if (run_dir / rundir.SUMMARY).is_file() else {}
    config = rundir.read_config(run_dir / rundir.CONFIG) if (run_dir / rundir.CONFIG).is_file() else {}
    scenario = _scenario_name(run_dir, summary, config)
    return (_save_both(tracking_figure(tr, summary, config, scenario), run_dir, FIG2_NAME)
            + _save_both(estimates_figure(tr, scenario), run_dir, FIG3_NAME))


# --------------------------------------------------------------------------- command line


def main(argv: list[str] | None = None) -> int:
    matplotlib.use("Agg")
    parser = argparse.ArgumentParser(
        prog="python3 -m hydroarc.plot",
        description="Figures and report.html for a hydroarc run directory "
                    "(timeseries.csv), comparison directory (comparison.csv) or campaign "
                    "directory (summary.json and runs.csv).")
    parser.add_argument("dir", type=Path, help="run, comparison or campaign directory")
    parser.add_argument("--no-report", action="store_true", help="figures only")
    args = parser.parse_args(argv)
    d: Path = args.dir
    run, comp, camp = rundir.is_run_dir(d), rundir.is_comparison_dir(d), rundir.is_campaign_dir(d)
    if not (run or comp or camp):
        why = "does not exist" if not d.exists() else (
            "is not a directory" if not d.is_dir() else
            f"has neither {rundir.TIMESERIES}, {rundir.TIMESERIES_H5}, {rundir.COMPARISON} nor "
            f"a campaign ({rundir.SUMMARY} with a \"campaign\" key and {rundir.RUNS} or "
            f"{rundir.RUNS_H5})")
        print(f"hydroarc.plot: error: '{d}' {why}", file=sys.stderr)
        return 2
    from hydroarc import report  # noqa: PLC0415  (report does not need matplotlib)

    try:
        written: list[Path] = []
        if run:
            written += plot_run(d)
        if comp:
            from hydroarc import compare_plot  # noqa: PLC0415

            written += compare_plot.plot_comparison(d)
        if camp:
            from hydroarc import campaign_plot  # noqa: PLC0415

            written += campaign_plot.plot_campaign(d)
        if not args.no_report:
            written.append(report.write_report(d))
    except (OSError, ValueError, KeyError) as e:
        print(f"hydroarc.plot: error: {e}", file=sys.stderr)
        return 1
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
