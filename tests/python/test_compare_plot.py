"""Tests of a comparison directory's figures and report (hydroarc.compare_plot,
hydroarc.report, `python3 -m hydroarc.plot DIR`): bar charts per metric, the pivot.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest

from support import REPO  # noqa: E402  (tests/python on sys.path)
PYDIR = REPO / "python"
sys.path.insert(0, str(PYDIR))

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import compare_plot, report, rundir  # noqa: E402
from plot_support import (  # noqa: E402
    CMP_PX, assert_axes_have_data, assert_not_blank, check_report, load_rgb, no_temporaries,
    png_size, run_cli,
)


COMPARISON_ROWS = [
    # controller, scenario, rms, max, max|u|, TV, saturated
    ("nnarc", "paper", "1.12e-05", "1.55e-05", "0.567", "0.244", "0"),
    ("pid", "paper", "3.4e-03", "5.1e-03", "1.5", "12.5", "0.12"),
    ("arc", "paper", "2.2e-04", "3.0e-04", "0.9", "1.1", "0"),
    ("nnarc", "step", "4.5e-05", "9.0e-05", "1.5", "0.8", "0.02"),
    ("pid", "step", "", "nan", "1.5", "30", "0.4"),      # missing / non-finite values
    ("arc", "step", "0", "1e-04", "1.2", "2.0", "0.01"),  # zero on a log axis
    ("nnarc", "no_disturbance", "8e-06", "1.2e-05", "0.4", "0.2", "0"),  # pairs missing
]


@pytest.fixture()
def comparison_dir(tmp_path) -> Path:
    d = tmp_path / "cmp"
    d.mkdir()
    with open(d / rundir.COMPARISON, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", "scenario", *rundir.COMPARISON_METRICS, "notes"])
        for r in COMPARISON_ROWS:
            w.writerow([*r, "a <b> & 'c'"])
    return d


def test_comparison_charts_and_report(comparison_dir):
    res = run_cli(str(comparison_dir))
    assert res.returncode == 0, res.stderr
    rows = rundir.read_comparison(comparison_dir / rundir.COMPARISON)[1]
    for metric in rundir.COMPARISON_METRICS:
        png = comparison_dir / f"comparison_{metric}.png"
        assert png.is_file(), metric
        assert png_size(png) == CMP_PX
        rgb = load_rgb(png)
        assert_not_blank(rgb)
        fig = compare_plot.comparison_figure(rows, metric)
        assert_axes_have_data(fig, rgb, min_span=0.3)
        ax = fig.axes[0]
        log_metrics = ("rms_error_rad", "max_error_rad", "u_total_variation_V_per_s")
        assert ax.get_yscale() == ("log" if metric in log_metrics else "linear")
        assert [t.get_text() for t in ax.get_xticklabels()] == ["paper", "step", "no_disturbance"]
        assert [t.get_text() for t in ax.get_legend().get_texts()] == ["nnarc", "pid", "arc"]
    no_temporaries(comparison_dir)
    p = check_report(comparison_dir)
    assert len(p.imgs) == len(rundir.COMPARISON_METRICS)
    text = (comparison_dir / report.REPORT).read_text(encoding="utf-8")
    assert text.count("<tr>") == len({r[1] for r in COMPARISON_ROWS}) + 1  # a row per scenario
    assert "a &lt;b&gt;" not in text and "<b> &" not in text  # a pivot, not the CSV's columns
    assert "timeseries.csv" not in text


def test_plot_comparison_function(comparison_dir, tmp_path):
    written = compare_plot.plot_comparison(comparison_dir)
    assert sorted(p.name for p in written) == sorted(
        f"comparison_{m}.png" for m in rundir.COMPARISON_METRICS)
    assert compare_plot.plot_comparison(tmp_path / "nowhere") == []
    out = report.write_report(comparison_dir)
    assert out == comparison_dir / report.REPORT and out.is_file()


def test_comparison_with_only_some_metrics(tmp_path):
    (tmp_path / rundir.COMPARISON).write_text(
        "scenario,controller,rms_error_rad\npaper,nnarc,1e-5\npaper,pid,1e-3\n")
    written = compare_plot.plot_comparison(tmp_path)
    assert [p.name for p in written] == ["comparison_rms_error_rad.png"]
    report.write_report(tmp_path)
    check_report(tmp_path)
