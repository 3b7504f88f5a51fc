"""Running a task: its solver from the task registry (:mod:`kinsolve.tasks`) in a solve context
of its own, and problems built in code.

:func:`solve` gives each derivation a solve context of its own (:mod:`.context`), with the time
budget of its simplifications, and passes it to the task's solver.

>>> solver("fk").__name__
'solve_fk'
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable

from ..tasks import TASKS

if TYPE_CHECKING:
    from ..derivation import Derivation
    from ..model.problem import Problem
    from ..symbolic.context import SolveContext

Solver = Callable[["Problem", "SolveContext"], "Derivation"]   # a solver: the problem, its context


def solver(task: str) -> Solver:
    """The solver function of a task."""
    return TASKS[task].load_solver()


SIMPLIFY_SECONDS = 20.0   # the time budget of one simplification (documented in docs/conventions.md)


def solve(problem: "Problem", seconds: float = SIMPLIFY_SECONDS) -> "Derivation":
    """Derive a problem with its task's solver in a solve context of its own, each
    simplification within ``seconds``.

    Expressions whose simplification ran out of time stay as derived (exact); the
    derivation then says how many, in a note that every renderer shows.
    """
    from .context import context_for, finished
    context = context_for(problem, seconds)
    return finished(solver(problem.task)(problem, context), context)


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
