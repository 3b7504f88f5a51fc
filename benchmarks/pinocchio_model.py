"""A Pinocchio model of a kinsolve robot, built from its DH rows (no URDF needed).

Each movable row's transform is split as ${}^{i-1}T_i = A_i\\,J(q_i)\\,B_i$ with $J$ a
rotation or translation about $z$ and $A_i$, $B_i$ constant:

- modified (Craig): $A = R_x(\\alpha_{i-1})T_x(a_{i-1})$, then $R_z(\\theta)$, then $T_z(d)$;
- standard: $A = I$, then $R_z(\\theta)$, then $T_z(d)T_x(a)R_x(\\alpha)$.

Pinocchio's joint $i$ sits at $B_{i-1}A_i$ in the frame of joint $i-1$ (fixed rows fold
into it), and the end frame is an operational frame at $B_n$ on the last joint.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import sympy

from kinsolve.model.robot import Joint, Robot, rot_x, rot_z, trans


def _split(row, q, convention: str):
    """(A, J-kind, B) of one movable DH row, with the joint variable's offset moved into B."""
    if row.joint is Joint.REVOLUTE:
        offset = row.theta.subs(q, 0)
        middle = rot_z(offset) * trans(z=row.d)
        kind = pin.JointModelRZ()
    else:
        offset = row.d.subs(q, 0)
        middle = trans(z=offset)
        kind = pin.JointModelPZ()
    if convention == "modified":
        A = rot_x(row.alpha) * trans(x=row.a) * (sympy.eye(4) if row.joint is Joint.REVOLUTE else rot_z(row.theta))
        return A, kind, middle
    A = sympy.eye(4) if row.joint is Joint.REVOLUTE else rot_z(row.theta)
    return A, kind, middle * trans(x=row.a) * rot_x(row.alpha)


def _se3(T, values) -> "pin.SE3":
    M = np.array(sympy.Matrix(T).subs(values).evalf(), dtype=float)
    return pin.SE3(M[:3, :3], M[:3, 3])


def build(robot: Robot) -> tuple["pin.Model", int]:
    """The Pinocchio model of ``robot`` at its numeric parameters, and its end frame's id."""
    values = robot.parameter_values
    model = pin.Model()
    parent, pending = 0, sympy.eye(4)
    for link, row in zip(robot.links, robot.rows):
        if not link.movable:
            pending = pending * sympy.Matrix(link.T).subs(values)
            continue
        if link.rate_scale != 1:
            raise ValueError(f"row {link.index}: only joint fields q + c are modelled here, not k*q + c")
        A, kind, B = _split(row, link.q, robot.convention.name)
        parent = model.addJoint(parent, kind, _se3(pending * A, values), f"joint{link.index}")
        pending = B
    frame = model.addFrame(pin.Frame("end", parent, 0, _se3(pending, values), pin.FrameType.OP_FRAME))
    return model, frame
