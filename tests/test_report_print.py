r"""Reports a lecturer prints as they are: every formula whole on the page, no scrollbar, numbered pages.

The formulas of the reports are broken over lines where they are wider than the page's text column
(present/fitting.py).  Checked here:

* a broken formula is the formula: the report's text is the same with and without the breaking,
  and each formula's lines and displays, joined again, are the unbroken formula -- by
  :func:`kinsolve.present.joining.joined`, and for a formula set as one display also by a reading of
  its own that only drops the markup the breaking adds;
* in headless Chromium, laid out for print at the width of A4's text column, no display formula
  of any bundled report (the committed ``reports/``, and the Stanford arm's statics and the PUMA 560
  Jacobian made afresh) is wider than the column; print has no scrollbar (on screen only a
  sideways one, where a formula is wider than the window); headings and lead-ins keep with what
  follows;
* a printed PDF has A4 pages (595 x 842 pt; Letter with ``--paper letter``), each with its number
  and the report's title in its footer, and no page ends with a heading or "At the configuration:".

The browser and PDF tests skip, saying why, without Chromium or poppler (tests/needs.py).
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
import sympy
from hypothesis import given, settings, strategies as st

from kinsolve.app.report import build_report
from kinsolve.present import fitting
from kinsolve.present.fitting import PAGE, WIDTH, fit
from kinsolve.present.html import MARGINS, mathml, page_style, render_page
from kinsolve.present.joining import joined, normal
from kinsolve.present.notation import latex
from kinsolve.present.texwidth import height, width
from tests.conftest import ROOT
from tests.needs import found, needs
from tests.test_report_cli import run

PROBLEMS = sorted((ROOT / "problems").glob("*.yaml")) + [ROOT / "problems/robots/stanford_statics.yaml",
                                                          ROOT / "problems/robots/puma560_jacobian.yaml"]
DISPLAY = re.compile(r"^\$\$\n(.*?)\n\$\$$", re.M | re.S)


# --- a broken formula is the formula ----------------------------------------------------------------

@pytest.fixture(scope="module")
def reports(tmp_path_factory) -> dict[str, tuple[str, str]]:
    """{stem: (the key's Markdown as written, the same with no formula broken)}."""
    folder = tmp_path_factory.mktemp("md")
    out = {}
    for path in PROBLEMS:
        broken = build_report(path, folder, pictures=False, audience="key")
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(fitting, "fit", lambda tex, budget=WIDTH: [tex])
            whole = build_report(path, folder, pictures=False, audience="key", solutions=broken.solutions)
        out[path.stem] = broken.markdown, whole.markdown
    return out


def pieces(markdown: str) -> list[tuple[str, object]]:
    """The report as ('text', line) and ('math', [display, …]) -- consecutive displays together."""
    out: list[tuple[str, object]] = []
    for k, part in enumerate(DISPLAY.split(markdown)):
        if k % 2:
            if out and out[-1][0] == "math":
                out[-1][1].append(part)
            else:
                out.append(("math", [part]))
        else:
            out += [("text", line) for line in part.split("\n") if line.strip()]
    return out


def markup_dropped(tex: str) -> str:
    r"""A formula without what the breaking adds -- ``aligned`` and every ``&``, ``\\`` and ``\quad``
    (a matrix's own ``&`` and ``\\`` go too, on both sides), ``\Bigl(``/``\Bigr)`` as ``\left(``/``\right)``
    -- and without spaces."""
    tex = re.sub(r"\\(?:begin|end)\{aligned\}|\\quad|&|\\\\", "", tex)
    return re.sub(r"\s+", "", tex.replace(r"\Bigl(", r"\left(").replace(r"\Bigr)", r"\right)"))


def formulas(broken: list[str], whole: list[str]) -> list[tuple[list[str], str]]:
    """Pair each unbroken display with the run of broken displays that sets it."""
    pairs, k = [], 0
    for formula in whole:
        for end in range(k + 1, len(broken) + 1):
            try:
                if normal(joined(broken[k:end])) == normal(formula):
                    break
            except ValueError:
                continue
        else:
            raise AssertionError(f"no run of displays from {broken[k][:80]!r} joins to {formula[:80]!r}")
        pairs.append((broken[k:end], formula))
        k = end
    assert k == len(broken), f"displays left over: {broken[k][:80]!r}"
    return pairs


def test_a_broken_formula_is_the_formula(reports):
    changed = 0
    for stem, (broken, whole) in reports.items():
        ours, theirs = pieces(broken), pieces(whole)
        assert [p for p in ours if p[0] == "text"] == [p for p in theirs if p[0] == "text"], stem
        for (_, displays), (_, originals) in zip([p for p in ours if p[0] == "math"],
                                                 [p for p in theirs if p[0] == "math"]):
            for run_of, formula in formulas(displays, originals):
                if run_of != [formula]:
                    changed += 1
                if len(run_of) == 1:
                    assert markup_dropped(run_of[0]) == markup_dropped(formula), (stem, run_of[0][:120])
    assert changed > 40                     # the Stanford arm's and the PUMA's long formulas were broken


def test_every_display_fits_the_column_by_the_estimate(reports):
    for stem, (broken, _) in reports.items():
        for tex in DISPLAY.findall(broken):
            assert width(tex) <= WIDTH + 1e-9, (stem, tex[:120])
            assert height(tex) <= PAGE, (stem, tex[:120])


def test_the_pairing_has_teeth():
    """A display that drops a term, or swaps two, joins to no formula of the report."""
    tex = r"\tau_{1} = " + " + ".join(f"a_{{{k}}} s_{{{k}}}" for k in range(1, 30))
    broken = fit(tex)
    assert len(broken) == 1 and broken[0] != tex
    for wrong in (broken[0].replace(" + a_{7} s_{7}", ""), broken[0].replace("a_{7} s_{7}", "a_{8} s_{7}")):
        with pytest.raises(AssertionError):
            formulas([wrong], [tex])
        assert markup_dropped(wrong) != markup_dropped(tex)


S = sympy.symbols("theta1:7")
FACTORS = [sympy.sin(q) for q in S] + [sympy.cos(q) for q in S] + list(sympy.symbols("d3 a2 F1 N2"))


@st.composite
def sums(draw, depth: int = 0):
    """Random sums of products of joint sines and cosines, lengths and loads, as the propagation
    writes them: some terms a product with a bracketed sum (two levels deep at most)."""
    terms = []
    for _ in range(draw(st.integers(2, 5 if depth else 12))):
        term = sympy.Rational(draw(st.integers(-12, 12)) or 1, draw(st.sampled_from([1, 2, 5, 10, 1000])))
        for factor in draw(st.lists(st.sampled_from(FACTORS), min_size=1, max_size=3)):
            term *= factor
        if depth < 2 and draw(st.integers(0, 3)) == 0:
            term *= draw(sums(depth + 1))
        terms.append(term)
    return sympy.Add(*terms)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(sums(), st.floats(20, 40), st.booleans())
def test_any_sum_broken_to_any_width_is_the_same_formula(expression, budget, vector):
    label = "{}^{0}n_{0}" if vector else r"\tau_{1}"
    tex = f"{label} = " + latex(sympy.Matrix([expression, expression / 3, 1]) if vector else expression,
                                dict(enumerate(S, 1)))
    displays = fit(tex, budget)
    assert normal(joined(displays)) == normal(tex)
    assert max(width(d) for d in displays) <= budget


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


# --- in Chromium ------------------------------------------------------------------------------------

SIDE_MM = float(MARGINS.split()[1].removesuffix("mm"))
COLUMN_PX = (210 - 2 * SIDE_MM) / 25.4 * 96              # A4 is 210 mm wide; CSS has 96 px to the inch
MEASURE = r"""(() => {
  const body = document.body, style = getComputedStyle(body), box = body.getBoundingClientRect();
  const left = box.left + parseFloat(style.paddingLeft), right = box.right - parseFloat(style.paddingRight);
  const wide = [], scrolling = [], loose = [];
  for (const m of document.querySelectorAll('math[display="block"]')) {
    let l = Infinity, r = -Infinity;
    for (const e of [m, ...m.querySelectorAll('*')]) {
      const b = e.getBoundingClientRect();
      if (b.width > 0) { l = Math.min(l, b.left); r = Math.max(r, b.right); }
    }
    if (l < left - 0.5 || r > right + 0.5) wide.push([Math.round(r - l), m.textContent.slice(0, 70)]);
    if (getComputedStyle(m).overflowX !== 'visible') scrolling.push(m.textContent.slice(0, 70));
  }
  const leads = [...document.querySelectorAll('h2, h3, h4, p')].filter(e => e.tagName !== 'P' ||
      (!e.querySelector('math[display="block"]') && e.nextElementSibling &&
       e.nextElementSibling.querySelector(':scope > math[display="block"]')));
  for (const e of leads) if (getComputedStyle(e).breakAfter !== 'avoid') loose.push(e.textContent.slice(0, 70));
  return {column: right - left, count: document.querySelectorAll('math[display="block"]').length,
          wide, scrolling, loose, leads: leads.length};
})()"""


def _pages(folder: Path) -> list[Path]:
    committed = sorted((ROOT / "reports").glob("*.html")) + sorted((ROOT / "reports").glob("*/*.html"))
    fresh = []
    for path in PROBLEMS[-2:]:
        report = build_report(path, folder, fmt="html", audience="key")
        fresh.append(folder / report.file)
        fresh[-1].write_text(report.markdown, encoding="utf-8")
    return committed + fresh


ON_SCREEN = r"""[...document.querySelectorAll('math[display="block"]')].map(m => {
  const style = getComputedStyle(m); return style.overflowX + ' ' + style.overflowY; })"""


def _measured(pages: list[Path]) -> tuple[dict[str, dict], list[str]]:
    """Each page's measures laid out for print; and how the first page's formulas overflow on screen."""
    from kinsolve.app.devtools import Browser
    out = {}
    with Browser(found("chromium")) as chromium:
        for page in pages:
            chromium.open(page.as_uri(), width=round(COLUMN_PX), media="print")
            name = page.relative_to(ROOT).as_posix() if page.is_relative_to(ROOT) else page.name
            out[name] = chromium.evaluate(MEASURE)
        chromium.open(pages[-1].as_uri(), width=800, media="screen")
        return out, chromium.evaluate(ON_SCREEN)


@pytest.mark.slow
@needs("laying out the HTML reports for print", "chromium", "font")
def test_no_formula_is_wider_than_the_text_column_of_a4(tmp_path):
    pages = _pages(tmp_path)
    too_wide = tmp_path / "too_wide.html"          # the check has teeth: an unbroken long formula
    long = r"\tau_{1} = " + " + ".join(f"\\frac{{1337 s_{{{k}}} c_{{{k + 1}}}}}{{10000}}" for k in range(1, 13))
    too_wide.write_text(render_page(f"# A long formula\n\n$$\n{long}\n$$\n", {}, title="t"), encoding="utf-8")
    measured, on_screen = _measured([too_wide] + pages)
    assert measured.pop("too_wide.html")["wide"]
    assert on_screen and set(on_screen) == {"auto hidden"}     # on screen a wide one scrolls sideways, no bar beside it
    assert len(measured) >= 30 and sum(m["count"] for m in measured.values()) > 400
    for name, m in measured.items():
        assert abs(m["column"] - COLUMN_PX) < 1, (name, m["column"])
        assert not m["wide"], f"{name}: wider than the {COLUMN_PX:.0f} px column: {m['wide']}"
        assert not m["scrolling"], f"{name}: a formula that scrolls in print: {m['scrolling'][:3]}"
        assert not m["loose"], f"{name}: may end a page: {m['loose'][:3]}"
    assert sum(m["leads"] for m in measured.values()) > 300


def test_the_teeth_page_is_too_wide_by_the_estimate_too():
    long = r"\tau_{1} = " + " + ".join(f"\\frac{{1337 s_{{{k}}} c_{{{k + 1}}}}}{{10000}}" for k in range(1, 13))
    assert width(long) > 2 * WIDTH and "<math" in mathml(long, True)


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
