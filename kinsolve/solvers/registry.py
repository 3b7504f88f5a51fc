"""Running a task: its solver from the task registry (:mod:`kinsolve.tasks`) under the
simplification budget, and problems built in code.

>>> solver("fk").__name__
'solve_fk'
"""
from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Callable

from ..derivation import Note, NoteCode
from ..tasks import TASKS

if TYPE_CHECKING:
    from ..derivation import Derivation
    from ..model.problem import Problem


def solver(task: str) -> Callable[["Problem"], "Derivation"]:
    """The solver function of a task."""
    return TASKS[task].load_solver()


SIMPLIFY_SECONDS = 20.0   # the time budget of one simplification (documented in docs/conventions.md)


def solve(problem: "Problem", seconds: float = SIMPLIFY_SECONDS) -> "Derivation":
    """Derive a problem with its task's solver, each simplification within ``seconds``.

    Expressions whose simplification ran out of time stay as derived (exact); the
    derivation then says how many, in a note that every renderer shows.
    """
    from ..derivation.step import named_intermediates
    from ..symbolic.intermediates import FROM_ROWS
    from ..symbolic.simplify import time_budget
    with time_budget(seconds, name_parts=problem.robot.n >= FROM_ROWS) as fallbacks:
        derivation = solver(problem.task)(problem)
        named = named_intermediates(derivation)
    if named:
        derivation = dataclasses.replace(derivation, intermediates=named)
    if fallbacks:
        note = Note.of(NoteCode.NOT_SIMPLIFIED, count=len(fallbacks), seconds=seconds)
        derivation = dataclasses.replace(derivation, notes=derivation.notes + (note,))
    return derivation


PROBLEM_FIELDS = ("configuration", "parameters", "symbols", "expected", "tolerance", "source", "part")


def make_problem(title: str, path: str, robot, task: str, **fields) -> "Problem":
    """A problem built in code: the common fields as given, the rest into the task's spec
    (``method`` may be a name: ``"geometric"``, ``"all"``).

    >>> from kinsolve.model.robot import DHRow, Robot
    >>> import sympy
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", sympy.Symbol("theta1"), 0, 1, 0)])
    >>> make_problem("t", "t.yaml", arm, "jacobian", frame=0, method="geometric").spec.methods
    (<Method.GEOMETRIC: 'geometric'>,)
    """
    from ..model.problem import Problem
    from ..model.tasks import Method
    common = {k: v for k, v in fields.items() if k in PROBLEM_FIELDS}
    spec = {k: v for k, v in fields.items() if k not in PROBLEM_FIELDS}
    if isinstance(spec.get("method"), str):
        spec["method"] = None if spec["method"] == "all" else Method(spec["method"])
    return Problem(title, path, robot, task, TASKS[task].spec(**spec), **common)
