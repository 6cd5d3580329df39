#!/usr/bin/env python3
"""Move NNARC's gains from controller.* to nnarc.* in scenario TOML files (issue 18).

  scripts/migrate-nnarc-keys.py FILE...   (rewrites each file in place)

controller.lambda, k2s1, k2s2, k3s1, k3s2, robust_gain, kinematic_feedforward
and the tables controller.bounds, .f2, .b2, .f3, .b3 became nnarc.*; the
controller's type, adapt switch, declared nominal model and guard stay. Handles
the forms a scenario file uses: a moved key in a [controller] table (moved, with
its own-line comments just above it, to an [nnarc] table written after that
table's last key), a [controller.f2] (or .bounds ...) table header, a moved
table written inline (f2 = {gamma = 1} in [controller]), and a dotted key
(controller.lambda = ..., or f2.gamma = ... in [controller]), in comments too. The line layout and every other line are kept. Prints each file it changed.
"""
import re
import sys

MOVED_KEYS = {"lambda", "k2s1", "k2s2", "k3s1", "k3s2", "robust_gain", "kinematic_feedforward"}
MOVED_TABLES = {"bounds", "f2", "b2", "f3", "b3"}

HEADER = re.compile(r"^(\s*)\[\s*([A-Za-z0-9_.\s]+?)\s*\](.*)$")
DOTTED = re.compile(
    r"\bcontroller\.((?:lambda|k2s1|k2s2|k3s1|k3s2|robust_gain|kinematic_feedforward)\b"
    r"|(?:bounds|f2|b2|f3|b3)\.)"
)
KEYLINE = re.compile(r"^(\s*)([A-Za-z0-9_.]+)(\s*=.*)$")


def moved(rest, value=""):
    """rest: a key after 'controller.'; true when it is an NNARC gain (a moved
    key, a key of a moved table, or a moved table written inline: value '= {...}')."""
    head = rest.split(".")[0]
    inline = rest in MOVED_TABLES and value.lstrip(" \t=").startswith("{")
    return (rest in MOVED_KEYS) or (head in MOVED_TABLES and "." in rest) or inline


def migrate(text):
    lines = text.split("\n")
    out = []
    table = ""  # the current table's dotted name
    pending = []  # [controller] lines moved to the [nnarc] table
    comments = []  # own-line comments since the last key of the table

    def flush(eof=False):
        nonlocal pending
        if not pending:
            return
        # After the table's last key: the blank lines and comments that follow
        # it belong to what comes next.
        tail = []
        while out and (out[-1].strip() == "" or out[-1].lstrip().startswith("#")):
            tail.insert(0, out.pop())
        out.extend(["", "[nnarc]"] + pending)
        if not eof and (not tail or tail[0].strip() != ""):
            out.append("")
        out.extend(tail)
        pending = []

    for line in lines:
        h = HEADER.match(line)
        if h and not line.lstrip().startswith("[["):
            flush()
            comments = []
            name = re.sub(r"\s+", "", h.group(2))
            parts = name.split(".")
            if len(parts) >= 2 and parts[0] == "controller" and parts[1] in MOVED_TABLES:
                name = "nnarc." + ".".join(parts[1:])
                line = h.group(1) + "[" + name + "]" + h.group(3)
            table = name
            out.append(line)
            continue
        if line.lstrip().startswith("#") or line.strip() == "":
            out.append(line)
            if line.lstrip().startswith("#"):
                comments.append(len(out) - 1)
            else:
                comments.clear()
            continue
        k = KEYLINE.match(line)
        if k:
            key = k.group(2)
            full = (table + "." + key) if table else key
            if full.startswith("controller.") and moved(full[len("controller."):], k.group(3)):
                rest = full[len("controller."):]
                if table == "controller":
                    # the comment lines just above it move with it
                    own = [out[i] for i in comments]
                    for i in reversed(comments):
                        del out[i]
                    pending.extend(own)
                    pending.append(k.group(1) + rest + k.group(3))
                    comments = []
                    continue
                if table == "":
                    line = k.group(1) + "nnarc." + rest + k.group(3)
        comments = []
        out.append(line)
    flush(eof=True)
    # The dotted form anywhere else (comments included): controller.lambda, controller.f2.gamma.
    return DOTTED.sub(r"nnarc.\1", "\n".join(out))


def main():
    for path in sys.argv[1:]:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        new = migrate(text)
        if new.count("\n[nnarc]") > 1 or new.startswith("[nnarc]") and "\n[nnarc]" in new:
            print(f"{path}: has an [nnarc] table already: moved by hand", file=sys.stderr)
            continue
        if new != text:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new)
            print(path)


if __name__ == "__main__":
    main()
