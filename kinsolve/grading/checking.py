r"""The verdict on one entry of an answer: numbers within tolerance, formulas by equivalence.

An entry of a student's answer and of its target (the expected value, or the
value recomputed from the student's own earlier steps) are both known by their
values at the answer key's seeded random points and at the problem's
configuration.  The rules (``docs/grading.md``):

* a **formula** is compared at the random points (:func:`numeric.agree`); when the
  points agree it is checked exactly under a time limit (:func:`compare`): equal
  (:func:`kinsolve.symbolic.simplify.is_zero`, verdict ``exact``); not equal, but every
  coefficient of its canonical trigonometric form within tolerance of the expected one
  (rounded coefficients such as ``8.4853*c4``: ``numeric``); or not equal -- then it is
  wrong, whatever the random points say (``0.001*l1`` added is a different formula).
  Only when the exact check cannot finish does the numeric agreement stand
  (``unconfirmed``, and the feedback says so);
* a **number** is compared with the target's value at the configuration:
  $|a - b| \le \max(r\cdot\max(|a|,|b|), t)$; for an item that accepts only formulas a
  number counts only where the expected entry is itself a constant;
* with ``accept: number`` a formula is evaluated at the configuration first.

When the numbers cannot decide (too few finite points) the exact test decides
alone; when that runs out of time the entry is left for a person (``review``).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import sympy

from ..symbolic import deadline
from ..checking.answer_key import close
from ..present.notation import number
from ..model.problem import Tolerance
from ..symbolic.simplify import is_zero, trig_normal
from .numeric import agree, close_value

__all__ = ["Entry", "Target", "Verdict", "Budget", "check_entry", "show_number"]


@dataclass(frozen=True)
class Entry:
    """One entry of a student's answer: the parsed expression and its values."""

    expr: sympy.Expr
    is_formula: bool              # has symbols (else a constant, known exactly)
    points: np.ndarray | None     # values at the key's random points; None: could not evaluate
    config: complex | None        # value at the problem's configuration; None: not numeric there


@dataclass(frozen=True)
class Target:
    """One entry of what an answer is compared with."""

    points: np.ndarray | None     # None: the target is known at the configuration only
    config: complex | None
    symbolic: bool                # the expected entry depends on the variables
    expr: sympy.Expr | None = None  # for the exact confirmation (expected values only)


@dataclass(frozen=True)
class Verdict:
    """``ok`` True (credit), False (no credit) or None (undecided: for a person to review)."""

    ok: bool | None
    code: str
    detail: str = ""


class _OutOfTime(Exception):
    pass


class Budget:
    """Time for exact confirmations: ``per_check`` seconds each, ``total`` for one submission.

    A check runs under a real-time interval timer (``SIGALRM``, :mod:`kinsolve.symbolic.deadline`) and
    is interrupted when it overruns; where no such timer can be set (not the main thread,
    no ``setitimer``, another deadline already running) exact checks are skipped and the
    numeric verdict stands.  A check that does not return even then is the process pool's
    to kill.
    """

    def __init__(self, per_check: float = 0.5, total: float = 3.0, enabled: bool = True) -> None:
        self.per_check, self.left, self.enabled = per_check, total, enabled

    def run(self, function, *args):
        """``function(*args)``, or None when disabled, out of budget, or interrupted (nested
        inside the submission's own deadline, which, when it passes first, wins)."""
        if not self.enabled or self.left <= 0 or not deadline.available():
            return None
        start = time.perf_counter()
        try:
            with deadline.deadline(min(self.per_check, self.left), _OutOfTime):
                return function(*args)
        except _OutOfTime:
            return None
        finally:
            self.left -= time.perf_counter() - start


def _coefficients(expr: sympy.Expr) -> dict | None:
    """An expanded sum as {symbolic monomial: numeric coefficient} (None: a coefficient is not a number)."""
    out: dict = {}
    for term in sympy.Add.make_args(expr):
        numeric, symbolic = [], []
        for factor in sympy.Mul.make_args(term):
            (symbolic if factor.free_symbols else numeric).append(factor)
        try:
            value = complex(sympy.Mul(*numeric))
        except (TypeError, ValueError, OverflowError):
            return None
        monomial = sympy.Mul(*symbolic)
        out[monomial] = out.get(monomial, 0) + value
    return out


def _has_denominator(expr: sympy.Expr) -> bool:
    return any(p.exp.is_negative and p.base.free_symbols for p in expr.atoms(sympy.Pow))


def _angle(arg: sympy.Expr) -> bool:
    """An integer combination of symbols plus a rational multiple of pi (not sin(1): sympy would not
    see that sin(2) = 2 sin(1) cos(1))."""
    for term in sympy.Add.make_args(arg):
        coeff, rest = term.as_coeff_Mul()
        if not (coeff.is_Rational and (rest.is_Symbol and coeff.is_Integer or rest is sympy.pi)):
            return False
    return True


def decidable(expr: sympy.Expr) -> bool:
    r"""Whether the exact zero test is complete for ``expr``: a rational function of symbols and of
    sines and cosines of integer combinations of them, with rational numbers, $\pi$ and square
    roots of rationals. Then "not zero" is a proof; elsewhere (half angles, ``atan2``, ``sqrt``
    of a symbol, nested radicals) it may only mean "not recognised".

    >>> t = sympy.Symbol("theta2")
    >>> decidable(sympy.sin(2*t) + sympy.sqrt(2)), decidable(sympy.sin(t/2)), decidable(sympy.sqrt(t))
    (True, False, False)
    """
    for node in sympy.preorder_traversal(expr):
        if isinstance(node, (sympy.sin, sympy.cos)):
            if not _angle(node.args[0]):
                return False
        elif node.is_Pow:
            if not (node.exp.is_Integer or node.base.is_Rational and node.exp == sympy.S.Half):
                return False
        elif not (node.is_Add or node.is_Mul or node.is_Symbol or node.is_Rational or node is sympy.pi):
            return False
    return True


def compare(answer: sympy.Expr, expected: sympy.Expr, tol: Tolerance) -> str:
    """The exact check of a formula against the expected one (slow: run it under a time limit).

    ``equal``; ``rounded`` -- not equal, but both are polynomials in the joint sines and cosines
    and the parameters whose canonical forms have every coefficient within ``tol`` (someone
    wrote 8.4853 for 6·√2); ``differs``; ``review`` -- not equal, and no coefficients to compare
    (a symbolic denominator); ``unknown`` -- the exact test cannot decide (see :func:`decidable`).
    """
    if is_zero(answer - expected):
        return "equal"
    if not (decidable(answer) and decidable(expected)):
        return "unknown"
    if _has_denominator(answer) or _has_denominator(expected):
        return "review"
    mine, theirs = _coefficients(trig_normal(answer)), _coefficients(trig_normal(expected))
    if mine is None or theirs is None:
        return "review"
    within = all(close(mine.get(m, 0), theirs.get(m, 0), tol) for m in mine.keys() | theirs.keys())
    return "rounded" if within else "differs"


_EXACT: dict = {}   # (answer, expected, tolerance) -> compare(), per process: each pair is checked once


def _exact(answer: sympy.Expr, expected: sympy.Expr, tol: Tolerance, budget: Budget) -> str | None:
    key = (answer, expected, tol)
    if key not in _EXACT:
        try:
            result = budget.run(compare, answer, expected, tol)
        except Exception:                 # sympy failed on it: as if out of time (the feedback says so)
            return None
        if result is None:
            return None
        if len(_EXACT) > 5_000:
            _EXACT.clear()
        _EXACT[key] = result
    return _EXACT[key]


ROUNDED_BUT_DIFFERENT = ("agrees within tolerance at the random points, but is not the expected formula "
                         "(checked exactly)")


def show_number(value: complex | None) -> str:
    """A value for messages: 6 significant digits, the imaginary part only when there is one."""
    if value is None or not np.isfinite(value):
        return "—"
    if abs(value.imag) <= 1e-12 * max(1.0, abs(value.real)):
        return number(value.real)
    return f"{number(value.real)} + {number(value.imag)}i"


def _numbers(a: complex | None, b: complex | None, tol: Tolerance, code: str) -> Verdict:
    if a is None or b is None:
        return Verdict(False, "no_value", "cannot be evaluated at the configuration")
    if close_value(a, b, tol):
        return Verdict(True, code)
    return Verdict(False, "differs", f"{show_number(a)} ≠ {show_number(b)}")


def check_entry(a: Entry, t: Target, accept: str, tol: Tolerance, budget: Budget) -> Verdict:
    """The verdict on one entry (see the module docstring for the rules)."""
    if a.is_formula and accept == "number":
        return _numbers(a.config, t.config, tol, "at_configuration")
    if not a.is_formula:
        if not t.symbolic:
            reference = t.config if t.config is not None else (t.points[0] if t.points is not None else None)
            return _numbers(a.config, reference, tol, "number")
        if accept == "formula":
            return Verdict(False, "formula_expected", "a formula is asked for, not a number")
        if t.config is None:
            return Verdict(False, "formula_expected",
                           "a formula is asked for (there is no configuration to check a number at)")
        return _numbers(a.config, t.config, tol, "at_configuration")
    decided = agree(a.points, t.points, tol) if a.points is not None and t.points is not None else None
    if decided is False:
        if a.config is not None and t.config is not None and close_value(a.config, t.config, tol):
            return Verdict(False, "differs", "right at the configuration, but not as a formula")
        return Verdict(False, "differs", "formula differs")
    exact = _exact(a.expr, t.expr, tol, budget) if t.expr is not None else None
    if exact == "equal":
        return Verdict(True, "exact")
    if exact == "rounded":
        return Verdict(True, "numeric")
    if exact == "differs":
        return Verdict(False, "differs", ROUNDED_BUT_DIFFERENT if decided else "formula differs")
    if exact == "review" or not decided:
        return Verdict(None, "undecided", "agrees within tolerance at the random points but is not exactly "
                       "equal, and its coefficients cannot be compared" if decided else
                       "could not be checked automatically")
    return Verdict(True, "unconfirmed")   # the exact check did not finish, or cannot decide: the numbers stand
