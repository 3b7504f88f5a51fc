r"""The verdict on one entry of an answer: numbers within tolerance, formulas by equivalence.

An entry of a student's answer and of its target (the expected value, or the
value recomputed from the student's own earlier steps) are both known by their
values at the answer key's seeded random points and at the problem's
configuration.  The rules (``docs/grading.md``):

* a **formula** is compared at the random points (:func:`numeric.agree`); when the
  points agree it is confirmed exactly, where that is cheap, by
  :func:`kinsolve.simplify.is_zero` under a time limit -- the verdict then reads
  ``exact``, otherwise ``numeric`` (equal within tolerance, e.g. rounded coefficients);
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

from .. import alarm
from ..notation import number
from ..problem import Tolerance
from ..simplify import is_zero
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

    A check runs under a real-time interval timer (``SIGALRM``, :mod:`kinsolve.alarm`) and
    is interrupted when it overruns; where no such timer can be set (not the main thread,
    no ``setitimer``, another deadline already running) exact checks are skipped and the
    numeric verdict stands.  A check that does not return even then is the process pool's
    to kill.
    """

    def __init__(self, per_check: float = 0.5, total: float = 3.0, enabled: bool = True) -> None:
        self.per_check, self.left, self.enabled = per_check, total, enabled

    def run(self, function, *args):
        """``function(*args)``, or None when disabled, out of budget, or interrupted."""
        if not self.enabled or self.left <= 0 or not alarm.available():
            return None
        start = time.perf_counter()
        try:
            with alarm.deadline(min(self.per_check, self.left), _OutOfTime):
                return function(*args)
        except _OutOfTime:
            return None
        finally:
            self.left -= time.perf_counter() - start


_EXACT: dict = {}   # (answer, expected) -> bool, per process: the same formula is confirmed once


def _exact(answer: sympy.Expr, expected: sympy.Expr, budget: Budget) -> bool | None:
    key = (answer, expected)
    if key not in _EXACT:
        result = budget.run(is_zero, answer - expected)
        if result is None:
            return None
        if len(_EXACT) > 5_000:
            _EXACT.clear()
        _EXACT[key] = bool(result)
    return _EXACT[key]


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
    exact = _exact(a.expr, t.expr, budget) if t.expr is not None else None
    if decided:
        return Verdict(True, "exact" if exact else "numeric")
    if exact is None:
        return Verdict(None, "undecided", "could not be checked automatically")
    return Verdict(exact, "exact" if exact else "differs", "" if exact else "formula differs")
