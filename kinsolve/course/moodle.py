"""``kinsolve export moodle``: a randomised sheet as Moodle XML, a question bank to draw from.

Per problem of the sheet one question category (``$course$/<sheet title>/<problem id>``) with one
Cloze question (Moodle's *embedded answers*, ``type="cloze"`` in its XML format) per variant: the
question text is the variant's student sheet (the HTML of ``kinsolve report --audience student``,
its pictures as base64 ``data:`` URIs), followed by one ``{1:NUMERICAL:=value:tolerance}`` field per
entry of each ``accept: number`` item -- the variant's key and the item's tolerance as Moodle's
absolute error.  A quiz's *random question* from a category then gives each student a variant.
Formula items have no Moodle field: they are left to ``kinsolve grade``.  The variants are those
of the ids ``variant-1``, ``variant-2``, ... drawn from the sheet's seed as a student's are (an id whose
draw the constraints refuse is passed over).
"""
from __future__ import annotations

import base64
import re
import tempfile
from pathlib import Path

from ..app.report import build_report
from ..errors import InputError
from ..grading.key import entry_names
from ..grading.sheet import Sheet, SheetItem, load_sheet
from ..grading.variants import ProblemVariant, sample_variants, templates
from ..io.files import write_atomic
from ..present.escape import xml_text

SVG_RE = re.compile(r"<svg\b.*?</svg>", re.S)
BODY_RE = re.compile(r"<body[^>]*>(.*)</body>", re.S)
STYLE_RE = re.compile(r"<style>.*?</style>", re.S)


def embedded_pictures(html: str) -> str:
    """Each inline SVG of a page as an ``<img>`` with the picture as a base64 ``data:`` URI (Moodle's
    editor strips inline SVG)."""
    def image(match: re.Match) -> str:
        data = base64.b64encode(match.group(0).encode("utf-8")).decode("ascii")
        return f'<img alt="figure" src="data:image/svg+xml;base64,{data}">'
    return SVG_RE.sub(image, html)


def cdata(text: str) -> str:
    """Text in a CDATA section (a ``]]>`` inside split across two).

    >>> cdata("a]]>b")
    '<![CDATA[a]]]]><![CDATA[>b]]>'
    """
    return "<![CDATA[" + text.replace("]]>", "]]]]><![CDATA[>") + "]]>"


def number_text(value: float) -> str:
    """A key's number for a Cloze field: 12 significant digits, no exponent Moodle would misread.

    >>> number_text(16.485281374238571), number_text(-0.0), number_text(1e-9)
    ('16.4852813742', '0', '0.000000001')
    """
    text = f"{value:.12g}"
    if "e" in text:
        text = f"{value:.15f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def fields(item: SheetItem, label: str, names, values) -> str:
    """The Cloze fields of one number item: one NUMERICAL per entry (named x, y, z / row i, column j),
    the key and its tolerance."""
    cells = []
    for name, v in zip(names, values):
        tolerance = max(item.tolerance.relative * abs(v), item.tolerance.absolute)
        shown = f"{xml_text(name)}: " if name else ""
        cells.append(f"<li>{shown}{{1:NUMERICAL:={number_text(v)}:{number_text(tolerance)}}}</li>")
    return f"<p>{xml_text(label)}</p><ul>{''.join(cells)}</ul>"


def question_html(sheet: Sheet, pv: ProblemVariant, page: str) -> str:
    """The student sheet's body, pictures embedded, and the fields of the number items."""
    body = BODY_RE.search(page)
    html = embedded_pictures(STYLE_RE.sub("", body.group(1) if body else page))
    sp = next(p for p in sheet.problems if p.id == pv.pid)
    parts = [html, "<h2>Answers</h2>"]
    for item in sp.items:
        if item.accept != "number":
            continue
        step = pv.derivation.quantity(item.key)
        values = [float(x) for row in step.value for x in row]
        parts.append(fields(item, item.title or item.name, entry_names(step), values))
    return "".join(parts)


def quiz(sheet: Sheet, count: int) -> tuple[str, int]:
    """The Moodle XML and its number of questions."""
    ts = templates(sheet)
    out = ['<?xml version="1.0" encoding="UTF-8"?>', "<quiz>"]
    n = 0
    with tempfile.TemporaryDirectory() as staging:
        for t in ts:
            out.append(f'<question type="category"><category><text>{xml_text(f"$course$/{sheet.title}/{t.sp.id}")}'
                       "</text></category></question>")
            for v in sample_variants(sheet, [t], count):
                who, pv = v.student, v.problems[0]
                path = Path(staging) / f"{who}-{t.sp.id}.yaml"
                path.write_text(pv.text, encoding="utf-8")
                page = build_report(path, staging, audience="student", fmt="html").markdown
                name = f"{sheet.title} {t.sp.id} {who} ({pv.values_text})"
                out += ['<question type="cloze">', f"<name><text>{xml_text(name)}</text></name>",
                        f'<questiontext format="html"><text>{cdata(question_html(sheet, pv, page))}</text>'
                        "</questiontext>",
                        '<generalfeedback format="html"><text></text></generalfeedback>',
                        "<penalty>0.3333333</penalty>", "<hidden>0</hidden>", "</question>"]
                n += 1
    out.append("</quiz>")
    return "\n".join(out) + "\n", n


def write_quiz(sheet_path: Path, output: Path, *, count: int = 20, robots: Path | None = None) -> int:
    """Write the quiz (whole, or not at all); the number of questions."""
    sheet = load_sheet(sheet_path, robots)
    if not sheet.randomized:
        raise InputError("the sheet draws nothing: give a problem a randomize: block (docs/variants.md)",
                         file=str(sheet_path))
    text, n = quiz(sheet, count)
    try:
        write_atomic(output, text)
    except OSError as exc:
        raise InputError(f"cannot write the quiz: {exc.strerror or exc}", file=str(output)) from None
    return n
