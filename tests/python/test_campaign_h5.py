"""runs.h5 (campaign.format = "hdf5") against runs.csv of the same campaign.

The two formats of one campaign must hold the same values: every column of
runs.csv, in its order, is a dataset of runs.h5 (float64 for numbers, int64 for
the sample, UTF-8 strings for text), and float() of each CSV field is the double
stored (the CSV is round-trip exact). A failed row (an invalid drawn scenario)
has NaN metrics and its message; a string choice is a string column. The file
carries the header, the resolved spec and the summary as attributes. Uses
$HYDROARC_BIN (default build/hydroarc).
"""
from __future__ import annotations

import csv
import json
import math
import subprocess

import numpy as np
import pytest

from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)

from support import REPO  # noqa: E402  (tests/python on sys.path)

h5py = pytest.importorskip("h5py")

# A small campaign on the paper scenario with a numeric, an integer, a string
# choice and a draw that makes some samples invalid (a negative inertia fails
# the plant's check: a failed row).
SPEC = """
[campaign]
name = "h5check"
base = "{base}"
controllers = ["pid", "nnarc_dc"]
tuned = ""
samples = 6
seed = 3
set = ["simulation.duration_s=0.3", "simulation.window_start_s=0.1"]

[[draw]]
name = "beta_factor"
key = "plant.bulk_modulus_Pa"
dist = "uniform"
low = 0.7
high = 1.3
relative = true

[[draw]]
name = "noise_seed"
key = "sensors.pressure_noise_seed"
dist = "integer"
low = 1
high = 1000

[[draw]]
name = "reference_type"
key = "reference.type"
dist = "choice"
values = ["sine", "multisine"]

[[draw]]
name = "inertia"
key = "plant.inertia_kgm2"
dist = "uniform"
low = -0.01
high = 0.03
"""




@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    base = tmp_path_factory.mktemp("campaign_h5")
    spec = base / "spec.toml"
    spec.write_text(SPEC.format(base=REPO / "configs" / "paper.toml"))
    outs = {}
    for fmt in ("csv", "hdf5", "hdf5_again"):
        out = base / fmt
        subprocess.run([str(hydroarc_bin()), "campaign", str(spec), "--out", str(out), "--quiet",
                        "--threads", "2", "--set", f"campaign.format={fmt.split('_')[0]}"],
                       check=True, capture_output=True, timeout=300)
        outs[fmt] = out
    return outs["csv"], outs["hdf5"], outs["hdf5_again"]


def test_each_format_writes_only_its_runs_file(campaign):
    c, h, _ = campaign
    assert (c / "runs.csv").is_file() and not (c / "runs.h5").exists()
    assert (h / "runs.h5").is_file() and not (h / "runs.csv").exists()
    # The aggregates do not depend on the format.
    assert (c / "aggregate.csv").read_bytes() == (h / "aggregate.csv").read_bytes()


def test_the_same_campaign_gives_the_same_runs_h5_bytes(campaign):
    _, h, again = campaign
    # No clock in the file: HDF5 stores object times unless told not to.
    assert (h / "runs.h5").read_bytes() == (again / "runs.h5").read_bytes()


def test_runs_h5_holds_the_values_of_runs_csv(campaign):
    c, h, _ = campaign
    with open(c / "runs.csv", newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    assert rows, "no rows"
    with h5py.File(h / "runs.h5") as f:
        assert f.attrs["columns"] == ",".join(header)
        assert set(f.keys()) == set(header)
        summary = json.loads(f.attrs["summary_json"])
        assert summary == json.loads((h / "summary.json").read_text())
        assert f.attrs["spec_toml"] == (h / "spec.toml").read_text()
        failed = 0
        for j, name in enumerate(header):
            d = f[name][...]
            assert d.shape == (len(rows),), name
            for i, r in enumerate(rows):
                text = r[j]
                if d.dtype.kind == "O":  # variable-length strings
                    v = d[i].decode() if isinstance(d[i], bytes) else d[i]
                    assert v == text, (name, i)
                elif d.dtype.kind == "i":
                    assert name == "sample"
                    assert int(text) == int(d[i]), (name, i)
                else:
                    assert d.dtype == np.float64, name
                    if text in ("", "nan"):
                        assert math.isnan(d[i]), (name, i, d[i])
                    else:
                        assert float(text) == d[i], (name, i, text, d[i])
        status = [s.decode() if isinstance(s, bytes) else s for s in f["status"][...]]
        failed = status.count("failed")
        # The inertia draw spans zero: some samples are invalid, some are not.
        assert 0 < failed < len(rows)
        for i, s in enumerate(status):
            if s == "failed":
                assert math.isnan(f["rms_error_rad"][i]) and math.isnan(f["samples"][i])
                msg = f["message"][i]
                assert "plant.inertia_kgm2" in (msg.decode() if isinstance(msg, bytes) else msg)
        assert f["noise_seed"].dtype == np.float64
        assert f["reference_type"].dtype.kind == "O"


def test_a_bad_format_is_refused_naming_the_key(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.format(base=REPO / "configs" / "paper.toml"))
    out = tmp_path / "out"
    p = subprocess.run([str(hydroarc_bin()), "campaign", str(spec), "--out", str(out), "--quiet",
                        "--set", "campaign.format=xml"], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 2
    assert "campaign.format" in p.stderr and "xml" in p.stderr and "hdf5" in p.stderr
    assert not out.exists()
