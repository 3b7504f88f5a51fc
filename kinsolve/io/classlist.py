"""A course's class list: the participants a learning platform exports, read from CSV.

One reader for every use of a class list (grading with ``--class-list``; a roster of students).
Three shapes are recognised by their header row (column names compared without regard to case,
spaces around them, or a byte-order mark):

* **Moodle** -- the participants page's *Download table data as* CSV, or a gradebook export
  (*Grades → Export → Plain text file*): ``First name``, ``Last name`` (or ``Surname``), ``ID number``,
  ``Username``, ``Email address`` (any of them may be missing but the one submissions are matched on).
* **Canvas** -- the gradebook export (*Grades → Export*): ``Student`` (the name), ``ID`` (Canvas's
  user id), ``SIS User ID``, ``SIS Login ID``, ``Section``; the row ``Points Possible``, the rows
  Canvas adds about posting (``Manual Posting``, ``Muted``), whose ``ID`` is empty, and the course's
  *Test Student* (``Student, Test``) are not students.
* **kinsolve** -- ``student`` (required), ``name``, ``email``, ``lms_id``.

Which column holds the student id that submissions write (their ``student:``) is the column the
gradebook matches rows on: Moodle ``ID number`` (or ``Username`` / ``Email address``, the sheet's
``export.moodle_identifier``), Canvas ``SIS User ID`` (or ``SIS Login ID`` / ``ID``, the sheet's
``export.canvas_identifier``).  A row without that id, two rows with one id (ids compared without
regard to case or spaces), or two rows with one Canvas ``ID`` or email address are refused, naming
the file and the lines: the class list is what grades are sent by, so it must be unambiguous.

>>> text = "Student,ID,SIS User ID,SIS Login ID,Section\\nPoints Possible,,,,\\nAda Lovelace,52017,s1,ada,A\\n"
>>> roster = parse_class_list(text, "grades.csv")
>>> roster.kind, [(p.student, p.name, p.lms_id, p.line) for p in roster.participants]
('canvas', [('s1', 'Ada Lovelace', '52017', 3)])
>>> roster.find("S1").name
'Ada Lovelace'
"""
from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from .yamlsource import read_limited

__all__ = ["Participant", "ClassList", "read_class_list", "parse_class_list", "MAX_BYTES"]

MAX_BYTES = 5_000_000
MAX_ID = 64
EMAIL_RE = re.compile(r"[A-Za-z0-9._%+-]+@[A-Za-z0-9-]+(\.[A-Za-z0-9-]+)+")
LMS_ID_RE = re.compile(r"[0-9]{1,20}")
CANVAS_NOT_STUDENTS = ("points possible", "student, test", "test student")   # rows of every course's export


@dataclass(frozen=True)
class Participant:
    """One student of the class list: the id submissions name, and what the platform knows."""

    student: str
    name: str = ""
    email: str = ""
    lms_id: str = ""      # the platform's own user id (Canvas's ID); empty where the export has none
    line: int = 0


@dataclass(frozen=True)
class ClassList:
    """The participants of a course, as the platform exported them (``kind``: moodle, canvas or kinsolve)."""

    file: str
    kind: str
    participants: tuple[Participant, ...]

    def find(self, student: str) -> Participant | None:
        """The participant with this student id (case and spaces do not count), or None."""
        wanted = _identity(student)
        return next((p for p in self.participants if _identity(p.student) == wanted), None)


def _identity(text: str) -> str:
    return "".join(text.split()).casefold()


def _normal(name: str) -> str:
    return " ".join(name.replace("\ufeff", "").split()).casefold()


def _kind(header: list[str]) -> str:
    names = set(header)
    if "student" in names and "id" in names and ({"sis user id", "sis login id"} & names):
        return "canvas"
    if "student" in names:
        return "kinsolve"
    if {"id number", "username", "email address"} & names:
        return "moodle"
    raise InputError("not a class list: the first row names none of the columns of a Moodle participants or "
                     "gradebook export (ID number, Username, Email address), a Canvas gradebook export (Student, ID, "
                     "SIS User ID) or kinsolve's own (student, name, email, lms_id)", line=1)


def _columns(kind: str, moodle_identifier: str, canvas_identifier: str) -> dict[str, tuple[str, ...]]:
    """Where each field is read from: field -> the column names (the first that is there)."""
    if kind == "canvas":
        return {"student": (canvas_identifier.casefold(),), "name": ("student",), "lms_id": ("id",), "email": ()}
    if kind == "moodle":
        return {"student": (moodle_identifier.casefold(),), "first": ("first name",),
                "last": ("last name", "surname"), "email": ("email address",), "lms_id": ()}
    return {"student": ("student",), "name": ("name",), "email": ("email",), "lms_id": ("lms_id",)}


def _cell(row: dict[str, str], names: tuple[str, ...]) -> str:
    return next((" ".join(row[n].split()) for n in names if row.get(n)), "")


def _participant(row: dict[str, str], columns: dict, line: int, kind: str) -> Participant | None:
    student = _cell(row, columns["student"])
    if kind == "canvas" and (_normal(row.get("student", "")) in CANVAS_NOT_STUDENTS or not row.get("id", "").strip()):
        return None
    name = _cell(row, columns["name"]) if "name" in columns else \
        " ".join(filter(None, (_cell(row, columns["first"]), _cell(row, columns["last"]))))
    field = columns["student"][0]
    if not student:
        raise InputError(f"no student id in column {field!r}", line=line)
    if len(student) > MAX_ID or not student.isprintable():
        raise InputError(f"the student id in column {field!r} is not an id (at most {MAX_ID} printable "
                         "characters)", line=line)
    email, lms_id = _cell(row, columns["email"]), _cell(row, columns["lms_id"])
    if email and not EMAIL_RE.fullmatch(email):
        raise InputError("not an email address: expected name@example.org", line=line, field="email")
    if lms_id and not LMS_ID_RE.fullmatch(lms_id):
        raise InputError("the platform's user id must be up to 20 digits", line=line,
                         field="ID" if kind == "canvas" else "lms_id")
    return Participant(student, name[:200], email, lms_id, line)


def _unique(participants: list[Participant]) -> None:
    """Refuse two rows with one student id, one platform id or one email address."""
    for what, key in (("student id", lambda p: _identity(p.student)), ("platform user id", lambda p: p.lms_id),
                      ("email address", lambda p: p.email.casefold())):
        seen: dict[str, Participant] = {}
        for p in participants:
            k = key(p)
            if k and k in seen:
                raise InputError(f"the {what} of this row is also on line {seen[k].line}: each student once",
                                 line=p.line)
            seen.setdefault(k, p)


def _dialect(text: str) -> str:
    first = text.split("\n", 1)[0]
    return max((",", ";", "\t"), key=first.count)


def parse_class_list(text: str, file: str, *, moodle_identifier: str = "ID number",
                     canvas_identifier: str = "SIS User ID") -> ClassList:
    """A class list from its CSV text (see the module docstring); an InputError names the line."""
    try:
        rows = list(csv.reader(io.StringIO(text.lstrip("\ufeff")), delimiter=_dialect(text)))
    except csv.Error as exc:
        raise InputError(f"not a CSV file: {exc}", file=file) from None
    if not rows:
        raise InputError("empty class list", file=file)
    header = [_normal(h) for h in rows[0]]
    try:
        kind = _kind(header)
        columns = _columns(kind, moodle_identifier, canvas_identifier)
        if columns["student"][0] not in header:
            raise InputError(f"no column {columns['student'][0]!r}, which holds the student ids submissions give",
                             line=1)
        found = []
        for line, cells in enumerate(rows[1:], start=2):
            if not any(c.strip() for c in cells):
                continue
            p = _participant(dict(zip(header, cells)), columns, line, kind)
            if p is not None:
                found.append(p)
        _unique(found)
    except InputError as exc:
        exc.file = file
        raise
    return ClassList(file, kind, tuple(found))


def read_class_list(path: str | Path, **identifiers: str) -> ClassList:
    """Read a class list file (at most :data:`MAX_BYTES`, UTF-8 with or without a byte-order mark)."""
    raw = read_limited(path, MAX_BYTES, follow_links=True)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {raw[exc.start]:#04x} at offset {exc.start}); export the class "
                         "list as UTF-8 CSV", file=str(path)) from None
    return parse_class_list(text, str(path), **identifiers)
