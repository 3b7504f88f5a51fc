r"""The verdict on one entry: numbers within tolerance, formulas by equivalence.

An entry of an answer (a student's, or an ``expected:`` item of a problem file) and of
its target (the derived value, or the value recomputed from the student's own earlier
steps) are known by their values at seeded random points (:mod:`.points`) and at the
problem's configuration, and by their expressions.  The rules, described once in
``docs/grading.md`` (*Checking*):

* a **formula** is equal to its target when the exact zero test says so (:mod:`.exact`),
  equal within tolerance when only rounded coefficients differ, and not equal when the
  exact test says so -- whatever the random points say.  A counterexample, a random point
  where the two differ by more than the tolerance, is a proof of "not equal" too.  Where
  the exact test cannot decide (forms outside its reach) or runs out of time, agreement at
  the points stands (``unconfirmed``) -- unless the answer holds a form the expected formula
  does not (:class:`.exact.Form`: ``atan2``, a half angle, ``exp`` ...), which could hide a
  small extra term: then, as when neither decides, the entry is for a person;
* a value with an imaginary part above the absolute tolerance, where the target's is not, is
  **not a real number** (at the configuration, or at any random point) -- never "close";
* a **number** is compared with the target's value at the configuration (or with the
  target itself where that is a constant): $|a - b| \le \max(r\cdot\max(|a|,|b|), t)$;
* ``accept`` (grading): ``number`` evaluates a formula at the configuration first;
  ``formula`` lets a number count only where the target is itself a constant.

Which of the two proofs is looked for first is the caller's choice of cost, not of
verdict: grading evaluates at the points first (:func:`check_entry`: many answers are
wrong, and a counterexample costs microseconds), the answer key tests exactly first
(:func:`check_expected`: keys are right, and a command that checks a right key needs no
numeric library).  The two could only disagree where rounding ruins the evaluation
(an answer that cancels a term of 10^15 against another), and there the first proof found stands.
This module imports no numpy: the points are evaluated only when a formula needs them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import sympy

from ..model.problem import Tolerance
from .exact import MAX_POWER, Budget, Exact, Form, exact, forms
from .verdicts import Reason, Verdict, Why, close_value, imaginary

__all__ = ["Entry", "Target", "check_entry", "constant_formula", "right_against", "check_expected", "settle",
           "unsettled"]


@dataclass(frozen=True)
class Entry:
    """One entry of an answer: the parsed expression and its values."""

    expr: sympy.Expr
    is_formula: bool              # has symbols (else a constant, known exactly)
    points: object | None         # values at the random points (a numpy array); None: could not evaluate
    config: complex | None        # value at the problem's configuration; None: not numeric there


@dataclass(frozen=True)
class Target:
    """One entry of what an answer is compared with."""

    points: object | None         # values at the random points; None: known at the configuration only
    config: complex | None
    symbolic: bool                # the target depends on the variables
    expr: sympy.Expr | None = None  # for the exact test (derived values only, not recomputed ones)


def _numbers(a: complex | None, b: complex | None, tol: Tolerance, reason: Reason) -> Verdict:
    if a is None or b is None:
        return Verdict(False, Reason.NO_VALUE, Why.NO_VALUE_HERE)
    if imaginary(a, tol) and not imaginary(b, tol):
        return Verdict(False, Reason.NOT_REAL, Why.NOT_REAL_NUMBER, (a,))
    if close_value(a, b, tol):
        return Verdict(True, reason)
    return Verdict(False, Reason.DIFFERS, Why.NUMBERS_DIFFER, (a, b))


def _number(a: Entry, t: Target, accept: str, tol: Tolerance) -> Verdict:
    """A constant answer."""
    if not t.symbolic:
        reference = t.config if t.config is not None else (t.points[0] if t.points is not None else None)
        return _numbers(a.config, reference, tol, Reason.NUMBER)
    if accept == "formula":
        return Verdict(False, Reason.FORMULA_EXPECTED, Why.FORMULA_ASKED)
    if t.config is None:
        return Verdict(False, Reason.FORMULA_EXPECTED, Why.FORMULA_ASKED_NO_CONFIGURATION)
    return _numbers(a.config, t.config, tol, Reason.AT_CONFIGURATION)


def _agree(a: Entry, t: Target, tol: Tolerance) -> bool | None:
    if a.points is None or t.points is None:
        return None
    from .numeric import agree        # numpy, only when formulas are compared at the points
    return agree(a.points, t.points, tol)


def _counterexample(a: Entry, t: Target, tol: Tolerance) -> Verdict:
    if close_value(a.config, t.config, tol):
        return Verdict(False, Reason.DIFFERS, Why.RIGHT_AT_CONFIGURATION_ONLY)
    return Verdict(False, Reason.DIFFERS, Why.FORMULA_DIFFERS)


def _not_real(a: Entry, t: Target, tol: Tolerance) -> Verdict | None:
    """:attr:`Reason.NOT_REAL` where a formula's value is not real at a random point or at the
    configuration and the target's is (None: real wherever the target is)."""
    if a.points is not None:
        from .numeric import not_real
        if not_real(a.points, t.points, tol):
            return Verdict(False, Reason.NOT_REAL, Why.NOT_REAL_AT_POINTS)
    if imaginary(a.config, tol) and not imaginary(t.config, tol):
        return Verdict(False, Reason.NOT_REAL, Why.NOT_REAL_AT_CONFIGURATION, (a.config,))
    return None


def unsettled(answer: sympy.Expr, expected: sympy.Expr | None, found: Exact | None) -> frozenset[Form]:
    """The forms an answer holds that the expected formula does not, where the exact test did not
    settle the two (it cannot decide, or ran out of time); empty where it did or was not run."""
    if expected is None or found not in (Exact.UNKNOWN, Exact.TIMEOUT):
        return frozenset()
    return forms(answer) - forms(expected)


def settle(found: Exact | None, agreed: bool | None, held: frozenset[Form] = frozenset()) -> Verdict:
    """The verdict on a formula from the exact test (None: not run) and the points (None: too
    few finite values to decide), for a formula without a counterexample (see :func:`check_entry`);
    ``held``: the forms of :func:`unsettled`."""
    if found is Exact.EQUAL:
        return Verdict(True, Reason.EXACT)
    if found is Exact.ROUNDED:
        return Verdict(True, Reason.NUMERIC)
    if found is Exact.DIFFERS:
        return Verdict(False, Reason.DIFFERS, Why.ROUNDED_BUT_DIFFERENT if agreed else Why.FORMULA_DIFFERS)
    if found is Exact.REVIEW and agreed:
        return Verdict(None, Reason.UNDECIDED, Why.NO_COEFFICIENTS)
    if not agreed:
        return Verdict(None, Reason.TIMEOUT if found is Exact.TIMEOUT else Reason.UNDECIDED, Why.NOT_CHECKED)
    if held:
        return Verdict(None, Reason.UNSETTLED, Why.UNSETTLED_FORMS, tuple(sorted(held, key=list(Form).index)))
    return Verdict(True, Reason.UNCONFIRMED)   # the exact test did not finish, or cannot decide: the numbers stand


def _decided(a: Entry, t: Target, agreed: bool | None, tol: Tolerance, found: Callable[[], Exact | None]) -> Verdict:
    """A formula's verdict: not real, a counterexample, or what the exact test (``found()``) and the
    points settle."""
    unreal = _not_real(a, t, tol)
    if unreal is not None:
        return unreal
    if agreed is False:
        return _counterexample(a, t, tol)
    result = found()
    return settle(result, agreed, unsettled(a.expr, t.expr, result) if agreed else frozenset())


def _formula(a: Entry, t: Target, agreed: bool | None, tol: Tolerance, budget: Budget) -> Verdict:
    return _decided(a, t, agreed, tol, lambda: exact(a.expr, t.expr, tol, budget) if t.expr is not None else None)


def constant_formula(expr: sympy.Expr, t: Target) -> bool:
    """An integer or exact constant (0, 1, sqrt(2)/2) where the target is a formula and there is
    no configuration: a formula that happens to be constant, compared as one -- not "a number".
    A fraction such as 1.5 is taken for a number, which needs a configuration."""
    return (t.symbolic and t.config is None and t.expr is not None and expr is not None
            and not expr.free_symbols and (expr.is_Integer or not expr.is_Rational))


def check_entry(a: Entry, t: Target, accept: str, tol: Tolerance, budget: Budget) -> Verdict:
    """The verdict on one entry, the points first (see the module docstring for the rules)."""
    if a.is_formula and accept == "number":
        return _numbers(a.config, t.config, tol, Reason.AT_CONFIGURATION)
    if not a.is_formula and not (accept != "number" and constant_formula(a.expr, t)):
        return _number(a, t, accept, tol)
    return _formula(a, t, _agree(a, t, tol), tol, budget)


def right_against(a: Entry, targets: Sequence[Target], accept: str, tol: Tolerance,
                  budget: Budget) -> list[bool | None]:
    """``[check_entry(a, t, ...).ok for t in targets]``, a formula's random points compared with
    every target's at once (for comparing one answer with many others)."""
    usable = [t.points is not None for t in targets]
    if not (a.is_formula and accept != "number" and a.points is not None and any(usable)):
        return [check_entry(a, t, accept, tol, budget).ok for t in targets]
    from .numeric import agree_rows
    rows = iter(agree_rows(a.points, [t.points for t, u in zip(targets, usable) if u], tol))
    agreed = [next(rows) if u else None for u in usable]
    return [False if ag is False else _formula(a, t, ag, tol, budget).ok for t, ag in zip(targets, agreed)]


def check_expected(key: sympy.Expr, t: Target, tol: Tolerance, budget: Budget,
                   evaluated: Callable[[], tuple[Entry, Target]]) -> Verdict:
    """The verdict on one entry of an answer key (``accept: either``), the exact test first;
    ``evaluated()`` gives the key's entry and the target with their values at the points,
    for when they are needed."""
    if not key.free_symbols and not constant_formula(key, t):
        return _number(Entry(key, False, None, complex(sympy.N(key, 17))), t, "either", tol)
    found = exact(key, t.expr, tol, budget)
    if found is Exact.EQUAL:
        return settle(found, None)
    a, t = evaluated()
    return _decided(a, t, _agree(a, t, tol), tol, lambda: found)
