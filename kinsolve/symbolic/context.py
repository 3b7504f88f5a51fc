"""The solve context: what the symbolic work of one derivation shares, passed explicitly.

A derivation compacts hundreds of expressions, and they share state that makes it fast and
consistent: the time budget of each simplification and the forms found so far
(:class:`~.budget.Budget`), the polynomial ring its formulas run on and the polynomials of the
expressions lifted into it (:class:`~.ring.Ring`), and the intermediates $u_k$ it names with
their derivatives and its seeded points (:class:`~.intermediates.Table`).  A
:class:`SolveContext` holds the three for one derivation: the task registry creates one per
solve (``kinsolve.solvers.context.context_for``) and the solvers pass it down to every function
that compacts, differentiates or tests for zero.  Nothing of it is global: two derivations run
side by side, in one thread or several, each with its own context, cannot see each other's
state, and the same problem derived with two fresh contexts gives the same derivation.

Without a context (``None``) the same functions work on an expression alone: a ring of its own,
no memo, no time limit, nothing named, formulas on sympy matrices.

>>> import sympy
>>> context = SolveContext.new(seconds=20.0)
>>> context.polynomial, context.names, context.budget.seconds
(False, False, 20.0)
>>> SolveContext.new(polynomial=True, names=True).names
True
"""
from __future__ import annotations

from dataclasses import dataclass

from .budget import Budget
from .intermediates import Table
from .ring import Ring

__all__ = ["SolveContext"]


@dataclass(frozen=True)
class SolveContext:
    """One derivation's symbolic state: its ``budget`` (the time per simplification, the
    expressions left as derived, the compact forms found), its polynomial ``ring``, its
    intermediates ``table``; and whether its recursions run on the ring (``polynomial``: an arm
    with constant-angle atoms, whose quantities are short polynomials in many generators).
    The three parts are caches owned by this derivation alone."""

    budget: Budget
    ring: Ring
    table: Table
    polynomial: bool = False

    @classmethod
    def new(cls, seconds: float | None = None, *, polynomial: bool = False, names: bool = False) -> "SolveContext":
        """A fresh context: each simplification within ``seconds`` (None: unlimited), the
        recursions on the ring when ``polynomial``, long parts named when ``names``."""
        return cls(Budget(seconds), Ring(), Table(enabled=names), polynomial)

    @property
    def names(self) -> bool:
        """Whether long parts of compacted expressions become intermediates $u_k$."""
        return self.table.enabled
