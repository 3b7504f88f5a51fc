"""Answers given with another student's numbers: a hint for a person, never a change of points.

On a randomised sheet every student has their own numbers.  A submission whose wrong numeric
entries are, every one, the numbers of another student's variant (at least ``MIN_ENTRIES`` of
them) is listed in the summary as *matches the variant of student X*.  This reads the graded
results only -- the points are decided before and stay as they are.
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

import dataclasses

from ..errors import KinsolveError
from .results import CourseResult, WrongEntry, identity
from .sheet import Sheet
from .variants import Variant, VariantKeys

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


def with_copies(keys: VariantKeys, course, roster=None):
    """The course with the submissions answered with another student's numbers (:mod:`.copies`): every
    student graded, and every student of the class list, is a candidate."""
    students = [r.student for r in course.results if r.student is not None and r.error is None]
    students += [p.student for p in roster.participants] if roster is not None else []
    variants = {}
    for s in {identity(s): s for s in students}.values():
        try:
            variants[identity(s)] = keys.variant(s)
        except KinsolveError:           # no draw met the constraints: that submission says so; no candidate
            continue
    students = [s for s in students if identity(s) in variants]
    students = list({identity(s): s for s in students}.values())
    numbers = {s: _numbers(keys, variants[identity(s)]) for s in students}
    ids = {who: v.id for who, v in variants.items()}
    return dataclasses.replace(course, copies=copied(keys.sheet, course, numbers, ids))


def _numbers(keys: VariantKeys, v: Variant) -> dict[tuple[str, str], np.ndarray]:
    """(problem, item) -> a variant's numbers of the number items, from its substituted derivation."""
    out = {}
    for sp in keys.sheet.problems:
        pv = v.problem(sp.id)
        derivation = pv.derivation if pv is not None else None
        for item in sp.items:
            if item.accept != "number":
                continue
            if derivation is None:
                ref = keys.base.problem(sp.id).references.get(item.name)
                config = getattr(getattr(ref, "values", None), "config", None)
                if config is not None:
                    out[(sp.id, item.name)] = np.asarray(config).ravel()
                continue
            step = derivation.quantity(item.key)
            if step is not None and step.value is not None:
                out[(sp.id, item.name)] = np.array([np.nan if x is None else x for row in step.value for x in row])
    return out
