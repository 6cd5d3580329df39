"""The workspace under --out: the snapshot tree of a commit (git archive, re-synced at
every start) and its incremental Release build."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from . import ROOT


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
