r"""HTML reports: the Markdown report as one self-contained page, the maths as MathML, pictures as SVG.

A page is made from the very Markdown :mod:`kinsolve.present.markdown` writes, so both formats
say the same: its maths (``$…$`` and ``$$…$$``) is taken out first and converted to MathML with
``latex2mathml``; the rest is rendered by ``markdown-it`` (CommonMark and tables) with raw HTML
off -- every character of text from a file reaches the page HTML-escaped, and the Markdown
escapes keep it from becoming markup; each picture's ``<img>`` is replaced by the picture itself
as inline SVG.  The page needs no JavaScript, no style sheet and no network: browsers render
MathML natively (Chromium from version 109, Firefox, Safari), and a printed page is a PDF.

>>> page = render_page("<!-- kinsolve report {} -->\n# A <b> title\n\n$$\n{}^{3}f_{3} = 0\n$$\n", {}, title="A <b>")
>>> "<title>A &lt;b&gt;</title>" in page, "<h1>A &lt;b&gt; title</h1>" in page, 'display="block"' in page
(True, True, True)
"""
from __future__ import annotations

import re
from typing import Mapping

from .escape import xml_text

MATH_TOKEN = "KSMATH{}X"                       # a placeholder markdown-it leaves alone
_DISPLAY_RE = re.compile(r"^\$\$\n(.*?)\n\$\$$", re.MULTILINE | re.DOTALL)
_INLINE_RE = re.compile(r"(?<![\\$])\$(?!\$)((?:[^$\\\n]|\\.)+?)(?<!\\)\$")
_TOKEN_RE = re.compile(r"KSMATH(\d+)X")
_IMAGE_RE = re.compile(r'<p><img src="([^"]*)" alt="[^"]*" /></p>')

PAPERS = {"a4": "A4", "letter": "letter"}       # --paper: the CSS page size
# top, sides, bottom: the side margins leave A4 a text column of 174 mm (present/fitting.py's WIDTH),
# the bottom one room for the footer with the page number (app/printing.py)
MARGINS = "18mm 18mm 20mm"
STYLE = """
body { font-family: "DejaVu Sans", "Helvetica", "Arial", sans-serif; max-width: 56rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.5; color: #1a1a1a; }
math { font-size: 1.1em; font-family: "DejaVu Math TeX Gyre", "STIX Two Math", "Latin Modern Math",
       "Cambria Math", math; }
math[display="block"] { margin: 0.8em 0; }
/* on screen a formula wider than the window scrolls sideways; the padding holds the ink of tall brackets */
@media screen { math[display="block"] { overflow-x: auto; overflow-y: hidden; padding: 0.3em 0; } }
/* the lines of a broken formula (split, from aligned): MathML Core ignores columnalign and columnspacing */
mtable[columnspacing="0em"] > mtr > mtd { padding-left: 0; padding-right: 0; }
mtd[columnalign="left"] { text-align: left; }
mtd[columnalign="right"] { text-align: right; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; }
figure.picture { margin: 1em 0; }
figure.picture svg { max-width: 100%; height: auto; }
blockquote { border-left: 4px solid #ccc; margin: 1em 0; padding: 0.1em 1em; color: #333; }
code { background: #f3f3f3; padding: 0 0.2em; }
@media print {
  body { max-width: none; margin: 0; padding: 0; }
  figure.picture, math[display="block"], tr { break-inside: avoid; }
  /* a heading, a step's label, "At the configuration:" and a picture stay with what follows */
  h1, h2, h3, h4, figure.picture { break-after: avoid; }
  p:not(:has(> math[display="block"])):has(+ p > math[display="block"]) { break-after: avoid; }
}
"""


def _parser():
    from markdown_it import MarkdownIt
    return MarkdownIt("commonmark", {"html": False}).enable("table")


def mathml(tex: str, display: bool) -> str:
    """LaTeX -> MathML (``display``: a block).  A formula the converter cannot read is shown as
    its LaTeX source in a ``<code class="tex">`` rather than as something it does not say."""
    from latex2mathml.converter import convert
    # latex2mathml knows amsmath's split, not aligned: the same pairs of columns, right and left aligned
    tex = tex.replace(r"\begin{aligned}", r"\begin{split}").replace(r"\end{aligned}", r"\end{split}")
    try:
        converted = convert(tex, display="block" if display else "inline")
    except Exception:                       # noqa: BLE001 - any converter failure shows the source
        return f'<code class="tex">{xml_text(tex)}</code>'
    # a matrix's brackets grow with it, as \left( \right) do
    return converted.replace("<mo>&#x00028;</mo><mtable>", f"<mo {_FENCE}\"prefix\">&#x00028;</mo><mtable>") \
        .replace("</mtable><mo>&#x00029;</mo>", f"</mtable><mo {_FENCE}\"postfix\">&#x00029;</mo>")


_FENCE = 'stretchy="true" fence="true" form='


def _take_math(markdown: str) -> tuple[str, list[tuple[str, bool]]]:
    """The Markdown with every formula replaced by a placeholder, and the formulas in order."""
    formulas: list[tuple[str, bool]] = []

    def keep(tex: str, display: bool) -> str:
        formulas.append((tex, display))
        return MATH_TOKEN.format(len(formulas) - 1)

    markdown = _DISPLAY_RE.sub(lambda m: keep(m.group(1), True), markdown)
    markdown = _INLINE_RE.sub(lambda m: keep(m.group(1).replace(r"\vert ", "|"), False), markdown)
    return markdown, formulas


def render_body(markdown: str, svgs: Mapping[str, str]) -> str:
    """The HTML of a Markdown report's body (its metadata line left out)."""
    lines = markdown.split("\n")
    if lines and lines[0].startswith("<!--"):
        lines = lines[1:]
    text, formulas = _take_math("\n".join(lines))
    html = _parser().render(text)
    html = _TOKEN_RE.sub(lambda m: mathml(*formulas[int(m.group(1))]), html)
    return _IMAGE_RE.sub(lambda m: _figure(m.group(1), svgs), html)


def _figure(link: str, svgs: Mapping[str, str]) -> str:
    import html as html_module
    from urllib.parse import unquote
    svg = svgs.get(unquote(html_module.unescape(link)))       # the Markdown link is percent-encoded
    return f'<figure class="picture">{svg}</figure>' if svg is not None else f"<p>(picture {link} missing)</p>"


def page_style(paper: str = "a4") -> str:
    """The page's style sheet, printed on ``paper`` (a key of :data:`PAPERS`) with its margins."""
    return STYLE + f"@page {{ size: {PAPERS[paper]}; margin: {MARGINS}; }}\n"


def render_page(markdown: str, svgs: Mapping[str, str], *, title: str, meta_line: str = "",
                paper: str = "a4") -> str:
    """A whole page: doctype, the metadata comment (for the index), title, style, body."""
    return "\n".join(["<!DOCTYPE html>", meta_line or "<!-- -->",
                      '<html lang="en"><head><meta charset="utf-8">',
                      '<meta name="viewport" content="width=device-width, initial-scale=1">',
                      f"<title>{xml_text(title)}</title><style>{page_style(paper)}</style></head>",
                      "<body>", render_body(markdown, svgs), "</body></html>", ""])


def inline_svg(svg: str) -> str:
    """An SVG file's text as an element to put in a page: no XML declaration, no doctype."""
    svg = re.sub(r"<\?xml[^>]*\?>\s*", "", svg)
    return re.sub(r"<!DOCTYPE[^>]*>\s*", "", svg).strip()
