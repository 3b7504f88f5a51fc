r"""Static force/moment propagation, inward from a wrench to the base, and joint torques.

The recursion (the same for both DH conventions once the robot is resolved):

$$ {}^if_i = {}^i_{i+1}R\,{}^{i+1}f_{i+1}, \qquad
   {}^in_i = {}^i_{i+1}R\,{}^{i+1}n_{i+1} + {}^iP_{i+1}\times{}^if_i $$

and the torque of joint $j$ is the moment about its axis, the $z$ axis of its
``axis_frame`` $a$: $\tau_j = k_j\,{}^an_a\cdot\hat z$ (revolute) or
$\tau_j = k_j\,{}^af_a\cdot\hat z$ (prismatic), with $k_j$ the joint's ``rate_scale``
(its field is $k_jq_j + c$; usually $k_j = 1$).  Sign: ``f, n`` is the wrench the
robot exerts on its environment (what a wrist sensor reports); then
$\tau = J^T\mathcal F$, the torques the joints must supply to hold it.
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from ..derivation import Derivation, Formula, Step, make_step
from ..model.robot import Robot
from ..present.notation import SUBSCRIPT, coefficient, frame_label
from ..model.problem import Problem, Tool
from ..symbolic.simplify import compact_matrix


def shift_wrench(T, f, n, collect_on=()) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    r"""The wrench (f, n) at the origin of frame B, moved to frame A, where ``T`` $= {}^AT_B$.

    $f_A = R f_B$, $n_A = R n_B + P\times f_A$ (3x1 each, expressed in A).

    >>> from kinsolve.model.robot import trans
    >>> shift_wrench(trans(0, 0, -9), sympy.Matrix([0, 6, 0]), sympy.Matrix([7, 0, 8]))[1].T
    Matrix([[61, 0, 8]])
    """
    R, P = T[:3, :3], T[:3, 3]
    fa = compact_matrix(R * sympy.Matrix(f), collect_on)
    na = compact_matrix(R * sympy.Matrix(n) + P.cross(fa), collect_on)
    return fa, na


def propagate_wrench(robot: Robot, frame: int, f, n, collect_on=()) -> dict[int, tuple]:
    """{i: (f_i, n_i)} for i = frame, frame-1, ... down to the lowest joint axis frame."""
    lowest = min([link.axis_frame for link in robot.joints if link.index <= frame] + [frame])
    wrenches = {frame: (ImmutableMatrix(f), ImmutableMatrix(n))}
    for i in range(frame - 1, lowest - 1, -1):
        wrenches[i] = shift_wrench(robot.link(i + 1).T, *wrenches[i + 1], collect_on)
    return wrenches


def joint_torques(robot: Robot, frame: int, wrenches: dict[int, tuple]) -> ImmutableMatrix:
    """One torque (or force) per movable joint; joints beyond ``frame`` carry none."""
    tau = []
    for link in robot.joints:
        if link.index > frame:
            tau.append(sympy.Integer(0))
        else:
            f, n = wrenches[link.axis_frame]
            tau.append(link.rate_scale * (n if link.joint == "revolute" else f)[2])
    return ImmutableMatrix(tau)


def joint_numbers(robot: Robot) -> tuple[str, ...]:
    """Entry names of a per-joint vector such as τ: the joints' row numbers."""
    return tuple(str(link.index) for link in robot.joints)


def to_tool(tool: Tool, f, n) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    r"""The wrench at the tool point: $f' = R^T f$, $n' = R^T(n - P\times f)$."""
    R, P = tool.rotation, tool.position
    return (compact_matrix(R.T * sympy.Matrix(f)),
            compact_matrix(R.T * (sympy.Matrix(n) - P.cross(sympy.Matrix(f)))))


def _recursion_formulas(i: int, offset: str) -> tuple[Formula, Formula]:
    j = i + 1
    f = Formula(rf"{{}}^{{{i}}}f_{{{i}}} = {{}}^{{{i}}}_{{{j}}}R\,{{}}^{{{j}}}f_{{{j}}}",
                f"{frame_label('f', i)[1]} = {frame_label('R', i, j)[1]}·{frame_label('f', j)[1]}")
    n = Formula(rf"{{}}^{{{i}}}n_{{{i}}} = {{}}^{{{i}}}_{{{j}}}R\,{{}}^{{{j}}}n_{{{j}}}"
                rf" + {{}}^{{{i}}}{offset}_{{{j}}}\times{{}}^{{{i}}}f_{{{i}}}",
                f"{frame_label('n', i)[1]} = {frame_label('R', i, j)[1]}·{frame_label('n', j)[1]}"
                f" + {frame_label(offset, i, j)[1]} × {frame_label('f', i)[1]}")
    return f, n


def _torque_formula(link) -> Formula:
    a, j = link.axis_frame, link.index
    q = "n" if link.joint == "revolute" else "f"
    k_tex, k_txt = coefficient(link.rate_scale)
    return Formula(rf"\tau_{{{j}}} = {k_tex}{{}}^{{{a}}}{q}_{{{a}}}\cdot{{}}^{{{a}}}\hat z_{{{a}}}",
                   f"τ{str(j).translate(SUBSCRIPT)} = {k_txt}{frame_label(q, a)[1]} · ẑ")


GIVEN = Formula("given", "given")


def wrench_steps(robot: Robot, wrenches: dict[int, tuple], values, offset: str,
                 given: Formula = GIVEN) -> list[Step]:
    """The propagation as steps, from the wrench's frame inward (the first one ``given``)."""
    steps = []
    for i in sorted(wrenches, reverse=True):
        f, n = wrenches[i]
        first = i == max(wrenches)
        ff, fn = (given, given) if first else _recursion_formulas(i, offset)
        for name, value, formula in (("f", f, ff), ("n", n, fn)):
            tex, txt = frame_label(name, i)
            steps.append(make_step(f"{name}_{i}", Formula(tex, txt), value, values,
                                   formula=formula, frame=i))
    return steps


def solve_statics(problem: Problem) -> Derivation:
    """The statics task of a problem: propagation steps, joint torques, tool wrench."""
    robot, wrench, values = problem.robot, problem.wrench, problem.values
    offset = robot.convention.offset_symbol
    wrenches = propagate_wrench(robot, wrench.frame, wrench.force, wrench.moment)
    steps = wrench_steps(robot, wrenches, values, offset)
    tau = joint_torques(robot, wrench.frame, wrenches)
    for link, t in zip(robot.joints, tau):
        note = "" if link.index <= wrench.frame else f"joint {link.index} lies beyond frame {wrench.frame}"
        label = Formula(rf"\tau_{{{link.index}}}", "τ" + str(link.index).translate(SUBSCRIPT))
        steps.append(make_step(f"tau_{link.index}", label, t, values,
                               formula=_torque_formula(link), note=note))
    result = [make_step("tau", Formula(r"\tau", "τ"), tau, values, components=joint_numbers(robot))]
    if problem.tool is not None:
        result += _tool_results(robot, problem.tool, wrench, wrenches, values, steps)
    return Derivation("statics", problem.title, robot, tuple(steps), tuple(result),
                      tuple(problem.values.items()))


def _tool_results(robot, tool, wrench, wrenches, values, steps) -> list[Step]:
    k = robot.n + 1
    f, n = wrenches[wrench.frame]
    if tool.frame != wrench.frame:
        f, n = shift_wrench(robot.transform(tool.frame, wrench.frame), f, n)
    ft, nt = to_tool(tool, f, n)
    w = tool.frame
    ftex, ftxt = frame_label("f", k)
    ntex, ntxt = frame_label("n", k)
    steps.append(make_step(f"f_{k}", Formula(ftex, ftxt), ft, values, frame=k, formula=Formula(
        rf"{{}}^{{{k}}}f_{{{k}}} = {{}}^{{{k}}}_{{{w}}}R\,{{}}^{{{w}}}f_{{{w}}}",
        f"{ftxt} = {frame_label('R', k, w)[1]}·{frame_label('f', w)[1]}")))
    steps.append(make_step(f"n_{k}", Formula(ntex, ntxt), nt, values, frame=k, formula=Formula(
        rf"{{}}^{{{k}}}n_{{{k}}} = {{}}^{{{k}}}_{{{w}}}R\,({{}}^{{{w}}}n_{{{w}}}"
        rf" - {{}}^{{{w}}}P_{{{k}}}\times{{}}^{{{w}}}f_{{{w}}})",
        f"{ntxt} = {frame_label('R', k, w)[1]}·({frame_label('n', w)[1]} - "
        f"{frame_label('P', w, k)[1]} × {frame_label('f', w)[1]})")))
    return [
        make_step("tool_force", Formula(ftex, ftxt), ft, values, frame=k),
        make_step("tool_moment", Formula(ntex, ntxt), nt, values, frame=k),
        make_step("tool_force_z", Formula(rf"{{}}^{{{k}}}f_{{{k}z}}", ftxt + "z"), ft[2], values, frame=k,
                  note="force along the tool's z axis"),
        make_step("tool_moment_z", Formula(rf"{{}}^{{{k}}}n_{{{k}z}}", ntxt + "z"), nt[2], values, frame=k,
                  note="moment about the tool's z axis"),
    ]
