r"""The Jacobian ${}^mJ$ of the end point: the pieces of the three methods that check each other.

Rows are $(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)$, one column per movable joint;
${}^mJ$ maps joint rates to the end point's twist expressed in frame $m$ (the reference
point is always the end point; $m$ only chooses the axes).

* velocities: column $j$ is the coefficient of $\dot q_j$ in the propagated end twist;
* forces: for a symbolic wrench $\mathcal F = (F_1, F_2, F_3, N_1, N_2, N_3)$ at the end
  point, given in frame $m$, $\tau = {}^mJ^T\mathcal F$ (virtual work);
* geometry: ${}^0J_v = \partial\,{}^0p/\partial q$ and ${}^0J_\omega$ stacks the joint axes
  $k_j\,{}^0\hat z_{a_j}$ of the revolute joints that precede the end point's frame.

A joint whose field is $k\,q + c$ turns at $k\dot q$: the velocity method propagates that
rate, the force method reads $\tau = k\,n\cdot\hat z$, the geometric one scales the axis
(and $\partial p/\partial q$ carries $k$ by itself).
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from ..model.problem import Tool
from ..model.robot import Joint, Link, Robot
from ..model.tasks import FORCE_METHOD_SYMBOLS
from ..symbolic.calculus import compact_jacobian, derivative
from ..symbolic.context import SolveContext
from ..symbolic.normal import is_zero
from ..symbolic.simplify import compact_matrix
from .velocity import end_twist, outward, rates_of

WRENCH = sympy.symbols(FORCE_METHOD_SYMBOLS)


def linear_coefficients(expr, symbols, context: SolveContext | None = None) -> list:
    r"""The coefficients of ``symbols`` in an expression linear in them: $\partial e/\partial x_k$.

    Read off the terms when each holds one of the symbols as a plain factor (the collected
    form the propagation gives), else by differentiation (through the intermediates of the
    derivation's ``context``).

    >>> x, y, a = sympy.symbols("x y a")
    >>> linear_coefficients(a*x - (a + 1)*y, (x, y))
    [a, -a - 1]
    """
    found = {x: [] for x in symbols}
    for term in sympy.Add.make_args(expr):
        factors = sympy.Mul.make_args(term)
        hits = [f for f in factors if f in found]
        if len(hits) != 1 or any(f.free_symbols & found.keys() for f in factors if f is not hits[0]):
            return [derivative(expr, x, context) for x in symbols]
        rest = list(factors)
        rest.remove(hits[0])
        found[hits[0]].append(sympy.Mul(*rest))
    return [sympy.Add(*found[x]) for x in symbols]


def twist_jacobian(twist, rates, context: SolveContext | None = None) -> ImmutableMatrix:
    r"""$J_{rj} = \partial\,\dot y_r/\partial\dot q_j$: the columns of J from a twist linear in the
    joint rates. Shapes: twist (6, 1), n rates -> (6, n).

    >>> w1, w2 = sympy.symbols("dtheta1 dtheta2")
    >>> twist_jacobian(sympy.Matrix([2*w1 + w2, 0, 0, 0, 0, w1]), (w1, w2))[:, 0].T
    Matrix([[2, 0, 0, 0, 0, 1]])
    """
    return compact_matrix(sympy.Matrix([linear_coefficients(twist[r], rates, context) for r in range(6)]), (), context)


def torques_jacobian(tau, wrench=WRENCH, context: SolveContext | None = None) -> ImmutableMatrix:
    r"""$J$ from $\tau = J^T\mathcal F$: $J^T_{jr} = \partial\tau_j/\partial\mathcal F_r$.
    Shapes: tau (n, 1) -> (6, n).

    >>> F1, F2, F3, N1, N2, N3 = WRENCH
    >>> torques_jacobian(sympy.Matrix([2*F2 + N3])).T
    Matrix([[0, 2, 0, 0, 0, 1]])
    """
    JT = sympy.Matrix([linear_coefficients(t, wrench, context) for t in tau])
    return compact_matrix(JT.T, (), context)


def velocity_jacobian(robot: Robot, frame: int, tool: Tool | None, context: SolveContext | None = None
                      ) -> ImmutableMatrix:
    r"""${}^mJ$ by the velocity method, without the steps (for the analyses that need J only). Shapes: (6, n).

    >>> from kinsolve.model.robot import DHRow
    >>> t1, t2, a1, a2 = sympy.symbols("theta1 theta2 a1 a2")
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, a1, 0), DHRow("revolute", t2, 0, a2, 0)])
    >>> list(velocity_jacobian(arm, 2, None)[:2, :])    # the lecture's planar arm, in its end frame
    [a1*sin(theta2), 0, a1*cos(theta2) + a2, a2]
    """
    rates = robot.joint_rates
    twists = {0: (ImmutableMatrix.zeros(3, 1), ImmutableMatrix.zeros(3, 1))}
    for j, link in outward(robot, rates_of(robot), collect_on=rates, shown=False, context=context).items():
        twists[j] = (link.omega.value, link.v.value)
    return twist_jacobian(end_twist(robot, twists, frame, tool, rates, context).value, rates, context)


def end_transform(robot: Robot, tool: Tool | None, frames=None, context: SolveContext | None = None
                  ) -> ImmutableMatrix:
    r"""${}^0T_e$ of the end point's frame: the tool frame when there is a tool, else frame n."""
    frames = frames or robot.frames(context)
    return compact_matrix(frames[tool.frame] * tool.T, (), context) if tool else frames[robot.n]


def joint_axis(frames, link: Link, end: int) -> ImmutableMatrix:
    r"""The column of ${}^0J_\omega$ of a joint: $k\,{}^0\hat z_a$ for a revolute joint that precedes
    frame ``end`` (the one the end point is fixed to); zero for a prismatic joint or one beyond it.
    Shapes: (3, 1)."""
    if link.joint is not Joint.REVOLUTE or link.index > end:
        return ImmutableMatrix.zeros(3, 1)
    return ImmutableMatrix(link.rate_scale * frames[link.axis_frame][:3, 2])


def axes_jacobian(robot: Robot, frames, end: int, context: SolveContext | None = None) -> ImmutableMatrix:
    r"""${}^0J_\omega$: the axis columns of every movable joint (:func:`joint_axis`). Shapes: (3, n)."""
    return compact_matrix(sympy.Matrix.hstack(*(joint_axis(frames, link, end) for link in robot.joints)), (), context)


def axes_operands(robot: Robot, frames, end: int, context: SolveContext | None = None
                  ) -> tuple[tuple[str, ImmutableMatrix], ...]:
    r"""The constants of ${}^0J_\omega$ (:func:`~kinsolve.kinematics.matrices.joint_axes`): ``Z``, each
    joint's axis ${}^0\hat z_a$ (a zero column for a prismatic joint or one beyond frame ``end``), and
    ``k``, each joint's rate scale."""
    Z = sympy.Matrix.hstack(*(joint_axis(frames, link, end) / link.rate_scale for link in robot.joints))
    k = sympy.Matrix([[link.rate_scale for link in robot.joints]])
    return (("Z", ImmutableMatrix(compact_matrix(Z, (), context))), ("k", ImmutableMatrix(k)))


def position_jacobian(p, q, context: SolveContext | None = None) -> ImmutableMatrix:
    r"""${}^0J_v = \partial\,{}^0p/\partial q$. Shapes: p (3, 1), n variables -> (3, n).

    >>> t = sympy.Symbol("theta1")
    >>> position_jacobian(sympy.Matrix([sympy.cos(t), sympy.sin(t), 0]), (t,)).T
    Matrix([[-sin(theta1), cos(theta1), 0]])
    """
    return compact_jacobian(list(p), q, context)


def differences(A, B, context: SolveContext | None = None) -> list[tuple[int, int]]:
    """Entries (row, column) where two Jacobians are not identically equal.

    >>> t = sympy.Symbol("theta1")
    >>> differences(sympy.Matrix([[sympy.sin(2*t), 1]]), sympy.Matrix([[2*sympy.sin(t)*sympy.cos(t), 0]]))
    [(0, 1)]
    """
    return [(r, c) for r in range(A.rows) for c in range(A.cols) if not is_zero(A[r, c] - B[r, c], context)]
