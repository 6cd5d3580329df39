"""The mutants: the layers of code mutated, every site of every operator in them
(enumerate_mutants, ids that survive a refactoring) and the selection (select:
the pinned classes of fault, then per layer a quota round robin over the operators)."""
from __future__ import annotations

import hashlib
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from .operators import OPERATORS, mask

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
                m = mask(line)
                nxt = mask(lines[no]) if no < len(lines) else ""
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
