"""The mutation operators: each takes a line of C++ with its string literals and
comment masked (mask) and yields the sites of its fault: (start, end, replacement,
variant tag). OPERATORS names them in the order the selection goes round."""
from __future__ import annotations

import re


def mask(line: str) -> str:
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
