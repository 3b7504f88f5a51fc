"""The answer-key check: a problem's ``expected:`` items against a derivation.

Numbers are compared with the numeric value (relative tolerance, with an
absolute floor near zero); formulas by exact equivalence (the canonical
trigonometric normal form of :mod:`kinsolve.simplify`), with evaluation at
seeded random points as a second opinion for forms outside its reach.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

import sympy

from .constants import atom_values
from .derivation import Derivation, Step
from .errors import InputError
from .problem import Expected, Problem, Tolerance
from .simplify import is_zero


@dataclass(frozen=True)
class Check:
    """The verdict on one answer-key item."""

    name: str
    passed: bool
    detail: str
    line: int | None = None
    skipped: bool = False


def close(a: float, b: float, tol: Tolerance) -> bool:
    """|a - b| <= max(relative * max(|a|, |b|), absolute).

    >>> close(18.7071, 18.707, Tolerance())
    True
    >>> close(1.0, 1.01, Tolerance())
    False
    """
    return abs(a - b) <= max(tol.relative * max(abs(a), abs(b)), tol.absolute)


def equivalent(a: sympy.Expr, b: sympy.Expr, seed: int = 0, points: int = 6) -> bool:
    """True when two formulas are equal: exactly, or at seeded random points to 1e-9.

    >>> t = sympy.Symbol("theta1")
    >>> equivalent(sympy.sin(2*t), 2*sympy.sin(t)*sympy.cos(t))
    True
    """
    difference = sympy.sympify(a) - sympy.sympify(b)
    if is_zero(difference):
        return True
    constants = atom_values(difference)          # constant angles stay at their values
    difference = difference.xreplace(constants)
    symbols = sorted(difference.free_symbols, key=lambda s: s.name)
    rng = random.Random(seed)
    f = sympy.lambdify(symbols, difference, "math")
    g = sympy.lambdify(symbols, (abs(sympy.sympify(a)) + abs(sympy.sympify(b)) + 1).xreplace(constants), "math")
    try:
        for _ in range(points):
            x = [rng.uniform(-2, 2) for _ in symbols]
            if abs(f(*x)) > 1e-9 * g(*x):
                return False
    except (ValueError, ZeroDivisionError, OverflowError, TypeError):
        return False
    return True


def _entry_verdict(expected, expression, value, tol: Tolerance) -> str | None:
    """None when the entry matches, else a short reason."""
    if expected.free_symbols:
        return None if equivalent(expression, expected) else "formula differs"
    target = float(sympy.N(expected))
    if value is None:
        if expression.free_symbols:
            return "the result is symbolic here (no configuration); the key gives a number"
        value = float(sympy.N(expression))
    return None if close(value, target, tol) else f"{value:.6g} ≠ {target:.6g}"


def check_item(item: Expected, quantity: Step, tol: Tolerance) -> Check:
    """Compare one answer-key item entry by entry."""
    if item.value.shape != quantity.expression.shape:
        shape = item.value.shape if item.value.shape[1] != 1 else item.value.shape[0]
        real = quantity.expression.shape if quantity.expression.shape[1] != 1 else quantity.expression.shape[0]
        raise InputError(f"the key has shape {shape}, the result {item.name!r} has shape {real}",
                         field=item.field, line=item.line)
    problems = []
    for index in range(len(item.value)):
        i, j = divmod(index, item.value.cols)
        value = quantity.value[i][j] if quantity.value is not None else None
        reason = _entry_verdict(item.value[i, j], quantity.expression[i, j], value, tol)
        if reason:
            problems.append(f"entry {index + 1}: {reason}")
    return Check(item.name, not problems, "; ".join(problems) or "matches", item.line)


def check_answers(problem: Problem, derivation: Derivation, strict: bool = True) -> tuple[Check, ...]:
    """Every ``expected:`` item of the problem, checked.

    An unknown name is an input error -- unless ``strict`` is off (the command line chose
    a narrower derivation than the file's, e.g. one Jacobian method): then it is skipped.
    """
    checks = []
    for item in problem.expected:
        quantity = derivation.quantity(item.name)
        if quantity is None and not strict:
            checks.append(Check(item.name, True, "not derived here, not checked", item.line, skipped=True))
            continue
        if quantity is None:
            raise InputError(f"unknown result {item.name!r}; this task gives: "
                             + ", ".join(derivation.names()), file=problem.path, field=item.field,
                             line=item.line)
        try:
            checks.append(check_item(item, quantity, problem.tolerance))
        except InputError as exc:
            exc.file = problem.path
            raise
    return tuple(checks)
