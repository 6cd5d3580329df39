"""A campaign's figures and report (hydroarc.campaign_plot, hydroarc.report,
`hydroarc plot DIR`): the RMS CDF, metric-vs-draw figures, the report; a summary
without a "campaign" key refused.
"""

from __future__ import annotations

import subprocess

import pytest

from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)

from support import use_source_package  # noqa: E402

use_source_package()

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import campaign_plot, plot, report, rundir  # noqa: E402
from campaign_support import (  # noqa: E402
    FAILING_SPEC, PNG_SIGNATURE, cli_campaign, synthetic_campaign, write_spec,
)


# --------------------------------------------------------------------------- figures, report


def test_cdf_keeps_diverged_runs_and_counts_failed(tmp_path):
    d = synthetic_campaign(tmp_path / "c")
    runs = rundir.read_runs(d)
    # nnarc: ok, ok, diverged, failed -> 3 runs count, the diverged one at +inf.
    m = runs.data["controller"] == "nnarc"
    x, y, n = campaign_plot.cdf_points(runs.data["rms_error_rad"][m], runs.data["status"][m])
    assert n == 3
    assert x.tolist() == [1.0e-6, 1.5e-6]
    assert y.tolist() == [1 / 3, 2 / 3]  # stops below 1: the diverged third is at +inf

    fig = campaign_plot.cdf_figure(runs, "s4_mismatch", "synthetic")
    ax = fig.axes[0]
    lines = {ln.get_gid(): ln for ln in ax.get_lines() if ln.get_gid()}
    assert set(lines) == {"cdf:nnarc", "cdf:pid", "cdf:nnarc_state"}
    assert max(lines["cdf:nnarc"].get_ydata()) == pytest.approx(2 / 3)
    assert max(lines["cdf:pid"].get_ydata()) == pytest.approx(1.0)  # unstable: finite, in it
    assert max(lines["cdf:pid"].get_xdata()) == pytest.approx(0.08)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    nnarc = next(t for t in labels if t.startswith("nnarc:"))
    assert "1 diverged (at +inf)" in nnarc and "1 failed" in nnarc and "n = 3" in nnarc
    assert any(t.startswith("nnarc_state (upper bound)") for t in labels)
    assert any("1 unstable" in t for t in labels if t.startswith("pid"))
    assert any("→ +inf" in t.get_text() for t in ax.texts)


def test_metric_vs_draw_marks_statuses(tmp_path):
    runs = rundir.read_runs(synthetic_campaign(tmp_path / "c"))
    fig = campaign_plot.metric_vs_draw_figure(runs, "rms_error_rad", "beta_factor")
    ax = fig.axes[0]
    assert ax.get_yscale() == "log"
    gids = {ln.get_gid(): ln for ln in ax.get_lines() if ln.get_gid()}
    assert gids["points:pid:unstable"].get_marker() != gids["points:pid:ok"].get_marker()
    assert gids["points:nnarc_state:chattering"].get_marker() != gids["points:nnarc:ok"].get_marker()
    assert "points:nnarc:diverged" in gids  # on the top edge, not dropped
    assert not any(g.endswith(":failed") for g in gids)
    assert any("3 failed" in t.get_text() for t in ax.texts)
    # a string-choice draw: categories on x
    fig = campaign_plot.metric_vs_draw_figure(runs, "rms_error_rad", "mode")
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["sine", "chirp"]


def test_plot_writes_campaign_figures_and_report(tmp_path):
    d = synthetic_campaign(tmp_path / "c")
    assert not rundir.is_run_dir(d) and not rundir.is_comparison_dir(d)
    assert plot.main([str(d)]) == 0
    expect = ["campaign_cdf_s4_mismatch.png", "campaign_cdf_s4_mismatch.svg",
              "campaign_rms_error_rad_vs_beta_factor.png", "campaign_rms_error_rad_vs_mode.png",
              "report.html"]
    for name in expect:
        assert (d / name).is_file() and (d / name).stat().st_size > 0, name
        if name.endswith(".png"):
            assert (d / name).read_bytes()[:8] == PNG_SIGNATURE
    svg = (d / "campaign_cdf_s4_mismatch.svg").read_bytes()
    assert plot.main([str(d), "--no-report"]) == 0
    assert (d / "campaign_cdf_s4_mismatch.svg").read_bytes() == svg  # reproducible SVG
    html = (d / "report.html").read_text(encoding="utf-8")
    assert "hydroarc campaign — synthetic" in html
    assert "beta_factor" in html and "reference.type" in html  # the drawn parameters
    assert html.count("data:image/png;base64,") == 3  # the CDF and both scatter figures
    assert "nnarc_state (upper bound)" in html
    assert "33.3 %" in html  # failure rate from aggregate.csv
    assert "aggregate.csv" in html and "spec.toml" in html
    assert not list(d.glob(".*.tmp"))  # atomic writes leave nothing behind


def test_plot_refuses_a_summary_without_campaign_key(tmp_path):
    d = synthetic_campaign(tmp_path / "c")
    (d / "summary.json").write_text('{"scenario": "x"}', encoding="utf-8")
    assert not rundir.is_campaign_dir(d)
    assert plot.main([str(d)]) == 2
    with pytest.raises(FileNotFoundError):
        report.write_report(d)


def test_hydroarc_plot_of_a_real_campaign(tmp_path):
    spec = write_spec(tmp_path, FAILING_SPEC)
    out = tmp_path / "c"
    r = cli_campaign(spec, out, "--set", "campaign.samples=4")
    assert r.returncode == 0, r.stderr
    r = subprocess.run([str(hydroarc_bin()), "plot", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("campaign_cdf_s4_mismatch.png", "campaign_cdf_s4_mismatch.svg",
                 "campaign_rms_error_rad_vs_inertia.png", "report.html"):
        assert (out / name).is_file(), name
    runs = rundir.read_runs(out)
    n_failed = int((runs.data["status"] == "failed").sum())
    assert n_failed > 0
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "pytest_failing" in html and f"failed {n_failed}" in html
