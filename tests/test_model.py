"""Forward kinematics of both conventions against an independent numpy implementation."""
import random

import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st

from kinsolve.io.robots import load_robots
from kinsolve.model.robot import DHRow, Robot
from tests.conftest import LIBRARY, ROOT, float_rows, numeric_frames, random_rows, robot_from


def _fk(robot, i, j, q):
    subs = {**robot.constant_values, **dict(zip(robot.joint_variables, q))}
    return np.array(robot.transform(i, j).xreplace(subs).evalf(), dtype=float)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(6))
def test_forward_kinematics_matches_numpy_reference(convention, seed):
    rng = random.Random(seed)
    rows = random_rows(rng, rng.randint(2, 5), fixed=seed % 2 == 0)
    robot = robot_from(rows, convention)
    q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
    frames = numeric_frames(float_rows(rows), convention, q)
    for i in range(robot.n + 1):
        np.testing.assert_allclose(_fk(robot, 0, i, q), frames[i], atol=1e-12)
    # between arbitrary frames, both directions
    i, j = 1, robot.n
    np.testing.assert_allclose(_fk(robot, i, j, q), np.linalg.inv(frames[i]) @ frames[j], atol=1e-12)
    np.testing.assert_allclose(_fk(robot, j, i, q), np.linalg.inv(frames[j]) @ frames[i], atol=1e-12)


def test_tum_3r_forward_kinematics_equals_the_sheet():
    robot = load_robots(LIBRARY)["tum_3r"]
    t1, t2, t3 = robot.joint_variables
    l1, l2, l3 = sympy.symbols("l1 l2 l3")
    c, s = sympy.cos, sympy.sin
    r = l1 + l2 * c(t2) + l3 * c(t2 + t3)
    sheet = sympy.Matrix([[c(t1) * c(t2 + t3), -c(t1) * s(t2 + t3), s(t1), r * c(t1)],
                          [s(t1) * c(t2 + t3), -s(t1) * s(t2 + t3), -c(t1), r * s(t1)],
                          [s(t2 + t3), c(t2 + t3), 0, l2 * s(t2) + l3 * s(t2 + t3)],
                          [0, 0, 0, 1]])
    assert (robot.transform(0, 4) - sheet).applyfunc(sympy.simplify) == sympy.zeros(4)


def test_joint_axes_follow_the_convention():
    t1, t2 = sympy.symbols("theta1 theta2")
    rows = [DHRow("revolute", t1, 0, 1, sympy.pi / 2), DHRow("prismatic", 0, sympy.Symbol("d2"), 0, 0)]
    std = Robot.from_rows("s", "standard", rows)
    mod = Robot.from_rows("m", "modified", rows)
    assert [l.axis_frame for l in std.joints] == [0, 1]
    assert [l.axis_frame for l in mod.joints] == [1, 2]
    assert [(q.name, q.joint, q.joint_type) for q in mod.joint_variables] == [("theta1", 1, "revolute"),
                                                                              ("d2", 2, "prismatic")]
    # standard: joint 1 turns about z0, which seen from frame 1 is R^T z
    R = std.link(1).R
    assert sympy.simplify(std.link(1).axis - R.T * sympy.Matrix([0, 0, 1])) == sympy.zeros(3, 1)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from(["standard", "modified"]))
def test_transform_composition(seed, convention):
    rng = random.Random(seed)
    rows = random_rows(rng, 3)
    robot = robot_from(rows, convention)
    q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
    np.testing.assert_allclose(_fk(robot, 0, 1, q) @ _fk(robot, 1, 3, q), _fk(robot, 0, 3, q), atol=1e-12)
