"""What the campaign tests share (test_campaign.py, test_campaign_read.py,
test_campaign_figures.py): small campaign specs, the CLI, a synthetic campaign
directory with rows of every status, and a bit-for-bit DataFrame comparison.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from support import hydroarc_bin  # noqa: E402  (tests/python on sys.path)

from support import REPO, use_source_package  # noqa: E402

use_source_package()

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from hydroarc import rundir  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SHORT = ["simulation.duration_s=1.0", "simulation.window_start_s=0.5"]
BASE = REPO / "configs" / "suite" / "s4_mismatch.toml"

# The oil's bulk modulus drawn +-30 % around the paper's 7e8 Pa, a named column.
BETA_DRAW = """[[draw]]
name = "beta_factor"
key = "plant.bulk_modulus_Pa"
dist = "uniform"
low = 0.7
high = 1.3
scale = 7e8
"""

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

{BETA_DRAW}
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
            # The metrics by name (the schema's order); any other field 0.
            chosen = {
                "rms_error_rad": repr(rms), "max_error_rad": repr(3 * rms if rms == rms else rms),
                "max_abs_u_V": "1.5", "u_total_variation_V_per_s": "0.5", "samples": "10000",
                "non_finite_values": "12" if status == "diverged" else "0",
                "first_non_finite_t_s": "0.75" if status == "diverged" else "nan",
                "window_start_s": "0.5", "window_end_s": "0.9999",
            }
            metrics = [chosen.get(m, "0") for m in rundir.RUNS_METRICS]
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
