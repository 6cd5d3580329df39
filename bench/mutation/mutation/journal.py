"""DIR/journal.jsonl: one verdict a line, appended as each mutant ends."""
from __future__ import annotations

import json
from pathlib import Path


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
