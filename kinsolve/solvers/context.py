"""The solve context of a problem, and what every derivation ends with.

Every solver is a function of its problem and a :class:`~kinsolve.symbolic.context.SolveContext`
(:func:`context_for`: the task registry makes one per solve, with its time budget) and passes
the context down to everything that compacts, differentiates or tests for zero; with the
context :func:`context_for` gives, a solver called directly gives the registry's derivation.  A
solver called without one uses a plain context (``SolveContext.new()``): no time limit, the
recursions on sympy matrices, nothing named -- every expression written out.  Its derivation is
:func:`finished` with the intermediates its quantities use and a note on the expressions left
unsimplified.

>>> import sympy
>>> from kinsolve.model.robot import DHRow, Robot
>>> from kinsolve.solvers.registry import make_problem
>>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", sympy.Symbol("theta1"), 0, 1, 0)])
>>> context = context_for(make_problem("t", "t.yaml", arm, "fk"), seconds=20.0)
>>> context.polynomial, context.names, context.budget.seconds
(False, False, 20.0)
"""
from __future__ import annotations

import dataclasses

from ..derivation import Derivation, Note, NoteCode
from ..derivation.step import named_intermediates
from ..model.problem import Problem
from ..symbolic import intermediates
from ..symbolic.context import SolveContext

__all__ = ["context_for", "finished", "SolveContext"]


def context_for(problem: Problem, seconds: float | None = None) -> SolveContext:
    """A fresh context for deriving ``problem``, each simplification within ``seconds`` (None:
    unlimited).  An arm with constant-angle atoms runs its recursions on the polynomial ring, and
    names its long parts when it has at least :data:`~kinsolve.symbolic.intermediates.FROM_ROWS`
    rows."""
    robot = problem.robot
    generic = bool(robot.constants)
    return SolveContext.new(seconds, polynomial=generic, names=generic and robot.n >= intermediates.FROM_ROWS)


def finished(derivation: Derivation, context: SolveContext) -> Derivation:
    """The derivation with the intermediates its quantities use (each with its value) and, when
    some simplification ran out of time, the note that says how many; a derivation already
    finished stays as it is (the registry finishes what a task's solver returns, which a built-in
    solver has finished itself)."""
    # only a context that names parts makes intermediates: without one there is nothing to look for
    named = () if derivation.intermediates or not context.names else named_intermediates(derivation)
    if named:
        derivation = dataclasses.replace(derivation, intermediates=named)
    fallbacks = context.budget.fallbacks
    if fallbacks and not any(n.code is NoteCode.NOT_SIMPLIFIED for n in derivation.notes):
        note = Note.of(NoteCode.NOT_SIMPLIFIED, count=len(fallbacks), seconds=context.budget.seconds)
        derivation = dataclasses.replace(derivation, notes=derivation.notes + (note,))
    return derivation
