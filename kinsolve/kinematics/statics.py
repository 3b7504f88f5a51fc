r"""Static force/moment propagation, inward from a wrench to the base, and the joint torques.

The recursion (the same for both DH conventions once the robot is resolved; the moment's
formula is the convention's own identifier, with the lecture's ${}^iu_{i+1}$ or Craig's
${}^iP_{i+1}$ for the offset):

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

import sympy  # noqa: F401 (used by the doctests)
from sympy import ImmutableMatrix

from ..model.formulas import Recursion
from ..model.problem import Tool
from ..model.robot import Joint, Link, Robot
from ..symbolic.context import SolveContext
from .applied import Applied, apply


def shift_wrench(T, f, n, collect_on=(), context: SolveContext | None = None) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    r"""The wrench (f, n) at the origin of frame B, moved to frame A, where ``T`` $= {}^AT_B$:
    $f_A = R f_B$, $n_A = R n_B + P\times f_A$ (3x1 each, expressed in A).

    >>> from kinsolve.model.robot import trans
    >>> shift_wrench(trans(0, 0, -9), sympy.Matrix([0, 6, 0]), sympy.Matrix([7, 0, 8]))[1].T
    Matrix([[61, 0, 8]])
    """
    fa, na = inward_step(T, f, n, Recursion.MOMENT_P, collect_on, context)
    return fa.value, na.value


def inward_step(T, f, n, moment: Recursion, collect_on=(), context: SolveContext | None = None
                ) -> tuple[Applied, Applied]:
    """:func:`shift_wrench` as the two recursions applied (``moment``: the convention's identifier)."""
    R, P = T[:3, :3], T[:3, 3]
    fa = apply(Recursion.ROTATE, (ImmutableMatrix(f),), {"R": R}, collect_on, context=context)
    na = apply(moment, (ImmutableMatrix(n), fa.value), {"R": R, "P": P}, collect_on, context=context)
    return fa, na


def lowest_frame(robot: Robot, frame: int) -> int:
    """The lowest frame the inward propagation from ``frame`` needs: the first joint axis frame."""
    return min([link.axis_frame for link in robot.joints if link.index <= frame] + [frame])


def inward(robot: Robot, frame: int, f, n, collect_on=(), context: SolveContext | None = None
           ) -> dict[int, tuple[Applied, Applied]]:
    """{i: (f_i, n_i)} as applied recursions for i = frame-1, frame-2, ... down to the lowest joint
    axis frame (the given wrench at ``frame`` is not among them)."""
    wrenches: dict[int, tuple[Applied, Applied]] = {}     # (the name the time limit's message reads)
    f_next, n_next = ImmutableMatrix(f), ImmutableMatrix(n)
    for i in range(frame - 1, lowest_frame(robot, frame) - 1, -1):
        wrenches[i] = inward_step(robot.link(i + 1).T, f_next, n_next, robot.convention.moment, collect_on, context)
        f_next, n_next = wrenches[i][0].value, wrenches[i][1].value
    return wrenches


def propagate_wrench(robot: Robot, frame: int, f, n, collect_on=(), context: SolveContext | None = None
                     ) -> dict[int, tuple]:
    """{i: (f_i, n_i)} for i = frame, frame-1, ... down to the lowest joint axis frame.

    >>> from kinsolve.model.robot import DHRow
    >>> t1 = sympy.Symbol("theta1")
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, 2, 0)])
    >>> propagate_wrench(arm, 1, [0, 1, 0], [0, 0, 0])[0][1].T       # the moment 2 about z_0
    Matrix([[0, 0, 2]])
    """
    wrenches = {frame: (ImmutableMatrix(f), ImmutableMatrix(n))}
    wrenches.update({i: (fa.value, na.value) for i, (fa, na) in inward(robot, frame, f, n, collect_on, context).items()})
    return wrenches


def joint_torque(link: Link, frame: int, wrenches: dict[int, tuple]) -> Applied:
    """One joint's torque (force, prismatic) from the wrench at its axis frame; joints beyond
    ``frame`` carry none. ``wrenches``: {frame: (f, n)} values."""
    if link.index > frame:
        return apply(Recursion.NO_LOAD, (), {"value": [[0]]}, simplify=False)
    f, n = wrenches[link.axis_frame]
    recursion = Recursion.JOINT_TORQUE if link.joint is Joint.REVOLUTE else Recursion.JOINT_FORCE
    source = n if link.joint is Joint.REVOLUTE else f
    return apply(recursion, (source,), {"k": [[link.rate_scale]]}, simplify=False)


def joint_torques(robot: Robot, frame: int, wrenches: dict[int, tuple]) -> ImmutableMatrix:
    """One torque (or force) per movable joint; joints beyond ``frame`` carry none.

    >>> from kinsolve.model.robot import DHRow
    >>> t1 = sympy.Symbol("theta1")
    >>> arm = Robot.from_rows("r", "modified", [DHRow("revolute", t1, 0, 0, 0)])
    >>> joint_torques(arm, 1, {1: (sympy.Matrix([0, 0, 0]), sympy.Matrix([0, 0, 5]))}).T
    Matrix([[5]])
    """
    return ImmutableMatrix.vstack(*(joint_torque(link, frame, wrenches).value for link in robot.joints))


def to_tool(tool: Tool, f, n, collect_on=(), context: SolveContext | None = None) -> tuple[ImmutableMatrix, ImmutableMatrix]:
    r"""The wrench at the tool point, in the tool frame: $f' = R^T f$, $n' = R^T(n - P\times f)$
    ($R$, $P$: the tool's rotation and position in its frame).

    >>> t = Tool(4, sympy.ImmutableMatrix([0, 0, 9]))
    >>> to_tool(t, sympy.Matrix([0, 6, 0]), sympy.Matrix([7, 0, 8]))[1].T
    Matrix([[61, 0, 8]])
    """
    ft, nt = tool_wrench(tool.rotation.T, tool.position, f, n, collect_on, context)
    return ft.value, nt.value


def tool_wrench(R, P, f, n, collect_on=(), context: SolveContext | None = None) -> tuple[Applied, Applied]:
    r"""A wrench $(f, n)$ at the origin of a frame moved to the point $P$ of that frame and turned by
    $R$ (the tool frame's axes seen from it, transposed): $R f$, $R(n - P\times f)$."""
    ft = apply(Recursion.ROTATE, (ImmutableMatrix(f),), {"R": R}, collect_on, context=context)
    nt = apply(Recursion.TOOL_MOMENT, (ImmutableMatrix(n), ImmutableMatrix(f)), {"R": R, "P": P}, collect_on,
               context=context)
    return ft, nt
