r"""The canonical form of a trigonometric polynomial, and the exact zero test built on it.

Sines and cosines of sums are expanded into products of $s_i = \sin\theta_i$,
$c_i = \cos\theta_i$, everything is multiplied out and reduced modulo $s_i^2 + c_i^2 - 1$
(replacing $c_i^2$ by $1 - s_i^2$).  The polynomials $c_i^2 + s_i^2 - 1$ for distinct angles form
a Groebner basis, so this normal form is canonical: an expression is zero exactly when its
normal form is (:func:`is_zero`).  It is computed on the one polynomial ring
(:mod:`.ring`) -- the derivation's, when one is given, so that what it has lifted before is not
expanded again -- and, for expressions outside that class (angles that are not integer
combinations of symbols, floats, other functions), by sympy's ``expand_trig`` and ``expand``.

>>> t1, t2 = sympy.symbols("theta1 theta2")
>>> trig_expand(sympy.cos(t1 + t2) * sympy.cos(t1))
-sin(theta1)**2*cos(theta2) - sin(theta1)*sin(theta2)*cos(theta1) + cos(theta2)
>>> trig_normal(sympy.cos(2*t1)), trig_normal(sympy.cos(t1 + sympy.pi/4)**2)
(1 - 2*sin(theta1)**2, -sin(theta1)*cos(theta1) + 1/2)
>>> is_zero(sympy.sin(t1)**2 - (1 - sympy.cos(t1))*(1 + sympy.cos(t1))), is_zero(sympy.sin(t1))
(True, False)
"""
from __future__ import annotations

import sympy
from sympy import cos, sin

from .constants import has_named_values
from .evaluation import may_hide_zero, vanishes
from .ring import Ring, Term, Unsupported

__all__ = ["normal_terms", "trig_terms", "trig_expand", "trig_normal", "trig_normal_sympy", "is_zero",
           "split", "has_symbolic_denominator", "has_cos_square"]


def split(term: sympy.Expr) -> Term:
    """A product term -> (numeric coefficient, {factor base: exponent}).

    >>> split(-3 * sympy.sqrt(2) * sympy.Symbol("x") ** 2)
    (-3*sqrt(2), {x: 2})
    """
    coeff, rest = term.as_coeff_Mul()
    factors: dict = {}
    for base, exp in rest.as_powers_dict().items():
        if base.is_number:
            coeff *= base ** exp
        else:
            factors[base] = factors.get(base, 0) + exp
    return coeff, factors


def trig_terms(expr, ring: Ring | None = None) -> list[Term]:
    """The terms of :func:`trig_expand` as (numeric coefficient, {factor: exponent}) pairs, on
    ``ring`` (a derivation's: what it lifted before is taken as it is) or a ring of their own.
    Raises :class:`~kinsolve.errors.Unsupported` outside the ring's class.

    >>> x = sympy.Symbol("x")
    >>> trig_terms(sympy.sqrt(2) * sympy.cos(x) ** 2)
    [(-sqrt(2), {sin(x): 2}), (sqrt(2), {})]
    """
    ring = Ring() if ring is None else ring
    return ring.terms(ring.lift(expr))


def normal_terms(expr, ring: Ring | None = None) -> list[Term]:
    """The terms of :func:`trig_normal`: on the ring where the expression is one of its
    polynomials, else from sympy's expansion."""
    try:
        return trig_terms(expr, ring)
    except Unsupported:
        return [split(term) for term in sympy.Add.make_args(trig_normal_sympy(expr))]


def trig_expand(expr) -> sympy.Expr:
    """``expr`` expanded in single-angle sines and cosines, reduced modulo $s_i^2+c_i^2-1$.

    Raises :class:`~kinsolve.errors.Unsupported` for expressions outside polynomials in
    symbols, sines and cosines of integer combinations of symbols, and square roots of integers.
    """
    return sympy.Add(*(c * sympy.Mul(*(b ** k for b, k in f.items())) for c, f in trig_terms(expr)))


def trig_normal(expr, ring: Ring | None = None) -> sympy.Expr:
    r"""Canonical polynomial form in single-angle sines and cosines, modulo $s^2+c^2=1$."""
    expr = sympy.sympify(expr)
    try:
        return sympy.Add(*(c * sympy.Mul(*(b ** k for b, k in f.items())) for c, f in trig_terms(expr, ring)))
    except Unsupported:
        return trig_normal_sympy(expr)


def trig_normal_sympy(expr) -> sympy.Expr:
    """:func:`trig_normal` by sympy's ``expand_trig`` and ``expand``: any expression, but slower.

    >>> trig_normal_sympy(sympy.cos(sympy.Symbol("x") + sympy.pi/4)**2)
    -sin(x)*cos(x) + 1/2
    """
    expr = sympy.sympify(expr)
    trig = expr.atoms(sin, cos)
    if not trig:
        return sympy.expand(expr)
    if any(not f.args[0].is_Symbol for f in trig):
        expr = sympy.expand_trig(expr)
    expr = sympy.expand(expr)
    while has_cos_square(expr):
        expr = sympy.expand(_reduce_cos_squares(expr))
    return expr


def _reduce_cos_squares(expr: sympy.Expr) -> sympy.Expr:
    def is_cos_power(e):
        return e.is_Pow and isinstance(e.base, cos) and e.exp.is_Integer and e.exp >= 2

    def reduce(e):
        k = int(e.exp)
        return cos(e.base.args[0]) ** (k % 2) * (1 - sin(e.base.args[0]) ** 2) ** (k // 2)

    return expr.replace(is_cos_power, reduce)


def has_cos_square(expr) -> bool:
    """True when ``expr`` holds a square (or higher power) of a cosine, which the normal form reduces."""
    return any(isinstance(p.base, cos) and p.exp.is_Integer and p.exp >= 2 for p in expr.atoms(sympy.Pow))


def has_symbolic_denominator(expr, ring: Ring | None = None) -> bool:
    """True when ``expr`` holds a negative power of a symbolic base.

    Each distinct subexpression is looked at once, and none that ``ring`` has lifted before
    (a polynomial has no denominator).
    """
    known = ring.cache if ring is not None else {}
    todo, seen = [expr], set()
    while todo:
        e = todo.pop()
        if e.is_Atom or e in seen or e in known:
            continue
        seen.add(e)
        if e.is_Pow and e.exp.is_negative and e.base.free_symbols:
            return True
        todo.extend(e.args)
    return False


def is_zero(expr, context=None) -> bool:
    """Exact zero test for rational functions of joint sines and cosines.

    The canonical form decides; where it holds atoms or intermediates, whose relations it does
    not know, and is not zero, the numbers at seeded points have the last word
    (:func:`~kinsolve.symbolic.constants.vanishes`).  ``context``: the derivation's
    (:class:`~kinsolve.symbolic.context.SolveContext`): its ring and its seeded points.
    """
    expr = sympy.sympify(expr)
    ring = context.ring if context is not None else Ring()
    if has_symbolic_denominator(expr, ring):
        expr, _ = sympy.fraction(sympy.together(expr))
    try:
        p = ring.lift(expr)
        if not p.terms:
            return True
        hides = any(has_named_values(g) for g in ring.generators(p))   # no sines of numbers in the ring
    except Unsupported:
        normal = trig_normal_sympy(expr)
        if normal == 0:
            return True
        hides = may_hide_zero(normal)
    return hides and vanishes(expr, table=context.table if context is not None else None)
