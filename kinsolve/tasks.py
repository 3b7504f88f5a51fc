"""The one table from a problem's ``task`` to the solver that derives it.

Solvers are imported when first used, so that a command pays only for what it runs.
"""
from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from .derivation import Derivation
    from .problem import Problem

# task -> (module, function), both under kinsolve.solvers
SOLVERS: dict[str, tuple[str, str]] = {
    "statics": ("statics", "solve_statics"),
    "fk": ("fk", "solve_fk"),
}
TASKS = tuple(SOLVERS)


def solver(task: str) -> Callable[["Problem"], "Derivation"]:
    """The solver function of a task.

    >>> solver("fk").__name__
    'solve_fk'
    """
    module, function = SOLVERS[task]
    return getattr(import_module(f"kinsolve.solvers.{module}"), function)


def solve(problem: "Problem") -> "Derivation":
    """Derive a problem with its task's solver."""
    return solver(problem.task)(problem)
