"""Campaigns from Python (hydroarc.campaign): the DataFrame against the CLI's
runs.csv, failed rows, refusals, resume. Reading campaign directories:
test_campaign_read.py; their figures and report: test_campaign_figures.py; shared
specs and helpers: campaign_support.py.

The DataFrame tests need pandas (Debian's python3-pandas) and, for
hydroarc.campaign, the compiled core (PYTHONPATH=<build>/python, as CTest sets
it) and the CLI ($HYDROARC_BIN, default build/hydroarc); the figure tests need
only numpy and matplotlib (the source tree's python/ package). Campaigns here
are small: 1 s runs (window [0.5, 1] s), a few samples.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)

from support import use_source_package  # noqa: E402

use_source_package()

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import rundir  # noqa: E402
from campaign_support import (  # noqa: E402
    FAILING_SPEC, assert_frames_identical, cli_campaign, core, write_spec,
)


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
