"""``grades.csv`` in the shape a learning platform imports.

* **Moodle** (Grades → Import → CSV file) imports the shape it exports: a column
  that identifies the student -- ``ID number`` (here the submission's
  ``student``) or ``Email address`` -- and one column per grade item.  On import
  choose *Map from* ``ID number``, *Map to* "useridnumber" (or the email pair),
  and map each grade column to its grade item.
* **Canvas** (Grades → Import) needs ``Student``, ``ID``, ``SIS User ID``,
  ``SIS Login ID``, ``Section`` in that order, then one column per assignment
  named ``Title (id)`` (``Title`` alone makes Canvas offer a new assignment), and
  takes an optional second row ``Points Possible``.  The submission's ``student``
  goes into the identifier column the sheet names (default ``SIS User ID``).

Rows are sorted by student id; points have at most two decimals, with a point.  Every
text cell goes through :func:`kinsolve.present.escape.csv_cell`: a cell (or a piece of one after a
``,`` or ``;``) that would start a spreadsheet formula gets a leading apostrophe, and
control characters are written as visible escapes.
"""
from __future__ import annotations

import csv
import io

from ..present.escape import csv_cell
from .results import CourseResult, SubmissionResult, rounded
from .sheet import Sheet

LMS = ("moodle", "canvas")
CANVAS_STUDENT_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")


def _grade_columns(sheet: Sheet, lms: str) -> list[str]:
    def name(title: str, ident: int | None) -> str:
        return f"{title} ({ident})" if lms == "canvas" and ident is not None else title
    return [csv_cell(name(p.column, p.canvas_id)) for p in sheet.problems] + \
        [csv_cell(name(sheet.export.total_column, sheet.export.canvas_total_id))]


def _grades(sheet: Sheet, r: SubmissionResult) -> list[str]:
    return [rounded(r.problem_points(p.id)) for p in sheet.problems] + [rounded(r.total)]


def grades_csv(sheet: Sheet, course: CourseResult, lms: str = "moodle") -> str:
    """The gradebook file's text for ``lms`` ('moodle' or 'canvas')."""
    if lms not in LMS:
        raise ValueError(f"lms must be one of {LMS}")
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    columns = _grade_columns(sheet, lms)
    rows = course.exported()
    if lms == "moodle":
        writer.writerow(["ID number", "Email address", *columns])
        for r in rows:
            writer.writerow([csv_cell(r.student), csv_cell(r.email), *_grades(sheet, r)])
        return out.getvalue()
    identifier = CANVAS_STUDENT_COLUMNS.index(sheet.export.canvas_identifier)
    writer.writerow([*CANVAS_STUDENT_COLUMNS, *columns])
    possible = [rounded(p.points) for p in sheet.problems] + [rounded(sheet.points)]
    writer.writerow(["Points Possible", "", "", "", "", *possible])
    for r in rows:
        student = ["", "", "", "", ""]
        student[0] = csv_cell(r.name or r.student)
        student[identifier] = csv_cell(r.student)
        writer.writerow([*student, *_grades(sheet, r)])
    return out.getvalue()
