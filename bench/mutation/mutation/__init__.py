"""The mutation bench's parts; bench/mutation/mutate.py is its command line.

    operators.py  the pattern operators (one line of C++ in, the sites of a fault out)
    mutants.py    the layers, every mutant of the code, the selection (quota, pinned)
    workspace.py  the snapshot tree and its build (git archive, cmake)
    suite.py      the suite on the current build, cheapest first, and its unmutated times
    journal.py    DIR/journal.jsonl read back
    run.py        `run`: each mutant applied, built, judged, journaled
    report.py     `report`: DIR/report.md from the journals
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]  # the repository
BENCH_DIR = Path(__file__).resolve().parents[1]  # bench/mutation
