r"""Intermediate quantities $u_k$: the long sub-expressions of a generic arm's derivation, named.

Written out in the joint angles, the quantities of an arm with measured twists grow by a
constant factor per link (every link's rotation has all nine entries non-zero), so that a
7-joint ${}^0J$ runs to tens of thousands of operations and no printer, checker or reader
copes with it.  Symbolic robot models for such arms are therefore written, since Khalil and
Kleinfinger's *customized symbolic* models, with *intermediate variables*: each link's
quantities are expressed in those of the link before, and a sub-expression that would
otherwise be copied into every later one gets a name.  Here, within a derivation that
names parts (its :class:`Table` enabled), every part of a compacted expression of an arm with constant-angle atoms
that is longer than :data:`LIMIT` operations becomes an :class:`Intermediate` $u_k$ whose
definition uses the joint variables, the atoms and earlier $u$'s; an identical part gets the
same $u_k$.  Sizes then grow linearly with the number of links.

The definitions are exact, so nothing is lost: numbers evaluate each $u_k$ from its
definition (:func:`kinsolve.symbolic.constants.value_at`), derivatives follow the chain rule
through the definitions (:mod:`.calculus`: a $\partial u_k/\partial\theta_j$ is itself named when
long), and the zero test, which cannot see through a name, decides with the numeric second
opinion at seeded points (:func:`kinsolve.symbolic.constants.vanishes`), each $u_k$ evaluated
once per point.  A derivation's intermediates, and what is remembered about them, are its
:class:`Table` (one of its :class:`~kinsolve.symbolic.context.SolveContext`).

>>> x, y = sympy.symbols("x y")
>>> u = Intermediate(1, x * y + 1)
>>> u, u.definition, sorted(u.free_symbols, key=str)
(u1, x*y + 1, [u1, x, y])
>>> inline(u ** 2 - 1)
(x*y + 1)**2 - 1
>>> table = Table()
>>> name_part(x * y, 2, table), name_part(sum(sympy.symbols("a:9")) * x, 9, table)
(x*y, u1)
"""
from __future__ import annotations

import secrets
from dataclasses import dataclass, field
from typing import Iterable

import sympy

from .sizes import count_ops

__all__ = ["Intermediate", "LIMIT", "TERMS", "FROM_ROWS", "Table", "name_part", "intermediates_in",
           "has_intermediates", "inline", "lambdify"]

LIMIT = 40          # operations (count_ops) above which a part of a generic arm's expression is named
TERMS = 8           # ... or terms written out: a short nested form may expand to many, and products multiply them
FROM_ROWS = 5       # arms with fewer DH rows keep every expression written out (they are fast without names)


class Intermediate(sympy.Symbol):
    """$u_k$: a symbol standing for its exact ``definition`` (in joint variables, atoms, earlier $u$'s).

    Its free symbols are itself and those of its definition, so that what it depends on
    (joint variables, atoms) is known; derivatives are taken by
    :func:`kinsolve.symbolic.calculus.derivative` (sympy's ``diff`` looks for a variable among the
    arguments, and an intermediate has none: it takes one for a constant); two intermediates are
    equal only when number and definition are.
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


@dataclass
class Table:
    """The intermediates of one derivation, and what is remembered about them within it."""

    enabled: bool = True                                # False: nothing is named (a short arm)
    token: int = field(default_factory=lambda: secrets.randbits(62))   # this derivation's, in every u_k
    named: dict = field(default_factory=dict)           # definition -> its Intermediate
    derivatives: dict = field(default_factory=dict)     # (u, symbol) -> d u / d symbol, compacted
    points: dict = field(default_factory=dict)          # point key -> ({symbol: float}, {symbol: mpf}), drawn once
    memos: dict = field(default_factory=dict)           # (point key, precision) -> {expression: (value, size)}

    def name(self, definition) -> "Intermediate":
        if definition not in self.named:
            self.named[definition] = Intermediate(len(self.named) + 1, definition, self.token)
        return self.named[definition]

    def memo(self, key, precision: str) -> dict:
        """The evaluation memo at one of the seeded points (``precision``: ``float`` or ``mp60``)."""
        return self.memos.setdefault((key, precision), {})


def name_part(part, terms: int = 0, table: Table | None = None):
    """``part`` itself when it is short -- at most :data:`LIMIT` operations and :data:`TERMS`
    terms written out (``terms``) -- or nothing is named (no ``table``, or one not enabled), else
    its :class:`Intermediate` in ``table``."""
    if table is None or not table.enabled or part.is_Atom or (terms <= TERMS and count_ops(part) <= LIMIT):
        return part
    return table.name(part)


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


def _replace(exprs, mapping):
    if isinstance(exprs, (list, tuple)):
        return type(exprs)(_replace(e, mapping) for e in exprs)
    return sympy.sympify(exprs).xreplace(mapping)
