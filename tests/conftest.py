"""Independent references for the tests: a numpy DH implementation and random robots.

Nothing here calls kinsolve's kinematics: the transforms below are written
anew from the two conventions' definitions, and Jacobians come from central
finite differences of that forward kinematics.
"""
from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest
import sympy

ROOT = Path(__file__).resolve().parent.parent


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _t(x=0.0, y=0.0, z=0.0):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def numeric_frames(rows, convention, q):
    """[0T0, 0T1, ..., 0Tn] for rows of floats (joint, theta, d, a, alpha); q fills the joint fields."""
    frames = [np.eye(4)]
    k = 0
    for joint, theta, d, a, alpha in rows:
        if joint == "revolute":
            theta = theta + q[k]
        if joint == "prismatic":
            d = d + q[k]
        k += joint != "fixed"
        if convention == "standard":
            link = _rz(theta) @ _t(z=d) @ _t(x=a) @ _rx(alpha)
        else:
            link = _rx(alpha) @ _t(x=a) @ _rz(theta) @ _t(z=d)
        frames.append(frames[-1] @ link)
    return frames


def numeric_jacobian(rows, convention, q, frame=None, h=1e-6):
    """6xn base-frame Jacobian of the origin of ``frame`` (default: the last), rows (v, ω)."""
    q = np.asarray(q, dtype=float)
    frame = len(rows) if frame is None else frame
    J = np.zeros((6, len(q)))
    R = numeric_frames(rows, convention, q)[frame][:3, :3]
    for j in range(len(q)):
        dq = np.zeros(len(q))
        dq[j] = h
        Tp = numeric_frames(rows, convention, q + dq)[frame]
        Tm = numeric_frames(rows, convention, q - dq)[frame]
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ R.T
        J[3:, j] = (W[2, 1] - W[1, 2]) / 2, (W[0, 2] - W[2, 0]) / 2, (W[1, 0] - W[0, 1]) / 2
    return J


def random_rows(rng: random.Random, n: int, *, prismatic=True, fixed=False):
    """Random DH rows as exact sympy numbers: (joint, theta, d, a, alpha) with offsets 0."""
    rows = []
    for i in range(n):
        kinds = ["revolute", "revolute"] + (["prismatic"] if prismatic else [])
        joint = "fixed" if fixed and i == n - 1 else rng.choice(kinds)
        alpha = sympy.pi * rng.choice([-1, 0, 1, 2, 3, -3]) / 6 if rng.random() < 0.6 \
            else sympy.Rational(rng.randint(-15, 15), 10)
        a = sympy.Rational(rng.randint(-10, 10), 10)
        d = sympy.Rational(rng.randint(-10, 10), 10)
        theta = sympy.Rational(rng.randint(-10, 10), 10) if joint != "revolute" else 0
        rows.append((joint, theta, d, a, alpha))
    return rows


def robot_from(rows, convention, name="random"):
    """A kinsolve Robot from random_rows (joint variables added to their fields)."""
    from kinsolve.model import DHRow, Robot, joint_variable
    dh = []
    for i, (joint, theta, d, a, alpha) in enumerate(rows, start=1):
        q = joint_variable(i, joint)
        dh.append(DHRow(joint, theta + q if joint == "revolute" else theta,
                        d + q if joint == "prismatic" else d, a, alpha))
    return Robot.from_rows(name, convention, dh)


def float_rows(rows):
    return [(j, float(t), float(d), float(a), float(al)) for j, t, d, a, al in rows]


@pytest.fixture
def root() -> Path:
    return ROOT
