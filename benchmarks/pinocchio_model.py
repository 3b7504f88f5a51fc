"""A Pinocchio model of a kinsolve robot, built from its DH rows (no URDF needed).

Each movable row's transform is split as ${}^{i-1}T_i = A_i\\,J(q_i)\\,B_i$ with $J$ a
rotation or translation about $z$ and $A_i$, $B_i$ constant:

- modified (Craig): $A = R_x(\\alpha_{i-1})T_x(a_{i-1})$, then $R_z(\\theta)$, then $T_z(d)$;
- standard: $A = I$, then $R_z(\\theta)$, then $T_z(d)T_x(a)R_x(\\alpha)$.

Pinocchio's joint $i$ sits at $B_{i-1}A_i$ in the frame of joint $i-1$ (fixed rows fold
into it), and the end frame is an operational frame at $B_n$ on the last joint.  A link with
inertial parameters is appended to its joint at frame $i$'s placement in the joint's frame ($B_i$,
times the fixed rows after it): its mass, centre of mass and tensor about the centre of mass, all
in frame $i$'s axes, as kinsolve reads them; each joint's armature is its motor's $G^2I_m$.
Pinocchio has no joint friction: a caller adds it (:func:`friction`).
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


def _floats(M, values) -> np.ndarray:
    return np.array(sympy.Matrix(M).subs(values).evalf(), dtype=float)


def _inertia(inertia, values) -> "pin.Inertia":
    return pin.Inertia(float(sympy.sympify(inertia.mass).subs(values)), _floats(inertia.com, values).ravel(),
                       _floats(inertia.inertia, values))


def build(robot: Robot) -> tuple["pin.Model", int]:
    """The Pinocchio model of ``robot`` at its numeric parameters (with its links' inertias and
    its joints' armature where it has them), and its end frame's id."""
    values = {**robot.constant_values, **robot.parameter_values}
    model = pin.Model()
    parent, pending = 0, sympy.eye(4)
    armature = []
    for link, row in zip(robot.links, robot.rows):
        if not link.movable:
            pending = pending * sympy.Matrix(link.T).subs(values)
        else:
            if link.rate_scale != 1:
                raise ValueError(f"row {link.index}: only joint fields q + c are modelled here, not k*q + c")
            A, kind, B = _split(row, link.q, robot.convention.name)
            parent = model.addJoint(parent, kind, _se3(pending * A, values), f"joint{link.index}")
            pending = B
            armature.append(0.0 if link.inertia is None else float(sympy.sympify(link.inertia.armature).subs(values)))
        if parent and link.inertia is not None and link.inertia.loaded:   # links on the base load no joint
            model.appendBodyToJoint(parent, _inertia(link.inertia, values), _se3(pending, values))
    model.armature = np.array(armature)
    frame = model.addFrame(pin.Frame("end", parent, 0, _se3(pending, values), pin.FrameType.OP_FRAME))
    return model, frame


def friction(robot: Robot, qd: np.ndarray) -> np.ndarray:
    """The joints' friction at the rates ``qd`` (N, joints): $B\dot q + T_c$, with $T_c^+$ for
    $\dot q > 0$, $T_c^-$ for $\dot q < 0$ and none at rest, as kinsolve's joint drive has it."""
    values = {**robot.constant_values, **robot.parameter_values}
    number = lambda x: float(sympy.sympify(x).subs(values))   # noqa: E731
    drives = [link.inertia for link in robot.joints]
    viscous = np.array([0.0 if d is None else number(d.viscous) for d in drives])
    plus = np.array([0.0 if d is None else number(d.coulomb[0]) for d in drives])
    minus = np.array([0.0 if d is None else number(d.coulomb[1]) for d in drives])
    return viscous * qd + np.where(qd > 0, plus, np.where(qd < 0, minus, 0.0))
