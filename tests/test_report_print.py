r"""Reports a lecturer prints as they are: A4 or Letter pages, each numbered, and no scrollbar in print.

Checked here: the page's style scrolls no formula in print (on screen only a sideways one) and
names its paper; ``--paper`` is for pages (html, pdf), not Markdown; a printed PDF has A4 pages
(595 x 842 pt; Letter with ``--paper letter``), each with its number and the report's title in its
footer, and no page ends with a heading or "At the configuration:".  The PDF test skips, saying
why, without Chromium or poppler (tests/needs.py).
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from kinsolve.present.html import page_style
from tests.conftest import ROOT
from tests.needs import found, needs
from tests.test_report_cli import run


# --- the page's style ------------------------------------------------------------------------------

def test_print_has_no_scrollbar_and_a_paper_size():
    style = page_style()
    printed = re.search(r"@media print \{(.*?)\n\}", style, re.S).group(1)
    assert "overflow" not in printed
    scrolling = [m.start() for m in re.finditer(r"overflow-x: auto", style)]
    screen = [(m.start(), m.end()) for m in re.finditer(r"@media screen \{[^}]*\}", style)]
    assert scrolling and all(any(a < at < b for a, b in screen) for at in scrolling)    # on screen only
    assert "@page { size: A4;" in style and "@page { size: letter;" in page_style("letter")


def test_paper_is_for_pages(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    p01 = str(ROOT / "problems/p01.yaml")
    refused = run("report", p01, "-o", "md", "--paper", "letter")
    assert refused.exit_code == 2 and "--paper" in refused.output and not (tmp_path / "md").exists()
    assert run("report", p01, "-o", "html", "--format", "html", "--paper", "letter").exit_code == 0
    assert "@page { size: letter;" in (tmp_path / "html/p01.html").read_text()
    assert "@page { size: letter;" in (tmp_path / "html/index.html").read_text()
    assert run("report", p01, "-o", "a4", "--format", "html").exit_code == 0
    assert "@page { size: A4;" in (tmp_path / "a4/p01.html").read_text()


# --- printed --------------------------------------------------------------------------------------

def _page_sizes(pdf: Path) -> list[tuple[float, float]]:
    info = subprocess.run([found("poppler").replace("pdftotext", "pdfinfo"), "-f", "1", "-l", "9999", str(pdf)],
                          capture_output=True, text=True, timeout=60).stdout
    return [(float(w), float(h)) for w, h in re.findall(r"Page\s+\d+ size:\s+([\d.]+) x ([\d.]+) pts", info)]


def _text(pdf: Path, page: int, top: float, bottom: float, page_width: float) -> str:
    """The text of a band of a page, ``top`` to ``bottom`` in pt from the page's top."""
    command = [found("poppler"), "-layout", "-f", str(page), "-l", str(page), "-x", "0", "-y", str(round(top)),
               "-W", str(round(page_width)), "-H", str(round(bottom - top)), str(pdf), "-"]
    return subprocess.run(command, capture_output=True, text=True, timeout=60).stdout


LEAD_INS = re.compile(r"^(?:At the configuration:|With the given values:|\d+\.\s.*|Given|Problem|Notation|Result|"
                      r"Answer key|Link transforms|Solution step by step|Velocity propagation|Force propagation|"
                      r"Geometric|Intermediate quantities)$")


@pytest.mark.slow
@needs("printing the reports and reading the pages back", "chromium", "poppler")
@pytest.mark.parametrize("paper, size", [("a4", (595, 842)), ("letter", (612, 792))])
def test_every_printed_page_has_its_number_and_the_title(tmp_path, monkeypatch, paper, size):
    monkeypatch.chdir(tmp_path)
    stanford = ROOT / "problems/robots/stanford_statics.yaml"
    args = ["report", str(stanford), "-o", "out", "--format", "pdf"] + (["--paper", paper] if paper != "a4" else [])
    assert run(*args).exit_code == 0
    pdf = tmp_path / "out/stanford_statics.pdf"
    sizes = _page_sizes(pdf)
    assert len(sizes) > 5 and all(abs(w - size[0]) < 1 and abs(h - size[1]) < 1 for w, h in sizes), sizes
    footer = (size[1] - 20 / 25.4 * 72, size[1])                    # the bottom margin, 20 mm
    for page in range(1, len(sizes) + 1):
        text = " ".join(_text(pdf, page, *footer, size[0]).split())
        assert f"page {page} of {len(sizes)}" in text, (page, text)
        assert "Stanford arm — joint loads from a wrist sensor, and a rotated tool" in text, (page, text)
        if page < len(sizes):
            body = [line.strip() for line in _text(pdf, page, 0, footer[0], size[0]).splitlines() if line.strip()]
            assert not LEAD_INS.match(body[-1]), f"page {page} ends with {body[-1]!r}"
