"""HTML and PDF reports: self-contained pages with MathML and inline SVG, checked in a headless Chromium.

The screenshot test renders the pages of p01 and of the PUMA 560 Jacobian in Chromium, as a
reader would see them, and checks that something was drawn (pixel variance) and that the
page's maths converted without error nodes.  Without Chromium on PATH it and the PDF test are
skipped, saying so (``tests/needs.py``), and so is it without a font for the pages' text; `.ci/run`
installs the Debian package (and the font it recommends), so CI runs them.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from kinsolve.app.report import build_report, write_reports
from tests.conftest import LIBRARY, ROOT
from tests.needs import found, needs
from tests.test_report_cli import run

PAGES = {"p01": ROOT / "problems/p01.yaml", "puma560_jacobian": ROOT / "problems/robots/puma560_jacobian.yaml"}


@pytest.fixture(scope="module")
def pages(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("html")
    write_reports([build_report(path, out, fmt="html", audience="key") for path in PAGES.values()], out)
    return out


def math_errors(page: str) -> list[str]:
    """MathML error nodes, LaTeX the converter left untranslated (a backslash command), formulas it refused."""
    errors = re.findall(r"<merror.*?</merror>", page, re.S)
    for math in re.findall(r"<math.*?</math>", page, re.S):
        errors += [f"untranslated {c} in {math[:120]}" for c in re.findall(r"\\[A-Za-z]+", math)]
    errors += re.findall(r'<code class="tex">.*?</code>', page)
    return errors


def test_the_error_check_has_teeth():
    from kinsolve.present.html import mathml
    assert math_errors(mathml(r"\foo x", False)) and not math_errors(mathml(r"{}^{3}_{4}R\,s_{23}", True))


def test_pages_are_self_contained(pages):
    assert sorted(p.name for p in pages.iterdir()) == ["index.html", "p01.html", "puma560_jacobian.html"]
    for name in PAGES:
        page = (pages / f"{name}.html").read_text()
        assert page.startswith("<!DOCTYPE html>") and "<script" not in page.lower()
        assert not re.search(r'(src|href)="(https?:)?//', page)          # nothing fetched from a network
        assert not re.search(r"<img\b", page) and page.count("<svg") >= 1   # pictures inline, as SVG
        assert page.count("<math") > 50 and not math_errors(page)
    index = (pages / "index.html").read_text()
    assert 'href="p01.html"' in index and 'href="puma560_jacobian.html"' in index


def test_text_from_files_is_escaped(tmp_path):
    problem = re.sub(r"^title: .*$", lambda m: 'title: "<script>alert(1)</script> & [x](javascript:y) $\\\\foo$ \\u202e"',
                     (ROOT / "problems/p01.yaml").read_text(), count=1, flags=re.M)
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "evil.yaml").write_text(problem)
    page = build_report(tmp_path / "evil.yaml", tmp_path, fmt="html").markdown
    assert "<script>" not in page and "&lt;script&gt;alert(1)&lt;/script&gt; &amp;" in page
    assert "[x](javascript:y)" in page and 'href="javascript' not in page      # shown as written, no link
    assert not math_errors(page)                          # the title's $…$ stays text, not maths
    assert "\u202e" not in page and "\\u202e" in page      # a control character is shown, not obeyed


def _screenshot(page: Path, png: Path) -> np.ndarray:
    import matplotlib.image
    command = [found("chromium"), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               f"--user-data-dir={png.parent / 'profile'}", "--window-size=1000,1600", f"--screenshot={png}",
               page.as_uri()]
    subprocess.run(command, capture_output=True, timeout=120)
    assert png.is_file(), "Chromium wrote no screenshot"
    return matplotlib.image.imread(png)


@needs("rendering the HTML reports", "chromium", "font")
@pytest.mark.parametrize("name", list(PAGES))
def test_chromium_renders_the_html_report(pages, tmp_path, name):
    pixels = _screenshot(pages / f"{name}.html", tmp_path / f"{name}.png")
    grey = pixels[..., :3].mean(axis=-1)
    assert grey.shape == (1600, 1000) and float(grey.var()) > 1e-3       # not blank
    assert float((grey < 0.5).mean()) > 0.01                                # text and pictures were drawn
    blank = _screenshot(_blank(tmp_path), tmp_path / "blank.png")[..., :3].mean(axis=-1)
    assert float(blank.var()) < 1e-6                                        # the measure tells a blank page


def _blank(folder: Path) -> Path:
    page = folder / "blank.html"
    page.write_text("<!DOCTYPE html><html><body></body></html>")
    return page


@needs("printing a PDF report", "chromium")
def test_pdf_is_printed_by_chromium(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run("report", str(ROOT / "problems/p01.yaml"), "-o", "out", "--format", "pdf")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out/p01.pdf").read_bytes().startswith(b"%PDF")


def test_pdf_without_chromium_says_so(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("PATH", str(tmp_path))
    result = run("report", str(ROOT / "problems/p01.yaml"), "-o", "out", "--format", "pdf")
    assert result.exit_code == 2 and "headless Chromium" in result.output and "apt-get install chromium" in result.output
    assert not (tmp_path / "out").exists()
