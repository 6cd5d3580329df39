"""Campaigns from Python (hydroarc.campaign, hydroarc.read_campaign), their
figures and report (hydroarc.campaign_plot, `hydroarc plot DIR`).

The DataFrame tests need pandas (Debian's python3-pandas) and, for
hydroarc.campaign, the compiled core (PYTHONPATH=<build>/python, as CTest sets
it) and the CLI ($HYDROARC_BIN, default build/hydroarc); the figure tests need
only numpy and matplotlib (the source tree's python/ package). Campaigns here
are small: 1 s runs (window [0.5, 1] s), a few samples.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)

REPO = Path(__file__).resolve().parents[2]
if not os.environ.get("PYTHONPATH"):
    sys.path.insert(0, str(REPO / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import campaign_plot, plot, report, rundir  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SHORT = ["simulation.duration_s=1.0", "simulation.window_start_s=0.5"]
BASE = REPO / "configs" / "suite" / "s4_mismatch.toml"

# Two real draws (one with a name, one named by its key), an integer draw and
# a choice among strings: every kind of drawn column.
SPEC = f"""
[campaign]
name = "pytest_small"
base = "{BASE}"
controllers = ["nnarc", "pid", "nnarc_state"]
samples = 3
seed = 7
set = {json.dumps(SHORT)}

[[draw]]
name = "beta_factor"
key = "plant.bulk_modulus_Pa"
dist = "uniform"
low = 0.7
high = 1.3
scale = 7e8

[[draw]]
key = "plant.inertia_kgm2"
dist = "uniform"
low = 0.8
high = 1.2
relative = true

[[draw]]
name = "delay"
key = "simulation.computation_delay_samples"
dist = "integer"
low = 0
high = 3

[[draw]]
name = "reference"
key = "reference.type"
dist = "choice"
values = ["sine", "chirp"]
"""

# Absolute inertia drawn partly below its allowed range (> 0): those samples
# are `failed` rows (no metrics, a message).
FAILING_SPEC = f"""
[campaign]
name = "pytest_failing"
base = "{BASE}"
controllers = ["pid"]
samples = 6
seed = 5
set = {json.dumps(SHORT)}

[[draw]]
name = "inertia"
key = "plant.inertia_kgm2"
dist = "uniform"
low = -0.02
high = 0.04
"""




def core():
    pytest.importorskip("hydroarc._core")
    import hydroarc  # noqa: PLC0415

    return hydroarc


def write_spec(tmp_path: Path, text: str = SPEC, name: str = "small.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def cli_campaign(spec: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(hydroarc_bin()), "campaign", str(spec), "--out", str(out), "--quiet",
                           "--threads", "2", *extra], capture_output=True, text=True)


def assert_frames_identical(a, b) -> None:
    """Same columns in the same order, same dtypes, same values; floats to the bit."""
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for c in a.columns:
        x, y = a[c].to_numpy(), b[c].to_numpy()
        assert x.dtype == y.dtype, c
        if x.dtype.kind == "f":
            assert np.array_equal(x.view(np.uint64), y.view(np.uint64)), c
        else:
            assert x.tolist() == y.tolist(), c


# --------------------------------------------------------------------------- hydroarc.campaign


def test_dataframe_is_the_clis_runs_csv_bit_for_bit(tmp_path):
    hydroarc = core()
    pd = pytest.importorskip("pandas")
    spec = write_spec(tmp_path)
    r = cli_campaign(spec, tmp_path / "cli")
    assert r.returncode == 0, r.stderr
    runs_csv = tmp_path / "cli" / "runs.csv"

    df = hydroarc.campaign(spec, threads=2)  # in memory
    header = runs_csv.read_text(encoding="utf-8").splitlines()[0].split(",")
    assert list(df.columns) == header
    assert len(df) == 3 * 3
    # dtypes: the brief's, column by column
    assert df["sample"].dtype == np.int64
    for c in ("scenario", "controller", "status", "message", "reference"):
        assert df[c].dtype == object and all(isinstance(v, str) for v in df[c]), c
    for c in ("beta_factor", "plant.inertia_kgm2", "delay") + rundir.RUNS_METRICS:
        assert df[c].dtype == np.float64, c
    assert set(df["reference"]) <= {"sine", "chirp"}
    assert df["controller"].tolist()[:3] == ["nnarc", "pid", "nnarc_state"]

    # Against pandas' own reading of the CLI's file (its round-trip float parser).
    cli = pd.read_csv(runs_csv, float_precision="round_trip")
    assert list(cli.columns) == list(df.columns)
    for c in df.columns:
        a = df[c].to_numpy()
        if a.dtype.kind == "f":
            b = cli[c].to_numpy(dtype=np.float64)
            assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), c  # the same bits
        elif c == "sample":
            assert np.array_equal(a, cli[c].to_numpy()), c
        else:  # pandas reads an empty message as NaN
            assert a.tolist() == cli[c].fillna("").astype(str).tolist(), c
    # And read_campaign of the CLI's directory gives the same frame.
    assert_frames_identical(df, hydroarc.read_campaign(tmp_path / "cli"))

    # With out: the directory the CLI writes, the same runs.csv byte for byte.
    out = tmp_path / "py"
    df2 = hydroarc.campaign(str(spec), out, threads=1)
    assert_frames_identical(df, df2)
    assert (out / "runs.csv").read_bytes() == runs_csv.read_bytes()
    for name in ("aggregate.csv", "aggregate.md", "spec.toml"):
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    py_summary = json.loads((out / "summary.json").read_text())
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert py_summary == cli_summary  # the program line too: either resumes the other's journal
    assert not list(tmp_path.glob(".py.journal.csv"))  # removed once published


def test_failed_rows_have_nan_metrics_and_a_message(tmp_path):
    hydroarc = core()
    pytest.importorskip("pandas")
    df = hydroarc.campaign(write_spec(tmp_path, FAILING_SPEC), threads=2)
    failed = df["status"] == "failed"
    assert 0 < failed.sum() < len(df)  # the draw leaves the range for some samples only
    for c in rundir.RUNS_METRICS:
        assert df.loc[failed, c].isna().all(), c
        if c != "first_non_finite_t_s":  # NaN in a run that stayed finite
            assert df.loc[~failed, c].notna().all(), c
    assert (df.loc[failed, "inertia"] <= 0).all()  # the drawn value is kept
    assert all("plant.inertia_kgm2" in m for m in df.loc[failed, "message"])
    assert (df.loc[~failed, "message"] == "").all()


def test_bad_set_raises_config_error_naming_the_key(tmp_path):
    hydroarc = core()
    spec = write_spec(tmp_path)
    out = tmp_path / "never"
    cases = {
        "campaign.samples=0": "campaign.samples",
        "campaign.nope=1": "campaign.nope",
        "draw.0.dist=gaussian": "draw.0.dist",
        "plant.no_such_key=1": "plant.no_such_key",
    }
    for assignment, key in cases.items():
        with pytest.raises(hydroarc.ConfigError) as err:
            hydroarc.campaign(spec, out, set=[assignment])
        assert key in err.value.key or key in str(err.value), (assignment, str(err.value))
        assert key in str(err.value)
    assert not out.exists() and not list(tmp_path.glob(".never*"))  # nothing written
    with pytest.raises(hydroarc.ConfigError):
        hydroarc.campaign(tmp_path / "missing.toml")
    with pytest.raises(ValueError):
        hydroarc.campaign(spec, resume=True)  # resume needs the directory
    with pytest.raises(TypeError):
        hydroarc.campaign(spec, set="campaign.samples=2")  # a list, not one string


def test_in_memory_campaign_writes_nothing(tmp_path, monkeypatch):
    hydroarc = core()
    pytest.importorskip("pandas")
    spec = write_spec(tmp_path, FAILING_SPEC)
    work = tmp_path / "cwd"
    work.mkdir()
    monkeypatch.chdir(work)
    before = sorted(p.name for p in tmp_path.iterdir())
    df = hydroarc.campaign(spec, set=["campaign.samples=2"])
    assert len(df) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert not any(work.iterdir())


def test_resume_of_a_published_and_plotted_campaign(tmp_path):
    hydroarc = core()
    pytest.importorskip("pandas")
    spec = write_spec(tmp_path)
    out = tmp_path / "c"
    df = hydroarc.campaign(spec, out, set=["campaign.samples=2"])
    # plotted by the CLI's `plot` (figures and report.html join the directory)
    r = subprocess.run([str(hydroarc_bin()), "plot", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (out / "report.html").is_file()
    # --resume of the published campaign still recognises it (nothing to run)...
    r = cli_campaign(spec, out, "--resume", "--set", "campaign.samples=2")
    assert r.returncode == 0, r.stderr
    assert "already complete" in r.stdout
    assert_frames_identical(df, hydroarc.campaign(spec, out, set=["campaign.samples=2"],
                                                  resume=True))
    # ... and re-plotting works.
    r = subprocess.run([str(hydroarc_bin()), "plot", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # Without --resume an existing directory is replaced as `hydroarc campaign` replaces it.
    df3 = hydroarc.campaign(spec, out, set=["campaign.samples=2"])
    assert_frames_identical(df, df3)


# --------------------------------------------------------------------------- read_campaign

STATUS_ROWS = [  # (sample, controller, status, rms): a failed, an unstable, a diverged row
    (0, "nnarc", "ok", 1.0e-6), (0, "pid", "ok", 2.0e-6), (0, "nnarc_state", "chattering", 4e-5),
    (1, "nnarc", "ok", 1.5e-6), (1, "pid", "unstable", 0.08), (1, "nnarc_state", "ok", 3e-7),
    (2, "nnarc", "diverged", float("nan")), (2, "pid", "ok", 2.5e-6),
    (2, "nnarc_state", "ok", 4e-7),
    (3, "nnarc", "failed", None), (3, "pid", "failed", None), (3, "nnarc_state", "failed", None),
]


def synthetic_campaign(d: Path) -> Path:
    """A campaign directory as the engine writes it, with rows of every status."""
    d.mkdir(parents=True, exist_ok=True)
    header = ",".join(rundir.RUNS_LEADING + ("beta_factor", "mode") + rundir.RUNS_TRAILING)
    lines = [header]
    for sample, ctrl, status, rms in STATUS_ROWS:
        beta = ["0.8", "1.1", "0.95", "1.25"][sample]
        mode = ["sine", "chirp", "sine", "chirp"][sample]
        if status == "failed":
            metrics = [""] * len(rundir.RUNS_METRICS)
            msg = "\"config key 'plant.x' = -1: allowed a finite number > 0\""
        else:
            metrics = [repr(rms), repr(3 * rms if rms == rms else rms), "1.5", "0.5", "0",
                       "10000", "12" if status == "diverged" else "0",
                       "0.75" if status == "diverged" else "nan", "0.5", "0.9999", "0", "0",
                       "0"]
            msg = "non-finite values from t = 0.75 s" if status == "diverged" else ""
        lines.append(",".join([str(sample), "s4_mismatch", ctrl, beta, mode, status] + metrics
                              + [msg]))
    (d / "runs.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (d / "spec.toml").write_text(
        "[campaign]\nname = 'synthetic'\nbase = '/nowhere/s4_mismatch.toml'\n"
        "controllers = ['nnarc', 'pid', 'nnarc_state']\nsamples = 4\nseed = 1\n\n"
        "[[draw]]\nname = 'beta_factor'\nkey = 'plant.bulk_modulus_Pa'\ndist = 'uniform'\n"
        "low = 0.7\nhigh = 1.3\nrelative = true\n\n"
        "[[draw]]\nname = 'mode'\nkey = 'reference.type'\ndist = 'choice'\n"
        "values = ['sine', 'chirp']\nrelative = false\n", encoding="utf-8")
    (d / "summary.json").write_text(json.dumps({
        "campaign": "synthetic", "spec_hash": "0123456789abcdef", "program": "test",
        "samples": 4, "seed": 1, "scenarios": ["s4_mismatch"],
        "controllers": ["nnarc", "pid", "nnarc_state"], "items": 12,
        "status": {"ok": 6, "chattering": 1, "unstable": 1, "diverged": 1, "failed": 3}}),
        encoding="utf-8")
    (d / "aggregate.csv").write_text(
        "scenario,controller,upper_bound,n,failed,diverged,unstable,chattering,failure_rate,"
        "chattering_rate,rms_median,rms_p90,rms_p95,rms_p99,rms_worst,max_median,max_p90,max_p95,"
        "max_p99,max_worst,rms_median_ci_lo,rms_median_ci_hi,rms_p95_ci_lo,rms_p95_ci_hi,best\n"
        "s4_mismatch,nnarc,0,4,1,1,0,0,0.3333,0,1.5e-06,inf,inf,inf,inf,4.5e-06,inf,inf,inf,inf,"
        "1e-06,inf,1.5e-06,inf,0.6667\n"
        "s4_mismatch,pid,0,4,1,0,1,0,0.3333,0,2.5e-06,0.064,0.072,0.0784,0.08,7.5e-06,0.19,0.21,"
        "0.23,0.24,2e-06,0.08,2.5e-06,0.08,0.3333\n"
        "s4_mismatch,nnarc_state,1,4,1,0,0,1,0,0.3333,4e-07,3.2e-05,3.6e-05,3.9e-05,4e-05,1.2e-06,"
        "9.6e-05,1e-04,1.1e-04,1.2e-04,3e-07,4e-05,4e-07,4e-05,\n", encoding="utf-8")
    return d


def write_runs_h5(csv_dir: Path, path: Path) -> None:
    """runs.h5 in the engine's layout, from the same rows."""
    h5py = pytest.importorskip("h5py")
    runs = rundir.read_runs(csv_dir)
    text = h5py.string_dtype("utf-8")
    with h5py.File(path, "w") as f:
        f.attrs["columns"] = ",".join(runs.columns)
        f.attrs["spec_toml"] = (csv_dir / "spec.toml").read_text(encoding="utf-8")
        f.attrs["summary_json"] = (csv_dir / "summary.json").read_text(encoding="utf-8")
        for c in runs.columns:
            v = runs.data[c]
            if v.dtype == object:
                f.create_dataset(c, data=np.array(v.tolist(), dtype=object), dtype=text)
            else:
                f.create_dataset(c, data=v)


def test_read_campaign_csv_and_h5_agree(tmp_path):
    pd = pytest.importorskip("pandas")
    from hydroarc import read_campaign  # pure Python: no compiled core needed

    d = synthetic_campaign(tmp_path / "csv")
    df = read_campaign(d)
    assert list(df.columns) == (list(rundir.RUNS_LEADING) + ["beta_factor", "mode"]
                                + list(rundir.RUNS_TRAILING))
    assert df["sample"].dtype == np.int64
    assert df["beta_factor"].dtype == np.float64 and df["mode"].dtype == object
    failed = df["status"] == "failed"
    assert failed.sum() == 3
    assert df.loc[failed, list(rundir.RUNS_METRICS)].isna().all().all()
    assert df.loc[~failed, "samples"].eq(10000.0).all()
    assert df.loc[failed, "message"].str.contains("plant.x").all()  # quoted field, commas kept
    assert df.loc[(df["status"] == "ok"), "message"].eq("").all()
    # bits: float() of the text, as the engine's shortest round-trip form reads back
    assert df["rms_error_rad"][0] == 1.0e-6 and df["beta_factor"][3] == 1.1 and df["beta_factor"][9] == 1.25

    h5 = tmp_path / "h5"
    h5.mkdir()
    shutil.copy(d / "summary.json", h5)
    write_runs_h5(d, h5 / "runs.h5")
    assert rundir.is_campaign_dir(h5)
    df_h5 = read_campaign(h5)
    assert_frames_identical(df, df_h5)
    assert isinstance(df_h5, pd.DataFrame)
    with pytest.raises(FileNotFoundError):
        read_campaign(tmp_path / "nothing")


def test_read_campaign_h5_refuses_a_wrong_layout(tmp_path):
    h5py = pytest.importorskip("h5py")
    d = tmp_path / "bad"
    d.mkdir()
    with h5py.File(d / "runs.h5", "w") as f:
        f.attrs["columns"] = "sample,scenario,controller,status"
        f.create_dataset("sample", data=np.arange(3))
    with pytest.raises(ValueError, match="runs table"):
        rundir.read_runs(d)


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


def test_ctrl_c_keeps_the_journal_and_resume_finishes_it(tmp_path):
    """SIGINT (Ctrl-C) in mid-campaign: KeyboardInterrupt, the finished rows in
    the journal, nothing published; resume=True gives the uninterrupted rows."""
    import signal  # noqa: PLC0415
    import time  # noqa: PLC0415

    hydroarc = core()
    pytest.importorskip("pandas")
    spec = write_spec(tmp_path, FAILING_SPEC)
    sets = ["campaign.samples=60", "draw.0.low=0.005"]  # 60 runs, none failed
    out = tmp_path / "c"
    journal = tmp_path / ".c.journal.csv"
    child = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, hydroarc; hydroarc.campaign(sys.argv[1], sys.argv[2], threads=1, "
         "set=sys.argv[3:])", str(spec), str(out), *sets],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(6000):  # until two rows are journaled (at most a minute)
            if journal.is_file() and journal.read_text().count("\n") >= 3:
                break
            time.sleep(0.01)
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode != 0
    assert "KeyboardInterrupt" in err and "resume=True" in err, err
    assert not out.exists()  # nothing published
    done = journal.read_text().count("\n") - 1
    assert 2 <= done < 60
    with pytest.raises(hydroarc.ConfigError, match="resume"):  # as the CLI: resume or delete
        hydroarc.campaign(spec, out, set=sets)
    df = hydroarc.campaign(spec, out, set=sets, resume=True)
    assert not journal.exists()
    assert_frames_identical(df, hydroarc.campaign(spec, set=sets, threads=2))


def test_pure_python_and_pandas_only_when_asked(tmp_path):
    """From the source tree (no compiled core): plotting a campaign never imports
    pandas; read_campaign works and imports it then."""
    pytest.importorskip("pandas")
    d = synthetic_campaign(tmp_path / "c")
    code = (
        "import sys, hydroarc\n"
        "from hydroarc import plot\n"
        "assert plot.main([sys.argv[1], '--no-report']) == 0\n"
        "assert 'pandas' not in sys.modules, 'pandas imported by import hydroarc or plot'\n"
        "assert 'hydroarc._core' not in sys.modules\n"
        "df = hydroarc.read_campaign(sys.argv[1])\n"
        "assert 'pandas' in sys.modules and len(df) == 12\n"
        "try:\n"
        "    hydroarc.campaign(sys.argv[1] + '/spec.toml')\n"
        "except ImportError as e:\n"
        "    assert 'compiled core' in str(e)\n"
        "else:\n"
        "    raise AssertionError('campaign ran without the core')\n")
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    r = subprocess.run([sys.executable, "-c", code, str(d)], capture_output=True, text=True,
                       env=env)
    assert r.returncode == 0, r.stderr


def test_a_runs_table_of_an_earlier_schema_reads_with_its_new_fields_nan(tmp_path):
    # A campaign published before safe_state_samples, fault_samples and
    # saturated_window_fraction joined the schema: its ten metric columns.
    pytest.importorskip("pandas")
    from hydroarc import read_campaign

    d = synthetic_campaign(tmp_path / "new")
    old = tmp_path / "old"
    old.mkdir()
    shutil.copy(d / "summary.json", old)
    shutil.copy(d / "spec.toml", old)
    added = ("safe_state_samples", "fault_samples", "saturated_window_fraction")
    with open(d / "runs.csv") as src, open(old / "runs.csv", "w") as dst:
        rows = list(csv.reader(src))
        keep = [i for i, c in enumerate(rows[0]) if c not in added]
        csv.writer(dst, lineterminator="\n").writerows([[r[i] for i in keep] for r in rows])
    df_old, df_new = read_campaign(old), read_campaign(d)
    assert list(df_old.columns) == list(df_new.columns)
    assert df_old[list(added)].isna().all().all()
    for c in df_new.columns:
        if c not in added:
            assert df_old[c].equals(df_new[c]), c
    # Anything else is still not a runs table.
    with open(old / "runs.csv", "w") as f:
        f.write("sample,scenario,controller,status,message\n")
    with pytest.raises(ValueError, match="not a campaign's runs table"):
        read_campaign(old)
