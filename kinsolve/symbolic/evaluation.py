r"""Numbers of expressions that hold constant-angle atoms and intermediates $u_k$.

Atoms and intermediates are symbols that stand for exact values (:mod:`.constants`,
:mod:`.intermediates`), which the canonical form treats as independent generators.  Their
numbers are computed here, from the atoms' exact values and the intermediates' definitions:

* :func:`value_at` -- an expression's float at a configuration (40 significant digits), each
  $u_k$ evaluated once per configuration when the values are an :class:`Evaluation`;
* :func:`vanishes`, :func:`terms_constant` -- the zero test's second opinion at seeded random
  points, where the canonical form cannot decide (a relation between constants, a cancellation
  hidden behind names); within a derivation its :class:`~kinsolve.symbolic.intermediates.Table`
  holds the points, drawn once, and what has been evaluated at them.
"""
from __future__ import annotations

from typing import Iterator, Mapping

import sympy
from sympy import cos, sin

from .constants import ConstantAngle, free_variables, has_named_values
from .intermediates import Intermediate

__all__ = ["Evaluation", "may_hide_zero", "vanishes", "terms_constant", "value_at"]


class Evaluation(Mapping):
    """Values of symbols (a configuration, parameters, rates) together with what has been
    evaluated at them: each $u_k$ and each value converted once, however many expressions of a
    derivation are evaluated there.  A mapping like any other otherwise.

    >>> x = sympy.Symbol("x")
    >>> at = Evaluation({x: sympy.Rational(1, 2)})
    >>> dict(at), value_at(ConstantAngle("alpha1", sympy.pi / 3) * x, at) == value_at(sympy.pi / 6, {})
    ({x: 1/2}, True)
    """

    def __init__(self, values: Mapping = ()):
        self._values = dict(values)
        self._memos: dict = {}

    def __getitem__(self, key):
        return self._values[key]

    def __iter__(self) -> Iterator:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def memo(self, kind: str) -> dict:
        """The memo of one kind of evaluation at these values."""
        return self._memos.setdefault(kind, {})


def _memo(values, kind: str) -> dict:
    return values.memo(kind) if isinstance(values, Evaluation) else {}


def may_hide_zero(expr) -> bool:
    """True when ``expr`` holds atoms or sines/cosines of generic constants: numbers whose
    algebraic relations the canonical form does not know (it treats them as independent) --
    or intermediates, whose definitions it does not look into."""
    expr = sympy.sympify(expr)
    return has_named_values(expr) or any(not f.args[0].free_symbols for f in expr.atoms(sin, cos))


def vanishes(expr, points: int = 3, seed: int = 0, table=None) -> bool:
    r"""True when ``expr`` (atoms at their values, other symbols at seeded random points in
    $[-2, 2]$) is zero at every point to 45 of 60 significant digits, relative to the size of
    its terms.

    The canonical form proves a zero; a non-zero canonical form of atoms may still denote zero
    through a relation between the constants ($\sin 2\alpha = 2 s_\alpha c_\alpha$ where both
    $\alpha$ and $2\alpha$ are in the table, or a key that writes $\cos 29.195^\circ$ as a
    radical).  Those are decided here: one point where the value is clearly not zero proves it
    is not zero; a value below 1e-45 of its terms' size at every point is taken as zero.
    ``table``: the derivation's intermediates, which hold its seeded points.

    >>> a = ConstantAngle("alpha1", sympy.pi / 60)            # 3 degrees
    >>> vanishes(sympy.sin(2 * a) - 2 * sympy.sin(a) * sympy.cos(a)), vanishes(sympy.cos(a) - 1)
    (True, False)
    """
    expr = sympy.sympify(expr)
    return _vanishes(lambda point, exact, memo: _evaluate(expr, point, exact, memo), free_variables(expr),
                     points, seed, table)


def terms_constant(terms, points: int = 3, seed: int = 0, denominator: int = 100, table=None):
    """The rational number (denominator up to ``denominator``) a sum of terms equals at every
    point (as :func:`vanishes` decides a zero), or None: a sum of intermediates that is a
    constant such as 1, which their names hide from the canonical form.

    >>> x = sympy.Symbol("x")
    >>> s, c = sympy.sin(x), sympy.cos(x)
    >>> terms_constant([(1, {s: 2}), (1, {c: 2})]), terms_constant([(1, {s: 1})])
    (1, None)
    """
    import math
    from fractions import Fraction

    import mpmath

    evaluate, free = _terms_evaluator(terms)
    if table is not None:
        point, _ = _shared_point(table, (seed, 0), sorted(free, key=lambda s: s.name))
        memo = table.memo((seed, 0), "float")
    else:
        import random
        rng = random.Random(seed)
        point, memo = {s: rng.uniform(-2, 2) for s in sorted(free, key=lambda s: s.name)}, {}
    try:
        value, size = evaluate(point, False, memo)
        value, size = float(value), float(size)
    except (TypeError, ValueError, ZeroDivisionError, OverflowError):
        return None             # not a real number here (complex, or symbols left): no constant
    if not math.isfinite(value):
        return None
    r = Fraction(value).limit_denominator(denominator)
    if abs(value - float(r)) > 1e-9 * max(size, 1e-300):
        return None

    def shifted(point, exact, memo):
        v, m = evaluate(point, exact, memo)
        return v - (mpmath.mpf(r.numerator) / r.denominator if exact else float(r)), m + abs(float(r))
    return sympy.Rational(r.numerator, r.denominator) if _vanishes(shifted, free, points, seed, table) else None


def _terms_evaluator(terms):
    """(evaluate(point, exact, memo) -> (value, size), free variables) of a sum of terms."""
    terms = [(sympy.sympify(c), f) for c, f in terms]
    free = set()
    for c, f in terms:
        for b in f:
            free |= free_variables(b)

    def evaluate(point, exact, memo):
        value = size = 0
        for c, f in terms:
            v, m = memo.get(c) or _evaluate(c, point, exact, memo)
            for b, e in f.items():
                bv, bm = memo.get(b) or _evaluate(b, point, exact, memo)
                v, m = (v * bv, m * bm) if e == 1 else (v * bv ** e, m * bm ** e)
            value, size = value + v, size + m
        return value, size
    return evaluate, free


def _vanishes(evaluate, free, points: int, seed: int, table) -> bool:
    """The test of :func:`vanishes`, for ``evaluate(point, exact, memo) -> (value, size)``."""
    import random

    import mpmath

    free = sorted(free, key=lambda s: s.name)
    rng = random.Random(seed)
    try:
        for k in range(points):
            if table is not None:       # the derivation's own points: each intermediate evaluated once
                point, exact_point = _shared_point(table, (seed, k), free)
                memo, exact_memo = table.memo((seed, k), "float"), table.memo((seed, k), "mp60")
            else:
                point = {s: rng.uniform(-2, 2) for s in free}
                exact_point, memo, exact_memo = {s: mpmath.mpf(v) for s, v in point.items()}, {}, {}
            value, size = evaluate(point, False, memo)
            if abs(value) > 1e-9 * size:
                return False
            with mpmath.workdps(60):
                value, size = evaluate(exact_point, True, exact_memo)
                if abs(value) > mpmath.mpf(10) ** -45 * max(size, mpmath.mpf(10) ** -300):
                    return False
    except (TypeError, ValueError, ZeroDivisionError, OverflowError):
        return False          # not decidable by numbers: the canonical form's verdict stands
    return True


def value_at(expr, values: Mapping) -> float | None:
    """The float value of an expression holding atoms at ``values`` (exact numbers for every
    other symbol), computed with 40 significant digits; None while symbols remain.  Where
    ``values`` is an :class:`Evaluation`, what is evaluated is remembered there.

    As exact as ``sympy.N(expr.xreplace(values), 17)`` wherever the terms do not cancel to
    below 1e-23 of their size, and many times faster on large expressions.
    """
    import mpmath

    expr = sympy.sympify(expr)
    free = free_variables(expr)
    if not free <= set(values):
        return None
    memo = _memo(values, "mp40")
    numbers = _memo(values, "mp40 point")     # each value converted once
    with mpmath.workdps(40):
        try:
            for s in free - numbers.keys():
                numbers[s] = mpmath.mpmathify(sympy.N(values[s], 45))
            value, _ = _evaluate(expr, {s: numbers[s] for s in free}, exact=True, memo=memo)
            value = complex(value)
        except (TypeError, ValueError, ZeroDivisionError):
            return None
    return value.real + 0.0 if abs(value.imag) <= 1e-12 * max(1.0, abs(value.real)) else None


def _shared_point(table, key, free) -> tuple[dict, dict]:
    """One of the derivation's seeded points (floats, and the same as mpmath numbers), with a
    value drawn once for every symbol the first time it is asked for."""
    import random

    import mpmath
    point, exact_point = table.points.setdefault(key, ({}, {}))
    new = [s for s in free if s not in point]
    if new:
        rng = random.Random(f"{key}:{len(point)}")
        for s in new:                   # drawn is what ``point`` holds: it is set last
            x = rng.uniform(-2, 2)
            exact_point[s] = mpmath.mpf(x)
            point[s] = x
    return point, exact_point


def _evaluate(expr, point: dict, exact: bool, memo: dict | None = None):
    """(value, size) of ``expr`` at ``point``, in floats or (``exact``) 60-digit mpmath numbers;
    size adds and multiplies absolute values, a bound of what rounding can leave.  An
    intermediate is its definition's value; ``memo`` (the same point, the same precision)
    may be shared between calls."""
    import math

    import mpmath
    lib = mpmath if exact else math
    memo = {} if memo is None else memo

    def number(e):
        free = e.free_symbols
        if any(s in point for s in free):
            raise TypeError(f"cannot evaluate {e.func.__name__} here")
        atoms = {s: s.value for s in free if isinstance(s, ConstantAngle)}
        v = sympy.N(e.xreplace(atoms), 70 if exact else 17)
        return mpmath.mpmathify(v) if exact else float(v)

    def walk(e):
        if e in memo:
            return memo[e]
        if e.is_Symbol and e in point:
            v = point[e]
            out = (v, abs(v))
        elif isinstance(e, Intermediate):
            out = walk(e.definition)
        elif e.is_Add or e.is_Mul:
            parts = [walk(a) for a in e.args]
            if e.is_Add:
                out = (sum(p[0] for p in parts), sum(p[1] for p in parts))
            else:
                out = parts[0]
                for v, size in parts[1:]:
                    out = (out[0] * v, out[1] * size)
        elif e.is_Pow and e.exp.is_Integer:
            v, size = walk(e.base)
            out = (v ** int(e.exp), size ** int(e.exp))
        elif e.is_Pow and e.exp.is_Rational and e.base.free_symbols and exact:
            (v, size), k = walk(e.base), mpmath.mpf(int(e.exp.p)) / int(e.exp.q)
            out = (v ** k, size ** k)
        elif isinstance(e, (sin, cos)):
            v = (lib.sin if isinstance(e, sin) else lib.cos)(walk(e.args[0])[0])
            out = (v, abs(v))
        else:                                   # numbers, atoms, anything else: by sympy
            v = number(e)
            out = (v, abs(v))
        memo[e] = out
        return out

    return walk(expr)
