"""A time limit for one problem's derivation, and a message that says where it stopped.

A large arm can make a symbolic derivation run for minutes (a 12-joint Jacobian) or for
ever (200 joints). :func:`within` runs a computation under a deadline (:mod:`kinsolve.symbolic.deadline`,
so it nests with the simplifier's own budget) and turns an overrun into a
:class:`~kinsolve.errors.TimeLimitError` that names what was being computed when the time
ran out -- read from the interrupted call stack: the method, the propagation and the link it
had reached, so the message also says how far it got.
"""
from __future__ import annotations

from typing import Callable, TypeVar

from ..symbolic import deadline
from ..errors import TimeLimitError

DEFAULT_SECONDS = 60.0   # per problem; documented in docs/formats.md and README.md
T = TypeVar("T")


class _OutOfTime(BaseException):
    """Raised by the timer; a BaseException, so no ``except Exception`` in a solver swallows it."""


# (module, function) -> what it computes; function None: anything in that module
ACTIVITIES = {
    ("kinsolve.io.problems", None): "reading the problem file",
    ("kinsolve.io.robots", None): "reading the problem file",
    ("kinsolve.io.fields", None): "reading the problem file",
    ("kinsolve.io.yamlsource", None): "reading the problem file",
    ("kinsolve.solvers.fk", "solve_fk"): "the forward kinematics",
    ("kinsolve.model.robot", "frames"): "the frames of the forward kinematics",
    ("kinsolve.solvers.velocity", "solve_velocity"): "the velocities",
    ("kinsolve.kinematics.velocity", "outward"): "the outward velocity propagation",
    ("kinsolve.solvers.statics", "solve_statics"): "the statics",
    ("kinsolve.kinematics.statics", "inward"): "the inward force and moment propagation",
    ("kinsolve.solvers.jacobian", "by_velocity"): "the Jacobian by velocity propagation",
    ("kinsolve.kinematics.jacobian", "velocity_jacobian"): "the Jacobian by velocity propagation",
    ("kinsolve.solvers.jacobian", "by_force"): "the Jacobian by force propagation",
    ("kinsolve.solvers.jacobian", "by_geometry"): "the Jacobian from the forward kinematics",
    ("kinsolve.kinematics.jacobian", "differences"): "the check that the Jacobian methods agree",
    ("kinsolve.solvers.singularity", "solve_singularity"): "the singularity analysis",
    ("kinsolve.kinematics.singular", "rank_measure"): "the determinant of the Jacobian",
    ("kinsolve.kinematics.singular", "factor_measure"): "the factors of the determinant",
    ("kinsolve.kinematics.singular", "analyse"): "the singular configurations",
    ("kinsolve.kinematics.roots", None): "a closed-form solution of a factor",
    ("kinsolve.kinematics.singular", "symbolic_direction"): "a symbolic lost direction",
    ("kinsolve.kinematics.singular", "set_direction"): "a symbolic lost direction",
    ("kinsolve.kinematics.zeros", None): "the numeric search for a factor's zeros",
    ("kinsolve.solvers.inverse", "solve_inverse"): "the joint rates from the Cartesian velocity",
    ("kinsolve.kinematics.inverse", "symbolic_inverse"): "the symbolic inverse of the Jacobian",
    ("kinsolve.symbolic.simplify", "compact"): "simplifying an expression",
    ("kinsolve.symbolic.simplify", "compact_det"): "a determinant",
    ("kinsolve.symbolic.normal", "is_zero"): "an exact zero test",
    ("kinsolve.symbolic.evaluation", "vanishes"): "the zero test at the constant angles' values",
    ("kinsolve.symbolic.evaluation", "value_at"): "a value with the constant angles substituted",
    ("kinsolve.symbolic.nesting", None): "the nested form of a sum",
    ("kinsolve.checking.answer_key", "check_answers"): "checking the answer key",
    ("kinsolve.kinematics.batch", None): "the survey at random states",
    ("kinsolve.app.report", None): "the report",
}


def _progress(local: dict) -> str:
    """Where a propagation loop stood: the link it was at, of how many, and what was done."""
    link, robot = local.get("link"), local.get("robot")
    index, count = getattr(link, "index", None), getattr(robot, "n", None)
    if isinstance(index, int) and isinstance(count, int):
        return f" at link {index} of {count}" + (f", links 1 to {index - 1} done" if index > 1 else "")
    step, frame = local.get("i"), local.get("frame")
    if "wrenches" in local and isinstance(step, int) and isinstance(frame, int):
        return f" at frame {step}, frames {step + 1} to {frame} done"
    return ""


def activity(tb) -> str:
    """What the interrupted computation was doing, outermost first, from its traceback.

    >>> activity(None)
    'deriving the problem'
    """
    parts: list[tuple[str, str]] = []       # (what, where)
    while tb is not None:
        frame = tb.tb_frame
        module, function = frame.f_globals.get("__name__", ""), frame.f_code.co_name
        what = ACTIVITIES.get((module, function)) or ACTIVITIES.get((module, None))
        if what and (not parts or parts[-1][0] != what):
            parts.append((what, _progress(frame.f_locals)))
        elif what:                            # a recursion of the same activity: the innermost place
            parts[-1] = (what, _progress(frame.f_locals) or parts[-1][1])
        tb = tb.tb_next
    if not parts:
        return "deriving the problem"
    first, *inner = [what + where for what, where in parts]
    return f"computing {first}" + (f" ({'; '.join(inner)})" if inner else "")


def within(seconds: float | None, file: str | None, function: Callable[..., T], *args) -> T:
    """``function(*args)``, stopped after ``seconds`` (None or 0: no limit) with a TimeLimitError."""
    if not seconds or not deadline.available():
        return function(*args)
    try:
        with deadline.deadline(seconds, _OutOfTime):
            return function(*args)
    except _OutOfTime as exc:
        where = activity(exc.__traceback__)
        raise TimeLimitError(f"stopped after {seconds:g} s while {where}; the derivation is too large "
                             "to finish in time (allow more with --timeout SECONDS, 0 for no limit)",
                             file=file) from None
