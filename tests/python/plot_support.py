"""What the figure and report tests share (test_plot.py, test_compare_plot.py,
test_traces.py): the command line, and checks of PNG files and reports.
"""

from __future__ import annotations

import base64
import html.parser
import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np

from support import REPO  # noqa: E402  (tests/python on sys.path)
PYDIR = REPO / "python"
sys.path.insert(0, str(PYDIR))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from hydroarc import compare_plot, plot, report  # noqa: E402

RUN_PX = (round(plot.RUN_FIGSIZE_IN[0] * plot.DPI), round(plot.RUN_FIGSIZE_IN[1] * plot.DPI))
CMP_PX = (round(compare_plot.COMPARISON_FIGSIZE_IN[0] * plot.DPI),
          round(compare_plot.COMPARISON_FIGSIZE_IN[1] * plot.DPI))
RUN_FILES = ("fig2_tracking.png", "fig2_tracking.svg", "fig3_estimates.png",
             "fig3_estimates.svg", "report.html")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------- helpers


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(PYDIR)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env["MPLBACKEND"] = "Agg"
    return subprocess.run([sys.executable, "-m", "hydroarc.plot", *args], env=env,
                          cwd=cwd or REPO, capture_output=True, text=True, timeout=300)


def png_size(path_or_bytes) -> tuple[int, int]:
    data = path_or_bytes if isinstance(path_or_bytes, bytes) else Path(path_or_bytes).read_bytes()[:32]
    assert data[:8] == PNG_SIGNATURE, "not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def load_rgb(path: Path) -> np.ndarray:
    img = matplotlib.image.imread(path)  # float in [0, 1], H x W x (3|4)
    return img[..., :3]


def colored_mask(rgb: np.ndarray) -> np.ndarray:
    """Pixels of a clearly coloured line (not white, grey grid, black text, or light shading)."""
    return (rgb.max(axis=2) - rgb.min(axis=2)) > 0.3


def assert_not_blank(rgb: np.ndarray) -> None:
    gray = rgb.mean(axis=2)
    assert gray.std() > 0.05, f"image looks blank (std {gray.std():.4f})"
    assert (gray < 0.9).mean() > 0.01, "almost no ink"


def assert_axes_have_data(fig: Figure, rgb: np.ndarray, min_span: float = 0.6) -> None:
    """Each axes' interior (from the in-process figure's layout) holds coloured curve
    pixels spread over at least min_span of its width."""
    fig.canvas.draw()
    height = rgb.shape[0]
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert axes
    for ax in axes:
        bb = ax.get_window_extent()
        x0, x1 = int(bb.x0) + 3, int(bb.x1) - 3
        r0, r1 = height - int(bb.y1) + 3, height - int(bb.y0) - 3
        region = rgb[r0:r1, x0:x1]
        assert region.size, f"empty axes region for {ax.get_title(loc='left')!r}"
        mask = colored_mask(region)
        assert mask.sum() > 200, f"no data drawn in axes {ax.get_title(loc='left')!r}"
        cols = np.flatnonzero(mask.any(axis=0))
        span = (cols.max() - cols.min()) / region.shape[1]
        assert span >= min_span, f"data of {ax.get_title(loc='left')!r} spans only {span:.0%}"


class HtmlCollector(html.parser.HTMLParser):
    VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta",
            "source", "track", "wbr"}

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[str] = []
        self.errors: list[str] = []
        self.imgs: list[dict] = []
        self.hrefs: list[str] = []
        self.tags: list[str] = []
        self.doctype = None
        self.text: list[str] = []

    def handle_decl(self, decl):
        self.doctype = decl

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        if tag == "img":
            self.imgs.append(a)
        if "href" in a:
            self.hrefs.append(a["href"])
        if tag in ("script", "link", "iframe", "object", "embed"):
            self.errors.append(f"unexpected <{tag}>")
        if "src" in a and tag != "img":
            self.errors.append(f"<{tag} src=...>")
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in self.VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in self.VOID:
            self.errors.append(f"end tag for void <{tag}>")
        elif not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes <{self.stack[-1] if self.stack else None}>")
        else:
            self.stack.pop()

    def handle_data(self, data):
        self.text.append(data)


def check_report(d: Path) -> HtmlCollector:
    """report.html: valid-looking HTML5, embedded PNGs decode, local links resolve."""
    path = d / report.REPORT
    assert path.is_file()
    text = path.read_text(encoding="utf-8")
    assert text.lstrip().lower().startswith("<!doctype html>")
    p = HtmlCollector()
    p.feed(text)
    p.close()
    assert p.doctype and p.doctype.lower() == "doctype html"
    assert not p.errors, p.errors
    assert not p.stack, f"unclosed tags {p.stack}"
    for tag in ("html", "head", "title", "body", "meta"):
        assert tag in p.tags
    assert "http://" not in text and "https://" not in text, "external resource"
    assert p.imgs, "no figures embedded"
    for img in p.imgs:
        src = img.get("src", "")
        assert src.startswith("data:image/png;base64,"), src[:40]
        data = base64.b64decode(src.split(",", 1)[1], validate=True)
        assert data[:8] == PNG_SIGNATURE
        png_size(data)
        assert img.get("alt"), "img without alt text"
    for href in p.hrefs:
        assert not href.startswith(("http:", "https:", "//")), href
        if href.startswith(("#", "data:")):
            continue
        assert (d / href).is_file(), f"broken link {href}"
    return p


def no_temporaries(d: Path) -> None:
    left = [p.name for p in d.iterdir() if p.name.endswith(".tmp")]
    assert not left, f"temporary files left: {left}"
