"""What the Python tests share: the source tree and the CLI they run."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def use_source_package() -> None:
    """Without PYTHONPATH (pytest run by hand in the source tree) hydroarc is
    imported from python/; under CTest, PYTHONPATH names the built package and
    it stays first."""
    src = str(REPO / "python")
    if not os.environ.get("PYTHONPATH") and src not in sys.path:
        sys.path.insert(0, src)


def hydroarc_bin() -> Path:
    """The CLI under test: $HYDROARC_BIN (CTest sets it; a relative path is
    taken from the source tree if not found here), else build/hydroarc (the
    test is skipped if that was not built)."""
    env = os.environ.get("HYDROARC_BIN")
    if env:
        p = Path(env)
        if not p.is_absolute() and not p.exists():
            p = REPO / p
        if not p.is_file():
            pytest.fail(f"HYDROARC_BIN={env}: no such file")
        return p
    p = REPO / "build" / "hydroarc"
    if not p.is_file():
        pytest.skip(f"{p} not built (cmake --build build), and HYDROARC_BIN not set")
    return p
