"""What grading returns: per item, per submission, and for the whole course.

Points are exact fractions (a vector of three entries worth 1 point gives 1/3 per
entry); they are rounded to two decimals only when shown or exported.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from enum import Enum
from functools import cached_property
from fractions import Fraction
from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:
    from ..checking.entries import Entry

class Status(str, Enum):
    """The verdict on an item, as a code (worded by :mod:`.words`)."""

    CORRECT = "correct"
    FOLLOW_THROUGH = "follow_through"
    PARTIAL = "partial"
    WRONG = "wrong"
    INVALID = "invalid"          # could not be read
    MISSING = "missing"          # no answer
    REVIEW = "review"            # left for a person

    def __str__(self) -> str:
        return self.value


STATUSES = tuple(s.value for s in Status)


class WrongEntry(NamedTuple):
    """One entry of an answer that is not right as given: as written, and as the checking core knows it
    -- its values at the random points (complex, as bytes) and at the configuration; the expression
    is not sent along (see :mod:`.analytics`).  An :class:`ItemResult` holds it as a plain tuple
    (:meth:`sent`), which a worker sends and the parent reads many times faster than this class."""

    value: int | float | str
    formula: bool
    points: bytes | None
    config: complex | None

    @staticmethod
    def sent(value: int | float | str, entry: "Entry") -> tuple:
        """The plain tuple of the entry ``value`` parsed into: ``WrongEntry(*sent(...))`` reads it."""
        return (value, entry.is_formula, None if entry.points is None else entry.points.tobytes(), entry.config)

    def entry(self, expr=None) -> "Entry":
        """The checking core's entry (``expr``: its expression, where it is known)."""
        import numpy as np
        from ..checking.entries import Entry
        points = None if self.points is None else np.frombuffer(self.points, dtype=complex)
        return Entry(expr, self.formula, points, self.config)


def coded(names, verdicts) -> tuple[tuple, ...]:
    """Every entry that is not right, as codes: (name, reason, what the checking core saw, its values)."""
    return tuple((name, v.reason.value, v.why.value if v.why else None, v.values)
                 for name, v in zip(names, verdicts) if not v.ok)


@dataclass(frozen=True)
class ItemResult:
    """The verdict on one answered (or unanswered) item."""

    problem: str
    item: str
    label: str              # the quantity in the lecture's notation: ³n₃, τ
    points: Fraction
    max_points: Fraction
    status: Status
    given: str              # the answer as written (shortened)
    expected: str           # the expected value in the lecture's notation
    code: str = ""          # a reason code for statistics: the checking core's (exact, numeric, differs ...,
                            # kinsolve.checking.verdicts.Reason) or why it could not be read (syntax, too_large ...)
    order: int = 0          # position of the quantity in the derivation
    follows_from: tuple[str, ...] = ()   # follow-through: the student's earlier steps it follows from (keys)
    wrong: tuple[tuple | None, ...] = ()  # an answer read but not right as given: per entry, None where that
                                          # entry is right as given, else WrongEntry.sent (for the summary)
    entries: tuple[tuple, ...] = ()   # every entry not right: (entry name, reason code, Why code or None, values)
    follows: tuple[str, ...] = ()     # the labels of the answers it follows from (³n₃), for the words
    share: Fraction = Fraction(1)     # what follow-through earns of an entry's credit
    message: str = ""                 # why the answer could not be read (the reader's message)

    @property
    def detail(self) -> str:
        """Which entries differ and why, or why the answer could not be read -- in words (:mod:`.words`)."""
        from .words import item_detail
        return item_detail(self)

    @property
    def reasons(self) -> tuple[tuple[str, str], ...]:
        """(entry name, reason code) of every entry that is not right."""
        return tuple((name, reason) for name, reason, *_ in self.entries)


@dataclass(frozen=True)
class FirstWrong:
    """The first step of a problem the student got wrong, and its correct value."""

    problem: str
    item: str
    label: str
    expected: str
    given: str
    detail: str = ""


@dataclass(frozen=True)
class SubmissionResult:
    """One submission file graded, or the reason it could not be."""

    file: str
    student: str | None
    name: str = ""
    email: str = ""
    lms_id: str = ""
    items: tuple[ItemResult, ...] = ()
    notes: tuple[str, ...] = ()
    error: str | None = None

    @cached_property
    def _points(self) -> dict[str, Fraction]:
        points: dict[str, Fraction] = {}
        for i in self.items:
            points[i.problem] = points.get(i.problem, Fraction(0)) + i.points
        return points

    @property
    def total(self) -> Fraction:
        return sum(self._points.values(), Fraction(0))

    def problem_points(self, pid: str) -> Fraction:
        return self._points.get(pid, Fraction(0))

    @property
    def first_wrong(self) -> tuple[FirstWrong, ...]:
        """Per problem, the first item in derivation order that is not right as given."""
        found: dict[str, FirstWrong] = {}
        for item in sorted(self.items, key=lambda i: i.order):
            if item.problem not in found and item.status not in ("correct", "missing"):
                found[item.problem] = FirstWrong(item.problem, item.item, item.label, item.expected, item.given,
                                                 item.detail)
        return tuple(found[p] for p in dict.fromkeys(i.problem for i in self.items) if p in found)

    @property
    def needs_review(self) -> bool:
        return any(i.status == "review" for i in self.items)


@dataclass(frozen=True)
class CourseResult:
    """Every submission of a run, in file order, and the decisions about identities."""

    results: tuple[SubmissionResult, ...]
    skipped: tuple[str, ...] = ()   # files in the folder that are not submissions
    class_list: str = ""            # the class list the identities come from (--class-list), if any
    unlisted: tuple[str, ...] = ()  # files whose student id is not on the class list (not exported)
    absent: tuple[str, ...] = ()    # students of the class list without a submission that was read

    @cached_property
    def _groups(self) -> dict[str, tuple[SubmissionResult, ...]]:
        """Identity (:func:`identity`) -> the results that claim it, in file order."""
        groups: dict[str, list[SubmissionResult]] = {}
        for r in self.results:
            if r.student is not None:
                groups.setdefault(identity(r.student), []).append(r)
        return {k: tuple(v) for k, v in groups.items()}

    @cached_property
    def _claims(self) -> dict[str, tuple[SubmissionResult, ...]]:
        """Identity -> its results, for identities claimed by more than one file."""
        return {k: v for k, v in self._groups.items() if len(v) > 1}

    def claimants(self) -> dict[str, tuple[SubmissionResult, ...]]:
        """The student id (as its first file in sorted order writes it) -> every result claiming it:
        ids that differ only in case or spaces are one student."""
        named = {min(r.student for r in group): group for group in self._groups.values()}
        return dict(sorted(named.items()))

    def duplicates(self) -> dict[str, tuple[str, ...]]:
        """Student id -> the files that claim it, for ids claimed by more than one file (ids
        compared without regard to case or spaces: ``Carol`` and ``carol`` are one id)."""
        return {student: tuple(r.file for r in group) for student, group in self.claimants().items()
                if len(group) > 1}

    def exported(self) -> tuple[SubmissionResult, ...]:
        """The results that go to the gradebook, sorted by id: a file that could be graded, whose
        student id no other file claims (and that is on the class list, when there is one).  (A broken file exports nothing rather than a 0 that
        would overwrite a grade entered by hand; the summary lists it.)"""
        keep = [r for r in self.results if r.error is None and r.student is not None
                and identity(r.student) not in self._claims and r.file not in self.unlisted]
        return tuple(sorted(keep, key=lambda r: r.student))

    def problems(self) -> tuple[SubmissionResult, ...]:
        """Submissions that need a person: unreadable, duplicate id, an answer left for review.
        (Notes -- an unknown item ignored, a name field ignored -- are not a reason: see ``noted``.)"""
        return tuple(r for r in self.results if self.attention(r))

    def noted(self) -> tuple[SubmissionResult, ...]:
        """Submissions with notes (names that were ignored), whether or not they need a person too."""
        return tuple(r for r in self.results if r.notes)

    def attention(self, r: SubmissionResult) -> list[str]:
        """Why a submission needs a person (empty: it does not); its notes are no such reason."""
        why = [r.error] if r.error else []
        claimed = self._claims.get(identity(r.student or ""), ())
        if len(claimed) > 1:
            files = ", ".join(c.file if c.student == r.student else f"{c.file} as {c.student!r}" for c in claimed)
            why.append(f"student id {r.student!r} is claimed by {len(claimed)} files ({files}); none is exported")
        if r.file in self.unlisted:
            why.append(f"student id {r.student!r} is not on the class list ({self.class_list}): not exported")
        if r.needs_review:
            why.append("an answer could not be checked automatically")
        return why

    def item_counts(self) -> dict[tuple[str, str], Counter]:
        """(problem, item) -> how many submissions had each status (graded submissions only)."""
        counts: dict[tuple[str, str], Counter] = {}
        for r in self.results:
            if r.error is None:
                for i in r.items:
                    counts.setdefault((i.problem, i.item), Counter())[i.status] += 1
        return counts

    def first_wrong_counts(self) -> Counter:
        """(problem, item) -> how many students went wrong first at that step."""
        return Counter((fw.problem, fw.item) for r in self.results if r.error is None for fw in r.first_wrong)


def identity(student: str) -> str:
    """What makes two student ids the same student: case and spaces do not count.

    >>> identity("Carol") == identity("carol ") == identity("CAROL")
    True
    """
    return "".join(student.split()).casefold()


def rounded(points: Fraction) -> str:
    """Points as shown and exported: at most two decimals, no trailing zeros.

    >>> rounded(Fraction(1, 3)), rounded(Fraction(5, 2)), rounded(Fraction(22)), rounded(Fraction(2, 3))
    ('0.33', '2.5', '22', '0.67')
    """
    if not isinstance(points, (int, Fraction)):
        points = Fraction(points)
    n, d = points.numerator, points.denominator
    hundredths = (200 * n + d) // (2 * d)            # half-way cases round up
    whole, cents = divmod(hundredths, 100)
    return f"{whole}.{cents:02d}".rstrip("0").rstrip(".") if cents else str(whole)


def percent(share: Fraction, sign: bool = True) -> str:
    """A share as a percentage with one decimal (half-way cases round up).

    >>> percent(Fraction(1, 3)), percent(Fraction(1)), percent(Fraction(1, 8), sign=False)
    ('33.3 %', '100 %', '12.5')
    """
    share = Fraction(share)
    whole, tenth = divmod((2000 * share.numerator + share.denominator) // (2 * share.denominator), 10)
    number = f"{whole}.{tenth}" if tenth else str(whole)
    return f"{number} %" if sign else number
