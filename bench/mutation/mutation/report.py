"""`report`: DIR/report.md (and stdout) from the journals, the latest verdict of a
mutant counting; scores with and without the equivalent mutants."""
from __future__ import annotations

import tomllib
from pathlib import Path

from . import BENCH_DIR
from .journal import load_journal
from .mutants import QUOTA


UNIT_BINARIES = ("hydroarc_tests", "hydroarc_baseline_tests", "hydroarc_campaign_tests",
                 "hydroarc_alloc_tests")


def equivalents() -> dict[str, str]:
    p = BENCH_DIR / "equivalent.toml"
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
