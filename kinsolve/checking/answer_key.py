"""The answer-key check: a problem's ``expected:`` items against its derivation.

Every entry of an item is checked by the rules of the checking core (``docs/grading.md``,
*Checking*) as a student's answer with ``accept: either`` is graded: a number against the
derived value at the configuration, a formula against the derived formula -- the exact
test first, the problem's random points (:mod:`.points`) where that does not prove them
equal -- with the problem's ``tolerance`` and one time :class:`~.exact.Budget` per problem.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import sympy

from ..derivation import Derivation, Step
from ..errors import InputError
from ..model.problem import Expected, Problem, Tolerance
from ..symbolic.intermediates import has_intermediates
from ..symbolic.normal import is_zero
from .exact import Budget
from .entries import Entry, Target, check_expected
from .verdicts import Reason, Verdict, Why, shape_error, weakest

__all__ = ["Check", "EntryCheck", "Question", "Skip", "check_answers", "check_item", "skipped"]


class Skip(str, Enum):
    """Why an answer-key item was not checked (the values are the codes written out)."""

    NOT_DERIVED = "not_derived"          # the command's options leave this quantity out (one method)
    OTHER_QUESTION = "other_question"    # an option changed what this quantity is (another frame, rows, tool)
    OTHER_TASK = "other_task"            # the command solves another task than the file's


@dataclass(frozen=True)
class Question:
    """How the command's question differs from the one a file's key answers: the file's task and
    each changed option as (option, the file's value, the command's value) -- ``changed`` those
    that change quantities (a frame, rows, a tool), ``route`` those that change only the way to
    them (the Jacobian method)."""

    task: str
    changed: tuple[tuple[str, object, object], ...] = ()
    route: tuple[tuple[str, object, object], ...] = ()


@dataclass(frozen=True)
class EntryCheck:
    """One entry of an item that is wrong, undecided or right in a way worth saying: its (row,
    column) counted from 0, the reason, the key's entry, the derived one and its value at the
    configuration, and what the verdict saw (``why``, ``values``: e.g. two numbers that differ)."""

    row: int
    column: int
    reason: Reason
    ok: bool | None
    expected: sympy.Expr
    got: sympy.Expr
    value: complex | None = None
    why: Why | None = None
    values: tuple = ()


@dataclass(frozen=True)
class Check:
    """The verdict on one answer-key item: ``reason`` is the weakest entry's reason code
    (:class:`~.verdicts.Reason`), ``mismatches`` the (row, column) of every entry that is not
    right, counted from 0; ``entries`` those entries (and the right ones found right only
    within tolerance), ``shape`` the item's; a skipped item says why in ``skip`` and
    ``question``.  Presenters word it (:func:`kinsolve.present.labels.check_detail`)."""

    name: str
    passed: bool
    line: int | None = None
    skipped: bool = False
    reason: str = ""
    mismatches: tuple[tuple[int, int], ...] = ()
    entries: tuple[EntryCheck, ...] = ()
    shape: tuple[int, int] = (1, 1)
    skip: Skip | None = None
    question: Question | None = None


class _Lazy:
    """The problem's random points, drawn the first time a formula needs them (numpy is imported
    only then: a command whose key the exact test confirms never loads it)."""

    def __init__(self, problem: Problem, symbols: set, values: dict) -> None:
        self.problem, self.symbols, self.values, self.points = problem, symbols, values, None

    def __call__(self):
        if self.points is None:
            from .points import problem_points
            self.points = problem_points(self.problem, f"{self.problem.title}/{self.problem.part}", self.symbols,
                                         self.values)
        return self.points


def _entry_verdict(key: sympy.Expr, step: Step, i: int, j: int, tol: Tolerance, budget: Budget,
                   points: _Lazy) -> Verdict:
    expr = step.expression[i, j]
    config = step.value[i][j] if step.value is not None else None
    if config is None and not expr.free_symbols:
        config = complex(sympy.N(expr, 17))
    target = Target(None, config, bool(expr.free_symbols), expr)

    def evaluated() -> tuple[Entry, Target]:
        from .numeric import Unsupported, entry, evaluate
        at = points()
        try:
            values = evaluate(expr, at.env, at.size)
        except Unsupported:               # the exact test decides alone
            values = None
        return entry(key, at), Target(values, config, target.symbolic, expr)

    return check_expected(key, target, tol, budget, evaluated)


def check_item(item: Expected, quantity: Step, tol: Tolerance, budget: Budget, points: _Lazy) -> Check:
    """Compare one answer-key item entry by entry (a key of the wrong shape is an input error)."""
    wrong = shape_error(item.value.shape, quantity.expression.shape)
    if wrong:
        raise InputError(f"the key of {item.name!r} does not have the result's shape: {wrong}",
                         field=item.field, line=item.line)
    verdicts, noted = [], []
    for index in range(len(item.value)):
        i, j = divmod(index, item.value.cols)
        verdict = _entry_verdict(item.value[i, j], quantity, i, j, tol, budget, points)
        verdicts.append(((i, j), verdict))
        if not verdict.ok or verdict.reason in (Reason.NUMERIC, Reason.UNCONFIRMED):
            value = quantity.value[i][j] if quantity.value is not None else None
            noted.append(EntryCheck(i, j, verdict.reason, verdict.ok, item.value[i, j], quantity.expression[i, j],
                                    value, verdict.why, verdict.values))
    reason = weakest(v.reason for _, v in verdicts).value if verdicts else ""
    mismatches = tuple(at for at, v in verdicts if not v.ok)
    return Check(item.name, not mismatches, item.line, reason=reason, mismatches=mismatches,
                 entries=tuple(noted), shape=item.value.shape)


def skipped(item: Expected, why: Skip, question: Question | None = None) -> Check:
    """An item not checked, and why."""
    return Check(item.name, True, item.line, skipped=True, reason=why.value, shape=item.value.shape,
                 skip=why, question=question)


def _same(a: Step, b: Step) -> bool:
    """The same quantity in two derivations: the same symbol, formula and value (then a key of
    one applies to the other).  The intermediates of two derivations are different symbols even
    where they stand for the same formulas: a formula in them is the same where the difference
    vanishes (the zero test, through their definitions)."""
    if (a.quantity, a.frame, a.of) != (b.quantity, b.frame, b.of) or a.value != b.value:
        return False
    if a.expression == b.expression:
        return True
    return (a.expression.shape == b.expression.shape and has_intermediates(a.expression)
            and all(is_zero(x - y) for x, y in zip(a.expression, b.expression)))


def check_answers(problem: Problem, derivation: Derivation, strict: bool = True, *,
                  question: Question | None = None, reference: Derivation | None = None) -> tuple[Check, ...]:
    """Every ``expected:`` item of the problem, checked.

    An unknown name is an input error -- unless ``strict`` is off (the command line chose
    a narrower derivation than the file's, e.g. one Jacobian method): then it is skipped.
    ``question`` says how the command's options changed the file's question; ``reference``
    is then the file's own question derived (None: the options change no quantity, only the
    way to it). An item whose quantity the options changed is skipped; one they left as it
    was (a velocity step under another ``--frame``) is checked.
    """
    found = {item.name: derivation.quantity(item.name) for item in problem.expected}
    symbols = set().union(*(item.value.free_symbols for item in problem.expected),
                          *(q.expression.free_symbols for q in found.values() if q is not None))
    checks, budget, points = [], Budget(), _Lazy(problem, symbols, dict(derivation.values))
    for item in problem.expected:
        quantity = found[item.name]
        if quantity is None and not strict:
            checks.append(skipped(item, Skip.NOT_DERIVED, question))
            continue
        if quantity is None:
            raise InputError(f"unknown result {item.name!r}; this task gives: "
                             + ", ".join(derivation.names()), file=problem.path, field=item.field,
                             line=item.line)
        if reference is not None:
            asked = reference.quantity(item.name)
            if asked is None or not _same(asked, quantity):
                checks.append(skipped(item, Skip.OTHER_QUESTION, question))
                continue
        try:
            checks.append(check_item(item, quantity, problem.tolerance, budget, points))
        except InputError as exc:
            exc.file = problem.path
            raise
    return tuple(checks)
