"""scripts/migrate-nnarc-keys.py (issue 18's rename of NNARC's gains to nnarc.*): every
form a scenario file writes a moved key in becomes the same values under nnarc.*, the
rest is kept, a second run changes nothing, and the CLI loads the result (where it was
built) while it refuses the old file naming the new key."""
from __future__ import annotations

import subprocess
import sys
import tomllib

import pytest
from support import REPO, hydroarc_bin

SCRIPT = REPO / "scripts" / "migrate-nnarc-keys.py"

OLD = """\
# an arm
[controller]
type = "nnarc"
# the observer's band
lambda = 3.0
f2 = {gamma = 1.5, width_factor = 1.2}
f3.gamma = 2.5
adapt = true

[controller.b3]
gamma = 2.0

[simulation]
duration_s = 0.2
window_start_s = 0.1
"""

EXPECTED = {
    "controller": {"type": "nnarc", "adapt": True},
    "nnarc": {"lambda": 3.0, "f2": {"gamma": 1.5, "width_factor": 1.2}, "f3": {"gamma": 2.5},
              "b3": {"gamma": 2.0}},
    "simulation": {"duration_s": 0.2, "window_start_s": 0.1},
}


def migrate(path):
    return subprocess.run([sys.executable, str(SCRIPT), str(path)], capture_output=True,
                          text=True, check=True)


def test_every_form_moves_to_nnarc_and_the_rest_is_kept(tmp_path):
    f = tmp_path / "arm.toml"
    f.write_text(OLD)
    r = migrate(f)
    assert r.stdout.strip() == str(f)  # says which file it changed
    text = f.read_text()
    assert tomllib.loads(text) == EXPECTED
    assert "# an arm\n[controller]\n" in text  # comments and layout kept
    assert "# the observer's band\nlambda = 3.0" in text  # its comment moves with the key
    # A second run finds nothing to move.
    r = migrate(f)
    assert r.stdout == "" and f.read_text() == text


def test_a_dotted_key_at_the_top_and_in_a_comment(tmp_path):
    f = tmp_path / "dotted.toml"
    f.write_text('# set controller.lambda for a faster observer\ncontroller.lambda = 2.0\n'
                 'controller.f2 = {gamma = 1.0}\ncontroller.type = "nnarc"\n')
    migrate(f)
    text = f.read_text()
    assert tomllib.loads(text) == {"nnarc": {"lambda": 2.0, "f2": {"gamma": 1.0}},
                                   "controller": {"type": "nnarc"}}
    assert "# set nnarc.lambda for" in text


def test_the_cli_refuses_the_old_file_and_loads_the_migrated_one(tmp_path):
    cli = hydroarc_bin()
    f = tmp_path / "arm.toml"
    f.write_text(OLD)
    old = subprocess.run([str(cli), "run", str(f), "--out", str(tmp_path / "old")],
                         capture_output=True, text=True)
    assert old.returncode == 2
    assert "renamed to nnarc." in old.stderr, old.stderr
    migrate(f)
    new = subprocess.run([str(cli), "run", str(f), "--out", str(tmp_path / "new")],
                         capture_output=True, text=True)
    if new.returncode != 0:
        pytest.fail(new.stderr)
    assert (tmp_path / "new" / "summary.json").is_file()
