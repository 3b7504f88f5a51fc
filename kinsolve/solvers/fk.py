r"""Forward kinematics: every ${}^{i-1}T_i$ and their product ${}^0T_n$."""
from __future__ import annotations

from ..derivation import Derivation, Formula, make_step
from ..present.notation import SUBSCRIPT, SUPERSCRIPT
from ..model.problem import Problem


def transform_label(i: int, j: int) -> Formula:
    r"""Label of ${}^{i}_{j}T$ (frame j in frame i)."""
    return Formula(rf"{{}}^{{{i}}}_{{{j}}}T", f"{str(i).translate(SUPERSCRIPT)}{str(j).translate(SUBSCRIPT)}T")


def rotation_label(i: int, j: int) -> Formula:
    r"""Label of ${}^{i}_{j}R$ (the axes of frame j in frame i)."""
    return Formula(rf"{{}}^{{{i}}}_{{{j}}}R", f"{str(i).translate(SUPERSCRIPT)}{str(j).translate(SUBSCRIPT)}R")


def solve_fk(problem: Problem) -> Derivation:
    """Link transforms from the DH rows, then ${}^0T_n = \\prod {}^{i-1}T_i$."""
    robot, values = problem.robot, problem.values
    steps = []
    for link in robot.links:
        formula = robot.convention.transform_formula
        steps.append(make_step(f"T_{link.index - 1}_{link.index}", transform_label(link.index - 1, link.index),
                               link.T, values, frame=link.index - 1,
                               formula=Formula(formula, f"row {link.index} of the DH table")))
    total = robot.transform(0, robot.n)
    product = " ".join(transform_label(i - 1, i).latex for i in range(1, robot.n + 1))
    end = make_step(f"T_0_{robot.n}", transform_label(0, robot.n), total, values, frame=0,
                    formula=Formula(product, "·".join(transform_label(i - 1, i).text
                                                       for i in range(1, robot.n + 1))))
    steps.append(end)
    position = make_step("position", Formula(rf"{{}}^{{0}}P_{{{robot.n}}}", f"⁰P{str(robot.n).translate(SUBSCRIPT)}"),
                         total[:3, 3], values, frame=0)
    return Derivation("fk", problem.title, robot, tuple(steps),
                      (make_step("T", end.label, total, values, frame=0), position),
                      tuple(values.items()))
