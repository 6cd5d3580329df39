"""Ctrl-C reaches a campaign's run in flight (issue 17): the bindings' signal
check feeds the engine's stop token, so a long run stops within its check
interval instead of running to its end. Before, the check ran only between
items: SIGINT during a one-hour run waited for the whole hour."""
from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from support import REPO  # noqa: E402  (tests/python on sys.path)

# One sample of one hour of the paper's run at 10 kHz (more than a minute of
# wall time on any machine that runs this suite): interrupted a second in.
LONG_SPEC = f"""
[campaign]
name = "pytest_long"
base = {json.dumps(str(REPO / "configs" / "paper.toml"))}
controllers = ["pid"]
tuned = ""
samples = 1
seed = 1
set = ["simulation.duration_s=3600.0"]

[[draw]]
key = "plant.inertia_kgm2"
dist = "uniform"
low = 0.9
high = 1.1
relative = true
"""

# A generous bound: the token is read every 1024 samples (about 2 ms here); the
# rest is the interpreter's start and the run's set-up on a loaded machine.
STOP_BOUND_S = 30.0


def _interrupt_after_start(args: list[str], started) -> tuple[int, str, float]:
    child = subprocess.Popen([sys.executable, "-c", *args], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(6000):  # until the run is in flight (at most a minute)
            if started():
                break
            time.sleep(0.01)
        time.sleep(1.0)
        t0 = time.perf_counter()
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=120)
        return child.returncode, err, time.perf_counter() - t0
    finally:
        if child.poll() is None:
            child.kill()


@pytest.mark.parametrize("published", [True, False], ids=["directory", "in_memory"])
def test_ctrl_c_stops_the_run_in_flight(tmp_path: Path, published: bool):
    pytest.importorskip("hydroarc._core")
    spec = tmp_path / "long.toml"
    spec.write_text(LONG_SPEC, encoding="utf-8")
    out = tmp_path / "c"
    journal = tmp_path / ".c.journal.csv"
    marker = tmp_path / "started"
    target = f"{str(out)!r}" if published else "None"
    code = (f"import hydroarc, pathlib; pathlib.Path({str(marker)!r}).touch(); "
            f"hydroarc.campaign({str(spec)!r}, {target}, threads=1, quiet=True)")
    rc, err, elapsed = _interrupt_after_start(
        [code], lambda: journal.is_file() if published else marker.is_file())
    assert rc != 0
    assert "KeyboardInterrupt" in err, err
    assert elapsed < STOP_BOUND_S, f"stopped {elapsed:.1f} s after SIGINT"
    assert not out.exists()  # nothing published
    if published:
        # The run in flight is unfinished: no row, the journal's two header lines.
        assert journal.read_text(encoding="utf-8").count("\n") == 2
        assert "resume=True" in err, err
