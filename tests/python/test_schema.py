"""The results schema (run_summary.hpp) has one home: the pure-Python mirror in
hydroarc._schema equals the compiled core's, and every output follows it."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
core = pytest.importorskip("hydroarc._core")
from hydroarc import _schema, rundir  # noqa: E402


def test_the_python_mirror_is_the_core_schema():
    assert list(_schema.SUMMARY_FIELDS) == list(core.summary_fields())
    assert _schema.RUN_STATUSES == tuple(core.RUN_STATUSES)


def test_the_plotted_comparison_metrics_are_schema_fields():
    comparison = {f["name"] for f in _schema.SUMMARY_FIELDS if f["in_comparison"]}
    assert set(rundir.COMPARISON_METRICS) <= comparison


def test_run_summary_and_summary_json_carry_the_schema_fields(tmp_path):
    import hydroarc

    sc = hydroarc.Scenario.from_file(str(ROOT / "configs" / "paper.toml"))
    sc.set("simulation.duration_s", 0.2)
    sc.set("simulation.window_start_s", 0.1)
    summary = hydroarc.run(sc)["summary"]
    wanted = [f["name"] for f in _schema.SUMMARY_FIELDS if f["in_summary_json"]]
    assert [k for k in summary if k in rundir.RUNS_METRICS] == wanted
    assert summary["status"] in _schema.RUN_STATUSES
    binary = Path(os.environ.get("HYDROARC_BIN", ROOT / "build" / "hydroarc"))
    subprocess.run([str(binary), "run", str(ROOT / "configs" / "paper.toml"), "--quiet", "--out",
                    str(tmp_path / "r"), "--set", "simulation.duration_s=0.2", "--set",
                    "simulation.window_start_s=0.1"], check=True, capture_output=True)
    js = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert [k for k in js if k in rundir.RUNS_METRICS] == wanted
    for k in wanted:  # the same numbers as the dict
        assert js[k] == summary[k], k


def test_docs_results_lists_every_field_and_status_in_order():
    text = (ROOT / "docs" / "results.md").read_text()
    fields = text.split("## Fields")[1].split("##")[0]
    names = [line.split("`")[1] for line in fields.splitlines() if line.startswith("| `")]
    assert names == [f["name"] for f in _schema.SUMMARY_FIELDS]
    statuses = text.split("## Status of a run")[1].split("##")[0]
    words = [line.split("`")[1] for line in statuses.splitlines() if line.startswith("| `")]
    assert tuple(words) == _schema.RUN_STATUSES
