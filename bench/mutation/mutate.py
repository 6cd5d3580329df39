#!/usr/bin/env python3
"""Mutation testing of hydroarc's suite: put one-line faults into the code, one at a
time, rebuild, run the suite; a mutant the suite does not fail on is a survivor.

    bench/mutation/mutate.py list   [--layer L]            # the selected mutants
    bench/mutation/mutate.py run    [--out DIR] [--only ID ...] [--tests-from COMMIT]
    bench/mutation/mutate.py report [--out DIR]

The operators (OPERATORS in mutation/operators.py) are applied by pattern to the code (comments and
string literals masked), never to hand-picked lines, so a site survives a
refactoring as long as its line does. A mutant's id is a hash of its file, operator,
the stripped line text, the occurrence of that line in the file and the variant, not
of its line number. Every site of every operator is enumerated; per layer the
mutants are taken in the order of their id (a fixed pseudo-random order), round
robin over the operators, up to the layer's quota (QUOTA in mutation/mutants.py).

Each mutant is applied to a snapshot of the commit (git archive, under --out),
built incrementally, then run against the suite in the order of its cost: each
GoogleTest binary with --gtest_fail_fast (the hour-long one last), then ctest for
the rest (the tests whose names start in lower case: CLI, Python, install,
layering), --stop-on-failure. The first failing
test kills the mutant; a time-out (3x the unmutated time + 60 s) counts as killed;
a mutant that does not compile is 'stillborn' and left out of the score. Results go
to DIR/journal.jsonl, one line a mutant, written as each ends: `run` again resumes,
skipping every mutant already judged against the same test tree (the git tree hash
of tests/ and the snapshot's commit).

Mutants judged equivalent (no test can tell them apart from the original) are listed
with the reason in bench/mutation/equivalent.toml; the report gives the score with
and without them. Not part of CI (hours of CPU): see docs/tests.md.

This file is the command line; the bench itself is the package mutation/ beside it
(its __init__.py says which module does what).
"""
from __future__ import annotations

import argparse
import sys

from mutation import ROOT
from mutation.mutants import LAYERS, enumerate_mutants, select
from mutation.report import cmd_report
from mutation.run import cmd_run


def cmd_list(args):
    muts = enumerate_mutants(ROOT, args.layer)
    chosen = select(muts)
    for m in chosen:
        print(f"{m.id} {m.layer:8} {m.op:13} {m.file}:{m.line}\n    - {m.original.strip()}\n"
              f"    + {m.mutated.strip()}")
    per = {l: sum(m.layer == l for m in muts) for l in LAYERS}
    print(f"# {len(chosen)} selected of {len(muts)} sites: {per}", file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("list", "run", "report"):
        p = sub.add_parser(name)
        p.add_argument("--layer", action="append", choices=list(LAYERS))
        p.add_argument("--out", default=str(ROOT / "build-mutation"))
        p.add_argument("--commit", default="HEAD", help="the commit whose code is mutated")
        p.add_argument("--tests-from", default=None,
                       help="take tests/ from this commit instead (e.g. the suite before a change)")
        p.add_argument("--only", nargs="*", help="mutant ids to run")
        p.add_argument("--suite", choices=["full", "no-long", "unit"], default="full",
                       help="full: every CTest test; no-long: without the hour-long run "
                            "(~70 s a surviving mutant); unit: the four C++ test binaries only "
                            "(seconds): cheaper runs, lower bounds on the score")
        p.add_argument("--merge", nargs="*", default=None,
                       help="report: earlier runs' DIRs whose verdicts this run's override")
        p.add_argument("--ids-from", default=None,
                       help="judge exactly the mutants of an earlier run's DIR (by id)")
        p.add_argument("--carry-killed", nargs="*", default=None,
                       help="DIRs of earlier runs whose killed mutants count as killed here")
    args = ap.parse_args()
    {"list": cmd_list, "run": cmd_run, "report": cmd_report}[args.cmd](args)


if __name__ == "__main__":
    main()
