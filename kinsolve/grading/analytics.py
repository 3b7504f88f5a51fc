"""What the course did, item by item: mean points, full marks, the hardest items, the common wrong answers.

Every figure counts the graded submissions (a file that could be read; the verdict counts of
the summary count the same ones): an item left out earns 0 and counts.  Items are ranked
hardest first by the mean share of their points, then by the share of full marks, then in
the sheet's order.

**Wrong answers** are the answers that were read but are not right as given (partly right,
wrong, or credited by follow-through only), grouped by equivalence: two answers are the same
wrong answer when every entry is -- an entry that is right as given is the same as every
other right one, and two wrong entries are the same when the checking core
(:func:`kinsolve.checking.entries.check_entry`, with the item's ``accept`` and tolerance) finds
the one right against the other as its target: ``[6*s4, 6*c4, 0]`` and ``[6*s4, 6*cos(theta4),
0.0]`` are one answer.  The entries' values at the random points come from the workers
(:class:`~.results.WrongEntry`); two formulas that agree within the tolerance at every point
are the same when they agree to 10 digits (``IDENTICAL``: the same function written another
way, ``c23`` for ``cos(theta2 + theta3)``), and otherwise only when the exact test says so --
both are parsed again here for it; it has a :class:`~kinsolve.checking.exact.Budget` for the
whole run (past it the numbers decide, as in grading).  The comparisons have a time limit
too (``SECONDS``): past it, the remaining entries are grouped by their text only, and the
summary says so.  Each group is shown by its most common spelling.
"""
from __future__ import annotations

import dataclasses
import time
from collections import Counter
from dataclasses import dataclass
from fractions import Fraction

from ..checking.entries import Target, check_entry, right_against
from ..checking.exact import Budget
from ..errors import ExpressionError
from ..io.expressions import parse_expression
from ..model.problem import Tolerance
from .key import AnswerKey, ProblemKey
from .results import CourseResult, WrongEntry
from .sheet import SheetItem

SHOWN = 3          # wrong answers listed per item
SECONDS = 10.0     # for comparing wrong entries over the whole course
IDENTICAL = Tolerance(relative=1e-10, absolute=1e-12)   # formulas this close at every point are one answer


@dataclass(frozen=True)
class WrongAnswer:
    """One group of equivalent wrong answers: its most common spelling and how many gave it."""

    given: str
    students: int


@dataclass(frozen=True)
class ItemStats:
    problem: str
    item: str
    label: str
    points: Fraction             # what the item is worth
    graded: int                  # graded submissions
    total: Fraction              # points earned, over all of them
    full: int                    # submissions with full marks
    counts: Counter              # status -> submissions
    first_wrong: int             # students whose first wrong step in the problem is this item
    wrong_given: int             # answers read but not right as given
    wrong: tuple[WrongAnswer, ...]  # the most common of them, most common first
    rank: int = 0                # 1: the hardest item

    @property
    def mean(self) -> Fraction:
        return self.total / self.graded if self.graded else Fraction(0)

    @property
    def mean_share(self) -> Fraction:
        return self.mean / self.points

    @property
    def full_share(self) -> Fraction:
        return Fraction(self.full, self.graded) if self.graded else Fraction(0)


@dataclass(frozen=True)
class Analysis:
    """The items in the sheet's order (each with its rank), and whether the comparisons ran out of time."""

    items: tuple[ItemStats, ...]
    out_of_time: bool = False

    def hardest_first(self) -> tuple[ItemStats, ...]:
        return tuple(sorted(self.items, key=lambda s: s.rank))


class _Clock:
    def __init__(self, seconds: float) -> None:
        self.end, self.out = time.perf_counter() + seconds, False

    def over(self) -> bool:
        self.out = self.out or time.perf_counter() > self.end
        return self.out


def _text_key(value) -> tuple[str, str]:
    return (type(value).__name__, " ".join(value.split()) if isinstance(value, str) else repr(value))


class _Grouping:
    """The wrong entries of one item, compared by the checking core."""

    def __init__(self, pk: ProblemKey, item: SheetItem, budget: Budget, clock: _Clock) -> None:
        self.pk, self.item, self.budget, self.clock = pk, item, budget, clock
        self.expressions: dict[tuple, object] = {}

    def expression(self, value):
        """The entry's expression, parsed again (the workers do not send it back), or None."""
        key = _text_key(value)
        if key not in self.expressions:
            try:
                self.expressions[key] = parse_expression(value, self.pk.names, joint_angles=self.pk.joint_angles)
            except ExpressionError:
                self.expressions[key] = None
        return self.expressions[key]

    def confirmed(self, a: WrongEntry, b: WrongEntry, target: Target, ok: bool | None) -> bool:
        """Whether ``a`` is right against ``b``, where the numbers within the item's tolerance did not tell
        them apart (``ok``): a number's check looks at no expression, so there ``ok`` stands; formulas
        equal at every point to ``IDENTICAL`` are the same; others are checked with both expressions."""
        if not a.formula:
            return ok is True
        if check_entry(a.entry(), target, self.item.accept, IDENTICAL, self.budget).ok:
            return True
        mine, theirs = self.expression(a.value), self.expression(b.value)
        if mine is None or theirs is None:
            return False
        verdict = check_entry(a.entry(mine), dataclasses.replace(target, expr=theirs),
                              self.item.accept, self.item.tolerance, self.budget)
        return verdict.ok is True

    def classes(self, entries: list[WrongEntry]) -> dict[tuple, int]:
        """Text key -> class number for the wrong entries of one position, most common texts first."""
        found: dict[tuple, list[WrongEntry]] = {}
        for e in entries:
            found.setdefault(_text_key(e.value), []).append(e)
        representatives: list[WrongEntry] = []
        targets: list[Target] = []
        classes: dict[tuple, int] = {}
        for k in sorted(found, key=lambda k: (-len(found[k]), k)):
            candidate, match = found[k][0], None
            entry = candidate.entry()
            if targets and not self.clock.over():
                oks = right_against(entry, targets, self.item.accept, self.item.tolerance, self.budget)
                match = next((n for n, ok in enumerate(oks) if ok is not False
                              and self.confirmed(candidate, representatives[n], targets[n], ok)), None)
            if match is None:
                match = len(representatives)
                representatives.append(candidate)
                targets.append(Target(entry.points, entry.config, entry.is_formula))
            classes[k] = match
        return classes


def _wrong_answers(pk: ProblemKey, item: SheetItem, answers: list, budget: Budget,
                   clock: _Clock) -> tuple[WrongAnswer, ...]:
    """The most common groups of equivalent answers among ``answers`` (ItemResults with ``wrong``;
    one item's answers all have its shape)."""
    size = len(answers[0].wrong)
    grouping = _Grouping(pk, item, budget, clock)
    positions = [grouping.classes([WrongEntry(*a.wrong[k]) for a in answers if a.wrong[k]]) for k in range(size)]
    groups: dict[tuple, Counter] = {}
    for a in answers:
        signature = tuple(-1 if e is None else positions[k][_text_key(e[0])] for k, e in enumerate(a.wrong))
        groups.setdefault(signature, Counter())[a.given] += 1
    shown = [WrongAnswer(min(c, key=lambda g: (-c[g], g)), sum(c.values())) for c in groups.values()]
    return tuple(sorted(shown, key=lambda w: (-w.students, w.given))[:SHOWN])


def _item_stats(pk: ProblemKey, item: SheetItem, results: list, first: int, budget: Budget,
                clock: _Clock) -> ItemStats:
    wrong = [i for i in results if i.wrong]
    earned = Counter(i.points for i in results)         # few distinct values: cheap to add up
    return ItemStats(pk.problem.id, item.name, pk.references[item.name].label,
                     item.points, len(results), sum((p * n for p, n in earned.items()), Fraction(0)),
                     sum(1 for i in results if i.points == item.points), Counter(i.status for i in results),
                     first, len(wrong), _wrong_answers(pk, item, wrong, budget, clock) if wrong else ())


def analyse(key: AnswerKey, course: CourseResult, seconds: float = SECONDS) -> Analysis:
    """Every item's figures and its most common wrong answers (see the module docstring)."""
    by_item: dict[tuple[str, str], list] = {}
    for r in course.results:
        if r.error is None:
            for i in r.items:
                by_item.setdefault((i.problem, i.item), []).append(i)
    first = course.first_wrong_counts()
    budget, clock = Budget(), _Clock(seconds)
    stats = [_item_stats(pk, item, by_item.get((pk.problem.id, item.name), []),
                         first.get((pk.problem.id, item.name), 0), budget, clock)
             for pk in key.problems for item in pk.problem.items]
    order = sorted(range(len(stats)), key=lambda k: (stats[k].mean_share, stats[k].full_share, k))
    ranks = {k: n + 1 for n, k in enumerate(order)}
    return Analysis(tuple(dataclasses.replace(s, rank=ranks[k]) for k, s in enumerate(stats)), clock.out)


__all__ = ["SHOWN", "SECONDS", "WrongAnswer", "ItemStats", "Analysis", "analyse"]
