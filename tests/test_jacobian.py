"""Velocities and Jacobians: the seeds' results, three methods against each other, and
finite differences of an independent forward kinematics."""
import json
import random

import numpy as np
import pytest
import sympy

from kinsolve.io.problems import load_problem
from kinsolve.model.problem import Tool
from kinsolve.solvers.jacobian import by_force, by_geometry, by_velocity, solve_jacobian
from kinsolve.solvers.velocity import solve_velocity
from kinsolve.solvers.registry import make_problem
from tests.conftest import LIBRARY, ROOT, float_rows, float_table, numeric_frames, numeric_jacobian, robot_from

c, s = sympy.cos, sympy.sin


def _zero(M):
    return sympy.Matrix(M).applyfunc(sympy.simplify) == sympy.zeros(*M.shape)


def test_sheet03_p02_jacobian_by_each_method():
    problem = load_problem(ROOT / "problems/p02.yaml")
    t1, t2, t3 = problem.robot.joint_variables
    l1, l2, l3 = sympy.symbols("l1 l2 l3")
    sheet = sympy.Matrix([[0, l2 * s(t3), 0], [0, l2 * c(t3) + l3, l3],
                          [-(l1 + l2 * c(t2) + l3 * c(t2 + t3)), 0, 0],
                          [s(t2 + t3), 0, 0], [c(t2 + t3), 0, 0], [0, 1, 1]])
    for method in (by_velocity, by_force, by_geometry):
        J, _ = method(problem.robot, 4, None, {})
        assert _zero(J - sheet), method.__name__
    d = solve_jacobian(problem)
    assert d.result.methods_agree is True and not d.failures


def test_sheet03_p02_geometric_steps_match_the_sheet():
    robot = load_problem(ROOT / "problems/p02.yaml").robot
    t1, t2, t3 = robot.joint_variables
    l1, l2, l3 = sympy.symbols("l1 l2 l3")
    _, steps = by_geometry(robot, 4, None, {})
    by_name = {st.name: st.expression for st in steps}
    r = l1 + l2 * c(t2) + l3 * c(t2 + t3)
    assert _zero(by_name["J_w"] - sympy.Matrix([[0, s(t1), s(t1)], [0, -c(t1), -c(t1)], [1, 0, 0]]))
    Jv = sympy.Matrix([[-r * s(t1), -(l2 * s(t2) + l3 * s(t2 + t3)) * c(t1), -l3 * s(t2 + t3) * c(t1)],
                       [r * c(t1), -(l2 * s(t2) + l3 * s(t2 + t3)) * s(t1), -l3 * s(t2 + t3) * s(t1)],
                       [0, l2 * c(t2) + l3 * c(t2 + t3), l3 * c(t2 + t3)]])
    assert _zero(by_name["J_v"] - Jv)


def test_lecture_planar_2r_velocity():
    d = solve_velocity(load_problem(ROOT / "problems/planar_2r_velocity.yaml"))
    (t1, t2), (w1, w2) = d.robot.joint_variables, d.robot.joint_rates
    a1, a2 = sympy.symbols("a1 a2")
    v0 = sympy.Matrix([-s(t1) * a1 * w1 - s(t1 + t2) * a2 * (w1 + w2),
                       c(t1) * a1 * w1 + c(t1 + t2) * a2 * (w1 + w2), 0])
    assert _zero(d.quantity("v_0").expression - v0)
    assert _zero(d.quantity("omega_0").expression - sympy.Matrix([0, 0, w1 + w2]))


def test_joint_velocities_give_numbers(tmp_path):
    text = (ROOT / "problems/planar_2r_velocity.yaml").read_text()
    text = text.replace("frame: 2", "frame: 2\nconfiguration: {theta1: 0, theta2: 90 deg}\n"
                                    "joint_velocities: [1, 2]\nparameters: {a1: 1, a2: 1}")
    text = text[:text.index("expected:")]
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "p.yaml").write_text(text)
    d = solve_velocity(load_problem(tmp_path / "p.yaml"))
    # at theta = (0, 90°), a1 = a2 = 1, rates (1, 2): 0v2 = (-s12*3, c1*1 + c12*3, 0) = (-3, 1, 0)
    assert [v[0] for v in d.quantity("v_0").value] == pytest.approx([-3, 1, 0])


def _random_rows(rng, n):
    """Random robots with exact twists and offsets, random lengths.

    Twists are multiples of pi/4 (and pi/6 on short arms: mixing both radicals on long
    arms makes exact arithmetic slow without testing anything more).
    """
    rows = []
    for _ in range(n):
        joint = rng.choice(["revolute", "revolute", "prismatic"])
        alpha = sympy.pi * rng.choice([0, 1, -1, 2, 3, -2]) / rng.choice([4, 2] if n > 5 else [4, 6, 2])
        a, d = (sympy.Rational(rng.randint(-10, 10), 10) for _ in range(2))
        theta = sympy.pi * rng.choice([-1, 0, 1, 2]) / 2 if joint == "prismatic" else 0
        rows.append((joint, theta, d, a, alpha))
    return rows


CASES = [(n, convention, seed) for n in range(2, 8) for convention in ("standard", "modified")
         for seed in range(2 if n < 6 else 1)]


@pytest.mark.parametrize("n,convention,seed", CASES)
def test_three_methods_agree_and_match_finite_differences(n, convention, seed):
    rng = random.Random(1000 * n + seed + (7 if convention == "standard" else 0))
    rows = _random_rows(rng, n)
    robot = robot_from(rows, convention)
    frame = rng.choice([0, robot.n])
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=frame))
    assert not d.failures, d.failures
    J = d.quantity("J").expression
    for _ in range(2):
        q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
        numeric = np.array(J.xreplace({**robot.constant_values, **dict(zip(robot.joint_variables, q))}).evalf(), dtype=float)
        J0 = numeric_jacobian(float_rows(rows), convention, q)
        R = numeric_frames(float_rows(rows), convention, q)[frame][:3, :3]
        expected = np.vstack([R.T @ J0[:3], R.T @ J0[3:]])
        np.testing.assert_allclose(numeric, expected, atol=1e-6)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_generic_twists_in_radians(convention):
    """Twists and offsets that are no nice multiples of pi (sin(7/10) stays a number)."""
    rows = [("revolute", 0, sympy.Rational(3, 10), sympy.Rational(1, 2), sympy.Rational(7, 10)),
            ("prismatic", sympy.Rational(-1, 2), 0, sympy.Rational(2, 5), sympy.Rational(-6, 5)),
            ("revolute", 0, sympy.Rational(1, 5), 1, sympy.Rational(3, 10))]
    robot = robot_from(rows, convention)
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=0))
    assert not d.failures
    q = [0.3, 0.25, -1.1]
    numeric = np.array(d.quantity("J").expression.xreplace({**robot.constant_values, **dict(zip(robot.joint_variables, q))}).evalf(),
                       dtype=float)
    np.testing.assert_allclose(numeric, numeric_jacobian(float_rows(rows), convention, q), atol=1e-6)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_tool_point_jacobian(convention):
    rows = [("revolute", 0, 0, 1, sympy.pi / 2), ("revolute", 0, 0, 1, 0), ("prismatic", 0, 0, 0, -sympy.pi / 2)]
    robot = robot_from(rows, convention)
    P = sympy.Matrix([sympy.Rational(1, 2), 0, 2])
    R = sympy.Matrix(sympy.rot_axis1(sympy.pi / 2)).T
    tool = Tool(robot.n, sympy.ImmutableMatrix(P), sympy.ImmutableMatrix(R))
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=0, tool=tool))
    assert not d.failures
    q = np.array([0.4, -0.7, 0.3])
    numeric = np.array(d.quantity("J").expression.xreplace({**robot.constant_values, **dict(zip(robot.joint_variables, q))}).evalf(),
                       dtype=float)
    fr = lambda x: numeric_frames(float_rows(rows), convention, x)[-1]  # noqa: E731
    h = 1e-6
    Jv = np.column_stack([((fr(q + h * e) @ np.r_[np.array(P, float).ravel(), 1])[:3]
                           - (fr(q - h * e) @ np.r_[np.array(P, float).ravel(), 1])[:3]) / (2 * h)
                          for e in np.eye(3)])
    np.testing.assert_allclose(numeric[:3], Jv, atol=1e-6)
    np.testing.assert_allclose(numeric[3:], numeric_jacobian(float_rows(rows), convention, q)[3:], atol=1e-6)


# --- a tool on an inner frame: only the joints before it move the tool ----------------------------

@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("k", [1, 2])
def test_tool_on_an_inner_frame_moves_with_the_joints_before_it_only(convention, k):
    rows = [("revolute", 0, sympy.Rational(1, 2), 1, sympy.pi / 2), ("prismatic", 0, 0, sympy.Rational(3, 10), 0),
            ("revolute", 0, 0, 1, -sympy.pi / 2), ("revolute", 0, sympy.Rational(1, 5), 1, 0)]
    robot = robot_from(rows, convention)
    P = sympy.ImmutableMatrix([sympy.Rational(1, 2), sympy.Rational(-1, 4), 1])
    tool = Tool(k, P, sympy.ImmutableMatrix(sympy.rot_axis1(sympy.pi / 2)))
    q = np.array([0.4, -0.3, 1.1, -0.6])
    expected = numeric_jacobian(float_rows(rows), convention, q, frame=k, point=[float(x) for x in P])
    assert np.abs(expected[:, k:]).max() < 1e-9          # the reference: joints beyond frame k do nothing
    for frame in (0, 3):
        R = numeric_frames(float_rows(rows), convention, q)[frame][:3, :3]
        for method in (by_geometry, by_velocity, by_force):
            J, _ = method(robot, frame, tool, {})
            numeric = np.array(J.xreplace(dict(zip(robot.joint_variables, q))).evalf(), dtype=float)
            np.testing.assert_allclose(numeric, np.vstack([R.T @ expected[:3], R.T @ expected[3:]]), atol=1e-6,
                                       err_msg=f"{method.__name__}, frame {frame}")


def test_the_planar_arm_with_a_tool_on_frame_1(tmp_path):
    """The geometric method's ωz row is [1, 0] (joint 2 lies beyond frame 1) and all methods agree."""
    from typer.testing import CliRunner

    from kinsolve.cli.commands import app
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "p.yaml").write_text("robot: planar_2r\ntask: jacobian\ntool: {frame: 1, position: [0.5, 0, 0]}\n")
    for method in ("geometric", "all"):
        result = CliRunner().invoke(app, ["jacobian", str(tmp_path / "p.yaml"), "--method", method, "--json"])
        assert result.exit_code == 0, result.output
        J = json.loads(result.output)["result"]["J"]["expression"]
        assert J[5] == ["1", "0"]
    q = [0.8, -1.3]
    reference = numeric_jacobian([("revolute", 0, 0, 1.0, 0), ("revolute", 0, 0, 1.0, 0)], "standard", q,
                                 frame=1, point=[0.5, 0, 0])
    a1 = sympy.Symbol("a1")
    numeric = np.array(sympy.Matrix([[sympy.sympify(x) for x in row] for row in J])
                       .xreplace({a1: 1, **dict(zip(sympy.symbols("theta1 theta2"), q))}).evalf(), dtype=float)
    np.testing.assert_allclose(numeric, reference, atol=1e-6)


def test_puma_tool_fixed_to_frame_3():
    from kinsolve.io.robots import load_robots
    puma = load_robots(LIBRARY, only="puma560")["puma560"]
    values = puma.parameter_values
    rows = float_table(puma)
    tool = Tool(3, sympy.ImmutableMatrix([sympy.Rational(1, 10), 0, sympy.Rational(2, 10)]))
    d = solve_jacobian(make_problem("t", "t.yaml", puma, "jacobian", frame=0, tool=tool, method="geometric"))
    q = np.array([0.3, -0.8, 0.5, 1.2, -0.4, 0.9])
    numeric = np.array(d.quantity("J").expression.xreplace({**values, **dict(zip(puma.joint_variables, q))}).evalf(),
                       dtype=float)
    reference = numeric_jacobian(rows, "modified", q, frame=3, point=[0.1, 0, 0.2])
    np.testing.assert_allclose(numeric, reference, atol=1e-6)
    assert np.abs(numeric[:, 3:]).max() == 0
