r"""Fast numeric evaluation of expressions at many points at once, and agreement at the points.

Formulas are compared by evaluating both sides at seeded random points (:mod:`.points`;
the way WeBWorK and Numbas do).  ``sympy.lambdify`` generates and compiles code for
every expression, which costs milliseconds; here the sympy tree (of the whitelist parser,
or of a derivation) is walked once with numpy, all points in one array, in complex
arithmetic (so ``sqrt`` of a negative number or ``log`` of one is a value, not an error).
Only the node types the parser and the solvers produce are known; any other raises
:class:`Unsupported`, and the caller decides by other means.

>>> import sympy
>>> x = sympy.Symbol("x")
>>> values = evaluate(sympy.sin(x)**2 + sympy.cos(x)**2, {x: np.array([0.3, -1.2, 2.0])})
>>> np.allclose(values, 1)
True
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np
import sympy

from ..derivation import Step
from ..errors import Unsupported
from ..model.problem import Tolerance
from ..symbolic.intermediates import Intermediate
from .entries import Entry
from .points import Points

__all__ = ["Unsupported", "Values", "evaluate", "agree", "agree_rows", "not_real", "matrix_values", "step_values",
           "entry", "MIN_POINTS"]

MIN_POINTS = 5   # finite points needed before the numbers may decide


_UNARY = {
    sympy.sin: np.sin, sympy.cos: np.cos, sympy.tan: np.tan,
    sympy.cot: lambda z: 1 / np.tan(z), sympy.sec: lambda z: 1 / np.cos(z),
    sympy.csc: lambda z: 1 / np.sin(z),
    sympy.asin: np.arcsin, sympy.acos: np.arccos, sympy.atan: np.arctan,
    sympy.exp: np.exp, sympy.log: np.log, sympy.Abs: lambda z: np.abs(z).astype(complex),
    sympy.sign: lambda z: np.where(z == 0, 0, z / np.abs(z)).astype(complex),   # z/|z| as sympy's (Coulomb friction)
}
_CONSTANTS = {sympy.pi: math.pi, sympy.E: math.e, sympy.I: 1j}


def _rational(value: sympy.Rational) -> complex:
    try:
        return complex(int(value.p) / int(value.q))
    except OverflowError:
        return complex(math.inf)


def _atan2(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    real = (np.abs(y.imag) < 1e-12) & (np.abs(x.imag) < 1e-12)
    return np.where(real, np.arctan2(y.real, x.real), np.nan).astype(complex)


def _power(base: np.ndarray, exponent: sympy.Expr, env, memo) -> np.ndarray:
    if exponent.is_Integer and abs(int(exponent)) <= 64:
        return base ** int(exponent)
    return np.power(base, _eval(exponent, env, memo))


def _eval(node: sympy.Basic, env: Mapping, memo: dict) -> np.ndarray | complex:
    if node in memo:
        return memo[node]
    if isinstance(node, Intermediate):          # u_k: its definition's value
        value = _eval(node.definition, env, memo)
    elif node.is_Symbol and node not in env and hasattr(node, "value"):   # a constant angle: its value
        value = _eval(node.value, env, memo)
    elif node.is_Symbol:
        if node not in env:
            raise Unsupported(f"no value for {node}")
        value = env[node]
    elif node.is_Rational:
        value = _rational(node)
    elif node.is_Float:                          # a number computed numerically (forward dynamics' q̈)
        value = complex(float(node))
    elif node in _CONSTANTS:
        value = _CONSTANTS[node]
    elif node.is_Add:
        value = sum((_eval(a, env, memo) for a in node.args), start=0j)
    elif node.is_Mul:
        value = 1 + 0j
        for a in node.args:
            value = value * _eval(a, env, memo)
    elif node.is_Pow:
        value = _power(np.asarray(_eval(node.base, env, memo), dtype=complex), node.exp, env, memo)
    elif node.func in _UNARY and len(node.args) == 1:
        value = _UNARY[node.func](np.asarray(_eval(node.args[0], env, memo), dtype=complex))
    elif node.func == sympy.atan2:
        y, x = (np.asarray(_eval(a, env, memo), dtype=complex) for a in node.args)
        value = _atan2(y, x)
    else:
        raise Unsupported(f"cannot evaluate {node.func.__name__} numerically")
    memo[node] = value
    return value


def evaluate(expr: sympy.Expr, env: Mapping[sympy.Symbol, np.ndarray], size: int | None = None,
             memo: dict | None = None) -> np.ndarray:
    """``expr`` at every point: ``env`` maps each symbol to an array of its values (complex result).

    Non-finite values (a pole hit, an overflow) come back as ``nan``/``inf`` entries.
    ``size`` is the number of points when ``env`` is empty (a constant expression).  An
    intermediate $u_k$ is evaluated from its definition; ``memo`` (for the same ``env``) may be
    shared between calls, so that each is evaluated once.
    """
    if size is None:
        size = len(next(iter(env.values()))) if env else 1
    with np.errstate(all="ignore"):
        try:
            value = _eval(sympy.sympify(expr), env, {} if memo is None else memo)
        except (OverflowError, ZeroDivisionError, ValueError):
            return np.full(size, complex(math.nan))
        return np.broadcast_to(np.asarray(value, dtype=complex), (size,)).copy()


def agree(a: np.ndarray, b: np.ndarray, tol: Tolerance) -> bool | None:
    r"""Whether two functions sampled at the same points are equal within ``tol``; None if undecided.

    At each finite point $|a - b| \le \max(r\cdot\max(|a|, |b|),\ r\cdot s,\ t)$ with
    $r, t$ the relative and absolute tolerance and $s$ the root mean square of $|b|$ over
    the points -- the scale of the expected function, so a zero crossing of $b$ does not
    demand more digits than elsewhere.  Fewer than ``MIN_POINTS`` finite points: None.

    >>> agree(np.array([1.0, 2, 3, 4, 5]), np.array([1.0005, 2, 3, 4, 5]), Tolerance(1e-3))
    True
    >>> agree(np.array([1.0, 2, 3, 4, 5]), np.array([1.1, 2, 3, 4, 5]), Tolerance(1e-3))
    False
    """
    finite = np.isfinite(a) & np.isfinite(b)
    if finite.sum() < MIN_POINTS:
        return None
    a, b = a[finite], b[finite]
    scale = math.sqrt(float(np.mean(np.abs(b) ** 2)))
    return bool(np.all(_within(a, b, max(tol.relative * scale, tol.absolute), tol)))


def not_real(a: np.ndarray, b: np.ndarray | None, tol: Tolerance) -> bool:
    """Whether ``a`` has, at a finite point, an imaginary part above the absolute tolerance where
    ``b`` (None: real everywhere) has none.

    >>> not_real(np.array([8 + 0.005j, 8]), None, Tolerance()), not_real(np.array([8 + 1e-9j]), None, Tolerance())
    (True, False)
    >>> not_real(np.array([1j, 2]), np.array([1j, 2]), Tolerance())       # the target is not real there either
    False
    """
    with np.errstate(all="ignore"):
        bad = np.isfinite(a) & (np.abs(a.imag) > tol.absolute)
        if b is not None:
            bad &= ~(np.isfinite(b) & (np.abs(b.imag) > tol.absolute))
    return bool(bad.any())


def _within(a: np.ndarray, b: np.ndarray, floor, tol: Tolerance) -> np.ndarray:
    """Point by point, the rule of :func:`agree` (``floor``: the larger of the relative tolerance times the
    root mean square of ``|b|``, and the absolute tolerance)."""
    return np.abs(a - b) <= np.maximum(tol.relative * np.maximum(np.abs(a), np.abs(b)), floor)


def agree_rows(a: np.ndarray, rows, tol: Tolerance) -> list[bool | None]:
    """:func:`agree` of ``a`` (N points) with each of ``rows`` (arrays of N points) at once.

    >>> agree_rows(np.array([1.0, 2, 3, 4, 5]), [np.array([1.0005, 2, 3, 4, 5]), np.array([1.1, 2, 3, 4, 5])],
    ...            Tolerance(1e-3))
    [True, False]
    """
    b = np.stack(rows)
    finite = np.isfinite(a) & np.isfinite(b)
    counts = finite.sum(axis=1)
    with np.errstate(all="ignore"):
        squares = np.where(finite, np.abs(b) ** 2, 0.0).sum(axis=1)
        scale = np.sqrt(squares / np.maximum(counts, 1))[:, None]
        ok = np.where(finite, _within(a, b, np.maximum(tol.relative * scale, tol.absolute), tol), True).all(axis=1)
    return [None if n < MIN_POINTS else bool(k) for n, k in zip(counts, ok)]


@dataclass(frozen=True)
class Values:
    """A quantity (rows x cols) known by its values: at the random points and at the configuration.

    ``points`` has shape (rows, cols, N), or is None when the quantity is known only at
    the configuration (a student's numbers); ``config`` has shape (rows, cols), or is
    None when there is no configuration (``nan`` marks an entry that is not numeric there).
    """

    points: np.ndarray | None
    config: np.ndarray | None

    def entry(self, i: int, j: int) -> tuple[np.ndarray | None, complex | None]:
        points = None if self.points is None else self.points[i, j]
        config = None if self.config is None or not np.isfinite(self.config[i, j]) else complex(self.config[i, j])
        return points, config


def matrix_values(matrix, env: Mapping, env_config: Mapping | None, size: int) -> Values:
    """The :class:`Values` of a sympy matrix: every entry at the points and at the configuration."""
    rows, cols = matrix.shape
    points = np.empty((rows, cols, size), dtype=complex)
    config = np.full((rows, cols), complex(math.nan)) if env_config is not None else None
    memo, memo_config = {}, {}
    for i in range(rows):
        for j in range(cols):
            points[i, j] = evaluate(matrix[i, j], env, size, memo)
            if config is not None:
                try:
                    config[i, j] = evaluate(matrix[i, j], env_config, 1, memo_config)[0]
                except Unsupported:
                    pass
    return Values(points, config)


def step_values(step: Step, points: Points) -> Values:
    """A derived quantity's :class:`Values`; at the configuration the solver's own numbers where it
    has them (computed exactly, then rounded once)."""
    values = matrix_values(step.expression, points.env, points.config, points.size)
    if step.value is not None and values.config is not None:
        for i, row in enumerate(step.value):
            for j, v in enumerate(row):
                if v is not None:
                    values.config[i, j] = v
    return values


def entry(expr: sympy.Expr, points: Points) -> Entry:
    """An answer's entry evaluated at the points (None where it cannot be) and at the configuration."""
    try:
        at_points = evaluate(expr, points.env, points.size)
    except Unsupported:
        at_points = None
    config = None
    if not expr.free_symbols or (points.config is not None and expr.free_symbols <= set(points.config)):
        try:
            value = evaluate(expr, points.config or {}, 1)[0]
            config = complex(value) if np.isfinite(value) else None
        except Unsupported:
            config = None
    return Entry(expr, bool(expr.free_symbols), at_points, config)
