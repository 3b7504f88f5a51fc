"""The one task registry: per task its spec type, solver, result type, the files it accepts.

The loader reads a problem file's task fields into the task's spec, the command line runs a
task on a file of another task it accepts, ``solve`` and reports derive any file through it,
and answer keys may name the symbols a task introduces (the force method's F1 ... N3).
Each solver is imported when first used, so that a command pays only for what it runs.
:func:`solve` gives each derivation a solve context of its own (:mod:`.context`), with the time
budget of its simplifications, and passes it to the task's solver.

>>> TASKS["statics"].spec.__name__, TASKS["jacobian"].symbols[:3]
('StaticsSpec', ('F1', 'F2', 'F3'))
>>> solver("fk").__name__
'solve_fk'
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

from ..derivation.results import (FkResult, InverseResult, JacobianResult, SingularityResult, StaticsResult,
                                  VelocityResult)
from ..model.tasks import (FORCE_METHOD_SYMBOLS, FkSpec, InverseSpec, JacobianSpec, SingularitySpec, StaticsSpec,
                           VelocitySpec, field_names, required_fields)

if TYPE_CHECKING:
    from ..derivation import Derivation
    from ..model.problem import Problem
    from ..symbolic.context import SolveContext

Solver = Callable[["Problem", "SolveContext"], "Derivation"]   # a solver: the problem, its context


def _statics():
    from .statics import solve_statics
    return solve_statics


def _fk():
    from .fk import solve_fk
    return solve_fk


def _velocity():
    from .velocity import solve_velocity
    return solve_velocity


def _jacobian():
    from .jacobian import solve_jacobian
    return solve_jacobian


def _singularity():
    from .singularity import solve_singularity
    return solve_singularity


def _inverse():
    from .inverse import solve_inverse
    return solve_inverse


@dataclass(frozen=True)
class TaskSpec:
    """One task: its name, what a problem of it reads (``spec``), its solver (imported on first
    use), what it returns, the tasks whose files it may run on, the symbols it introduces."""

    name: str
    spec: type
    load_solver: Callable[[], Solver]
    result: type
    accepts: tuple[str, ...] = ()
    symbols: tuple[str, ...] = ()

    @property
    def fields(self) -> tuple[str, ...]:
        return field_names(self.spec)

    @property
    def required(self) -> tuple[str, ...]:
        return required_fields(self.spec)


# every task runs on a problem file of any task: the file has a robot (and maybe a configuration);
# what the task needs beyond that (a wrench, a wanted velocity) the file must give
ANY_TASK = ("statics", "fk", "velocity", "jacobian", "singularity", "inverse")

TASKS: dict[str, TaskSpec] = {t.name: t for t in (
    TaskSpec("statics", StaticsSpec, _statics, StaticsResult, accepts=ANY_TASK),
    TaskSpec("fk", FkSpec, _fk, FkResult, accepts=ANY_TASK),
    TaskSpec("velocity", VelocitySpec, _velocity, VelocityResult, accepts=ANY_TASK),
    TaskSpec("jacobian", JacobianSpec, _jacobian, JacobianResult, accepts=ANY_TASK, symbols=FORCE_METHOD_SYMBOLS),
    TaskSpec("singularity", SingularitySpec, _singularity, SingularityResult, accepts=ANY_TASK),
    TaskSpec("inverse", InverseSpec, _inverse, InverseResult, accepts=ANY_TASK),
)}
TASK_FIELDS = tuple(dict.fromkeys(f for t in TASKS.values() for f in t.fields))   # every task field, once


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
    from .context import context_for
    return solver(problem.task)(problem, context_for(problem, seconds))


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
