r"""Intermediate quantities $u_k$: the long sub-expressions of a generic arm's derivation, named.

Written out in the joint angles, the quantities of an arm with measured twists grow by a
constant factor per link (every link's rotation has all nine entries non-zero), so that a
7-joint ${}^0J$ runs to tens of thousands of operations and no printer, checker or reader
copes with it.  Symbolic robot models for such arms are therefore written, since Khalil and
Kleinfinger's *customized symbolic* models, with *intermediate variables*: each link's
quantities are expressed in those of the link before, and a sub-expression that would
otherwise be copied into every later one gets a name.  Here, within a derivation
(:func:`naming`), every part of a compacted expression of an arm with constant-angle atoms
that is longer than :data:`LIMIT` operations becomes an :class:`Intermediate` $u_k$ whose
definition uses the joint variables, the atoms and earlier $u$'s; an identical part gets the
same $u_k$.  Sizes then grow linearly with the number of links.

The definitions are exact, so nothing is lost: numbers evaluate each $u_k$ from its
definition (:func:`kinsolve.symbolic.constants.value_at`), derivatives follow the chain rule
through the definitions (a $\partial u_k/\partial\theta_j$ is itself named when long), and
the zero test, which cannot see through a name, decides with the numeric second opinion at
seeded points (:func:`kinsolve.symbolic.constants.vanishes`), each $u_k$ evaluated once per
point.

>>> x, y = sympy.symbols("x y")
>>> u = Intermediate(1, x * y + 1)
>>> u, u.definition, sorted(u.free_symbols, key=str)
(u1, x*y + 1, [u1, x, y])
>>> derivative(3 * u, x)
3*y
>>> inline(u ** 2 - 1)
(x*y + 1)**2 - 1
"""
from __future__ import annotations

import secrets
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Iterable

import sympy

from .sizes import count_ops

__all__ = ["Intermediate", "LIMIT", "TERMS", "FROM_ROWS", "naming", "naming_parts", "name_part", "intermediates_in", "has_intermediates", "inline",
           "lambdify", "derivative", "jacobian", "Table", "current"]

LIMIT = 40          # operations (count_ops) above which a part of a generic arm's expression is named
TERMS = 8           # ... or terms written out: a short nested form may expand to many, and products multiply them
FROM_ROWS = 5       # arms with fewer DH rows keep every expression written out (they are fast without names)


class Intermediate(sympy.Symbol):
    """$u_k$: a symbol standing for its exact ``definition`` (in joint variables, atoms, earlier $u$'s).

    Its free symbols are itself and those of its definition, so that what it depends on
    (joint variables, atoms) is known; derivatives are taken by :func:`derivative` (sympy's
    ``diff`` looks for a variable among the arguments, and an intermediate has none); two
    intermediates are equal only when number and definition are.
    """

    __slots__ = ("number", "definition", "table", "_free", "_all")

    def __new__(cls, number: int, definition, table: int = 0) -> "Intermediate":
        obj = sympy.Symbol.__xnew__(cls, f"u{number}", real=True)
        obj.number = int(number)
        obj.definition = sympy.sympify(definition)
        obj.table = int(table)
        obj._free = frozenset(obj.definition.free_symbols)
        obj._all = obj._free | {obj}
        return obj

    def __getnewargs_ex__(self):
        return ((self.number, self.definition, self.table), {})

    def _hashable_content(self):
        # the table's random token keeps apart the u_k of different derivations without
        # comparing their definitions (which, through earlier u's, would be deep)
        return super()._hashable_content() + (self.number, self.table, hash(self.definition))

    @property
    def free_symbols(self) -> set:
        return set(self._all)

    def _eval_derivative(self, s):
        # sympy's diff never gets here for a variable of the definition (it looks for the
        # variable among the arguments, and an intermediate has none): use :func:`derivative`
        return derivative(self, s)


@dataclass
class Table:
    """The intermediates of one derivation, and what is remembered about them within it."""

    simplify: object = staticmethod(lambda e: e)       # the compaction a derivative goes through
    enabled: bool = True                                # False: nothing is named (a short arm)
    token: int = field(default_factory=lambda: secrets.randbits(62))   # this derivation's, in every u_k
    named: dict = field(default_factory=dict)           # definition -> its Intermediate
    derivatives: dict = field(default_factory=dict)     # (u, symbol) -> d u / d symbol
    points: dict = field(default_factory=dict)          # point number -> {symbol: value}, drawn once
    values: dict = field(default_factory=dict)          # (point key, exact) -> {expression: (value, size)}
    held: list = field(default_factory=list)            # the value mappings whose ids are keys above

    def name(self, definition) -> "Intermediate":
        if definition not in self.named:
            self.named[definition] = Intermediate(len(self.named) + 1, definition, self.token)
        return self.named[definition]

    def memo(self, point, exact: bool) -> dict:
        """The shared evaluation memo for one point (a mapping kept alive while the table is)."""
        if not any(p is point for p in self.held):
            self.held.append(point)
        return self.values.setdefault((id(point), exact), {})


_TABLE: ContextVar[Table | None] = ContextVar("kinsolve_intermediates", default=None)


def current() -> Table | None:
    """The table of the derivation running in this context, if any."""
    return _TABLE.get()


@contextmanager
def naming(simplify=None, enabled: bool = True):
    """Within this block long parts of generic arms' expressions are named (:func:`name_part`)
    when ``enabled``; ``simplify`` compacts the derivatives taken through the definitions."""
    table = Table(simplify=simplify or (lambda e: e), enabled=enabled)
    token = _TABLE.set(table)
    try:
        yield table
    finally:
        _TABLE.reset(token)


def name_part(part, terms: int = 0):
    """``part`` itself when it is short -- at most :data:`LIMIT` operations and :data:`TERMS`
    terms written out (``terms``) -- or no derivation is naming, else its :class:`Intermediate`."""
    table = _TABLE.get()
    if table is None or not table.enabled or part.is_Atom or (terms <= TERMS and count_ops(part) <= LIMIT):
        return part
    return table.name(part)


def naming_parts() -> bool:
    """True within a derivation that names long parts."""
    table = _TABLE.get()
    return table is not None and table.enabled


def has_intermediates(expr) -> bool:
    """True when ``expr`` holds an :class:`Intermediate` (an expression or a matrix)."""
    return any(isinstance(s, Intermediate) for s in sympy.sympify(expr).free_symbols)


def intermediates_in(exprs: Iterable) -> tuple[Intermediate, ...]:
    """Every intermediate the expressions use, directly or through definitions, by number.

    >>> x = sympy.Symbol("x")
    >>> u1 = Intermediate(1, x + 1); u2 = Intermediate(2, u1 * x)
    >>> intermediates_in([u2 + 3])
    (u1, u2)
    """
    found: set = set()
    for e in exprs:
        found |= {s for s in sympy.sympify(e).free_symbols if isinstance(s, Intermediate)}
    return tuple(sorted(found, key=lambda u: u.number))


def inline(expr):
    """``expr`` with every intermediate replaced by its definition, recursively (for small cases:
    the result is as long as the expression written out)."""
    expr = sympy.sympify(expr)
    for u in reversed(intermediates_in([expr])):
        expr = expr.xreplace({u: u.definition})
    return expr


def lambdify(args, expr, modules="numpy", fixed=None, cse=False):
    """``sympy.lambdify`` of an expression (or matrix, or list) that may hold intermediates: the
    generated function computes each $u_k$ once, in order, under a name no argument can have.

    ``fixed`` maps symbols to the values they keep (parameters, constant angles), put into the
    expression and into every definition; an intermediate is always computed from its definition,
    never taken from ``fixed``.  ``cse``: sympy's common-subexpression elimination of what remains.

    >>> x, a = sympy.symbols("x a")
    >>> u = Intermediate(1, a * x + 1)
    >>> lambdify([x], [u ** 2, u + a], fixed={a: 2, u: 7})(1.0)
    [9.0, 5.0]
    """
    fixed = {k: sympy.sympify(v) for k, v in dict(fixed or {}).items() if not isinstance(k, Intermediate)}
    exprs = list(expr) if isinstance(expr, (list, tuple)) else expr
    us = intermediates_in(exprs if isinstance(exprs, list) else
                          list(exprs) if isinstance(exprs, sympy.MatrixBase) else [exprs])
    exprs = _replace(exprs, fixed) if fixed else exprs
    if not us:
        return sympy.lambdify(args, exprs, modules, cse=cse)
    dummies = {u: sympy.Dummy(f"u{u.number}") for u in us}
    definitions = [(dummies[u], u.definition.xreplace(fixed).xreplace(dummies)) for u in us]

    def eliminate(given):
        body = _replace(given, dummies)
        if not cse:
            return definitions, body
        shared, reduced = sympy.cse(body if isinstance(body, list) else [body])
        return definitions + shared, reduced if isinstance(body, list) else reduced[0]
    return sympy.lambdify(args, exprs, modules, cse=eliminate)


def derivative(expr, s):
    r"""$\partial e/\partial s$ of an expression that may hold intermediates, by the chain rule
    through their definitions ($\partial u_k/\partial s$ remembered within the derivation, and
    named when long).  ``sympy.diff`` cannot be used on such an expression: it takes an
    intermediate for a constant.

    >>> x, y = sympy.symbols("x y")
    >>> u = Intermediate(1, sympy.sin(x) * y)
    >>> derivative(u**2 + x, x), sympy.diff(u**2 + x, x)
    (2*u1*y*cos(x) + 1, 1)
    """
    expr = sympy.sympify(expr)
    return _Differentiator(s).d(expr)


def jacobian(exprs, variables) -> sympy.ImmutableMatrix:
    r"""$\partial e_r/\partial q_c$ for a column of expressions (see :func:`derivative`)."""
    exprs = list(exprs)
    return sympy.ImmutableMatrix(len(exprs), len(variables),
                                 [derivative(e, q) for e in exprs for q in variables])


class _Differentiator:
    def __init__(self, s):
        self.s = s
        self.memo: dict = {}

    def d(self, e):
        if e in self.memo:
            return self.memo[e]
        if self.s not in e.free_symbols:
            out = sympy.S.Zero
        elif isinstance(e, Intermediate):
            out = self.intermediate(e)
        elif e.is_Symbol:
            out = sympy.S.One if e == self.s else sympy.S.Zero
        elif e.is_Add:
            out = sympy.Add(*(self.d(a) for a in e.args))
        elif e.is_Mul:               # the product rule, over the factors that depend on s
            args = e.args
            out = sympy.Add(*(sympy.Mul(*args[:k], da, *args[k + 1:])
                              for k, da in ((k, self.d(a)) for k, a in enumerate(args)) if da != 0))
        elif e.is_Pow and not e.exp.free_symbols:
            out = e.exp * e.base ** (e.exp - 1) * self.d(e.base)
        elif isinstance(e, sympy.sin):
            out = sympy.cos(e.args[0]) * self.d(e.args[0])
        elif isinstance(e, sympy.cos):
            out = -sympy.sin(e.args[0]) * self.d(e.args[0])
        elif not has_intermediates(e):
            out = sympy.diff(e, self.s)
        else:
            raise TypeError(f"cannot differentiate {type(e).__name__} holding intermediates")
        self.memo[e] = out
        return out

    def intermediate(self, u: Intermediate):
        table = _TABLE.get()
        key = (u, self.s)
        if table is not None and key in table.derivatives:
            return table.derivatives[key]
        out = self.d(u.definition)
        if table is not None:
            out = table.simplify(out)
            table.derivatives[key] = out
        return out


def _replace(exprs, mapping):
    if isinstance(exprs, (list, tuple)):
        return type(exprs)(_replace(e, mapping) for e in exprs)
    return sympy.sympify(exprs).xreplace(mapping)
