r"""Derivatives of derived expressions, with the one chain rule through intermediates.

An expression of a generic arm's derivation may hold intermediates $u_k$ (:mod:`.intermediates`),
symbols that stand for their definitions; sympy's ``diff`` takes them for constants.  Every
derivative here therefore adds, for each $u$ an expression holds, $\partial e/\partial u \cdot
\partial u/\partial s$, where $\partial u/\partial s$ (:func:`chain`) is the derivative of $u$'s
definition -- itself through the $u$'s that definition holds -- compacted (so named when long)
and remembered in the derivation's table.  The same chain serves the polynomial derivative
(:func:`compact_jacobian`, on the ring, for an arm whose recursions run there) and the one of
a sympy expression (:func:`derivative`).

>>> x, y = sympy.symbols("x y")
>>> u = Intermediate(1, sympy.sin(x) * y)
>>> derivative(u**2 + x, x), sympy.diff(u**2 + x, x)
(2*u1*y*cos(x) + 1, 1)
>>> compact_jacobian([u * x], [x, y])
Matrix([[u1 + x*y*cos(x), x*sin(x)]])
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import sympy
from sympy import cos, sin
from sympy.polys.domains import QQ

from .intermediates import Intermediate
from .ring import P, Ring, Unsupported, times, without
from .simplify import compact, compact_matrix, compact_value

if TYPE_CHECKING:
    from .context import SolveContext

__all__ = ["chain", "derivative", "jacobian", "compact_jacobian"]


def chain(u: Intermediate, s, context: SolveContext | None = None) -> sympy.Expr:
    r"""$\partial u/\partial s$ through the definition of the intermediate ``u``: compacted, and
    remembered within the derivation (``context``), which names it when long."""
    table = context.table if context is not None else None
    key = (u, s)
    if table is not None and key in table.derivatives:
        return table.derivatives[key]
    ring = context.ring if context is not None else Ring()
    try:
        d = compact_value(_derivative(ring.lift(u.definition), s, context), (), context)
    except Unsupported:                     # a definition outside the ring's polynomials
        d = compact(derivative(u.definition, s, context), (), context)
    if table is not None:
        table.derivatives[key] = d
    return d


def derivative(expr, s, context: SolveContext | None = None) -> sympy.Expr:
    r"""$\partial e/\partial s$ of an expression that may hold intermediates: sympy's derivative
    with each intermediate held constant, plus $\partial e/\partial u\cdot$ :func:`chain` for
    each one that depends on ``s``."""
    return _Differentiator(s, context).d(sympy.sympify(expr))


class _Differentiator:
    """:func:`derivative` by the sum, product, power and sine/cosine rules, each subexpression
    once (sympy's ``diff`` rebuilds a large expression term by term), an intermediate by
    :func:`chain`, anything else by ``sympy.diff``."""

    def __init__(self, s, context: SolveContext | None):
        self.s, self.context, self.memo = s, context, {}

    def d(self, e):
        if e not in self.memo:
            self.memo[e] = self._d(e)
        return self.memo[e]

    def _d(self, e):
        if self.s not in e.free_symbols:
            return sympy.S.Zero
        if isinstance(e, Intermediate):
            return chain(e, self.s, self.context)
        if e.is_Symbol:
            return sympy.S.One
        if e.is_Add:
            return sympy.Add(*(self.d(a) for a in e.args))
        if e.is_Mul:                 # the product rule, over the factors that depend on s
            args = e.args
            return sympy.Add(*(sympy.Mul(*args[:k], da, *args[k + 1:])
                               for k, da in ((k, self.d(a)) for k, a in enumerate(args)) if da != 0))
        if e.is_Pow and not e.exp.free_symbols:
            return e.exp * e.base ** (e.exp - 1) * self.d(e.base)
        if isinstance(e, sin):
            return cos(e.args[0]) * self.d(e.args[0])
        if isinstance(e, cos):
            return -sin(e.args[0]) * self.d(e.args[0])
        if not e.atoms(Intermediate):
            return sympy.diff(e, self.s)
        raise TypeError(f"cannot differentiate {type(e).__name__} holding intermediates")


def jacobian(exprs, variables, context: SolveContext | None = None) -> sympy.ImmutableMatrix:
    r"""$\partial e_r/\partial q_c$ for a column of expressions (see :func:`derivative`)."""
    exprs = list(exprs)
    return sympy.ImmutableMatrix(len(exprs), len(variables),
                                 [derivative(e, q, context) for e in exprs for q in variables])


def compact_jacobian(exprs, variables, context: SolveContext | None = None) -> sympy.ImmutableMatrix:
    r"""$\partial e_r/\partial q_c$ of a column of expressions, compacted: on the ring's polynomials
    in a derivation whose recursions run there, else by :func:`jacobian` and :func:`compact`."""
    exprs, variables = list(exprs), list(variables)
    if context is None or not context.polynomial:
        return compact_matrix(jacobian(exprs, variables, context), (), context)
    ring = context.ring
    try:
        lifted = [ring.lift(e) for e in exprs]
    except Unsupported:
        return compact_matrix(jacobian(exprs, variables, context), (), context)
    return sympy.ImmutableMatrix([[compact_value(_derivative(p, q, context), (), context) for q in variables]
                                  for p in lifted])


def _derivative(p: P, s, context) -> P:
    r"""$\partial p/\partial s$ of a polynomial for a symbol ``s``, by the product rule over its
    generators (an intermediate's through :func:`chain`)."""
    ring = p.ring
    out: dict = {}
    known: dict = {}
    for m, c in p.terms.items():
        for i, e in m:
            if i not in known:
                known[i] = _generator_derivative(ring, i, s, context)
            d = known[i]
            if not d.terms:
                continue
            rest = without(m, i)
            for dm, dc in d.terms.items():
                ring.reduce_into(out, times(rest, dm), c * e * dc)
    return P(ring, {m: c for m, c in out.items() if c})


def _generator_derivative(ring: Ring, i: int, s, context) -> P:
    g = ring.gens[i]
    if g == s:
        return P(ring, {(): QQ.one})
    if isinstance(g, sin) and g.args[0] == s:
        return ring.unit(cos(s))
    if isinstance(g, cos) and g.args[0] == s:
        return -ring.unit(sin(s))
    if isinstance(g, Intermediate) and s in g.free_symbols:
        return ring.lift(chain(g, s, context))
    if isinstance(g, (sin, cos)) and s in g.args[0].free_symbols:
        raise Unsupported(g)         # not a generator's angle (cannot happen for lifted angles)
    return P(ring, {})
