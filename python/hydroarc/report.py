"""Self-contained HTML report of a hydroarc run, comparison or campaign directory.

``write_report(DIR)`` writes DIR/report.html: the figures are embedded as
base64 PNG (the report still works when moved on its own), and the SVG/PNG
files beside it are linked. No external resources, no scripts.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from hydroarc import rundir
from hydroarc.report_html import cell as _cell
from hydroarc.report_html import e as _e
from hydroarc.report_html import figure as _figure
from hydroarc.report_html import img as _img
from hydroarc.report_html import num as _num
from hydroarc.report_html import page as _page
from hydroarc.report_html import table as _table

REPORT = "report.html"

FIGURES_RUN = (
    ("fig2_tracking", "Fig. 2 — Position tracking and control input",
     "(a) reference θ<sub>d</sub> and plant angle θ; (b) tracking error e = θ − θ<sub>d</sub> "
     "on its own scale, with the steady-state window of the metrics shaded; (c) valve command u "
     "(held from each control sample to the next) with the ±u<sub>max</sub> limits dashed. "
     "Each plotted point keeps the minimum and maximum of its bucket of samples, so no peak is lost."),
    ("fig3_estimates", "Fig. 3 — Function estimates of the RBF networks",
     "True terms of eq. 10 (solid) and network outputs (dashed). The f<sub>2</sub> network "
     "estimates the lumped f<sub>2</sub> + d<sub>2</sub>, where d<sub>2</sub> = τ<sub>d</sub>/I "
     "is the disturbance, so it is compared with f<sub>2</sub> + d<sub>2</sub>."),
)

#: summary.json keys: (label, unit): the run's identity, the window, the results schema's
#: fields (hydroarc._schema) and the wall time, in that order.
SUMMARY_FIELDS: dict[str, tuple[str, str]] = {
    "scenario": ("scenario", ""),
    "window_s": ("steady-state window", "s"),
    **{f["name"]: (f["label"], f["unit"] or "–") for f in rundir.SUMMARY_FIELDS
       if f["in_summary_json"]},
    "wall_time_s": ("wall time of the simulation", "s"),
}

def _summary_table(summary: dict[str, Any]) -> str:
    rows = []
    keys = [k for k in SUMMARY_FIELDS if k in summary] + [k for k in summary if k not in SUMMARY_FIELDS]
    for k in keys:
        label, unit = SUMMARY_FIELDS.get(k, (k, ""))
        v = summary[k]
        numeric = isinstance(v, (int, float)) and not isinstance(v, bool)
        if k == "window_s" and isinstance(v, list):
            value = "[" + ", ".join(format(x, ".6g") if isinstance(x, (int, float)) else _num(x)
                                    for x in v) + "]"
            numeric = True
        elif k == "saturated_fraction" and isinstance(v, (int, float)) and math.isfinite(v):
            value = f"{_num(float(v))} ({100 * v:.2f} %)"
        else:
            value = _num(v)
        warn = (k == "non_finite_values" and isinstance(v, int) and v > 0) or v is None
        cls = ' class="warn"' if warn else ""
        vcls = ' class="num"' if numeric else ""
        rows.append(f"<tr{cls}><td>{_e(label)}</td><td><code>{_e(k)}</code></td>"
                    f"<td{vcls}>{_e(value)}</td><td>{_e(unit)}</td></tr>")
    return _table(rows, "<th>metric</th><th>key</th><th>value</th><th>unit</th>")


def _run_section(d: Path) -> tuple[str, str]:
    summary = rundir.read_summary(d / rundir.SUMMARY) if (d / rundir.SUMMARY).is_file() else {}
    config_text = (d / rundir.CONFIG).read_text(encoding="utf-8") if (d / rundir.CONFIG).is_file() else None
    scenario = summary.get("scenario")
    if not scenario and config_text is not None:
        scenario = rundir.read_config(d / rundir.CONFIG).get("scenario", {}).get("name")
    scenario = str(scenario or d.name)
    parts = [f"<h2>Run: scenario <q>{_e(scenario)}</q></h2>"]
    if summary:
        parts.append("<h3>Metrics (summary.json)</h3>" + _summary_table(summary))
    else:
        parts.append(f'<p class="muted">{rundir.SUMMARY} not found.</p>')
    if config_text is not None:
        parts.append('<details><summary>Resolved scenario (config.toml)</summary>'
                     f"<pre>{_e(config_text)}</pre></details>")
    parts.append("<h3>Figures</h3>")
    parts += [_figure(d, *f) for f in FIGURES_RUN]
    return scenario, "\n".join(parts)


#: Statuses of a run that may be the best of its scenario (docs/results.md).
BEST_STATUSES = ("ok", "chattering")


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _upper_bound(r: dict[str, str]) -> bool:
    """comparison.csv's upper_bound column (1: fed what the arm cannot measure, never the
    best); a comparison.csv from before that column: the one such controller by name."""
    if "upper_bound" in r:
        return (r.get("upper_bound") or "").strip() == "1"
    return r.get("controller") == "nnarc_state"


def comparison_pivot(rows: list[dict[str, str]]) -> tuple[list[str], list[str], dict]:
    """(scenarios, controllers, cells) of comparison.csv's RMS error: cells[(scenario,
    controller)] = dict(rms, ratio, status, best, upper_bound). The best of a scenario is
    the lowest finite RMS among its deployable controllers whose run was ok or chattering
    (a row without a status column counts as ok); ratio = rms / that best (NaN if none)."""
    scenarios, controllers, values = rundir.comparison_matrix(rows, "rms_error_rad")
    cells: dict[tuple[str, str], dict[str, Any]] = {}
    for r in rows:
        s, c = r["scenario"], r["controller"]
        rms = float(values[scenarios.index(s), controllers.index(c)])
        status = (r.get("status") or "").strip() or ("ok" if "status" not in r else "")
        cells[(s, c)] = dict(rms=rms, ratio=math.nan, status=status, best=False,
                             upper_bound=_upper_bound(r))
    for s in scenarios:
        mine = [cells[(s, c)] for c in controllers if (s, c) in cells]
        eligible = [x for x in mine if not x["upper_bound"] and x["status"] in BEST_STATUSES
                    and math.isfinite(x["rms"])]
        if not eligible:
            continue
        best = min(eligible, key=lambda x: x["rms"])
        best["best"] = True
        for x in mine:
            if math.isfinite(x["rms"]) and best["rms"] > 0:
                x["ratio"] = x["rms"] / best["rms"]
    return scenarios, controllers, cells


def _pivot_table(rows: list[dict[str, str]]) -> str:
    scenarios, controllers, cells = comparison_pivot(rows)
    upper = {c for (_, c), x in cells.items() if x["upper_bound"]}
    head = "<th>scenario</th>" + "".join(
        f"<th>{_e(c)}" + (" (upper bound)" if c in upper else "") + "</th>" for c in controllers)
    body = []
    for s in scenarios:
        tds = [f"<td>{_e(s)}</td>"]
        for c in controllers:
            x = cells.get((s, c))
            if x is None:
                tds.append(_cell("–", "num"))
                continue
            inner = _e(_num(x["rms"]) if math.isfinite(x["rms"]) else "n/a")
            if x["best"]:
                inner += ' <span class="ratio">best</span>'
            elif math.isfinite(x["ratio"]):
                r = x["ratio"]  # 3 digits, never an exponent: ×0.0123, ×1.8, ×1316
                ratio = f"{r:.3g}" if 1e-3 <= r < 1e3 else (f"{r:.0f}" if r >= 1e3 else f"{r:.1e}")
                inner += f' <span class="ratio">(×{ratio})</span>'
            if x["status"] != "ok":
                inner += f' <span class="status">{_e(x["status"] or "no status")}</span>'
            cls = "num" + (" best" if x["best"] else "") + (" warn" if x["status"] != "ok" else "")
            tds.append(_cell(inner, cls))
        body.append("<tr>" + "".join(tds) + "</tr>")
    return _table(body, head)


def _comparison_section(d: Path) -> str:
    header, rows = rundir.read_comparison(d / rundir.COMPARISON)
    files = " · ".join(f'<a href="{n}">{n}</a>' for n in (rundir.COMPARISON, "comparison.md")
                       if (d / n).is_file())
    parts = ["<h2>Comparison</h2>"]
    if "rms_error_rad" in header:
        parts += ["<h3>RMS tracking error over the window [rad]</h3>", _pivot_table(rows),
                  '<p class="muted">A row per scenario, a column per controller. In brackets: '
                  "the ratio to the best of the scenario, the lowest RMS among the deployable "
                  "controllers whose run was ok or chattering (highlighted); an upper bound is "
                  "fed what the arm cannot measure and is never the best. In red: the status "
                  f"of a run that was not ok. All columns: {files}.</p>"]
    else:
        parts.append(f'<p class="muted">{rundir.COMPARISON} has no rms_error_rad column. '
                     f"All columns: {files}.</p>")
    from_metrics = [c for c in rundir.COMPARISON_METRICS if c in header]
    charts = [m for m in from_metrics if (d / f"comparison_{m}.png").is_file()]
    if charts:
        parts.append("<h3>Charts</h3>")
    for m in charts:
        png = d / f"comparison_{m}.png"
        parts.append(f"<figure>{_img(png, m)}<figcaption><code>{_e(m)}</code>: one group per "
                     f"scenario, one bar per controller"
                     f"{' (log scale)' if m in ('rms_error_rad', 'max_error_rad') else ''}. "
                     f'File: <a href="{_e(png.name)}">PNG</a>.</figcaption></figure>')
    missing = [m for m in from_metrics if m not in charts]
    if missing:
        parts.append(f'<p class="muted">Charts not found for: {_e(", ".join(missing))} '
                     "(make them with <code>python3 -m hydroarc.plot DIR</code>).</p>")
    return "\n".join(parts)


# --------------------------------------------------------------------------- campaign

#: aggregate.csv columns shown, with their headings (rates and best as %).
AGGREGATE_COLUMNS = (
    ("scenario", "scenario"), ("controller", "controller"), ("n", "n"), ("failed", "failed"),
    ("diverged", "diverged"), ("unstable", "unstable"), ("safe_state", "safe state"),
    ("saturated", "saturated"), ("chattering", "chattering"),
    ("failure_rate", "failure rate"), ("chattering_rate", "chattering rate"),
    ("rms_median", "median RMS [rad]"), ("rms_median_ci", "95 % CI of median"),
    ("rms_p90", "p90 RMS"), ("rms_p95", "p95 RMS"), ("rms_p95_ci", "95 % CI of p95"),
    ("rms_p99", "p99 RMS"), ("rms_worst", "worst RMS"), ("max_median", "median max [rad]"),
    ("max_p95", "p95 max"), ("max_worst", "worst max"), ("best", "best"),
)


def _float(raw: str | None) -> float:
    try:
        return float(raw) if raw not in (None, "") else math.nan
    except ValueError:
        return math.nan


def _aggregate_table(d: Path) -> str:
    path = d / rundir.AGGREGATE
    if not path.is_file():
        return f'<p class="muted">{rundir.AGGREGATE} not found.</p>'
    _, rows = rundir.read_aggregate(path)
    # lowest median and p95 RMS of each scenario among the deployable controllers
    best: set[tuple[int, str]] = set()
    for col in ("rms_median", "rms_p95"):
        per: dict[str, tuple[float, int]] = {}
        for i, r in enumerate(rows):
            v = _float(r.get(col))
            if r.get("upper_bound") == "1" or not math.isfinite(v):
                continue
            if r["scenario"] not in per or v < per[r["scenario"]][0]:
                per[r["scenario"]] = (v, i)
        best |= {(i, col) for _, i in per.values()}
    head = "".join(f"<th>{_e(h)}</th>" for _, h in AGGREGATE_COLUMNS)
    body = []
    for i, r in enumerate(rows):
        cells = []
        for col, _ in AGGREGATE_COLUMNS:
            cls = "num"
            if col == "controller":
                text = r.get(col, "") + (" (upper bound)" if r.get("upper_bound") == "1" else "")
                cls = ""
            elif col == "scenario":
                text, cls = r.get(col, ""), ""
            elif col.endswith("_ci"):
                lo, hi = _float(r.get(col[:-3] + "_ci_lo")), _float(r.get(col[:-3] + "_ci_hi"))
                text = f"[{_num(lo)}, {_num(hi)}]"
            elif col in ("failure_rate", "chattering_rate", "best"):
                v = _float(r.get(col))
                text = f"{100 * v:.1f} %" if math.isfinite(v) else "–"
            else:
                raw = r.get(col, "")
                text = raw if col in ("n", "failed", "diverged", "unstable", "safe_state",
                                      "saturated", "chattering") \
                    else _num(_float(raw))
            if (i, col) in best:
                cls += " best"
            cells.append(_cell(_e(text), cls))
        warn = _float(r.get("failure_rate")) > 0 or (r.get("failed") not in ("0", "", None))
        tr = '<tr class="warn">' if warn else "<tr>"
        body.append(tr + "".join(cells) + "</tr>")
    return (_table(body, head) +
            '<p class="muted">Quantiles over the runs that did not fail (type 7; a diverged run '
            "counts as an infinite error); 95 % intervals: percentile bootstrap. failure rate = "
            "(diverged + unstable) / (n − failed). best: share of the samples in which the "
            "controller had the lowest RMS among the deployable controllers. Highlighted: lowest "
            "median and p95 RMS of each scenario (upper bound excluded). Rows in red: failures. "
            f'All columns: <a href="{rundir.AGGREGATE}">{rundir.AGGREGATE}</a>.</p>')


def _spec_summary(spec: dict[str, Any], summary: dict[str, Any]) -> str:
    c = spec.get("campaign", {}) if isinstance(spec, dict) else {}
    items = [
        ("base", c.get("base")), ("scenarios", ", ".join(map(str, summary.get("scenarios", [])))),
        ("controllers", ", ".join(map(str, summary.get("controllers", c.get("controllers", []))))),
        ("tuned gains", c.get("tuned") if c.get("tuned") != "" else "(defaults)"),
        ("samples", summary.get("samples", c.get("samples"))),
        ("seed", summary.get("seed", c.get("seed"))),
        ("set on every base", "; ".join(map(str, c.get("set", []))) or "–"),
        ("runs", summary.get("items")),
        ("status counts", ", ".join(f"{k} {v}" for k, v in summary.get("status", {}).items())),
        ("spec hash", summary.get("spec_hash")), ("program", summary.get("program")),
    ]
    rows = [f"<tr><td>{_e(k)}</td>" + _cell(_e(_num(v)), "num" if _is_number(v) else "") + "</tr>"
            for k, v in items if v is not None]
    parts = [_table(rows)]
    draws = spec.get("draw", []) if isinstance(spec, dict) else []
    if draws:
        drows = []
        for dr in draws:
            keys = dr.get("keys") or [dr.get("key")]
            dist = dr.get("dist", "")
            if dist == "choice":
                params = "values " + ", ".join(_num(v) for v in dr.get("values", []))
            elif dist == "normal":
                params = f"mean {_num(dr.get('mean'))}, std {_num(dr.get('std'))}"
                if "low" in dr or "high" in dr:
                    params += f", in [{_num(dr.get('low'))}, {_num(dr.get('high'))}]"
            else:
                params = f"[{_num(dr.get('low'))}, {_num(dr.get('high'))}]"
            if dr.get("relative"):
                how = "× the base value"
            else:
                sc, off = dr.get("scale", [1.0]), dr.get("offset", [0.0])
                how = ("offset " + ", ".join(map(_num, off)) + " + scale "
                       + ", ".join(map(_num, sc)) + " × the number")
            drows.append(f"<tr><td><code>{_e(dr.get('name', ''))}</code></td>"
                         f"<td>{_e(', '.join(map(str, keys)))}</td><td>{_e(dist)}</td>"
                         f"<td>{_e(params)}</td><td>{_e(how)}</td></tr>")
        parts.append("<h3>Drawn parameters</h3>" + _table(
            drows, "<th>column</th><th>keys</th><th>distribution</th><th>parameters</th>"
                   "<th>value of each key</th>"))
    return "\n".join(parts)


def _campaign_section(d: Path) -> tuple[str, str]:
    summary = rundir.read_summary(d / rundir.SUMMARY)
    spec_path = d / rundir.SPEC
    spec_text = spec_path.read_text(encoding="utf-8") if spec_path.is_file() else None
    spec = rundir.read_config(spec_path) if spec_text is not None else {}
    name = str(summary.get("campaign") or d.name)
    parts = [f"<h2>Campaign <q>{_e(name)}</q></h2>", _spec_summary(spec, summary)]
    if spec_text is not None:
        parts.append('<details><summary>Resolved spec (spec.toml)</summary>'
                     f"<pre>{_e(spec_text)}</pre></details>")
    parts += ["<h3>Statistics per scenario and controller (aggregate.csv)</h3>", _aggregate_table(d),
              "<h3>Figures</h3>"]
    scenarios = [str(s) for s in summary.get("scenarios", [])]
    draws = [str(dr.get("name")) for dr in spec.get("draw", []) if dr.get("name")]
    for scen in scenarios:
        parts.append(_figure(
            d, rundir.campaign_cdf_stem(scen), f"CDF of the RMS error, scenario '{scen}'",
            "Empirical CDF per controller (log x) over the runs that did not fail; a diverged run "
            "is an infinite error, so its curve stops below 1 (the arrow at the right edge gives "
            "their count); the legend counts diverged, unstable, chattering and failed runs."))
    for metric in rundir.CAMPAIGN_VS_DRAW_METRICS:
        for dr in draws:
            stem = rundir.campaign_vs_draw_stem(metric, dr)
            png = d / f"{stem}.png"
            if png.is_file():
                parts.append(f"<figure>{_img(png, stem)}<figcaption><b>{_e(metric)} against the "
                             f"drawn <code>{_e(dr)}</code>.</b> One colour per controller, one "
                             "marker per status (log y); diverged runs on the top edge, failed "
                             f'runs counted. File: <a href="{_e(png.name)}">PNG</a>.'
                             "</figcaption></figure>")
            else:
                parts.append(f'<p class="muted">{_e(png.name)} not found (make it with '
                             "<code>hydroarc plot DIR</code>).</p>")
    return name, "\n".join(parts)


def write_report(dir) -> Path:
    """Writes DIR/report.html for a run, comparison or campaign directory; returns its path.

    Embeds the figures already in DIR (see hydroarc.plot). Raises
    FileNotFoundError if DIR holds neither timeseries.csv, comparison.csv nor a campaign.
    """
    d = Path(dir)
    run, comp, camp = rundir.is_run_dir(d), rundir.is_comparison_dir(d), rundir.is_campaign_dir(d)
    if not (run or comp or camp):
        raise FileNotFoundError(
            f"{d}: neither {rundir.TIMESERIES}, {rundir.TIMESERIES_H5}, {rundir.COMPARISON} "
            f"nor a campaign ({rundir.SUMMARY} and {rundir.RUNS} or {rundir.RUNS_H5})")
    sections, title = [], "hydroarc report"
    if camp:
        name, sec = _campaign_section(d)
        title = f"hydroarc campaign — {name}"
        sections.append(sec)
    if run:
        scenario, sec = _run_section(d)
        title = f"hydroarc run — {scenario}"
        sections.append(sec)
    if comp:
        sections.append(_comparison_section(d))
        if not run:
            title = f"hydroarc comparison — {d.name}"
    doc = _page(title, d.name, sections)
    return rundir.write_text_atomic(d / REPORT, doc)
