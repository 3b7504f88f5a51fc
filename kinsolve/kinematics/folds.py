r"""What a singular configuration is: a fold of the workspace (its boundary) or not, and the shape of a fold.

:func:`classify` tells a **boundary** singularity (the end point stays on one side of a surface:
the arm stretched or folded) from an **interior** one; :func:`shape` names a boundary one
``stretched`` or ``folded`` where the geometry says so. Both work with numbers at a point of the
singular set (:class:`NumericArm`, compiled once).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy

from ..derivation.results import SingularKind
from ..model.problem import Tool
from ..model.robot import Robot
from ..model.tasks import TASK_ROWS
from ..symbolic.calculus import jacobian
from ..symbolic.context import SolveContext
from ..symbolic.intermediates import lambdify
from .jacobian import end_transform

FLAT = 1e-9          # a distance that changes by less than this share along the joint does not change
PHASE = 1e-6         # the point is at the distance's extremum when its phase is within this


@dataclass(frozen=True)
class NumericArm:
    r"""What the analysis evaluates at many configurations, compiled once (parameters fixed):
    ``J`` the selected rows of ${}^mJ$, ``p`` the end point (the tool point when there is a
    tool) in the base, ``dp`` its derivative $\partial p/\partial q$, ``R`` ${}^0_mR$, the
    axes of the frame $m$ that $J$ is expressed in, and ``axes`` every joint's axis in the base,
    a point of it and its direction (6 x joints)."""

    J: Callable
    p: Callable
    dp: Callable
    R: Callable
    axes: Callable


def numeric_arm(robot: Robot, tool: Tool | None, J, frame: int, values, context: SolveContext | None = None
                ) -> NumericArm:
    q = robot.joint_variables
    fixed = {k: v for k, v in values.items() if k not in q}
    p = sympy.Matrix(end_transform(robot, tool, context=context)[:3, 3])
    axes = sympy.Matrix.hstack(*(sympy.Matrix([*robot.transform(0, link.axis_frame, context)[:3, 3],
                                               *robot.transform(0, link.axis_frame, context)[:3, 2]])
                                 for link in robot.joints))
    compiled = [lambdify([q], sympy.Matrix(M), "numpy", fixed=fixed) for M in
                (J, p, jacobian(list(p), q, context), robot.rotation(0, frame, context), axes)]
    return NumericArm(*compiled)


def classify(arm: NumericArm, q0: np.ndarray, lost: np.ndarray, rows: tuple[str, ...]) -> SingularKind:
    r"""'boundary' (a fold: the end point stays on one side) or 'interior'.

    With $u$ the lost direction and $K$ a basis of the joint motions that do not move the
    end point to first order ($JK = 0$), the singularity is a fold of the workspace --
    its boundary, arm stretched or folded -- when the Hessian of $u\cdot p(q)$ restricted
    to $K$ is semi-definite and not zero; otherwise (indefinite or zero, e.g. the end point
    on a joint axis) the arm is singular inside its workspace. $u$ is found in the frame
    of $J$ and turned into the base, where $p$ is: ${}^0u = {}^0_mR(q_0)\,{}^mu$. The
    Hessian along $K$ is the central difference of the exact gradient $(\partial p/\partial q)^Tu$,
    so that a shallow fold (the PUMA's folded elbow) is told from a flat one.
    """
    translational = [i for i, r in enumerate(rows) if r in TASK_ROWS[:3]]
    if not translational or np.linalg.norm(lost[translational]) < 1e-6:
        return SingularKind.INTERIOR
    u_m = np.zeros(3)
    for i in translational:
        u_m[TASK_ROWS.index(rows[i])] = lost[i]
    u = np.array(arm.R(q0), dtype=float) @ u_m
    n = len(q0)
    _, sigma, vt = np.linalg.svd(np.array(arm.J(q0), dtype=float))
    sigma = np.concatenate([sigma, np.zeros(n - len(sigma))])
    K = vt.T[:, sigma < 1e-6 * max(1.0, sigma.max())]
    if K.shape[1] == 0:
        return SingularKind.INTERIOR
    gradient = lambda x: np.array(arm.dp(x), dtype=float).T @ u  # noqa: E731  the gradient of u·p
    h = 1e-5
    HK = np.column_stack([(gradient(q0 + h * d) - gradient(q0 - h * d)) / (2 * h) for d in K.T])
    M = K.T @ HK
    eig = np.linalg.eigvalsh((M + M.T) / 2)
    tol = 1e-8 * max(1.0, float(np.abs(np.array(arm.dp(q0), dtype=float)).max()))
    # semi-definite and not zero: joints that never move the end point (a wrist, when only
    # the position rows are analysed) add zero eigenvalues, not a second side
    one_sided = (eig.min() > -tol and eig.max() > tol) or (eig.max() < tol and eig.min() < -tol)
    return SingularKind.BOUNDARY if one_sided else SingularKind.INTERIOR


def shape(robot: Robot, arm: NumericArm, joint: sympy.Symbol | None, x: np.ndarray) -> str:
    r"""'stretched' or 'folded' at the point ``x`` of a boundary singularity of the revolute ``joint``
    $q_k$ alone; '' where the geometry does not say.

    Turning $q_k$ moves the end point on a circle about axis $k$. Its distance from a point $o$ of
    the axis of an earlier revolute joint, taken where that axis comes nearest to axis $k$ (the foot
    of their common normal; for parallel axes, where it meets the circle's plane), is
    $d^2(t) = K + R\cos(t - t_0)$ along $q_k$ -- one largest and one smallest value per turn, half
    a turn apart, whatever the lengths: the arm is **stretched** where $d$ is largest and
    **folded** where it is smallest. The nearest earlier revolute joint whose distance changes
    along $q_k$ is taken (an axis that meets axis $k$ gives a constant distance); '' when there is
    none, when ``x`` is neither extremum, or when ``joint`` is prismatic or not one joint.
    """
    links = robot.joints
    k = next((i for i, link in enumerate(links) if link.q == joint), None)
    if k is None or not links[k].revolute:
        return ""
    axes = np.array(arm.axes(x), dtype=float)
    for j in reversed(range(k)):
        if not links[j].revolute:
            continue
        found = _extremum(arm, axes[:, j], axes[:, k], x, k)
        if found is not None:
            return found
    return ""


def _extremum(arm: NumericArm, before: np.ndarray, axis: np.ndarray, x: np.ndarray, k: int) -> str | None:
    """'stretched', 'folded' or '' (see :func:`shape`); None when the distance does not change along joint k."""
    o = _nearest_point(before, axis, np.ravel(np.array(arm.p(x), dtype=float)))
    def squared(t: float) -> float:
        y = x.copy()
        y[k] += t
        return float(np.sum((np.ravel(np.array(arm.p(y), dtype=float)) - o) ** 2))
    f0, f1, f2 = squared(0.0), squared(2 * np.pi / 3), squared(-2 * np.pi / 3)
    a, b = (2 * f0 - f1 - f2) / 3, (f1 - f2) / np.sqrt(3)       # d²(t) = K + a·cos t + b·sin t
    amplitude = float(np.hypot(a, b))
    if amplitude <= FLAT * max(1.0, (f0 + f1 + f2) / 3):
        return None
    if abs(b) > PHASE * amplitude:
        return ""
    return "stretched" if a > 0 else "folded"


def _nearest_point(before: np.ndarray, axis: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The point of the line ``before`` (a point and a direction, 6 numbers) nearest the line ``axis``;
    for parallel lines, where ``before`` meets the plane through ``p`` normal to them."""
    a0, z0 = before[:3], before[3:] / np.linalg.norm(before[3:])
    a1, z1 = axis[:3], axis[3:] / np.linalg.norm(axis[3:])
    w, b = a0 - a1, float(z0 @ z1)
    if 1 - b * b < 1e-12:
        return a0 + z0 * float(z0 @ (p - a0))
    s = (b * float(z1 @ w) - float(z0 @ w)) / (1 - b * b)
    return a0 + s * z0
