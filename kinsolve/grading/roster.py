"""Submissions matched with the course's class list (``kinsolve grade --class-list FILE``).

With a class list, who a submission is comes from the list, never from the file: its name, email
address and platform user id (Canvas's ``ID``) are the list's, and a file that gives others is
told so in a note.  A submission whose student id is not on the list is not exported and goes to
*Submissions that need a person*; students of the list without a submission are counted in the
summary.  The list is read by :mod:`kinsolve.io.classlist`.
"""
from __future__ import annotations

import dataclasses

from ..io.classlist import ClassList, Participant
from .results import CourseResult, SubmissionResult, identity
from .submission import Note, quoted


def _matched(r: SubmissionResult, p: Participant) -> SubmissionResult:
    notes = list(r.notes)
    for field, own, listed in (("lms_id", r.lms_id, p.lms_id), ("email", r.email, p.email)):
        if own and own.casefold() != listed.casefold():
            shown = quoted(listed) if listed else "none"
            notes.append(Note(f"field {field!r} ignored: the class list gives {shown} for this student",
                              f"field {field!r} (class list)"))
    return dataclasses.replace(r, name=p.name or r.name, email=p.email, lms_id=p.lms_id, notes=tuple(notes))


def with_class_list(course: CourseResult, roster: ClassList) -> CourseResult:
    """The course with every identity taken from ``roster``; files whose id is not on it ``unlisted``,
    students of it without a readable submission ``absent``."""
    results, unlisted, present = [], [], set()
    for r in course.results:
        p = roster.find(r.student) if r.student is not None else None
        if p is None:
            results.append(dataclasses.replace(r, email="", lms_id="") if r.student is not None else r)
            if r.student is not None:
                unlisted.append(r.file)
            continue
        present.add(identity(p.student))
        results.append(_matched(r, p))
    absent = tuple(p.student for p in roster.participants if identity(p.student) not in present)
    return dataclasses.replace(course, results=tuple(results), unlisted=tuple(unlisted), absent=absent,
                               class_list=roster.file)
