"""report.html as a reader sees it (issue 17): each report (a run, a comparison, a
campaign) laid out by headless Chromium (Debian's chromium, scripts/install-deps.sh) at a
wide and a narrow window. A script injected into a copy of the page measures, on load:

- no table is wider than its container unless the container scrolls sideways
  (computed overflow-x auto or scroll);
- no numeric cell (class num, or text made of digits, signs, brackets, ×, %) renders on
  more than one line (distinct line tops of its text's client rects);
- no cell may break words anywhere (word-break: break-all, overflow-wrap: anywhere);

and writes the verdict as JSON into <pre id="verdict">, which --dump-dom prints.
Skipped if chromium is not installed. Also here: compare's pivot table against
comparison.csv's own best and ratio columns, and the bar charts' scenario labels.

    /usr/bin/python3 -m pytest tests/python/test_report_browser.py
"""

from __future__ import annotations

import html
import json
import math
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from support import REPO, hydroarc_bin  # noqa: E402  (tests/python on sys.path)

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

from hydroarc import campaign_plot, compare_plot, plot, report, rundir  # noqa: E402

from campaign_support import BETA_DRAW, SHORT  # noqa: E402
#: Window widths [px]: a laptop's and a narrow one where wide tables must scroll.
WIDTHS = (1000, 600)
#: Two scenarios of the suite, one with a long name; an upper bound among the controllers.
SUITE = ("s1_paper.toml", "s6b_point_to_point.toml")
CONTROLLERS = ("nnarc", "pid", "nnarc_state")

CHECK_JS = r"""
window.addEventListener("load", function () {
  var v = {width: window.innerWidth, tables: 0, scrolling: 0, numeric: 0,
           overflow: [], wrapped: [], breakAll: []};
  function lines(el) {
    var r = document.createRange();
    r.selectNodeContents(el);
    var tops = [];
    Array.prototype.forEach.call(r.getClientRects(), function (q) {
      if (q.width < 0.5) return;
      var t = Math.round(q.top);
      if (tops.every(function (u) { return Math.abs(u - t) > 2; })) tops.push(t);
    });
    return tops.length;
  }
  var numeric = /^[\s\[\](),%×x+\-−–.\deE]*\d[\s\[\](),%×x+\-−–.\deE]*$/;
  document.querySelectorAll("table").forEach(function (t, i) {
    v.tables++;
    var c = t.parentElement, ox = getComputedStyle(c).overflowX;
    if (t.scrollWidth > c.clientWidth) {
      if (ox === "auto" || ox === "scroll") v.scrolling++;
      else v.overflow.push({table: i, width: t.scrollWidth, container: c.clientWidth,
                            overflowX: ox});
    }
  });
  document.querySelectorAll("td, th").forEach(function (td) {
    var s = getComputedStyle(td);
    if (s.wordBreak === "break-all" || s.overflowWrap === "anywhere")
      v.breakAll.push(td.textContent.slice(0, 40));
    var text = td.textContent.trim();
    if (!(td.classList.contains("num") || numeric.test(text))) return;
    v.numeric++;
    var n = lines(td);
    if (n > 1) v.wrapped.push({text: text.slice(0, 60), lines: n});
  });
  var pre = document.createElement("pre");
  pre.id = "verdict";
  pre.textContent = JSON.stringify(v);
  document.body.appendChild(pre);
});
"""


def chromium() -> str:
    exe = shutil.which("chromium")
    if exe is None:
        pytest.skip("chromium not installed (Debian's chromium; scripts/install-deps.sh "
                    "installs it): report.html's layout not checked")
    return exe


def layout(page: Path, width: int, work: Path) -> dict:
    """The verdict of CHECK_JS on a copy of page, laid out in a width x 800 window."""
    text = page.read_text(encoding="utf-8")
    assert text.count("</body>") == 1
    probe = work / f"{page.parent.name}_{width}.html"
    probe.write_text(text.replace("</body>", f"<script>{CHECK_JS}</script></body>"),
                     encoding="utf-8")
    profile = tempfile.mkdtemp(prefix="chromium-", dir=work)
    cmd = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", f"--user-data-dir={profile}", f"--window-size={width},800",
           "--virtual-time-budget=2000", "--dump-dom", probe.as_uri()]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    m = re.search(r'<pre id="verdict">(.*?)</pre>', res.stdout, re.S)
    assert m, f"no verdict from chromium (exit {res.returncode}): {res.stderr[-2000:]}"
    return json.loads(html.unescape(m.group(1)))


def cli(*args: str) -> None:
    res = subprocess.run([str(hydroarc_bin()), *args], capture_output=True, text=True,
                         timeout=600)
    assert res.returncode == 0, res.stderr


@pytest.fixture(scope="module")
def dirs(tmp_path_factory) -> dict[str, Path]:
    """A short run, a comparison of 2 scenarios x 3 controllers and a campaign of 2
    samples, each with its figures and report.html."""
    root = tmp_path_factory.mktemp("reports")
    sets = [a for s in SHORT for a in ("--set", s)]
    run = root / "run"
    cli("run", "--out", str(run), *sets)
    plot.plot_run(run)
    suite = root / "suite"
    suite.mkdir()
    for name in SUITE:
        shutil.copy(REPO / "configs" / "suite" / name, suite / name)
    cmp = root / "compare"
    cli("compare", "--suite", str(suite), "--tuned", "", "--out", str(cmp), "--quiet",
        "--threads", "2", *[a for c in CONTROLLERS for a in ("--controller", c)], *sets)
    compare_plot.plot_comparison(cmp)
    spec = root / "spec.toml"
    spec.write_text(f"""[campaign]
name = "browser_small"
base = "{REPO / 'configs' / 'suite' / 's4_mismatch.toml'}"
controllers = {json.dumps(list(CONTROLLERS))}
samples = 2
seed = 3
set = {json.dumps(SHORT)}

{BETA_DRAW}""", encoding="utf-8")
    camp = root / "campaign"
    cli("campaign", str(spec), "--out", str(camp), "--quiet", "--threads", "2")
    campaign_plot.plot_campaign(camp)
    out = {"run": run, "compare": cmp, "campaign": camp}
    for d in out.values():
        report.write_report(d)
    return out


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("kind", ("run", "compare", "campaign"))
def test_tables_fit_or_scroll_and_numbers_never_break(dirs, kind, width, tmp_path):
    v = layout(dirs[kind] / report.REPORT, width, tmp_path)
    assert v["width"] == width
    assert v["tables"] > 0 and v["numeric"] > 0, v
    assert v["overflow"] == [], f"tables wider than a container that does not scroll: {v}"
    assert v["wrapped"] == [], f"numeric cells on more than one line: {v}"
    assert v["breakAll"] == [], f"cells that break words anywhere: {v}"
    if kind == "campaign" and width == min(WIDTHS):
        # the aggregate table is wider than a narrow window: it scrolls, so the check
        # above met a table wider than its container
        assert v["scrolling"] >= 1, v


def test_compare_pivot_agrees_with_comparison_csv(dirs):
    """The pivot's best cell and ratios are comparison.csv's own best and
    rms_ratio_to_best (computed by the core): the report's rule is the documented one."""
    header, rows = rundir.read_comparison(dirs["compare"] / rundir.COMPARISON)
    assert {"upper_bound", "best", "rms_ratio_to_best", "status"} <= set(header)
    scenarios, controllers, cells = report.comparison_pivot(rows)
    assert len(scenarios) == len(SUITE) and sorted(controllers) == sorted(CONTROLLERS)
    for r in rows:
        x = cells[(r["scenario"], r["controller"])]
        assert x["best"] == (r["best"] == "1"), r
        assert x["status"] == r["status"] and x["upper_bound"] == (r["upper_bound"] == "1")
        want = float(r["rms_ratio_to_best"] or "nan")
        if math.isfinite(want) and math.isfinite(x["ratio"]):
            assert x["ratio"] == pytest.approx(want, rel=1e-6), r
    assert not any(x["best"] and x["upper_bound"] for x in cells.values())
    text = (dirs["compare"] / report.REPORT).read_text(encoding="utf-8")
    body = text[text.index("<h3>RMS tracking error"):text.index("</table>")]
    assert body.count("<tr>") == len(scenarios) + 1  # header + a row per scenario
    assert body.count('class="num best"') == sum(r["best"] == "1" for r in rows)
    assert "nnarc_state (upper bound)" in body
    assert "u_total_variation_V_per_s" not in text.split("<h3>Charts")[0]  # no CSV dump


def test_pivot_marks_status_and_escapes(tmp_path):
    (tmp_path / rundir.COMPARISON).write_text(
        "controller,scenario,upper_bound,rms_error_rad,status\n"
        "pid,<b>&x,0,2e-3,ok\narc,<b>&x,0,,diverged\nnnarc,<b>&x,0,1e-3,saturated\n"
        "nnarc_state,<b>&x,1,1e-4,ok\n", encoding="utf-8")
    text = report.write_report(tmp_path).read_text(encoding="utf-8")
    assert "<b>&x" not in text and "&lt;b&gt;&amp;x" in text
    _, _, cells = report.comparison_pivot(rundir.read_comparison(tmp_path / rundir.COMPARISON)[1])
    # saturated is not ok, the upper bound never best: pid is
    assert [c for (_, c), x in cells.items() if x["best"]] == ["pid"]
    assert cells[("<b>&x", "nnarc_state")]["ratio"] == pytest.approx(0.05)
    assert '<span class="status">diverged</span>' in text
    assert '<span class="status">saturated</span>' in text


@pytest.mark.parametrize("count,suffix", ((3, ""), (4, "_with_payload_and_friction"), (9, "")))
def test_comparison_labels_do_not_overlap(count, suffix):
    """The suite's scenario names under the bars: whole (the pieces of a wrapped name join
    back), inside the figure, and no two neighbours overlap: level labels' boxes are
    disjoint, rotated labels (parallel lines) lie more than a line height apart."""
    names = sorted(p.stem for p in (REPO / "configs" / "suite").glob("*.toml"))[-count:]
    assert len(names) == count
    names = [n + suffix for n in names]
    rows = [dict(scenario=s, controller=c, rms_error_rad=str(1e-4 * (1 + i + j)))
            for i, s in enumerate(names) for j, c in enumerate(CONTROLLERS)]
    fig = compare_plot.comparison_figure(rows, "rms_error_rad")
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ticks = fig.axes[0].get_xticklabels()
    assert [t.get_text().replace("\n", "") for t in ticks] == names
    boxes = [t.get_window_extent(renderer) for t in ticks]
    for t, b in zip(ticks, boxes):
        assert fig.bbox.x0 - 1 <= b.x0 and b.x1 <= fig.bbox.x1 + 1, f"{t.get_text()} cut off"
        assert b.y0 >= fig.bbox.y0 - 1, f"{t.get_text()} cut off"
    for (t, b), (u, c) in zip(zip(ticks, boxes), zip(ticks[1:], boxes[1:])):
        angle = math.radians(t.get_rotation())
        if angle == 0:
            assert b.x1 < c.x0, f"labels {t.get_text()!r} and {u.get_text()!r} overlap"
        else:
            line = t.get_fontsize() * fig.dpi / 72
            (x0, _), (x1, _) = (t.get_transform().transform(t.get_position()),
                                u.get_transform().transform(u.get_position()))
            assert (x1 - x0) * math.sin(angle) > 1.2 * line, (t.get_text(), u.get_text())
