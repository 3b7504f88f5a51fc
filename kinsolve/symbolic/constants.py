r"""Constant angles of a DH table that are not special angles, as atoms of their own.

A twist such as $\alpha_2 = -29.195^\circ$ has no small closed form for its sine and
cosine (sympy keeps ``cos(5839*pi/36000)``, or expands 3° into nested radicals), and
carrying such numbers through a derivation makes it slow and unreadable.  So every
constant angle that is not a multiple of 15° or 18° becomes a :class:`ConstantAngle`
symbol -- ``alpha2``, printed $\alpha_2$, whose sine and cosine print as $s_{\alpha_2}$,
$c_{\alpha_2}$ -- exactly as the lecture abbreviates $\sin\theta_2$ as $s_2$.  The
canonical form treats $\sin\alpha_2$, $\cos\alpha_2$ like a joint angle's (reducing
modulo $s^2 + c^2 - 1$), and numbers come from substituting the atom's exact value
into the same expression at the very end.

The atom carries its exact value, so any expression that holds it can be evaluated
without further context (the zero test's numeric second opinion does so).

>>> from kinsolve.model.robot import DHRow
>>> theta1, theta2 = sympy.symbols("theta1 theta2")
>>> rows, table = atomize_rows([DHRow("revolute", theta1, 0, 1, -sympy.pi * 5839 / 36000),
...                             DHRow("revolute", theta2 + sympy.pi * 5 / 72, 0, 1, sympy.pi / 2)], "standard")
>>> rows[0].alpha, rows[1].theta, rows[1].alpha
(alpha1, phi2 + theta2, pi/2)
>>> [(c.symbol, c.degrees, c.role) for c in table]
[(alpha1, -29.195, 'twist of row 1'), (phi2, 12.5, 'offset of joint 2')]
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Iterable, Sequence

import sympy
from sympy import cos, sin

from .intermediates import Intermediate, current

__all__ = ["ConstantAngle", "Constant", "atomize_rows", "is_special", "with_atoms", "atom_values",
           "has_atoms", "holds_atom", "free_variables", "may_hide_zero", "vanishes", "terms_constant",
           "has_named_values", "value_at"]


class ConstantAngle(sympy.Symbol):
    """A constant angle of the table standing for its exact ``value`` (radians).

    Two atoms are equal only when both name and value are; an atom never equals a plain
    symbol of the same name.
    """

    __slots__ = ("value",)

    def __new__(cls, name: str, value) -> "ConstantAngle":
        obj = sympy.Symbol.__xnew__(cls, name, real=True)
        obj.value = sympy.sympify(value)
        return obj

    def __getnewargs_ex__(self):
        return ((self.name, self.value), {})

    def _hashable_content(self):
        return super()._hashable_content() + (self.value,)


@dataclass(frozen=True)
class Constant:
    """One atom of a robot: the symbol, its exact value, and which table entry it comes from."""

    symbol: ConstantAngle
    role: str            # 'twist of row 2', 'offset of joint 3', 'angle of row 4'

    @property
    def value(self) -> sympy.Expr:
        return self.symbol.value

    @property
    def degrees(self) -> float | None:
        """The angle in degrees when it is a rational multiple of pi (``-29.195``), else None."""
        ratio = self.value / sympy.pi
        return float(ratio * 180) if ratio.is_Rational else None

    def numbers(self) -> tuple[float, float]:
        """(sin, cos) of the angle as floats."""
        return float(sympy.sin(self.value).evalf(17)), float(sympy.cos(self.value).evalf(17))


def is_special(angle) -> bool:
    """True when the sine and cosine of a constant angle keep their closed form (no atom).

    Multiples of 15° and 18° are special; so is an angle whose cosine sympy evaluates
    outright (``acos(1/3)``).  Any other rational multiple of pi is not, even where sympy
    would expand it into nested radicals (3°, 22.5°).

    >>> is_special(sympy.pi / 4), is_special(sympy.pi / 5), is_special(sympy.pi * 5839 / 36000)
    (True, True, False)
    >>> is_special(sympy.pi / 60), is_special(sympy.Rational(13, 10)), is_special(sympy.acos(sympy.Rational(1, 3)))
    (False, False, True)
    """
    angle = sympy.sympify(angle)
    ratio = angle / sympy.pi
    if ratio.is_Rational:
        degrees = ratio * 180
        return (degrees / 15).is_Integer or (degrees / 18).is_Integer
    return not isinstance(cos(angle), cos)


def _related(value, known: Sequence[ConstantAngle]):
    """``sign * atom + r`` with r a multiple of 90° when ``value`` is such a shift of a known atom."""
    for atom in known:
        for sign in (1, -1):
            rest = value - sign * atom.value
            ratio = rest / (sympy.pi / 2)
            if ratio.is_Integer:
                return sign * atom + rest
    return None


def _atomized(angle, name: str, role: str, known: list[ConstantAngle], table: list[Constant],
              taken: set[str]):
    """The angle with its generic constant part replaced by an atom (a known one where related)."""
    angle = sympy.sympify(angle)
    const, var = angle.as_independent(*angle.free_symbols, as_Add=True) if angle.free_symbols else (angle, 0)
    if const == 0 or is_special(const):
        return angle
    related = _related(const, known)
    if related is not None:
        return var + related
    while name in taken:
        name += "_"
    atom = ConstantAngle(name, const)
    taken.add(name)
    known.append(atom)
    table.append(Constant(atom, role))
    return var + atom


def atomize_rows(rows: Iterable, convention: str, taken: Iterable[str] = ()) -> tuple[list, tuple[Constant, ...]]:
    r"""The rows with every generic constant angle replaced by an atom, and the table of atoms.

    Twists are named as the convention numbers them ($\alpha_i$ in row *i* of the standard
    table, $\alpha_{i-1}$ in the modified one); the constant part of a row's $\theta$
    (a revolute joint's offset, the whole angle of a prismatic or fixed row) is $\varphi_i$.
    An angle that equals $\pm$ an earlier atom up to a multiple of 90° reuses that atom.
    ``taken`` are names already in use (the robot's parameters), never given to an atom.
    """
    known: list[ConstantAngle] = []
    table: list[Constant] = []
    used = set(taken)
    out = []
    for i, row in enumerate(rows, start=1):
        k = i if convention == "standard" else i - 1
        alpha = _atomized(row.alpha, f"alpha{k}", f"twist of row {i}", known, table, used)
        role = f"offset of joint {i}" if row.joint == "revolute" else f"angle of row {i}"
        theta = _atomized(row.theta, f"phi{i}", role, known, table, used)
        out.append(replace(row, theta=theta, alpha=alpha))
    return out, tuple(table)


def holds_atom(factor) -> bool:
    """True for a symbol-like factor that is an atom, or a sine/cosine of an angle holding one (fast)."""
    if factor.is_Symbol:
        return isinstance(factor, ConstantAngle)
    if isinstance(factor, (sin, cos)):
        arg = factor.args[0]
        return isinstance(arg, ConstantAngle) if arg.is_Symbol else has_atoms(arg)
    return has_atoms(factor)


def has_atoms(expr) -> bool:
    """True when an expression holds a :class:`ConstantAngle`."""
    return any(isinstance(s, ConstantAngle) for s in sympy.sympify(expr).free_symbols)


def has_named_values(expr) -> bool:
    """True when ``expr`` holds an atom or an intermediate $u_k$: symbols that stand for exact
    values, which :func:`value_at` evaluates (an expression or a matrix)."""
    return any(isinstance(s, (ConstantAngle, Intermediate)) for s in sympy.sympify(expr).free_symbols)


def free_variables(expr) -> set:
    """The free symbols of ``expr`` that are not atoms: what its value depends on.

    >>> a, x = ConstantAngle("alpha1", sympy.pi / 7), sympy.Symbol("x")
    >>> free_variables(x * sympy.cos(a)), free_variables(sympy.cos(a))
    ({x}, set())
    """
    return {s for s in sympy.sympify(expr).free_symbols if not isinstance(s, (ConstantAngle, Intermediate))}


def atom_values(expr) -> dict:
    """{atom: exact value} for every atom in ``expr``."""
    return {s: s.value for s in sympy.sympify(expr).free_symbols if isinstance(s, ConstantAngle)}


def with_atoms(expr, atoms: Iterable[ConstantAngle]):
    r"""``expr`` with every $\sin c$, $\cos c$ of a constant that is $\pm$ an atom's angle up to a
    multiple of 90° written with that atom -- so an answer key may write ``cos(-29.195 deg)``.

    >>> a = ConstantAngle("alpha2", -sympy.pi * 5839 / 36000)
    >>> with_atoms(sympy.cos(sympy.pi * 5839 / 36000) + sympy.sin(sympy.pi * 5839 / 36000 + sympy.pi / 2), [a])
    2*cos(alpha2)
    """
    atoms = list(atoms)
    if not atoms:
        return expr

    def generic(e):
        return isinstance(e, (sin, cos)) and not e.args[0].free_symbols and not is_special(e.args[0])

    def rewrite(e):
        related = _related(e.args[0], atoms)
        return e.func(related) if related is not None else e

    return sympy.sympify(expr).replace(generic, rewrite)



# --- the zero test's second opinion ---------------------------------------------------------

def may_hide_zero(expr) -> bool:
    """True when ``expr`` holds atoms or sines/cosines of generic constants: numbers whose
    algebraic relations the canonical form does not know (it treats them as independent) --
    or intermediates, whose definitions it does not look into."""
    expr = sympy.sympify(expr)
    return has_named_values(expr) or any(not f.args[0].free_symbols for f in expr.atoms(sin, cos))


def vanishes(expr, points: int = 3, seed: int = 0) -> bool:
    r"""True when ``expr`` (atoms at their values, other symbols at seeded random points in
    $[-2, 2]$) is zero at every point to 45 of 60 significant digits, relative to the size of
    its terms.

    The canonical form proves a zero; a non-zero canonical form of atoms may still denote zero
    through a relation between the constants ($\sin 2\alpha = 2 s_\alpha c_\alpha$ where both
    $\alpha$ and $2\alpha$ are in the table, or a key that writes $\cos 29.195^\circ$ as a
    radical).  Those are decided here: one point where the value is clearly not zero proves it
    is not zero; a value below 1e-45 of its terms' size at every point is taken as zero.

    >>> a = ConstantAngle("alpha1", sympy.pi / 60)            # 3 degrees
    >>> vanishes(sympy.sin(2 * a) - 2 * sympy.sin(a) * sympy.cos(a)), vanishes(sympy.cos(a) - 1)
    (True, False)
    """
    expr = sympy.sympify(expr)
    return _vanishes(lambda point, exact, memo: _evaluate(expr, point, exact, memo), free_variables(expr),
                     points, seed)


def terms_constant(terms, points: int = 3, seed: int = 0, denominator: int = 100):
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
    table = current()
    if table is not None:
        point, _ = _shared_point(table, (seed, 0), sorted(free, key=lambda s: s.name))
        memo = table.memo(point, "float")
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
    return sympy.Rational(r.numerator, r.denominator) if _vanishes(shifted, free, points, seed) else None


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


def _vanishes(evaluate, free, points: int, seed: int) -> bool:
    """The test of :func:`vanishes`, for ``evaluate(point, exact, memo) -> (value, size)``."""
    import random

    import mpmath

    free = sorted(free, key=lambda s: s.name)
    table = current()
    rng = random.Random(seed)
    try:
        for k in range(points):
            if table is not None:       # the derivation's own points: each intermediate evaluated once
                point, exact_point = _shared_point(table, (seed, k), free)
                memo, exact_memo = table.memo(point, "float"), table.memo(exact_point, "mp60")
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


def value_at(expr, values) -> float | None:
    """The float value of an expression holding atoms at ``values`` (exact numbers for every
    other symbol), computed with 40 significant digits; None while symbols remain.

    As exact as ``sympy.N(expr.xreplace(values), 17)`` wherever the terms do not cancel to
    below 1e-23 of their size, and many times faster on large expressions.
    """
    import mpmath

    expr = sympy.sympify(expr)
    free = free_variables(expr)
    if not free <= set(values):
        return None
    table = current()
    memo = table.memo(values, "mp40") if table is not None else {}
    numbers = table.memo(values, "mp40 point") if table is not None else {}     # each value converted once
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
        for s in new:
            point[s] = rng.uniform(-2, 2)
            exact_point[s] = mpmath.mpf(point[s])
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
