r"""The arm at one configuration, in numbers: ${}^0T_i$ for every frame, from the robot's own link transforms.

>>> import sympy
>>> from kinsolve.model.robot import DHRow, Robot
>>> t1 = sympy.Symbol("theta1")
>>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, 2, 0)])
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
