"""Answers given with another student's numbers: a hint for a person, never a change of points.

On a randomised sheet every student has their own numbers.  A submission whose wrong numeric
entries are, every one, the numbers of another student's variant (at least ``MIN_ENTRIES`` of
them) is listed in the summary as *matches the variant of student X*.  This reads the graded
results only -- the points are decided before and stay as they are.
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

from .results import CourseResult, WrongEntry, identity
from .sheet import Sheet

MIN_ENTRIES = 2


def _close(a: complex, b: complex, relative: float, absolute: float) -> bool:
    return abs(a - b) <= max(relative * max(abs(a), abs(b)), absolute)


def _wrong_numbers(sheet: Sheet, result) -> list[tuple[tuple[str, str], int, complex, object]]:
    """(problem, item), entry index, the number given and the item's tolerance, for each wrong number."""
    items = {(p.id, i.name): i for p in sheet.problems for i in p.items}
    out = []
    for r in result.items:
        item = items.get((r.problem, r.item))
        if item is None or item.accept != "number":
            continue
        for k, sent in enumerate(r.wrong):
            if sent is None:
                continue
            entry = WrongEntry(*sent)
            if not entry.formula and entry.config is not None:
                out.append(((r.problem, r.item), k, complex(entry.config), item.tolerance))
    return out


def copied(sheet: Sheet, course: CourseResult, numbers: Mapping[str, Mapping[tuple[str, str], np.ndarray]],
           variant_ids: Mapping[str, str]) -> tuple[tuple[str, str, str], ...]:
    """(file, student, other student) for every submission whose wrong numbers are another's variant's;
    ``numbers``: student id -> (problem, item) -> the key's numbers of their variant."""
    found = []
    for r in course.results:
        if r.student is None or r.error is not None:
            continue
        own = identity(r.student)
        wrong = _wrong_numbers(sheet, r)
        if len(wrong) < MIN_ENTRIES:
            continue
        for other, theirs in numbers.items():
            if identity(other) == own or variant_ids.get(identity(other)) == variant_ids.get(own):
                continue
            if all(where in theirs and k < theirs[where].size
                   and _close(given, complex(theirs[where][k]), t.relative, t.absolute)
                   for where, k, given, t in wrong):
                found.append((r.file, r.student, other))
                break
    return tuple(found)
