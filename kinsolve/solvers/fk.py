r"""Forward kinematics: every ${}^{i-1}T_i$ and their product ${}^0T_n$."""
from __future__ import annotations

from ..derivation import names
from ..derivation import Derivation, Quantity, Recursion, make_step
from ..derivation.results import FkResult
from ..model.problem import Problem
from ..symbolic.evaluation import Evaluation
from .context import SolveContext, finished


def solve_fk(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """Link transforms from the DH rows, then ${}^0T_n = \\prod {}^{i-1}T_i$ (within ``context``;
    without one, a plain context, :mod:`.context`)."""
    context = SolveContext.new() if context is None else context
    robot, values = problem.robot, Evaluation(problem.values)
    steps = [make_step(names.transform(link.index - 1, link.index), Quantity.T, link.T, values, frame=link.index - 1,
                       of=(link.index - 1, link.index), recursion=robot.convention.transform,
                       operands=tuple((name, getattr(row, name)) for name in ("theta", "d", "a", "alpha")))
             for link, row in zip(robot.links, robot.rows)]
    n = robot.n
    total = robot.transform(0, n, context)
    end = make_step(names.transform(0, n), Quantity.T, total, values, frame=0, of=(0, n), chain=tuple(range(n + 1)),
                    recursion=Recursion.TRANSFORM_PRODUCT, inputs=tuple(s.name for s in steps))
    steps.append(end)
    result = FkResult(make_step("T", Quantity.T, total, values, frame=0, of=(0, n), recursion=Recursion.SAME,
                                inputs=(end.name,)),
                      make_step("position", Quantity.P, total[:3, 3], values, frame=0, of=n,
                                recursion=Recursion.TRANSLATION, inputs=(end.name,)))
    return finished(Derivation("fk", problem.title, robot, tuple(steps), result, tuple(values.items())), context)
