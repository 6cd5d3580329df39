#!/usr/bin/env python3
"""Mutation testing of hydroarc's suite: put one-line faults into the code, one at a
time, rebuild, run the suite; a mutant the suite does not fail on is a survivor.

    bench/mutation/mutate.py list   [--layer L]            # the selected mutants
    bench/mutation/mutate.py run    [--out DIR] [--only ID ...] [--tests-from COMMIT]
    bench/mutation/mutate.py report [--out DIR]

The operators (OPERATORS below) are applied by pattern to the code (comments and
string literals masked), never to hand-picked lines, so a site survives a
refactoring as long as its line does. A mutant's id is a hash of its file, operator,
the stripped line text, the occurrence of that line in the file and the variant, not
of its line number. Every site of every operator is enumerated; per layer the
mutants are taken in the order of their id (a fixed pseudo-random order), round
robin over the operators, up to the layer's quota (QUOTA).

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
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass, asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent

# Layers and the files whose code is mutated (headers with inline code included
# where the layer's equations live there).
# A file belongs to the first layer whose patterns match it (the servo plant's
# files are a layer of their own, so that the model layer's mutants stay the ones
# scored before it existed).
LAYERS = {
    "servo": ["src/model/servo_plant*.cpp", "src/model/include/hydroarc/model/servo/*.hpp"],
    "core": ["src/core/control/*.cpp", "src/core/estimation/*.cpp", "src/core/nn/*.cpp"],
    "model": ["src/model/*.cpp", "src/model/*/*.cpp",
              "src/model/include/hydroarc/model/swing_cylinder.hpp"],
    "sim": ["src/sim/*.cpp", "src/sim/include/hydroarc/sim/rk4.hpp"],
    "config": ["src/config/*.cpp"],
    "campaign": ["src/app/campaign/*.cpp"],
}
# Mutants per layer (at least 80 in all; a mutant costs ~1-6 min here).
QUOTA = {"servo": 20, "core": 30, "model": 16, "sim": 16, "config": 10, "campaign": 16}

# ------------------------------------------------------------------ operators


def _mask(line: str) -> str:
    """The line with string/char literals and the // comment blanked (same length)."""
    out, i, n = [], 0, len(line)
    while i < n:
        c = line[i]
        if c == "/" and i + 1 < n and line[i + 1] == "/":
            out.append(" " * (n - i))
            break
        if c in "\"'":
            j = i + 1
            while j < n and line[j] != c:
                j += 2 if line[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)[:n]


def _matching(text: str, open_at: int) -> int:
    """Index of the bracket closing the one at open_at (-1 if not on this line)."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    want, depth = pairs[text[open_at]], 0
    for i in range(open_at, len(text)):
        if text[i] in pairs:
            depth += 1
        elif text[i] in ")]}":
            depth -= 1
            if depth == 0:
                return i if text[i] == want else -1
    return -1


def _operand_end(m: str, start: int) -> int:
    """End of the additive operand starting at start: the next top-level + or -
    (binary), or the closing bracket / ; / , / ? / : that ends the expression."""
    depth, i = 0, start
    while i < len(m):
        c = m[i]
        if c in "([{":
            depth += 1
        elif c in ")]}":
            if depth == 0:
                return i
            depth -= 1
        elif depth == 0 and c == ":" and m.startswith("::", i):
            i += 2
            continue
        elif depth == 0 and c in ";,?:":
            return i
        elif depth == 0 and m.startswith((" + ", " - "), i):
            return i
        i += 1
    return i


ARITH = re.compile(r"(?<=[\w)\]]) ([+\-])(?= [\w(.]| *$)")
MULDIV = re.compile(r"(?<=[\w)\]]) ([*/]) (?=[\w(.])")
REL = re.compile(r"(?<=[\w)\]]) (<=|>=|<|>) (?=[\w(.\-!])")
UNARY_MINUS = re.compile(r"(?:(?<=[=(,?:] )|(?<=return )|(?<=\())-(?=[\w(])")
NUMBER = re.compile(r"(?<![\w.])(\d+\.\d*(?:e[-+]?\d+)?|\d+e[-+]?\d+|\d*\.\d+(?:e[-+]?\d+)?)(?![\w.])")
IF = re.compile(r"\bif \(")
NOT = re.compile(r"!\((?=[\w!(])")
STREAM = re.compile(r"\bstreamSeed\(([^,()]+), ([^,()]+), ")
XOR_SALT = re.compile(r" \^ (0x[0-9a-f]+ULL)")
STREAM_MIX = re.compile(r" \^ \((\w+) \+ 0x[0-9a-f]+ULL\)")


def op_arith_swap(m):
    for x in ARITH.finditer(m):
        yield x.start(1), x.end(1), "-" if x.group(1) == "+" else "+", ""


def op_drop_term(m):
    # "a + b" -> "a": drop the operand after a top-level binary + or -.
    for x in ARITH.finditer(m):
        end = _operand_end(m, x.end(0))
        if m[x.end(0):end].strip():
            yield x.start(0), end, "", ""


def op_mul_div(m):
    for x in MULDIV.finditer(m):
        yield x.start(1), x.end(1), "/" if x.group(1) == "*" else "*", ""


def op_rel_twin(m):
    twin = {"<": "<=", "<=": "<", ">": ">=", ">=": ">"}
    for x in REL.finditer(m):
        if "<" in x.group(1) and re.search(r"\b(template|static_cast|array|vector|pair|std::\w+)\s*$",
                                           m[: x.start(0)]):
            continue
        yield x.start(1), x.end(1), twin[x.group(1)], ""


def op_negate(m):
    for x in UNARY_MINUS.finditer(m):
        yield x.start(0), x.end(0), "", ""
    for x in NOT.finditer(m):
        yield x.start(0), x.start(0) + 1, "", ""


def op_const_factor(m):
    for x in NUMBER.finditer(m):
        v = float(x.group(1))
        if v == 0.0:
            continue
        yield x.start(1), x.end(1), repr(v * 10.0), "x10"


CHECK_BODY = re.compile(r"(throw\b|fault \|=|\w+\.status \|=|return false\b|empty = true)")


def op_skip_check(m, nxt=""):
    # if (cond) <a throw, a fault/status bit, a refusal> -> if (false && (cond)); the
    # body may open a block whose first statement (the next line) is the refusal.
    for x in IF.finditer(m):
        close = _matching(m, x.end(0) - 1)
        if close < 0:
            continue
        body = m[close + 1:].strip()
        if CHECK_BODY.match(body) or (body == "{" and CHECK_BODY.match(nxt.strip())):
            yield x.end(0), close, "false && (" + m[x.end(0):close] + ")", ""


def op_reuse_stream(m):
    # Every stream of a sample on one seed: streamSeed(seed, sample, k) -> (..., 0);
    # a salted stream seed loses its salt.
    for x in STREAM.finditer(m):
        close = _matching(m, m.index("(", x.start(0)))
        if close > x.end(0):
            yield x.end(0), close, "0", ""
    for x in XOR_SALT.finditer(m):
        yield x.start(0), x.end(0), "", ""
    for x in STREAM_MIX.finditer(m):  # the stream index no longer mixed in (x 0 keeps it used)
        yield x.start(1), x.end(1), "0 * " + x.group(1), ""


OPERATORS = {
    "arith_swap": (op_arith_swap, "binary + <-> -"),
    "drop_term": (op_drop_term, "a term of a sum dropped (a + b -> a)"),
    "mul_div": (op_mul_div, "binary * <-> /"),
    "rel_twin": (op_rel_twin, "a comparison replaced by its strict/non-strict twin"),
    "negate": (op_negate, "a unary minus or a logical not removed"),
    "const_factor": (op_const_factor, "a floating-point constant multiplied by 10"),
    "skip_check": (op_skip_check, "a check skipped (if (c) throw/flag -> if (false && (c)))"),
    "reuse_stream": (op_reuse_stream, "random streams shared (stream index or salt dropped)"),
}

# ------------------------------------------------------------------ mutants


@dataclass
class Mutant:
    id: str
    layer: str
    file: str
    line: int  # 1-based, of the snapshot the list was made from
    op: str
    original: str
    mutated: str


def _skippable(stripped: str) -> bool:
    return (not stripped or stripped.startswith(("#", "//", "*", "/*", "static_assert", "namespace",
                                                 "using ", "template", "}", "X(")))


# Text, not numbers: + on these lines joins strings (a mutant would not compile, or
# only change a message), so the arithmetic operators leave them alone.
STRINGY = re.compile(r'"|std::string|\.string\(\)|\bstring\(|to_string|formatDouble|\bprefix\b|'
                     r'\broot\b|\bkey\b|\bname\b|\btext\b|\bpath\b|substr|\bstd::uint64_t \w+[,)]')
NUMERIC_OPS = {"arith_swap", "drop_term", "mul_div", "reuse_stream"}


def enumerate_mutants(src_root: Path, layers=None) -> list[Mutant]:
    out, claimed = [], set()
    for layer, globs in LAYERS.items():
        files = sorted({p for g in globs for p in src_root.glob(g)} - claimed)
        claimed |= set(files)
        if layers and layer not in layers:
            continue
        for path in files:
            rel = str(path.relative_to(src_root))
            lines = path.read_text().split("\n")
            seen: dict[str, int] = {}
            for no, line in enumerate(lines, 1):
                stripped = line.strip()
                occ = seen.get(stripped, 0)
                seen[stripped] = occ + 1
                if _skippable(stripped) or "ConfigError(" in line and "throw" not in line:
                    continue
                m = _mask(line)
                nxt = _mask(lines[no]) if no < len(lines) else ""
                made = set()
                for op, (fn, _) in OPERATORS.items():
                    joined = line + (lines[no] if no < len(lines) and
                                     line.rstrip().endswith(("+", "-")) else "")
                    if op in NUMERIC_OPS and STRINGY.search(joined):
                        continue
                    sites = fn(m, nxt) if op == "skip_check" else fn(m)
                    for k, (a, b, repl, tag) in enumerate(sites):
                        new = line[:a] + repl + line[b:]
                        if new == line or new in made:
                            continue
                        made.add(new)
                        key = f"{rel}|{op}|{stripped}|{occ}|{k}|{tag}"
                        mid = hashlib.sha1(key.encode()).hexdigest()[:10]
                        out.append(Mutant(mid, layer, rel, no, op, line, new))
    return out


# Always selected, beside the quota: the classes of fault that survived the suite of
# 7748fd5 (issue 16), each found by pattern: (file, a substring of the line, operator,
# a substring of the mutated line or "").
PINNED = [
    ("src/core/estimation/high_gain_observer.cpp", "const double k1 = p_.h1 / e, k2", "mul_div", "h1 * e"),
    ("src/core/control/nnarc.cpp", "const double da2 = a2.d_x1 * x2h", "drop_term", "+ a2.d_x2hat * est.domega_hat;"),
    ("src/core/control/nnarc_dc.cpp", "a2.d_t + a2.d_z1 * z2h", "drop_term", "z1_learn_;"),
    ("src/core/control/measurement_guard.cpp", "if (theta_frozen || p_frozen)", "skip_check", ""),
    ("src/core/control/measurement_guard.cpp", "dt > p_.max_interval_factor", "skip_check", ""),
    ("src/sim/metrics.cpp", "if (x.t >= s_.window_start_s)", "rel_twin", ""),
    ("src/sim/scenario.cpp", "noise_cutoff_rad_s * d.noise_step_s <= 0.5", "const_factor", ""),
    ("src/app/campaign/draw.cpp", "return mix64(mix64(mix64(seed) ^ sample)", "reuse_stream", "0 * stream"),
    ("src/model/swing_cylinder.cpp", "p_.ram_area_m2 * p_.displacement_per_rad_m * x.omega_rad_s +", "arith_swap", ""),
    ("src/core/control/arc.cpp", "const double a3a = (da2 + theta_[4] * x3", "arith_swap", "(da2 - theta_[4]"),
    ("src/sim/include/hydroarc/sim/rk4.hpp", "return x + (h / 6.0) * (k1 + 2.0 * k2", "const_factor", "20.0 * k2"),
]


def select(mutants: list[Mutant]) -> list[Mutant]:
    chosen = []
    for f, text, op, new in PINNED:
        hits = [m for m in mutants if m.file == f and text in m.original and m.op == op
                and new in m.mutated]
        if not hits:
            print(f"mutate: pinned site not found: {f}: {text} ({op})", file=sys.stderr)
        chosen += hits[:1]
    for layer, quota in QUOTA.items():
        by_op: dict[str, list[Mutant]] = {}
        for mu in sorted((m for m in mutants if m.layer == layer), key=lambda m: m.id):
            by_op.setdefault(mu.op, []).append(mu)
        queues = [by_op[o] for o in OPERATORS if o in by_op]
        picked: list[Mutant] = []
        while len(picked) < quota and any(queues):
            for q in queues:
                if q and len(picked) < quota:
                    mu = q.pop(0)
                    if mu not in chosen:
                        picked.append(mu)
        chosen += [m for m in picked if m not in chosen]
    return chosen


# ------------------------------------------------------------------ running


def sh(cmd, cwd=None, timeout=None, env=None):
    return subprocess.run(cmd, cwd=cwd, timeout=timeout, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, errors="replace")


class Workspace:
    def __init__(self, out: Path, commit: str, tests_from: str | None):
        self.out, self.commit, self.tests_from = out, commit, tests_from
        self.tree, self.build = out / "tree", out / "build"
        self.suite = "full"

    def fingerprint(self) -> str:
        tests = self.tests_from or self.commit
        t = sh(["git", "rev-parse", f"{tests}:tests"], cwd=ROOT).stdout.strip()
        c = sh(["git", "rev-parse", f"{self.commit}^{{commit}}"], cwd=ROOT).stdout.strip()
        return f"{c[:12]}+tests:{t[:12]}"

    def sync(self, paths: str = "") -> None:
        """Make the tree the snapshot (commit, tests/ from tests_from): files that
        differ are written anew (their mtime makes the build recompile them), files
        the snapshot lacks are removed. Also undoes a mutant left by a run stopped
        mid-way (SIGKILL, power)."""
        ref = self.out / "pristine"
        shutil.rmtree(ref, ignore_errors=True)
        ref.mkdir(parents=True)
        subprocess.run(f"git archive {self.commit} {paths} | tar -x -C {ref}", shell=True,
                       cwd=ROOT, check=True)
        if self.tests_from and not paths:
            shutil.rmtree(ref / "tests")
            subprocess.run(f"git archive {self.tests_from} tests | tar -x -C {ref}", shell=True,
                           cwd=ROOT, check=True)
        self.tree.mkdir(parents=True, exist_ok=True)
        want = {f.relative_to(ref) for f in ref.rglob("*") if f.is_file()}
        for rel in sorted(want):
            mine, theirs = self.tree / rel, (ref / rel).read_bytes()
            if not mine.exists() or mine.read_bytes() != theirs:
                mine.parent.mkdir(parents=True, exist_ok=True)
                mine.write_bytes(theirs)
                os.chmod(mine, (ref / rel).stat().st_mode)
        scope = self.tree / paths if paths else self.tree
        for f in [f for f in scope.rglob("*") if f.is_file()]:
            if f.relative_to(self.tree) not in want:
                f.unlink()
        shutil.rmtree(ref)

    def prepare(self):
        stamp = self.out / "snapshot.txt"
        if stamp.exists() and stamp.read_text().strip() == self.fingerprint():
            self.sync("src")
            return
        self.sync()
        r = sh(["cmake", "-S", str(self.tree), "-B", str(self.build), "-DCMAKE_BUILD_TYPE=Release",
                "-DPython3_EXECUTABLE=/usr/bin/python3",
                # a mutant that leaves a variable unused is still a mutant
                "-DHYDROARC_WARNINGS_AS_ERRORS=OFF"])
        if r.returncode:
            sys.exit("mutate: configure failed:\n" + r.stdout[-3000:])
        stamp.write_text(self.fingerprint() + "\n")

    def compile(self, timeout=1800, target: str | None = None) -> tuple[bool, str]:
        r = sh(["cmake", "--build", str(self.build), "-j", str(os.cpu_count() or 2)]
               + (["--target", target] if target else []), timeout=timeout)
        return r.returncode == 0, r.stdout[-2000:]

    def gtest_binaries(self) -> list[Path]:
        names = ["hydroarc_tests", "hydroarc_baseline_tests", "hydroarc_campaign_tests",
                 "hydroarc_alloc_tests", "hydroarc_long_tests"]
        return [self.build / "tests" / n for n in names if (self.build / "tests" / n).exists()]


def _gtest(ws: Workspace, b: Path, limit: float, env) -> str:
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
        why = _gtest(ws, b, 3.0 * budget.get(b.name, 60.0) + 60.0, env)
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
        why = _gtest(ws, b, 3.0 * budget.get(b.name, 120.0) + 60.0, env)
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


def load_journal(out: Path) -> list[dict]:
    p = out / "journal.jsonl"
    if not p.exists():
        return []
    rows = []
    for line in p.read_text().splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            pass  # a line cut by an interruption: that mutant runs again
    return rows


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
                killer = _gtest(ws, first, 3.0 * budget.get(FIRST_BINARY, 60.0) + 60.0,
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


UNIT_BINARIES = ("hydroarc_tests", "hydroarc_baseline_tests", "hydroarc_campaign_tests",
                 "hydroarc_alloc_tests")


def equivalents() -> dict[str, str]:
    p = HERE / "equivalent.toml"
    if not p.exists():
        return {}
    return {k: v["reason"] for k, v in tomllib.loads(p.read_text()).items()}


def cmd_report(args):
    out = Path(args.out).resolve()
    rows = {}
    # The last judgement of a mutant counts: the journals of --merge DIRs (in that
    # order) are read before this one's.
    for d in [Path(m).resolve() for m in (args.merge or [])] + [out]:
        for r in load_journal(d):
            rows[r["id"]] = r
    eq = equivalents()
    lines = [f"# Mutation report ({len(rows)} mutants)", ""]
    fps = sorted({r["fingerprint"] for r in rows.values()})
    lines.append("Snapshot and test tree: " + ", ".join(fps))
    lines += ["", "| layer | mutants | stillborn | killed | survived | equivalent | score | "
              "score without equivalent | killed by the C++ test binaries |",
              "|---|---|---|---|---|---|---|---|---|"]
    for layer in list(QUOTA) + ["all"]:
        rs = [r for r in rows.values() if layer == "all" or r["layer"] == layer]
        if not rs:
            continue
        n = len(rs)
        s = sum(r["status"] == "stillborn" for r in rs)
        k = sum(r["status"] == "killed" for r in rs)
        v = sum(r["status"] == "survived" for r in rs)
        e = sum(r["status"] == "survived" and r["id"] in eq for r in rs)
        score = k / (k + v) if k + v else float("nan")
        score_eq = k / (k + v - e) if k + v - e else float("nan")
        unit = sum(r["status"] == "killed" and r["killer"].startswith(UNIT_BINARIES) for r in rs)
        lines.append(f"| {layer} | {n} | {s} | {k} | {v} | {e} | {100 * score:.0f} % | "
                     f"{100 * score_eq:.0f} % | {unit} ({100 * unit / (k + v) if k + v else 0:.0f} %) |")
    t = sum(r["build_s"] + r["tests_s"] for r in rows.values())
    lines += ["", f"CPU-bound wall time of the mutants: {t / 60:.0f} min "
              f"(build {sum(r['build_s'] for r in rows.values()) / 60:.0f} min).", "",
              "## Survivors", ""]
    for r in sorted(rows.values(), key=lambda r: (r["layer"], r["file"], r["line"])):
        if r["status"] != "survived":
            continue
        tag = f" (equivalent: {eq[r['id']]})" if r["id"] in eq else ""
        lines += [f"- `{r['id']}` {r['layer']} {r['op']} `{r['file']}:{r['line']}`{tag}",
                  f"  - `{r['original'].strip()}`", f"  - `{r['mutated'].strip()}`"]
    lines += ["", "## Stillborn (do not compile; not scored)", ""]
    for r in rows.values():
        if r["status"] == "stillborn":
            lines.append(f"- `{r['id']}` `{r['file']}:{r['line']}` {r['op']}")
    text = "\n".join(lines) + "\n"
    (out / "report.md").write_text(text)
    print(text)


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
