r"""The arm at one configuration, in numbers: ${}^0T_i$ for every frame, from the robot's own link transforms.

>>> import sympy
>>> from kinsolve.model.robot import DHRow, Robot
>>> t1 = sympy.Symbol("theta1")
>>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, 2, 0)])
>>> t1, = arm.joint_variables             # the robot's own: values are keyed by its joint symbols
>>> frame_poses(arm, {t1: sympy.pi / 2})[1][:2, 3].round(12).tolist()
[0.0, 2.0]
"""
from __future__ import annotations

from typing import Mapping

import numpy as np
import sympy

from ..model.robot import Robot


def frame_poses(robot: Robot, values: Mapping) -> list[np.ndarray]:
    r"""$[{}^0T_0, {}^0T_1, \dots, {}^0T_n]$ (4x4 each) at ``values`` (every symbol of the table must
    have one): ${}^0T_i = {}^0T_{i-1}\,{}^{i-1}T_i$, each link's transform evaluated first."""
    T = np.eye(4)
    poses = [T]
    for link in robot.links:
        T = T @ np.array(sympy.Matrix(link.T).xreplace(dict(values)).evalf(), dtype=float)
        poses.append(T)
    return poses


# joint values tried, in order, for a drawing of a problem that gives no configuration: small
# distinct angles first (30°, 45°, ...), so that no two links line up (θ = 0 stretches most arms
# into a singularity); prismatic joints at half a unit.  The first that is not singular is drawn.
DRAWING_ANGLES = (30, 45, 60, -30, 20, 75)          # degrees
DRAWING_STROKE = sympy.Rational(1, 2)


def geometric_jacobian(robot: Robot, values: Mapping) -> np.ndarray:
    r"""${}^0J$ of the last frame's origin at ``values``, from the frame poses (6 x joints):
    a revolute column $(\hat z \times (p_e - p_a);\ \hat z)$, a prismatic one $(\hat z;\ 0)$."""
    poses = frame_poses(robot, values)
    end = poses[-1][:3, 3]
    columns = []
    for link in robot.joints:
        z, p = poses[link.axis_frame][:3, 2], poses[link.axis_frame][:3, 3]
        columns.append(np.r_[np.cross(z, end - p), z] if link.revolute else np.r_[z, 0.0, 0.0, 0.0])
    return np.array(columns).T if columns else np.zeros((6, 0))


def is_singular(J: np.ndarray, tolerance: float = 1e-6) -> bool:
    """Whether J has less than full rank (min of rows and columns), by its singular values."""
    if J.size == 0:
        return False
    sigma = np.linalg.svd(J, compute_uv=False)
    return bool(sigma[min(J.shape) - 1] <= tolerance * max(sigma[0], 1.0))


def regular_configuration(robot: Robot, values: Mapping) -> tuple[dict, bool]:
    r"""Values for the joints ``values`` leaves open such that the arm is not singular (${}^0J$ and its
    translational rows of full rank), and whether
    one was found: every open revolute joint at the same angle of ``DRAWING_ANGLES`` (the first that
    works), every open prismatic joint at ``DRAWING_STROKE``; the other symbols must have values.

    >>> t1, t2 = sympy.symbols("theta1 theta2")
    >>> from kinsolve.model.robot import DHRow
    >>> arm = Robot.from_rows("r2", "standard", [DHRow("revolute", t1, 0, 1, 0), DHRow("revolute", t2, 0, 1, 0)])
    >>> chosen, found = regular_configuration(arm, {})
    >>> list(chosen.values()), found
    ([pi/6, pi/6], True)
    """
    open_joints = [link for link in robot.joints if link.q not in values]
    first = None
    for angle in DRAWING_ANGLES:
        chosen = {link.q: sympy.pi * angle / 180 if link.revolute else DRAWING_STROKE for link in open_joints}
        first = first or chosen
        J = geometric_jacobian(robot, {**values, **chosen})
        if not (is_singular(J) or is_singular(J[:3])):        # neither the twist nor the end point's velocity
            return chosen, True
    return first or {}, not open_joints
