"""``grades.csv`` in the shape a learning platform imports.

* **Moodle** (Grades → Import → CSV file) imports the shape it exports: a column that
  identifies the student, then one column per grade item.  The sheet's
  ``export.moodle_identifier`` says which: ``ID number`` (the submission's ``student``;
  the default), ``Username`` (the ``student`` is the login name) or ``Email address`` (the
  submission's ``email``).  The header is ``ID number,Email address,...`` for the first and
  the last, ``Username,Email address,...`` for the second; on import *Map from* that
  column to "useridnumber", "username" or "useremail".
* **Canvas** (Grades → Import) reads ``Student``, ``ID``, then optionally ``SIS User ID``
  and ``SIS Login ID`` (both, in that order), then ``Section``, then one column per
  assignment named ``Title (id)`` (``Title`` alone makes Canvas offer a new assignment),
  and an optional second row ``Points Possible``.  It finds a row's student by ``ID``
  first (Canvas's own user id), then by the SIS columns, then by the name.  So ``ID``
  holds the submission's ``lms_id`` (Canvas's user id, digits) -- never another id, which
  Canvas would take for a user id -- and the ``student`` goes into the column the sheet's
  ``export.canvas_identifier`` names (``SIS User ID`` by default; ``ID`` when the ids are
  Canvas's own).  Canvas computes its own totals, so the total column is written only when
  the sheet asks (``export.total: true``); Moodle's gradebook file has it unless
  ``export.total: false``.

A row is written for each exported submission (:meth:`CourseResult.exported`) whose key --
the column the platform matches on -- is there and no other row has: a submission without
an email address when Moodle matches on email, or two rows with one email address or one
``lms_id``, are left out, and the summary lists them.  Rows are sorted by student id;
points have at most two decimals, with a point.  Every text cell goes through
:func:`kinsolve.present.escape.csv_cell`: a cell (or a piece of one after a ``,`` or ``;``)
that would start a spreadsheet formula gets a leading apostrophe, and control characters
are written as visible escapes.
"""
from __future__ import annotations

import csv
import io
from dataclasses import dataclass

from ..present.escape import csv_cell
from .results import CourseResult, SubmissionResult, rounded
from .sheet import Sheet
from .submission import quoted

LMS = ("moodle", "canvas")
CANVAS_STUDENT_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")


@dataclass(frozen=True)
class Gradebook:
    """The rows of ``grades.csv`` and the exported submissions left out of it (file -> why)."""

    rows: tuple[SubmissionResult, ...]
    left_out: dict[str, str]


def _key(sheet: Sheet, lms: str, r: SubmissionResult) -> tuple[str, str] | None:
    """(what the platform matches the row on, its value) where that is not the student id itself."""
    if lms == "moodle" and sheet.export.moodle_identifier == "Email address":
        return ("email address", r.email.casefold())
    if lms == "canvas" and sheet.export.canvas_identifier != "ID" and r.lms_id:
        return ("lms_id", r.lms_id)
    return None


def gradebook(sheet: Sheet, course: CourseResult, lms: str) -> Gradebook:
    """The exported submissions that can be matched in ``lms``'s gradebook, and those that cannot.

    A key (an email address or ``lms_id`` the platform matches rows on) is checked against every
    submission that was read -- the ones withheld from the gradebook too (a student id claimed twice,
    a file that could not be graded): a key two files give is nobody's, and every file that gives it is
    named (otherwise a file could take a classmate's key while the classmate's own row is withheld).
    With a class list the keys are the list's, one per student (:mod:`.roster`)."""
    claims: dict[tuple[str, str], list[str]] = {}
    for r in course.results if not course.class_list else ():     # a class list's keys are its own, unique
        key = _key(sheet, lms, r) if r.student is not None else None
        if key is not None and key[1]:
            claims.setdefault(key, []).append(r.file)
    rows, left_out = [], {}
    for r in course.results:
        key = _key(sheet, lms, r) if r.student is not None else None
        shared = claims.get(key, ()) if key is not None else ()
        if len(shared) > 1:
            files = ", ".join(quoted(f) for f in shared)
            left_out[r.file] = (f"{key[0]} {quoted(key[1])} is given by {len(shared)} submissions ({files}): "
                                "none of them is in grades.csv")
    for r in course.exported():
        key = _key(sheet, lms, r)
        if r.file in left_out:
            continue
        if key is not None and not key[1]:
            left_out[r.file] = f"no {key[0]}, which the gradebook file is matched on: not in grades.csv"
        else:
            rows.append(r)
    return Gradebook(tuple(rows), left_out)


def _grade_columns(sheet: Sheet, lms: str) -> list[str]:
    def name(title: str, ident: int | None) -> str:
        return f"{title} ({ident})" if lms == "canvas" and ident is not None else title
    columns = [name(p.column, p.canvas_id) for p in sheet.problems]
    if sheet.export.has_total(lms):
        columns.append(name(sheet.export.total_column, sheet.export.canvas_total_id))
    return [csv_cell(c) for c in columns]


def _grades(sheet: Sheet, lms: str, r: SubmissionResult) -> list[str]:
    return [rounded(r.problem_points(p.id)) for p in sheet.problems] + \
        ([rounded(r.total)] if sheet.export.has_total(lms) else [])


def _moodle(sheet: Sheet, rows, writer) -> None:
    identifier = "Username" if sheet.export.moodle_identifier == "Username" else "ID number"
    writer.writerow([identifier, "Email address", *_grade_columns(sheet, "moodle")])
    for r in rows:
        writer.writerow([csv_cell(r.student), csv_cell(r.email), *_grades(sheet, "moodle", r)])


def _canvas(sheet: Sheet, rows, writer) -> None:
    identifier = CANVAS_STUDENT_COLUMNS.index(sheet.export.canvas_identifier)
    writer.writerow([*CANVAS_STUDENT_COLUMNS, *_grade_columns(sheet, "canvas")])
    possible = [rounded(p.points) for p in sheet.problems] + \
        ([rounded(sheet.points)] if sheet.export.has_total("canvas") else [])
    writer.writerow(["Points Possible", "", "", "", "", *possible])
    for r in rows:
        student = [csv_cell(r.name or r.student), csv_cell(r.lms_id), "", "", ""]
        student[identifier] = csv_cell(r.student)
        writer.writerow([*student, *_grades(sheet, "canvas", r)])


def grades_csv(sheet: Sheet, course: CourseResult, lms: str = "moodle") -> str:
    """The gradebook file's text for ``lms`` ('moodle' or 'canvas')."""
    if lms not in LMS:
        raise ValueError(f"lms must be one of {LMS}")
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    rows = gradebook(sheet, course, lms).rows
    (_moodle if lms == "moodle" else _canvas)(sheet, rows, writer)
    return out.getvalue()
