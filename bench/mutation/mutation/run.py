"""`run`: each selected mutant applied to the snapshot, built (the first test binary
alone first), judged by the suite and appended to the journal; resumable."""
from __future__ import annotations

import json
import os
import signal
import sys
import time
from dataclasses import asdict
from pathlib import Path

from .journal import load_journal
from .mutants import Mutant, enumerate_mutants, select
from .report import cmd_report
from .suite import FIRST_BINARY, measure_budget, run_gtest, run_suite
from .workspace import Workspace


def _terminate(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")  # so that the mutant is undone (finally)


def cmd_run(args):
    signal.signal(signal.SIGTERM, _terminate)
    signal.signal(signal.SIGHUP, _terminate)
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    ws = Workspace(out, args.commit, args.tests_from)
    ws.prepare()
    ws.suite = args.suite
    fp = ws.fingerprint() + ("" if args.suite == "full" else "-" + args.suite)
    if args.ids_from:
        # Exactly the mutants of an earlier run (the score before and after a change
        # compared on one set), wherever their lines are now.
        ids = {r["id"] for r in load_journal(Path(args.ids_from).resolve())}
        mutants = [m for m in enumerate_mutants(ws.tree, args.layer) if m.id in ids]
        gone = ids - {m.id for m in mutants}
        if gone:
            print(f"mutate: {len(gone)} mutants of {args.ids_from} have no line here: "
                  + " ".join(sorted(gone)), flush=True)
    else:
        mutants = select(enumerate_mutants(ws.tree, args.layer))
    if args.only:
        mutants = [m for m in mutants if m.id in args.only]
    done = {r["id"] for r in load_journal(out)
            if r.get("fingerprint") == fp and r["status"] != "stillborn"}
    todo = [m for m in mutants if m.id not in done]
    # Cheapest first: a mutant in a header rebuilds every file that includes it.
    todo.sort(key=lambda m: m.file.endswith(".hpp"))
    carry = [Path(c).resolve() for c in args.carry_killed or []]

    def carried(mu: Mutant) -> dict | None:
        # A mutant killed by an earlier suite stays killed by a suite that only
        # added tests (check with git diff that none was removed or weakened). The
        # earlier run's journal is read again before every mutant, so the two runs
        # can go on side by side.
        hits = [r for c in carry for r in load_journal(c)
                if r["id"] == mu.id and r["status"] == "killed"]
        return hits[-1] if hits else None

    if carry:
        # The earlier runs' survivors and stillborn first, the mutants they have not
        # judged yet last, from the end of the order.
        judged = {r["id"]: r["status"] for c in carry for r in load_journal(c)}
        todo = ([m for m in todo if judged.get(m.id) in ("survived", "stillborn")] +
                [m for m in todo if judged.get(m.id) == "killed"] +
                [m for m in reversed(todo) if m.id not in judged])
    print(f"mutate: {len(mutants)} mutants, {len(todo)} to run ({fp})", flush=True)
    ok, log = ws.compile()
    if not ok:
        sys.exit("mutate: the unmutated snapshot does not build:\n" + log)
    budget = measure_budget(ws)
    t_all = time.monotonic()
    for i, mu in enumerate(todo, 1):
        old = carried(mu)
        if old is not None:
            row = dict(old, fingerprint=fp, carried_from=old["fingerprint"])
            with open(out / "journal.jsonl", "a") as f:
                f.write(json.dumps(row) + "\n")
            print(f"[{i}/{len(todo)}] {mu.id} {mu.layer:8} {mu.op:13} killed    (carried) "
                  f"{old['killer']}", flush=True)
            continue
        path = ws.tree / mu.file
        text = path.read_text()
        lines = text.split("\n")
        if lines[mu.line - 1] != mu.original:
            sys.exit(f"mutate: {mu.file}:{mu.line} is not the line listed for {mu.id}")
        lines[mu.line - 1] = mu.mutated
        t0 = time.monotonic()
        path.write_text("\n".join(lines))
        try:
            # Stage 1: the main test binary alone (a header mutant otherwise
            # rebuilds the CLI, the Python module and the benches first).
            ok, log = ws.compile(target=FIRST_BINARY)
            t_build = time.monotonic() - t0
            status, killer, t_tests = "", "", 0.0
            if not ok:
                status, killer = "stillborn", log.strip().splitlines()[-1][:200]
            else:
                t1 = time.monotonic()
                first = ws.build / "tests" / FIRST_BINARY
                killer = run_gtest(ws, first, 3.0 * budget.get(FIRST_BINARY, 60.0) + 60.0,
                                   dict(os.environ, GTEST_COLOR="no"))
                t_tests = time.monotonic() - t1
                status = "killed" if killer else ""
            if not status:  # stage 2: everything, the rest of the suite
                t2 = time.monotonic()
                ok, log = ws.compile()
                t_build += time.monotonic() - t2
                if not ok:
                    status, killer = "stillborn", log.strip().splitlines()[-1][:200]
                else:
                    status, killer, t_rest = run_suite(ws, budget, passed=(FIRST_BINARY,))
                    t_tests += t_rest
        finally:
            path.write_text(text)
        row = dict(asdict(mu), status=status, killer=killer, build_s=round(t_build, 1),
                   tests_s=round(t_tests, 1), fingerprint=fp)
        with open(out / "journal.jsonl", "a") as f:
            f.write(json.dumps(row) + "\n")
        print(f"[{i}/{len(todo)}] {mu.id} {mu.layer:8} {mu.op:13} {status:9} "
              f"{t_build:5.0f}+{t_tests:4.0f} s  {mu.file}:{mu.line}  {killer}", flush=True)
    ws.compile()  # leave the build unmutated
    print(f"mutate: {len(todo)} mutants in {time.monotonic() - t_all:.0f} s", flush=True)
    cmd_report(args)
