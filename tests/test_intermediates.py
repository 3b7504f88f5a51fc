"""Generic arms whose derivations name their long parts u_k: every number, check and picture.

Arms of 5-7 joints with measured twists (three decimals of a degree), a prismatic joint and
a fixed row are derived through :func:`kinsolve.solvers.registry.solve`, so that the
intermediates u_k appear (each test asserts that they do), and every number is compared
with the independent numpy forward kinematics of ``tests/conftest.py`` (central finite
differences, $\\tau = J^TF$, numpy's svd, solve and lstsq); answer keys and submissions are
written from a sympy product of the DH matrices written out below, not from kinsolve.
"""
from __future__ import annotations

import json
import random
from unittest import mock

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import Rational as R
from typer.testing import CliRunner

import kinsolve.symbolic.intermediates as intermediates
from kinsolve.cli.commands import app
from kinsolve.kinematics.batch import compile_matrix
from kinsolve.model.problem import Tool, Wrench
from kinsolve.solvers.registry import make_problem, solve
from kinsolve.symbolic.intermediates import has_intermediates
from tests.conftest import float_rows, numeric_frames, numeric_jacobian, robot_from

DEG = sympy.pi / 180
runner = CliRunner()


def measured_rows(rng: random.Random, joints: int):
    """``joints`` joints (one prismatic, the others revolute) and one fixed row among them, every
    twist a measured angle, some offsets too; lengths with four decimals."""
    kinds = ["revolute"] * joints
    kinds[rng.randrange(1, joints)] = "prismatic"
    kinds.insert(rng.randrange(1, joints + 1), "fixed")
    rows = []
    for joint in kinds:
        alpha = R(rng.randint(-179000, 179000), 1000) * DEG
        theta = R(rng.randint(-40000, 40000), 1000) * DEG if joint != "revolute" or rng.random() < 0.3 else 0
        rows.append((joint, theta, R(rng.randint(-9999, 9999), 10000), R(rng.randint(-9999, 9999), 10000), alpha))
    return rows


def configuration(robot, rng: random.Random):
    q = [round(rng.uniform(-3, 3), 3) for _ in robot.joint_variables]
    return tuple(zip(robot.joint_variables, [R(str(x)) for x in q])), q


def in_frame(J0, frames, m):
    """A base-frame Jacobian (v, ω rows) in the axes of frame m."""
    Rm = frames[m][:3, :3]
    return np.vstack([Rm.T @ J0[:3], Rm.T @ J0[3:]])


def values(step) -> np.ndarray:
    return np.array(step.value, dtype=float)


# --- the Jacobian, the torques ------------------------------------------------------------------

@settings(max_examples=2, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), joints=st.integers(5, 6), convention=st.sampled_from(["standard", "modified"]))
def test_jacobian_of_generic_arms_with_a_tool_on_an_inner_frame(seed, joints, convention):
    rng = random.Random(seed)
    rows = measured_rows(rng, joints)
    robot = robot_from(rows, convention)
    config, q = configuration(robot, rng)
    k = rng.randint(3, robot.n - 1)                       # a tool on an inner frame: later joints move nothing
    P = [R(rng.randint(-9, 9), 10) for _ in range(3)]
    tool = Tool(k, sympy.ImmutableMatrix(P), sympy.ImmutableMatrix(sympy.rot_axis3(R(7, 10)).T))
    frame = rng.choice([0, robot.n])
    d = solve(make_problem("t", "t.yaml", robot, "jacobian", frame=frame, tool=tool, configuration=config))
    assert d.intermediates and has_intermediates(d.quantity("J").expression)
    assert not d.failures, d.failures                      # velocity, force and geometric methods agree
    frames = numeric_frames(float_rows(rows), convention, q)
    expected = in_frame(numeric_jacobian(float_rows(rows), convention, q, frame=k, point=np.array(P, dtype=float)),
                        frames, frame)
    for name in ("J", "J_velocity", "J_force", "J_geometric"):
        np.testing.assert_allclose(values(d.quantity(name)), expected, atol=1e-6, err_msg=name)
    # the same expressions compiled for many configurations, each u_k from its definition
    f = compile_matrix(d.quantity("J").expression, robot.joint_variables, robot.constant_values)
    Q = np.array([[rng.uniform(-3, 3) for _ in q] for _ in range(3)])
    for x, J in zip(Q, f(Q)):
        J0 = numeric_jacobian(float_rows(rows), convention, x, frame=k, point=np.array(P, dtype=float))
        np.testing.assert_allclose(J, in_frame(J0, numeric_frames(float_rows(rows), convention, x), frame), atol=1e-6)


@settings(max_examples=2, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), convention=st.sampled_from(["standard", "modified"]))
def test_torques_of_generic_arms_are_the_jacobian_transpose_times_the_wrench(seed, convention):
    rng = random.Random(seed)
    rows = measured_rows(rng, 5)
    robot = robot_from(rows, convention)
    config, q = configuration(robot, rng)
    f = [R(rng.randint(-9, 9), 3) for _ in range(3)]
    n = [R(rng.randint(-9, 9), 3) for _ in range(3)]
    wrench = Wrench(robot.n, sympy.ImmutableMatrix(f), sympy.ImmutableMatrix(n))
    d = solve(make_problem("t", "t.yaml", robot, "statics", wrench=wrench, configuration=config))
    assert has_intermediates(d.quantity("tau").expression)
    Rn = numeric_frames(float_rows(rows), convention, q)[-1][:3, :3]
    F = np.concatenate([Rn @ np.array(f, dtype=float), Rn @ np.array(n, dtype=float)])
    expected = numeric_jacobian(float_rows(rows), convention, q).T @ F
    np.testing.assert_allclose(values(d.quantity("tau")).ravel(), expected, atol=1e-6)


@settings(max_examples=5, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), convention=st.sampled_from(["standard", "modified"]))
def test_short_arms_named_at_a_low_limit_keep_their_numbers(seed, convention):
    """With intermediates named from 8 operations on, 2- and 3-joint arms use them everywhere:
    J and τ still are the finite differences and JᵀF, and the three methods still agree."""
    rng = random.Random(seed)
    rows = measured_rows(rng, rng.randint(2, 3))
    robot = robot_from(rows, convention)
    config, q = configuration(robot, rng)
    wrench = Wrench(robot.n, sympy.ImmutableMatrix([1, -2, R(1, 2)]), sympy.ImmutableMatrix([R(1, 3), 0, 1]))
    with mock.patch.object(intermediates, "LIMIT", 8):
        d = solve(make_problem("t", "t.yaml", robot, "jacobian", frame=0, configuration=config))
        s = solve(make_problem("t", "t.yaml", robot, "statics", wrench=wrench, configuration=config))
    assert has_intermediates(d.quantity("J").expression) and has_intermediates(s.quantity("tau").expression)
    assert not d.failures, d.failures
    J0 = numeric_jacobian(float_rows(rows), convention, q)
    np.testing.assert_allclose(values(d.quantity("J")), J0, atol=1e-6)
    Rn = numeric_frames(float_rows(rows), convention, q)[-1][:3, :3]
    F = np.concatenate([Rn @ np.array([1, -2, 0.5]), Rn @ np.array([1 / 3, 0, 1])])
    np.testing.assert_allclose(values(s.quantity("tau")).ravel(), J0.T @ F, atol=1e-6)


def test_sympy_diff_cannot_see_through_an_intermediate_and_derivative_can():
    """Why every derivative of a derived quantity goes through intermediates.derivative."""
    x = sympy.Symbol("x")
    u = intermediates.Intermediate(1, sympy.sin(x) ** 2)
    assert sympy.diff(3 * u, x) == 0
    assert sympy.simplify(intermediates.derivative(3 * u, x) - 6 * sympy.sin(x) * sympy.cos(x)) == 0


# --- singularity and joint rates from the command line ----------------------------------------

def yaml_of(rows, convention: str, task: str, q, extra: str = "") -> str:
    """A problem file of the rows (angles in degrees as the file writes them)."""
    def angle(x):
        return f"{float(x / DEG):.3f} deg" if x != 0 else "0"
    links = []
    for i, (joint, theta, d, a, alpha) in enumerate(rows, start=1):
        t, dd = angle(theta), f"{float(d):.4f}"
        if joint == "revolute":
            t = f"theta{i} + {angle(theta)}" if theta != 0 else f"theta{i}"
        if joint == "prismatic":
            dd = f"d{i} + {float(d):.4f}"
        links.append(f"    - {{joint: {joint}, theta: {t}, d: {dd}, a: {float(a):.4f}, alpha: {angle(alpha)}}}")
    values = ", ".join(f"{x} deg" if rows_joint == "revolute" else str(x)
                       for x, rows_joint in zip(q, [r[0] for r in rows if r[0] != "fixed"]))
    return (f"title: generic\nrobot:\n  title: generic arm\n  convention: {convention}\n  links:\n"
            + "\n".join(links) + f"\ntask: {task}\nconfiguration: [{values}]\n{extra}")


def run_json(path, command: str) -> dict:
    result = runner.invoke(app, [command, str(path), "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_singularity_and_joint_rates_of_a_generic_arm_agree_with_numpy(tmp_path, convention):
    rng = random.Random(5)
    rows = measured_rows(rng, 5)                   # 5 joints, six rows of J: tall, least squares
    q_deg = [round(rng.uniform(-170, 170), 1) for _ in range(5)]
    kinds = [r[0] for r in rows if r[0] != "fixed"]
    q_deg = [x if kind == "revolute" else round(x / 300, 3) for x, kind in zip(q_deg, kinds)]
    q = [np.radians(x) if kind == "revolute" else x for x, kind in zip(q_deg, kinds)]
    y = [0.1, -0.2, 0.05, 0.3, 0.0, -0.1]
    path = tmp_path / "generic.yaml"
    path.write_text(yaml_of(rows, convention, "inverse", q_deg, f"cartesian_velocity: {y}\n"))
    J = numeric_jacobian(float_rows(rows), convention, q)
    sigma = np.linalg.svd(J, compute_uv=False)
    s = run_json(path, "singularity")
    assert s["result"]["rows"] == ["vx", "vy", "vz", "wx", "wy", "wz"] and s["result"]["singularities"] == []
    assert s["result"]["sigma_min"] == pytest.approx(sigma.min(), rel=1e-6)
    assert s["result"]["sigma_max"] == pytest.approx(sigma.max(), rel=1e-6)
    assert s["result"]["rank"] == 5 and "det" not in s["result"]
    assert any("intermediate quantities" in n and "analysed numerically" in n for n in s["notes"])
    r = run_json(path, "inverse")
    assert r["result"]["method"] == "least squares"
    rates = np.array([float(x) for x in np.ravel(r["result"]["joint_rates"]["value"])])
    np.testing.assert_allclose(rates, np.linalg.lstsq(J, np.array(y), rcond=None)[0], atol=1e-7)


def test_joint_rates_of_a_square_generic_arm_without_a_symbolic_inverse(tmp_path):
    rng = random.Random(11)
    rows = measured_rows(rng, 6)
    kinds = [r[0] for r in rows if r[0] != "fixed"]
    q_deg = [30.0, -45.5, 60.0, 12.25, -80.0, 100.0]
    q_deg = [x if kind == "revolute" else 0.25 for x, kind in zip(q_deg, kinds)]
    q = [np.radians(x) if kind == "revolute" else x for x, kind in zip(q_deg, kinds)]
    y = [0.1, -0.2, 0.05, 0.3, 0.0, -0.1]
    path = tmp_path / "square.yaml"
    path.write_text(yaml_of(rows, "standard", "inverse", q_deg, f"cartesian_velocity: {y}\n"))
    J = numeric_jacobian(float_rows(rows), "standard", q)
    assert np.linalg.svd(J, compute_uv=False).min() > 1e-2        # regular: the inverse applies
    r = run_json(path, "inverse")
    assert r["result"]["method"] == "inverse" and "J_inv" not in {s["name"] for s in r["steps"]}
    assert any("J⁻¹ is not formed" in n for n in r["notes"])
    rates = np.array([float(x) for x in np.ravel(r["result"]["joint_rates"]["value"])])
    np.testing.assert_allclose(rates, np.linalg.solve(J, np.array(y)), atol=1e-7)
