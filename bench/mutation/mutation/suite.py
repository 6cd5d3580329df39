"""The suite on the workspace's current build, cheapest first (the GoogleTest
binaries, CTest's other tests, the hour-long run), and its unmutated times (the
budget the time-outs are drawn from)."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from .workspace import Workspace, sh


def run_gtest(ws: Workspace, b: Path, limit: float, env) -> str:
    """'' when binary b passes, else what failed."""
    try:
        r = sh([str(b), "--gtest_fail_fast", "--gtest_brief=1"], cwd=ws.build / "tests",
               timeout=limit, env=env)
    except subprocess.TimeoutExpired:
        return f"{b.name} (time-out {limit:.0f} s)"
    if r.returncode != 0:
        fails = re.findall(r"\[  FAILED  \] (\S+)", r.stdout)
        return f"{b.name}: {fails[0] if fails else 'exit %d' % r.returncode}"
    return ""


#: Built and run alone first: most mutants die in it, before the rest is rebuilt.
FIRST_BINARY = "hydroarc_tests"


def run_suite(ws: Workspace, budget: dict[str, float],
              passed: tuple[str, ...] = ()) -> tuple[str, str, float]:
    """(status, killer, seconds) of the whole suite on the current build, cheapest
    first: the GoogleTest binaries (seconds), then CTest's other tests (the CLI,
    Python, install, layering: names in lower case), then the hour-long run.
    `passed`: binaries already run on this mutant (not run again)."""
    t0 = time.monotonic()
    env = dict(os.environ, GTEST_COLOR="no")
    bins = ws.gtest_binaries()
    for b in [b for b in bins if b.name != "hydroarc_long_tests" and b.name not in passed]:
        why = run_gtest(ws, b, 3.0 * budget.get(b.name, 60.0) + 60.0, env)
        if why:
            return "killed", why, time.monotonic() - t0
    if ws.suite == "unit":
        return "survived", "", time.monotonic() - t0
    limit = 3.0 * budget.get("ctest", 600.0) + 60.0
    try:
        r = sh(["ctest", "--test-dir", str(ws.build), "-j", str(os.cpu_count() or 2), "-R", "^[a-z]",
                "--stop-on-failure", "--timeout", str(int(limit))], timeout=limit + 60, env=env)
    except subprocess.TimeoutExpired:
        return "killed", f"ctest (time-out {limit:.0f} s)", time.monotonic() - t0
    if r.returncode != 0:
        fails = re.findall(r"\d+ - (\S+) \((Failed|Timeout|SEGFAULT|Subprocess aborted|Exception)",
                           r.stdout)
        why = fails[0][0] if fails else f"ctest exit {r.returncode}"
        return "killed", why, time.monotonic() - t0
    for b in [b for b in bins if b.name == "hydroarc_long_tests" and ws.suite == "full"]:
        why = run_gtest(ws, b, 3.0 * budget.get(b.name, 120.0) + 60.0, env)
        if why:
            return "killed", why, time.monotonic() - t0
    return "survived", "", time.monotonic() - t0


def measure_budget(ws: Workspace) -> dict[str, float]:
    path = ws.out / "budget.json"
    if path.exists():
        return json.loads(path.read_text())
    if ws.suite == "unit" and (ws.out / "budget-unit.json").exists():
        return json.loads((ws.out / "budget-unit.json").read_text())
    budget = {}
    for b in ws.gtest_binaries():
        if ws.suite != "full" and b.name == "hydroarc_long_tests":
            continue
        t0 = time.monotonic()
        r = sh([str(b), "--gtest_brief=1"], cwd=ws.build / "tests")
        if r.returncode:
            sys.exit(f"mutate: the unmutated {b.name} fails:\n{r.stdout[-3000:]}")
        budget[b.name] = time.monotonic() - t0
    if ws.suite != "unit":
        t0 = time.monotonic()
        r = sh(["ctest", "--test-dir", str(ws.build), "-j", str(os.cpu_count() or 2), "-R", "^[a-z]"])
        if r.returncode:
            sys.exit(f"mutate: the unmutated suite fails:\n{r.stdout[-3000:]}")
        budget["ctest"] = time.monotonic() - t0
        path.write_text(json.dumps(budget, indent=1) + "\n")
        return budget
    (ws.out / "budget-unit.json").write_text(json.dumps(budget, indent=1) + "\n")
    return budget
