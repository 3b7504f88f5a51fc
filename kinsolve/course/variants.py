"""``kinsolve variants``: every student's variant of a randomised sheet, written to a folder.

Per student (a folder named after the id): the problem files with the drawn values in place, the
student sheet (student audience) and the worked solution (solution audience) of each problem, as
Markdown and HTML (and PDF, printed by headless Chromium, with ``--pdf``); and for the course
``manifest.csv`` (student, variant id, the drawn values, the
students who drew the same).  Everything is rendered before anything is written, every file is
written whole (:func:`kinsolve.io.files.write_atomic`), and a run with the same inputs writes the
same bytes (PDFs aside: Chromium stamps each with the time it was printed).
"""
from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass
from pathlib import Path

from ..app.printing import find_browser, print_pdfs
from ..app.report import build_report, index_page
from ..errors import InputError
from ..grading.sheet import Sheet, load_sheet
from ..grading.variants import Variant, coincidences, course_variants
from ..io.classlist import read_class_list
from ..io.files import write_atomic

AUDIENCES = ("student", "solution")
FORMATS = ("md", "html")
UNSAFE_RE = re.compile(r"[^A-Za-z0-9._+@-]")


@dataclass(frozen=True)
class Written:
    variants: tuple[Variant, ...]
    same: tuple[tuple[str, tuple[str, ...]], ...]     # variant id -> the students who drew it
    files: int


def folder_name(student: str) -> str:
    """A student's folder: the id with anything but letters, digits and ``. _ + @ -`` as ``_``.

    >>> folder_name("s1"), folder_name("a b/c")
    ('s1', 'a_b_c')
    """
    return UNSAFE_RE.sub("_", student)[:64] or "_"


def manifest(sheet: Sheet, variants: tuple[Variant, ...]) -> str:
    """One row per student: id, variant, each drawn value (``p1.theta2``), the students with the same draw."""
    names = [f"{p.pid}.{n}" for p in variants[0].problems for n, _ in p.written] if variants else []
    same = {vid: who for vid, who in coincidences(variants)}
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["student", "variant", *names, "same_as"])
    for v in variants:
        values = [text for p in v.problems for _, text in p.written]
        others = [s for s in same.get(v.id, ()) if s != v.student]
        writer.writerow([v.student, v.id, *values, " ".join(others)])
    return out.getvalue()


def _reports(path: Path, folder: Path) -> dict[Path, bytes]:
    """The student sheet and the worked solution of one variant problem file, as ``kinsolve report``
    writes them into ``folder/student`` and ``folder/solution``."""
    files = {}
    for audience in AUDIENCES:
        for fmt in FORMATS:
            report = build_report(path, folder / audience, audience=audience, fmt=fmt)
            for link, data in report.pictures:
                files[folder / audience / link] = data
            files[folder / audience / report.file] = report.markdown.encode("utf-8")
    return files


def write_variants(sheet_path: Path, roster_path: Path, out: Path, *, reports: bool = True, pdf: bool = False,
                   robots: Path | None = None) -> Written:
    """Draw, render and write every student's variant (see the module); ``pdf``: the sheets and solutions
    printed to PDF too (by headless Chromium: without one, an error before anything is written)."""
    browser = find_browser() if pdf and reports else None
    sheet = load_sheet(sheet_path, robots)
    if not sheet.randomized:
        raise InputError("the sheet draws nothing: give a problem a randomize: block (docs/variants.md)",
                         file=str(sheet_path))
    roster = read_class_list(roster_path, moodle_identifier=sheet.export.moodle_identifier,
                             canvas_identifier=sheet.export.canvas_identifier)
    students = [p.student for p in roster.participants]
    variants = course_variants(sheet, students)
    count = 0
    try:
        for v in variants:                       # the problem files first: the reports link to them
            home = out / folder_name(v.student)
            for pv in v.problems:
                write_atomic(home / f"{pv.pid}.yaml", pv.text)
                count += 1
        for v in variants if reports else ():
            home = out / folder_name(v.student)
            pages: dict[Path, list[tuple[str, str]]] = {}
            for pv in v.problems:
                for path, data in _reports(home / f"{pv.pid}.yaml", home).items():
                    write_atomic(path, data)
                    count += 1
                    if path.suffix == ".html":
                        pages.setdefault(path.parent, []).append((path.stem, data.decode("utf-8")))
            for folder in pages:                 # student/ and solution/: an index of their pages
                for fmt in FORMATS:
                    write_atomic(folder / f"index.{fmt}", index_page(folder, fmt))
                    count += 1
            for folder, printed in pages.items() if browser is not None else ():
                count += len(print_pdfs(printed, folder, browser))
        write_atomic(out / "manifest.csv", manifest(sheet, variants))
    except OSError as exc:
        raise InputError(f"cannot write the variants: {exc.strerror or exc}", file=str(exc.filename or out)) from None
    return Written(variants, coincidences(variants), count + 1)
