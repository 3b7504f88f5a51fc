"""An independent reference arm for the grading tests: the DH links written out and the outward
velocity and inward statics recursions as rigid-body formulas (an axis through a point, the moment of a
force about a point) -- none of kinsolve's kinematics.  ``tests/test_grading_followthrough.py`` checks
these propagations against a differentiated forward kinematics and virtual work (τ = Jᵀ𝓕).
"""
from __future__ import annotations

import sympy
from sympy import Matrix, cos, sin

from tests.conftest import robot_from

def rot(axis: str, angle) -> Matrix:
    c, s = cos(angle), sin(angle)
    if axis == "z":
        return Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    return Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def link(convention: str, row, q) -> tuple[Matrix, Matrix]:
    """(ⁱ⁻¹ᵢR, ⁱ⁻¹Pᵢ) of a row, written out: standard Rz(θ)Tz(d)Tx(a)Rx(α), modified Rx(α)Tx(a)Rz(θ)Tz(d)."""
    joint, theta, d, a, alpha = row
    theta, d = (theta + q, d) if joint == "revolute" else (theta, d + q)
    ex, ez = Matrix([1, 0, 0]), Matrix([0, 0, 1])
    if convention == "standard":
        R = rot("z", theta) * rot("x", alpha)
        return R, d * ez + a * (rot("z", theta) * ex)
    R = rot("x", alpha) * rot("z", theta)
    return R, a * ex + d * (rot("x", alpha) * ez)


class Arm:
    """The reference arm: its variables, rates and links."""

    def __init__(self, convention: str, rows) -> None:
        self.convention, self.rows = convention, rows
        self.robot = robot_from(rows, convention)
        self.q, self.dq = self.robot.joint_variables, self.robot.joint_rates
        movable = iter(zip(self.q, self.dq))
        variables = [next(movable) if row[0] != "fixed" else (0, 0) for row in rows]   # a fixed row: none
        self.links = [link(convention, row, q) for row, (q, _) in zip(rows, variables)]
        self.rates = [rate for _, rate in variables]

    def axis(self, j: int) -> tuple[Matrix, Matrix]:
        """Joint j's axis and a point on it, in frame i = j - 1: ẑ of frame i through its origin
        (standard), ẑ of frame j through its origin (modified)."""
        R, P = self.links[j - 1]
        if self.convention == "standard":
            return Matrix([0, 0, 1]), Matrix([0, 0, 0])
        return R * Matrix([0, 0, 1]), P

    def relative(self, j: int, w: Matrix) -> tuple[Matrix, Matrix]:
        """(ⁱωⱼ, the velocity joint j gives origin j relative to frame i), in frame i, for frame i's ⁱωᵢ = ``w``."""
        kind, (axis, through), rate = self.rows[j - 1][0], self.axis(j), self.rates[j - 1]
        P = self.links[j - 1][1]
        if kind == "revolute":
            return w + rate * axis, rate * axis.cross(P - through)
        return w, (rate * axis if kind == "prismatic" else Matrix([0, 0, 0]))

    def outward(self, j: int, w: Matrix, v: Matrix) -> tuple[Matrix, Matrix]:
        """(ʲωⱼ, ʲvⱼ) from (ⁱωᵢ, ⁱvᵢ), i = j - 1: joint j turns (slides) about (along) its axis."""
        R, P = self.links[j - 1]
        w_j, slide = self.relative(j, w)
        return R.T * w_j, R.T * (v + w.cross(P) + slide)

    def inward(self, j: int, f: Matrix, n: Matrix) -> tuple[Matrix, Matrix]:
        """(ⁱfᵢ, ⁱnᵢ) from (ʲfⱼ, ʲnⱼ), i = j - 1: the same wrench, its moment taken about origin i."""
        R, P = self.links[j - 1]
        return R * f, R * n + P.cross(R * f)

    def rotation(self, i: int, j: int) -> Matrix:
        R = sympy.eye(3)
        for k in range(i, j):
            R = R * self.links[k][0]
        return R

    def axis_frame(self, j: int) -> int:
        return j - 1 if self.convention == "standard" else j

    def forward(self, j: int) -> tuple[Matrix, Matrix]:
        """(⁰Rⱼ, ⁰Pⱼ) by multiplying the links."""
        R, P = sympy.eye(3), Matrix([0, 0, 0])
        for Rk, Pk in self.links[:j]:
            R, P = R * Rk, P + R * Pk
        return R, P
