"""The answer-key check: a problem's ``expected:`` items against its derivation.

Every entry of an item is checked by the rules of the checking core (``docs/grading.md``,
*Checking*) as a student's answer with ``accept: either`` is graded: a number against the
derived value at the configuration, a formula against the derived formula -- the exact
test first, the problem's random points (:mod:`.points`) where that does not prove them
equal -- with the problem's ``tolerance`` and one time :class:`~.exact.Budget` per problem.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy

from ..derivation import Derivation, Step
from ..errors import InputError
from ..model.problem import Expected, Problem, Tolerance
from .exact import Budget
from .entries import Entry, Target, check_expected
from .verdicts import HOW, Reason, Verdict, shape_error, weakest

__all__ = ["Check", "check_answers", "check_item"]


@dataclass(frozen=True)
class Check:
    """The verdict on one answer-key item: ``reason`` is the weakest entry's reason code
    (:class:`~.verdicts.Reason`), ``mismatches`` the (row, column) of every entry that is not
    right, counted from 0."""

    name: str
    passed: bool
    detail: str
    line: int | None = None
    skipped: bool = False
    reason: str = ""
    mismatches: tuple[tuple[int, int], ...] = ()


class _Lazy:
    """The problem's random points, drawn the first time a formula needs them (numpy is imported
    only then: a command whose key the exact test confirms never loads it)."""

    def __init__(self, problem: Problem, symbols: set) -> None:
        self.problem, self.symbols, self.points = problem, symbols, None

    def __call__(self):
        if self.points is None:
            from .points import problem_points
            self.points = problem_points(self.problem, f"{self.problem.title}/{self.problem.part}", self.symbols)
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


def _words(verdict: Verdict) -> str:
    if verdict.reason is Reason.FORMULA_EXPECTED:
        return "the result is symbolic here (no configuration); the key gives a number"
    return verdict.detail or verdict.reason.value


def check_item(item: Expected, quantity: Step, tol: Tolerance, budget: Budget, points: _Lazy) -> Check:
    """Compare one answer-key item entry by entry (a key of the wrong shape is an input error)."""
    wrong = shape_error(item.value.shape, quantity.expression.shape)
    if wrong:
        raise InputError(f"the key of {item.name!r} does not have the result's shape: {wrong}",
                         field=item.field, line=item.line)
    verdicts, problems, right = [], [], []
    for index in range(len(item.value)):
        i, j = divmod(index, item.value.cols)
        verdict = _entry_verdict(item.value[i, j], quantity, i, j, tol, budget, points)
        verdicts.append(((i, j), verdict))
        if not verdict.ok:
            problems.append(f"entry {index + 1}: {_words(verdict)}")
        elif verdict.reason in (Reason.NUMERIC, Reason.UNCONFIRMED):
            right.append(f"entry {index + 1}: {HOW[verdict.reason]}")
    reason = weakest(v.reason for _, v in verdicts).value if verdicts else ""
    detail = "; ".join(problems) or "matches" + (f" ({'; '.join(right)})" if right else "")
    return Check(item.name, not problems, detail, item.line, reason=reason,
                 mismatches=tuple(at for at, v in verdicts if not v.ok))


def check_answers(problem: Problem, derivation: Derivation, strict: bool = True) -> tuple[Check, ...]:
    """Every ``expected:`` item of the problem, checked.

    An unknown name is an input error -- unless ``strict`` is off (the command line chose
    a narrower derivation than the file's, e.g. one Jacobian method): then it is skipped.
    """
    found = {item.name: derivation.quantity(item.name) for item in problem.expected}
    symbols = set().union(*(item.value.free_symbols for item in problem.expected),
                          *(q.expression.free_symbols for q in found.values() if q is not None))
    checks, budget, points = [], Budget(), _Lazy(problem, symbols)
    for item in problem.expected:
        quantity = found[item.name]
        if quantity is None and not strict:
            checks.append(Check(item.name, True, "not derived here, not checked", item.line, skipped=True))
            continue
        if quantity is None:
            raise InputError(f"unknown result {item.name!r}; this task gives: "
                             + ", ".join(derivation.names()), file=problem.path, field=item.field,
                             line=item.line)
        try:
            checks.append(check_item(item, quantity, problem.tolerance, budget, points))
        except InputError as exc:
            exc.file = problem.path
            raise
    return tuple(checks)
