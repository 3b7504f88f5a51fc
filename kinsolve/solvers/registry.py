"""The one table from a problem's ``task`` to the solver that derives it.

Solvers are imported when first used, so that a command pays only for what it runs.
"""
from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from ..derivation import Derivation
    from ..model.problem import Problem

# task -> (module, function), both under kinsolve.solvers
SOLVERS: dict[str, tuple[str, str]] = {
    "statics": ("statics", "solve_statics"),
    "fk": ("fk", "solve_fk"),
    "velocity": ("velocity", "solve_velocity"),
    "jacobian": ("jacobian", "solve_jacobian"),
    "singularity": ("singularity", "solve_singularity"),
    "inverse": ("inverse", "solve_inverse"),
}
TASKS = tuple(SOLVERS)
# symbols a task's solver introduces, which answer keys may use: the force method's wrench
SOLVER_SYMBOLS: dict[str, tuple[str, ...]] = {"jacobian": ("F1", "F2", "F3", "N1", "N2", "N3")}


def solver(task: str) -> Callable[["Problem"], "Derivation"]:
    """The solver function of a task.

    >>> solver("fk").__name__
    'solve_fk'
    """
    module, function = SOLVERS[task]
    return getattr(import_module(f"kinsolve.solvers.{module}"), function)


SIMPLIFY_SECONDS = 20.0   # the time budget of one simplification (documented in docs/conventions.md)


def solve(problem: "Problem", seconds: float = SIMPLIFY_SECONDS) -> "Derivation":
    """Derive a problem with its task's solver, each simplification within ``seconds``.

    Expressions whose simplification ran out of time stay as derived (exact); the
    derivation then says how many, in a note that every renderer shows.
    """
    import dataclasses

    from ..symbolic.simplify import time_budget
    with time_budget(seconds) as fallbacks:
        derivation = solver(problem.task)(problem)
    if fallbacks:
        note = (f"{len(fallbacks)} expression(s) took longer than {seconds:g} s to simplify and are shown "
                "as derived: exact, not simplified")
        derivation = dataclasses.replace(derivation, notes=derivation.notes + (note,))
    return derivation
