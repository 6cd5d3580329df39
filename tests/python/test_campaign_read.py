"""Reading a campaign directory (hydroarc.read_campaign, hydroarc.rundir.read_runs):
runs.csv and runs.h5 alike, a wrong layout refused, an earlier schema's table, and
pure-Python use (no compiled core; pandas only when asked).
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest


from support import REPO, use_source_package  # noqa: E402

use_source_package()

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import rundir  # noqa: E402
from campaign_support import (  # noqa: E402
    assert_frames_identical, synthetic_campaign, write_runs_h5,
)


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
    # saturated_window_fraction joined the schema: its ten metric columns, the
    # schema's fields up to window_end_s (every field added since is read NaN).
    pytest.importorskip("pandas")
    from hydroarc import read_campaign

    d = synthetic_campaign(tmp_path / "new")
    old = tmp_path / "old"
    old.mkdir()
    shutil.copy(d / "summary.json", old)
    shutil.copy(d / "spec.toml", old)
    added = rundir.RUNS_METRICS[rundir.RUNS_METRICS.index("window_end_s") + 1:]
    assert added[:3] == ("safe_state_samples", "fault_samples", "saturated_window_fraction")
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
