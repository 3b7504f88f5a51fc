"""Statics against the seeds' worked numbers and against tau = J^T F from finite differences."""
import random

import numpy as np
import pytest
import sympy

from kinsolve.io.problems import load_problem
from kinsolve.model.problem import Tool, Wrench
from kinsolve.kinematics.statics import propagate_wrench, shift_wrench, to_tool
from kinsolve.solvers.statics import solve_statics
from kinsolve.solvers.registry import make_problem
from tests.conftest import ROOT, float_rows, numeric_frames, numeric_jacobian, random_rows, robot_from


def _values(step):
    return [v[0] for v in step.value]


def test_sheet03_p01_numbers():
    d = solve_statics(load_problem(ROOT / "problems/p01.yaml"))
    np.testing.assert_allclose(_values(d.quantity("tau")), [18.707, 12.707, 16.485, 8], atol=5e-4)
    np.testing.assert_allclose(_values(d.quantity("tool_force")), [0, 6, 0], atol=1e-12)
    np.testing.assert_allclose(_values(d.quantity("tool_moment")), [61, 0, 8], atol=1e-12)
    assert d.quantity("tool_force_z").value[0][0] == 0
    assert d.quantity("tool_moment_z").value[0][0] == 8


def test_sheet03_p01_symbolic_torque_is_the_sheets_for_every_theta():
    d = solve_statics(load_problem(ROOT / "problems/p01.yaml"))
    robot = d.robot
    tau = sympy.lambdify(robot.joint_variables, d.quantity("tau").expression, "numpy")
    r2 = np.sqrt(2)
    rng = np.random.default_rng(3)
    for t1, t2, t3, t4 in rng.uniform(-np.pi, np.pi, (50, 4)):
        s2, c2, s34, c34, c4 = np.sin(t2), np.cos(t2), np.sin(t3 + t4), np.cos(t3 + t4), np.cos(t4)
        sheet = [-6 * s2 * s34 + (7 * r2 / 2 - 6) * s34 + 3 * r2 * c2 * c34 + 6 * c4 + 4 * r2,
                 (7 * r2 / 2 - 6) * s34 + 6 * c4 + 4 * r2,
                 8 + 6 * r2 * c4,
                 8]
        np.testing.assert_allclose(np.ravel(tau(t1, t2, t3, t4)), sheet, atol=1e-12)


def test_lecture_planar_2r_statics():
    d = solve_statics(load_problem(ROOT / "problems/planar_2r_statics.yaml"))
    a1, a2, f2x, f2y = sympy.symbols("a1 a2 f2x f2y")
    t2 = d.robot.joint_variables[1]
    tau1, tau2 = d.quantity("tau").expression
    assert sympy.simplify(tau1 - (a2 * f2y + sympy.sin(t2) * a1 * f2x + sympy.cos(t2) * a1 * f2y)) == 0
    assert sympy.simplify(tau2 - a2 * f2y) == 0
    # standard convention: joint 1 reads the moment in frame 0, as the lecture's 0n0
    assert d.quantity("n_0") is not None


def _problem(robot, frame, f, n, tool=None):
    return make_problem("t", "t.yaml", robot, "statics", wrench=Wrench(frame, sympy.ImmutableMatrix(f),
                                                                   sympy.ImmutableMatrix(n)), tool=tool)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(8))
def test_torques_equal_jacobian_transpose_times_wrench(convention, seed):
    """tau = J^T F, J from finite differences of an independent FK, F in the base frame."""
    rng = random.Random(100 + seed)
    rows = random_rows(rng, rng.randint(2, 5), fixed=seed % 3 == 0)
    robot = robot_from(rows, convention)
    f = [sympy.Rational(rng.randint(-9, 9), 3) for _ in range(3)]
    n = [sympy.Rational(rng.randint(-9, 9), 3) for _ in range(3)]
    d = solve_statics(_problem(robot, robot.n, f, n))
    q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
    tau = np.array(d.quantity("tau").expression.xreplace({**robot.constant_values, **dict(zip(robot.joint_variables, q))}).evalf(),
                   dtype=float).ravel()
    frames = numeric_frames(float_rows(rows), convention, q)
    R = frames[-1][:3, :3]
    F = np.concatenate([R @ np.array(f, dtype=float), R @ np.array(n, dtype=float)])
    J = numeric_jacobian(float_rows(rows), convention, q)
    np.testing.assert_allclose(tau, J.T @ F, atol=1e-6)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_wrench_at_an_inner_frame_loads_only_the_joints_before_it(convention):
    rng = random.Random(7)
    rows = [("revolute", 0, sympy.Rational(1, 2), 1, sympy.pi / 2), ("revolute", 0, 0, 1, 0),
            ("prismatic", 0, 0, sympy.Rational(3, 10), -sympy.pi / 2), ("revolute", 0, 0, 1, 0)]
    robot = robot_from(rows, convention)
    k = 2
    f, n = [1, -2, 3], [sympy.Rational(1, 2), 0, -1]
    d = solve_statics(_problem(robot, k, f, n))
    q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
    tau = np.array(d.quantity("tau").expression.xreplace({**robot.constant_values, **dict(zip(robot.joint_variables, q))}).evalf(),
                   dtype=float).ravel()
    frames = numeric_frames(float_rows(rows), convention, q)
    R = frames[k][:3, :3]
    F = np.concatenate([R @ np.array(f, float), R @ np.array(n, float)])
    J = numeric_jacobian(float_rows(rows), convention, q, frame=k)
    expected = J.T @ F
    np.testing.assert_allclose(tau, expected, atol=1e-6)
    assert tau[k:].tolist() == [0.0] * (len(tau) - k)


def test_prismatic_joint_torque_is_the_force_along_its_axis():
    rows = [("prismatic", 0, 0, 0, 0)]
    robot = robot_from(rows, "modified")
    d = solve_statics(_problem(robot, 1, [1, 2, 3], [4, 5, 6]))
    assert list(d.quantity("tau").expression) == [3]


def test_tool_shift_is_undone_by_shifting_back():
    rng = random.Random(5)
    R = sympy.Matrix(sympy.rot_axis3(sympy.Rational(7, 10)) * sympy.rot_axis1(-sympy.pi / 3))
    P = sympy.Matrix([sympy.Rational(rng.randint(-9, 9), 4) for _ in range(3)])
    f, n = sympy.Matrix([1, -2, 3]), sympy.Matrix([0, 5, -1])
    ft, nt = to_tool(Tool(4, sympy.ImmutableMatrix(P), sympy.ImmutableMatrix(R.T)), f, n)
    T = R.T.row_join(P).col_join(sympy.Matrix([[0, 0, 0, 1]]))
    fb, nb = shift_wrench(T, ft, nt)
    assert sympy.simplify(fb - f) == sympy.zeros(3, 1)
    assert sympy.simplify(nb - n) == sympy.zeros(3, 1)


def test_propagation_reaches_frame_zero_only_in_the_standard_convention():
    rows = [("revolute", 0, 0, 1, 0), ("revolute", 0, 0, 1, 0)]
    std = propagate_wrench(robot_from(rows, "standard"), 2, [1, 0, 0], [0, 0, 0])
    mod = propagate_wrench(robot_from(rows, "modified"), 2, [1, 0, 0], [0, 0, 0])
    assert sorted(std) == [0, 1, 2]
    assert sorted(mod) == [1, 2]


@pytest.mark.parametrize("seed", range(6))
def test_the_tool_wrench_on_any_frame_is_the_rigid_body_shift_of_the_sensed_one(seed):
    """The wrench at a tool point of frame w, from a wrench sensed in frame k -- w below, at or above k --
    against the rigid-body shift in the base with an independent numpy FK."""
    rng = random.Random(seed)
    rows = random_rows(rng, 3)
    convention = rng.choice(["standard", "modified"])
    robot = robot_from(rows, convention)
    k, w = rng.randint(1, robot.n), rng.randint(0, robot.n)
    f, n = [1, -2, 3], [0, 1, 2]
    P, R = [0.5, 0.0, -1.0], sympy.rot_axis1(sympy.pi / 2).T          # the tool frame's axes in frame w
    tool = Tool(w, sympy.ImmutableMatrix([sympy.Rational(1, 2), 0, -1]), sympy.ImmutableMatrix(R))
    d = solve_statics(_problem(robot, k, f, n, tool))
    q = [rng.uniform(-2, 2) for _ in robot.joint_variables]
    frames = numeric_frames(float_rows(rows), convention, q)
    F0 = frames[k][:3, :3] @ np.array(f, float)
    N0 = frames[k][:3, :3] @ np.array(n, float)
    point = frames[w][:3, :3] @ np.array(P) + frames[w][:3, 3]            # the tool point in the base
    axes = frames[w][:3, :3] @ np.array(R, dtype=float)
    at = {**robot.constant_values, **dict(zip(robot.joint_variables, q))}   # constant-angle atoms too
    got_f = np.array(d.quantity("tool_force").expression.xreplace(at).evalf(), dtype=float).ravel()
    got_n = np.array(d.quantity("tool_moment").expression.xreplace(at).evalf(), dtype=float).ravel()
    np.testing.assert_allclose(got_f, axes.T @ F0, atol=1e-9)
    np.testing.assert_allclose(got_n, axes.T @ (N0 - np.cross(point - frames[k][:3, 3], F0)), atol=1e-9)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(4))
def test_a_wrench_at_the_tool_point_loads_the_joints_by_the_tool_points_jacobian(convention, seed):
    """``wrench: {frame: tool}``: the wrench at a tool point of frame w, in the tool frame t, gives
    τ = ᵗJᵀ𝓕, with ᵗJ the tool point's Jacobian (finite differences of an independent numpy FK) in the
    tool's axes; joints beyond frame w carry nothing.  The tool's results are the wrench as given."""
    rng = random.Random(40 + seed)
    rows = random_rows(rng, 4, fixed=seed % 2 == 0)
    robot = robot_from(rows, convention)
    w = rng.randint(1, robot.n)
    f, n = [1, -2, 3], [sympy.Rational(1, 2), 0, -1]
    P, R = [0.5, 0.0, -1.0], sympy.rot_axis3(sympy.pi / 3).T
    tool = Tool(w, sympy.ImmutableMatrix([sympy.Rational(1, 2), 0, -1]), sympy.ImmutableMatrix(R))
    d = solve_statics(_problem(robot, robot.n + 1, f, n, tool))
    q = [rng.uniform(-2, 2) for _ in robot.joint_variables]
    at = {**robot.constant_values, **dict(zip(robot.joint_variables, q))}
    tau = np.array(d.quantity("tau").expression.xreplace(at).evalf(), dtype=float).ravel()
    frames = numeric_frames(float_rows(rows), convention, q)
    axes = frames[w][:3, :3] @ np.array(R, dtype=float)                  # ⁰_tR
    J = numeric_jacobian(float_rows(rows), convention, q, frame=w, point=P)
    Jt = np.vstack([axes.T @ J[:3], axes.T @ J[3:]])
    np.testing.assert_allclose(tau, Jt.T @ np.array([*f, *n], dtype=float), atol=1e-6)
    assert [list(d.quantity(name).expression) for name in ("tool_force", "tool_moment")] == [f, n]


def test_a_wrench_at_the_tool_point_needs_a_tool_and_a_frame_out_of_range_names_the_frames(tmp_path):
    from kinsolve.errors import InputError
    from kinsolve.io.problems import load_problem
    text = (ROOT / "problems/p01.yaml").read_text(encoding="utf-8")
    (tmp_path / "no_tool.yaml").write_text(text.replace("wrench: {frame: 4", "wrench: {frame: tool")
                                           .replace("tool: {frame: 4, position: [0, 0, 9]}", ""))
    with pytest.raises(InputError, match="needs the problem's tool"):
        load_problem(tmp_path / "no_tool.yaml")
    (tmp_path / "far.yaml").write_text(text.replace("wrench: {frame: 4", "wrench: {frame: 7"))
    with pytest.raises(InputError, match=r"0\.\.4, or 'tool' for the tool point"):
        load_problem(tmp_path / "far.yaml")
