"""Tests of hydroarc.plot and hydroarc.report for run directories (figures,
report.html, command line, errors). Comparison directories: test_compare_plot.py;
the traces the figures draw: test_traces.py; shared helpers: plot_support.py.

Run from anywhere with Debian's interpreter:

    /usr/bin/python3 -m pytest tests/python

The run-directory tests use the hydroarc binary named by $HYDROARC_BIN
(default: build/hydroarc in the repository root); they are skipped if the
default binary has not been built, and fail if $HYDROARC_BIN names a missing one.
"""

from __future__ import annotations

import base64
import json
import shutil
import subprocess
import sys
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from support import REPO  # noqa: E402  (tests/python on sys.path)
PYDIR = REPO / "python"
sys.path.insert(0, str(PYDIR))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402

from hydroarc import plot, report, rundir  # noqa: E402
from plot_support import (  # noqa: E402
    RUN_FILES, RUN_PX, HtmlCollector, assert_axes_have_data, assert_not_blank, check_report,
    load_rgb, no_temporaries, png_size, run_cli,
)
from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)


# --------------------------------------------------------------------------- run directory


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    exe = hydroarc_bin()
    d = tmp_path_factory.mktemp("run") / "short"
    sim = subprocess.run(
        [str(exe), "run", "--out", str(d), "--set", "simulation.duration_s=2",
         "--set", "simulation.window_start_s=1"],
        capture_output=True, text=True, timeout=300)
    assert sim.returncode == 0, sim.stderr
    res = run_cli(str(d))
    assert res.returncode == 0, res.stderr
    d.joinpath("cli_stdout.txt").write_text(res.stdout)
    return d


@pytest.fixture(scope="module")
def run_data(run_dir):
    tr = rundir.load_traces(run_dir / rundir.TIMESERIES, plot.MAX_POINTS)  # as the CLI does
    summary = rundir.read_summary(run_dir / rundir.SUMMARY)
    config = rundir.read_config(run_dir / rundir.CONFIG)
    return tr, summary, config


def test_cli_writes_figures_and_report(run_dir):
    for name in RUN_FILES:
        assert (run_dir / name).is_file(), name
        assert (run_dir / name).stat().st_size > 1000, name
    printed = (run_dir / "cli_stdout.txt").read_text().split()
    assert {Path(p).name for p in printed} >= set(RUN_FILES)
    no_temporaries(run_dir)


@pytest.mark.parametrize("stem", ["fig2_tracking", "fig3_estimates"])
def test_png_size_and_content(run_dir, run_data, stem):
    png = run_dir / f"{stem}.png"
    assert png_size(png) == RUN_PX
    rgb = load_rgb(png)
    assert rgb.shape[:2] == (RUN_PX[1], RUN_PX[0])
    assert_not_blank(rgb)
    tr, summary, config = run_data
    fig = (plot.tracking_figure(tr, summary, config, summary["scenario"]) if stem == "fig2_tracking"
           else plot.estimates_figure(tr, summary["scenario"]))
    assert len(fig.axes) == (3 if stem == "fig2_tracking" else 4)
    assert_axes_have_data(fig, rgb)
    for ax in fig.axes:
        assert ax.get_ylabel() and "[" in ax.get_ylabel(), "y label with unit"
    assert any("[s]" in ax.get_xlabel() for ax in fig.axes)


def test_outputs_are_reproducible(run_dir, tmp_path):
    """Same run, same bytes: no dates or random ids in the figures or the report."""
    for name in (rundir.TIMESERIES, rundir.SUMMARY, rundir.CONFIG):
        shutil.copy(run_dir / name, tmp_path / name)
    plot.plot_run(tmp_path)
    report.write_report(tmp_path)
    for name in RUN_FILES:
        same = (tmp_path / name).read_bytes() == (run_dir / name).read_bytes()
        if name == report.REPORT:  # names its directory, else identical
            same = ((tmp_path / name).read_text().replace(tmp_path.name, run_dir.name)
                    == (run_dir / name).read_text())
        assert same, name


@pytest.mark.parametrize("stem", ["fig2_tracking", "fig3_estimates"])
def test_svg_is_xml(run_dir, stem):
    root = ET.parse(run_dir / f"{stem}.svg").getroot()
    assert root.tag.endswith("svg")
    paths = [e for e in root.iter() if e.tag.endswith("path")]
    assert len(paths) > 50


def test_tracking_error_on_its_own_scale(run_data):
    tr, summary, config = run_data
    fig = plot.tracking_figure(tr, summary, config)
    ax_pos, ax_err, ax_u = fig.axes
    lo, hi = ax_err.get_ylim()
    emax = summary["max_error_rad"]
    # the settled error fills the axis: not squashed by the angle scale or the start-up peak
    assert hi >= emax and -lo >= emax
    assert hi < 10 * emax
    assert ax_pos.get_ylim()[1] > 100 * hi
    # the steady-state window is shaded over [start, end]
    spans = [p for p in ax_err.patches if p.get_label().startswith("steady-state window")]
    assert len(spans) == 1
    xs = spans[0].get_xy()[:, 0] if hasattr(spans[0], "get_xy") else None
    if xs is not None:
        assert min(xs) == pytest.approx(summary["window_s"][0])
        assert max(xs) == pytest.approx(summary["window_s"][1])
    # dashed limit lines at +-u_max of the resolved scenario
    u_max = config["controller"]["u_max_V"]
    levels = sorted({round(float(ln.get_ydata()[0]), 12) for ln in ax_u.get_lines()
                     if ln.get_linestyle() == "--" and np.ptp(ln.get_ydata()) == 0})
    assert levels == [-u_max, u_max]


def test_estimates_figure_compares_f2_hat_with_f2_plus_d2(run_data):
    tr, _, _ = run_data
    fig = plot.estimates_figure(tr)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("f_2 + d_2" in s and "true" in s for s in labels)
    assert any(r"\hat f_2" in s for s in labels)


def test_report_for_run(run_dir, run_data):
    _, summary, config = run_data
    p = check_report(run_dir)
    text = (run_dir / report.REPORT).read_text(encoding="utf-8")
    assert len(p.imgs) == 2
    assert {"fig2_tracking.svg", "fig3_estimates.svg"} <= set(p.hrefs)
    assert summary["scenario"] in "".join(p.text)
    for key in summary:
        assert f"<code>{key}</code>" in text, key
    assert format(summary["rms_error_rad"], ".4g") in text
    assert "<details>" in text and "u_max_V" in text  # the resolved scenario
    # still complete when moved on its own: the figures are embedded
    moved = run_dir.parent / "moved"
    moved.mkdir(exist_ok=True)
    shutil.copy(run_dir / report.REPORT, moved / report.REPORT)
    q = HtmlCollector()
    q.feed((moved / report.REPORT).read_text(encoding="utf-8"))
    for img in q.imgs:
        assert png_size(base64.b64decode(img["src"].split(",", 1)[1])) == RUN_PX


# --------------------------------------------------------------------------- errors, atomicity


def test_bad_directory_exit_code_2(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    res = run_cli(str(empty))
    assert res.returncode == 2
    assert ("neither timeseries.csv, timeseries.h5, comparison.csv nor a campaign"
            in res.stderr)
    assert "Traceback" not in res.stderr
    assert list(empty.iterdir()) == []
    res = run_cli(str(tmp_path / "missing"))
    assert res.returncode == 2 and "does not exist" in res.stderr
    assert run_cli().returncode == 2  # no argument: usage error


def test_malformed_csv_is_an_error_not_a_traceback(tmp_path):
    (tmp_path / rundir.TIMESERIES).write_text("t,theta\n0,0\n")
    res = run_cli(str(tmp_path))
    assert res.returncode == 1
    assert "lacks column" in res.stderr and "Traceback" not in res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [rundir.TIMESERIES]


def test_failed_save_leaves_no_partial_file(tmp_path, monkeypatch):
    target = tmp_path / "fig.png"
    target.write_bytes(b"old")
    fig = Figure()

    def broken(self, f, **kw):
        f.write(b"half a PNG")
        raise RuntimeError("disk full")

    monkeypatch.setattr(Figure, "savefig", broken)
    with pytest.raises(RuntimeError):
        plot.save_figure(fig, target)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["fig.png"]
    with pytest.raises(RuntimeError):
        plot.save_figure(fig, tmp_path / "new.svg")
    assert [p.name for p in tmp_path.iterdir()] == ["fig.png"]


def test_diverged_run_still_plots(tmp_path, run_dir):
    """Non-finite values (a diverged run) become gaps, not an exception."""
    shutil.copy(run_dir / rundir.CONFIG, tmp_path / rundir.CONFIG)
    shutil.copy(run_dir / rundir.SUMMARY, tmp_path / rundir.SUMMARY)
    lines = (run_dir / rundir.TIMESERIES).read_text().splitlines()
    cut = len(lines) * 3 // 4
    for i in range(cut, len(lines)):
        f = lines[i].split(",")
        f[1:-1] = ["nan" if i % 2 else ("inf" if k % 2 else "-inf") for k in range(len(f) - 2)]
        lines[i] = ",".join(f)
    (tmp_path / rundir.TIMESERIES).write_text("\n".join(lines) + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # not even a RuntimeWarning
        written = plot.plot_run(tmp_path)
    assert sorted(p.name for p in written) == sorted(RUN_FILES[:4])
    assert_not_blank(load_rgb(tmp_path / "fig2_tracking.png"))


def test_summary_with_nulls_renders(tmp_path, run_dir):
    """A diverged run: summary.json has null metrics; the report marks them n/a."""
    for name in (rundir.TIMESERIES, rundir.CONFIG, *RUN_FILES[:4]):
        shutil.copy(run_dir / name, tmp_path / name)
    s = json.loads((run_dir / rundir.SUMMARY).read_text())
    s.update(rms_error_rad=None, non_finite_values=3)
    (tmp_path / rundir.SUMMARY).write_text(json.dumps(s))
    assert report.write_report(tmp_path) == tmp_path / report.REPORT
    text = (tmp_path / report.REPORT).read_text(encoding="utf-8")
    assert "n/a" in text and 'class="warn"' in text
    check_report(tmp_path)


@pytest.mark.parametrize("chunk_rows", [200_000, 3_001])
def test_streamed_traces_keep_extrema_and_counts(run_dir, chunk_rows):
    full = rundir.read_timeseries(run_dir / rundir.TIMESERIES)
    tr = rundir.load_traces(run_dir / rundir.TIMESERIES, plot.MAX_POINTS, chunk_rows=chunk_rows)
    n = len(full["t"])
    assert tr.rows == n and tr.t_first == full["t"][0] and tr.t_last == full["t"][-1]
    assert tr.saturated_rows == int(((full["status"].astype(int) & 1) != 0).sum())
    assert tr.non_finite_rows == 0 and tr.first_non_finite_t is None
    derived = {"e": full["theta"] - full["theta_ref"], "f2_plus_d2": full["f2"] + full["d2"]}
    for name in [c for c in rundir.TIMESERIES_COLUMNS if c != "status"] + list(derived):
        y_full = derived.get(name, full.get(name))
        t, y = tr[name]
        assert len(y) <= plot.MAX_POINTS + 2 * (n // chunk_rows + 2), name
        assert np.all(np.diff(t) > 0), name
        assert y.min() == y_full.min() and y.max() == y_full.max(), name
        assert t[0] == full["t"][0] and t[-1] == full["t"][-1]
    # full columns are accepted too
    assert len(plot.tracking_figure(full, {}, {}).axes) == 3
