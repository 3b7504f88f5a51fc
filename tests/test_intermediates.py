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
import re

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


def generic_arm(seed: int, joints: int, convention: str):
    """(rng, rows, robot, configuration, q): a measured arm (:func:`measured_rows`) and a random
    configuration of it, exact and as floats."""
    rng = random.Random(seed)
    rows = measured_rows(rng, joints)
    robot = robot_from(rows, convention)
    q = [round(rng.uniform(-3, 3), 3) for _ in robot.joint_variables]
    return rng, rows, robot, tuple(zip(robot.joint_variables, [R(str(x)) for x in q])), q


def base_wrench(rows, convention: str, q, f, n) -> np.ndarray:
    """A force and a moment given in the last frame, in the base: (f, n) stacked."""
    Rn = numeric_frames(float_rows(rows), convention, q)[-1][:3, :3]
    return np.concatenate([Rn @ np.array(f, dtype=float), Rn @ np.array(n, dtype=float)])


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
    rng, rows, robot, config, q = generic_arm(seed, joints, convention)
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


@settings(max_examples=3, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), joints=st.integers(5, 7), convention=st.sampled_from(["standard", "modified"]))
def test_torques_of_generic_arms_are_the_jacobian_transpose_times_the_wrench(seed, joints, convention):
    rng, rows, robot, config, q = generic_arm(seed, joints, convention)
    f = [R(rng.randint(-9, 9), 3) for _ in range(3)]
    n = [R(rng.randint(-9, 9), 3) for _ in range(3)]
    wrench = Wrench(robot.n, sympy.ImmutableMatrix(f), sympy.ImmutableMatrix(n))
    d = solve(make_problem("t", "t.yaml", robot, "statics", wrench=wrench, configuration=config))
    assert has_intermediates(d.quantity("tau").expression)
    expected = numeric_jacobian(float_rows(rows), convention, q).T @ base_wrench(rows, convention, q, f, n)
    np.testing.assert_allclose(values(d.quantity("tau")).ravel(), expected, atol=1e-6)


def test_sympy_diff_cannot_see_through_an_intermediate_and_derivative_can():
    """Why every derivative of a derived quantity goes through calculus.derivative."""
    from kinsolve.symbolic.calculus import derivative
    x = sympy.Symbol("x")
    u = intermediates.Intermediate(1, sympy.sin(x) ** 2)
    assert sympy.diff(3 * u, x) == 0
    assert sympy.simplify(derivative(3 * u, x) - 6 * sympy.sin(x) * sympy.cos(x)) == 0


def test_a_coefficient_read_off_a_term_looks_into_the_intermediates():
    """x·u₁ with u₁ = x + y is not linear in x: its coefficient is ∂/∂x, not u₁."""
    from kinsolve.kinematics.jacobian import linear_coefficients
    x, y = sympy.symbols("x y")
    u = intermediates.Intermediate(1, x + y)
    (coefficient,) = linear_coefficients(x * u + 3 * y, (x,))
    assert sympy.expand(intermediates.inline(coefficient) - (2 * x + y)) == 0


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


def run_json(path, command: str, *options: str) -> dict:
    result = runner.invoke(app, [command, str(path), "--json", *options])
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
    # the survey over random configurations: J compiled once, each u_k from its definition
    from kinsolve.io.problems import load_problem
    from kinsolve.kinematics.batch import random_configurations
    survey = run_json(path, "jacobian", "--samples", "20", "--method", "geometric")["survey"]
    Q = random_configurations(load_problem(path).robot.joints, 20, 0)
    smin = [np.linalg.svd(numeric_jacobian(float_rows(rows), convention, x), compute_uv=False).min() for x in Q]
    np.testing.assert_allclose(survey["sigma_min"], [min(smin), np.median(smin), max(smin)], rtol=1e-6)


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


# --- answer keys and grading: an instructor's formulas in joint variables ----------------------

GENERIC_3R = """title: calibrated 3R arm
robot:
  title: calibrated 3R arm with a fixed tool row
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0.2892, a: 0.0305, alpha: -29.195 deg}
    - {joint: revolute, theta: theta2 + 12.5 deg, d: 0, a: 0.4318, alpha: -98.488 deg}
    - {joint: revolute, theta: theta3, d: 0.1501, a: -0.0203, alpha: 90 deg}
    - {joint: fixed, theta: 5.588 deg, d: 0.0563, a: 0, alpha: 0}
task: jacobian
frame: 0
configuration: [30 deg, -45 deg, 60 deg]
"""
T1, T2, T3 = sympy.symbols("theta1:4")
ANGLES = (R("-29.195") * DEG, R("-98.488") * DEG, R("12.5") * DEG, R("5.588") * DEG)   # alpha1, alpha2, phi2, phi4


def instructor_formulas(a2=R("0.4318")):
    """The end point and ∂p/∂θ of GENERIC_3R from the standard DH matrices multiplied out in sympy,
    the constant angles named as the arm names them (alpha1, alpha2, phi2, phi4)."""
    a1, al2, p2, p4 = sympy.symbols("alpha1 alpha2 phi2 phi4")

    def link(theta, d, a, alpha):
        ct, st, ca, sa = sympy.cos(theta), sympy.sin(theta), sympy.cos(alpha), sympy.sin(alpha)
        return sympy.Matrix([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                             [0, sa, ca, d], [0, 0, 0, 1]])
    v = sympy.Matrix([0, 0, 0, 1])
    for row in reversed([(T1, R("0.2892"), R("0.0305"), a1), (T2 + p2, 0, a2, al2),
                         (T3, R("0.1501"), R("-0.0203"), sympy.pi / 2), (p4, R("0.0563"), 0, 0)]):
        v = link(*row) * v
    p = v[:3, :]
    return p, p.jacobian([T1, T2, T3])


def flow(M) -> str:
    """A matrix as a YAML flow sequence of quoted formulas."""
    return json.dumps([[sympy.sstr(x) for x in M.row(i)] for i in range(M.rows)] if M.cols > 1
                      else [sympy.sstr(x) for x in M])


@pytest.fixture
def short_arms_named(monkeypatch):
    """Name the long parts of short arms too (by default only arms of five rows and more are),
    so that a 3- or 4-row arm, quick to derive, has intermediates."""
    monkeypatch.setattr("kinsolve.symbolic.intermediates.FROM_ROWS", 1)


def test_an_answer_key_of_a_generic_arm_in_joint_variables(tmp_path, short_arms_named):
    from kinsolve.app.pipeline import solve_file, solve_task
    p, Jv = instructor_formulas()
    right = tmp_path / "right.yaml"
    right.write_text(GENERIC_3R + f"expected:\n  p: {flow(p)}\n  J_v: {flow(Jv)}\n")
    (solution,) = solve_file(right)
    assert has_intermediates(solution.derivation.quantity("p").expression)
    assert has_intermediates(solution.derivation.quantity("J_v").expression)
    assert [(c.name, c.passed) for c in solution.checks] == [("p", True), ("J_v", True)], solution.findings()
    # --frame 2 asks for another J; p and J_v (in the base) are the same quantities, in other u's
    other = solve_task(right, "jacobian", frame=2)
    assert [(c.name, c.passed, c.skipped) for c in other.checks] == [("p", True, False), ("J_v", True, False)]
    # the twists' sines and cosines as six-decimal numbers: equal within tolerance, decided at the
    # random points (each u_k from its definition there), which no exact test can confirm
    rounded = {f(a): R(f"{float(f(v)):.6f}") for a, v in zip(sympy.symbols("alpha1 alpha2 phi2 phi4"), ANGLES)
               for f in (sympy.sin, sympy.cos)}
    near = tmp_path / "rounded.yaml"
    near.write_text(GENERIC_3R + f"expected:\n  p: {flow(p.xreplace(rounded))}\n  J_v: {flow(Jv.xreplace(rounded))}\n")
    (solution,) = solve_file(near)
    assert [(c.name, c.passed) for c in solution.checks] == [("p", True), ("J_v", True)], solution.findings()
    p, Jv = instructor_formulas(a2=R("0.4381"))        # two digits swapped in one length
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(GENERIC_3R + f"expected:\n  p: {flow(p)}\n  J_v: {flow(Jv)}\n")
    (solution,) = solve_file(wrong)
    assert [(c.name, c.passed) for c in solution.checks] == [("p", False), ("J_v", False)]
    assert [(c.name, c.passed) for c in solve_task(wrong, "jacobian", frame=2).checks] == [("p", False), ("J_v", False)]
    J_v = next(c for c in solution.checks if c.name == "J_v")
    assert (2, 0) not in J_v.mismatches and (0, 0) in J_v.mismatches   # ∂z/∂θ1 = 0 holds either way


def test_grading_a_submission_for_a_generic_arm(tmp_path):
    from kinsolve.grading.grade import grade_submission
    from kinsolve.grading.key import prepare
    from kinsolve.grading.sheet import load_sheet
    from kinsolve.grading.submission import parse_submission
    (tmp_path / "generic.yaml").write_text(GENERIC_3R)
    (tmp_path / "sheet.yaml").write_text(
        "title: generic arm sheet\nproblems:\n  g:\n    file: generic.yaml\n    items:\n"
        "      p: {points: 1, accept: formula}\n"
        "      p_value: {key: p, points: 1, accept: number}\n"
        "      J_v: {points: 9, accept: formula}\n")
    key = prepare(load_sheet(tmp_path / "sheet.yaml"))
    p, Jv = instructor_formulas()
    at = {T1: 30 * DEG, T2: -45 * DEG, T3: 60 * DEG, **dict(zip(sympy.symbols("alpha1 alpha2 phi2 phi4"), ANGLES))}
    numbers = [float(x.xreplace(at)) for x in p]
    wrong = Jv.copy()
    wrong[1, 2] = wrong[1, 2] + R(1, 100)                  # one entry of nine off
    text = (f"student: ada\nanswers:\n  g:\n    p: {flow(p)}\n    p_value: {json.dumps([round(x, 6) for x in numbers])}\n"
            f"    J_v: {flow(wrong)}\n")
    result = grade_submission(key, parse_submission(text, "ada.yaml"))
    got = {i.item: i for i in result.items}
    assert got["p"].status == "correct" and got["p_value"].status == "correct", {k: i.detail for k, i in got.items()}
    assert got["J_v"].status == "partial" and got["J_v"].points == 8
    assert "row 2, column 3" in got["J_v"].detail


def instructor_statics(n2_error):
    """³f₃ ... ⁰n₀ and τ of GENERIC_3R for the wrench f = (0, 6, 0), n = (7, 0, 8) in frame 4, by
    ⁱfᵢ = ⁱᵢ₊₁R ⁱ⁺¹fᵢ₊₁ and ⁱnᵢ = ⁱᵢ₊₁R ⁱ⁺¹nᵢ₊₁ + ⁱPᵢ₊₁ × ⁱfᵢ, with ``n2_error`` added to ²n₂
    (and carried on, as a student who goes on from a wrong ²n₂ does)."""
    a1, al2, p2, p4 = sympy.symbols("alpha1 alpha2 phi2 phi4")
    links = [(T1, R("0.2892"), R("0.0305"), a1), (T2 + p2, 0, R("0.4318"), al2),
             (T3, R("0.1501"), R("-0.0203"), sympy.pi / 2), (p4, R("0.0563"), 0, 0)]
    f, n, out = sympy.Matrix([0, 6, 0]), sympy.Matrix([7, 0, 8]), {}
    for i in (3, 2, 1, 0):
        theta, d, a, alpha = links[i]                     # ⁱT_{i+1}
        Rot = sympy.rot_axis3(-theta) * sympy.rot_axis1(-alpha)
        P = sympy.Matrix([a * sympy.cos(theta), a * sympy.sin(theta), d])
        f = Rot * f
        n = Rot * n + P.cross(f) + (sympy.Matrix(n2_error) if i == 2 else sympy.zeros(3, 1))
        out[f"f_{i}"], out[f"n_{i}"] = f, n
    out["tau"] = sympy.Matrix([out[f"n_{i}"][2] for i in (0, 1, 2)])   # standard DH: joint i turns about z_{i-1}
    return out


def test_follow_through_from_a_wrong_step_of_a_generic_arm(tmp_path, short_arms_named):
    """A wrong ²n₂, and ¹n₁ and τ computed on from it: the later items earn follow-through credit,
    recomputed by the recursions at the key's points, where ¹n₁ and τ are in u's."""
    from kinsolve.grading.grade import grade_submission
    from kinsolve.grading.key import prepare
    from kinsolve.grading.sheet import load_sheet
    from kinsolve.grading.submission import parse_submission
    (tmp_path / "statics.yaml").write_text(GENERIC_3R.replace("task: jacobian\nframe: 0", "task: statics") +
                                           "wrench: {frame: 4, force: [0, 6, 0], moment: [7, 0, 8]}\n")
    (tmp_path / "sheet.yaml").write_text(
        "title: generic statics\nproblems:\n  s:\n    file: statics.yaml\n    items:\n"
        + "".join(f"      {k}: {{points: 3, accept: formula}}\n" for k in ("f_2", "n_2", "f_1", "n_1", "tau")))
    key = prepare(load_sheet(tmp_path / "sheet.yaml"))
    assert has_intermediates(key.problems[0].references["n_1"].step.expression)

    def graded(error):
        answers = instructor_statics(error)
        text = "student: ada\nanswers:\n  s:\n" + "".join(f"    {k}: {flow(answers[k])}\n"
                                                            for k in ("f_2", "n_2", "f_1", "n_1", "tau"))
        return {i.item: i for i in grade_submission(key, parse_submission(text, "ada.yaml")).items}
    right = graded([0, 0, 0])
    assert all(i.status == "correct" for i in right.values()), {k: i.detail for k, i in right.items()}
    got = graded([R(1, 2), 0, 0])
    assert got["f_2"].status == got["f_1"].status == "correct"
    assert got["n_2"].status == "partial" and got["n_2"].points == 2
    assert got["n_1"].status == "follow_through" and got["n_1"].points == 3, got["n_1"].detail
    assert "n_2" in got["n_1"].follows_from
    assert got["tau"].points == 3, got["tau"].detail
    # a student is shown the expected value in numbers, not in u's nobody defined for them
    shown = got["n_1"].expected
    assert re.fullmatch(r"\(-?[0-9.e+-]+(, -?[0-9.e+-]+)*\)", shown), shown

# --- reports and pictures ------------------------------------------------------------------------

ROWS_3R = [("revolute", 0.0, 0.2892, 0.0305, np.radians(-29.195)), ("revolute", np.radians(12.5), 0.0, 0.4318,
           np.radians(-98.488)), ("revolute", 0.0, 0.1501, -0.0203, np.pi / 2), ("fixed", np.radians(5.588), 0.0563, 0.0, 0.0)]


def test_a_report_with_pictures_of_a_generic_arm_renders(tmp_path):
    rng = random.Random(2)
    rows = measured_rows(rng, 5)
    (tmp_path / "jacobian.yaml").write_text(GENERIC_3R)
    (tmp_path / "singular.yaml").write_text(yaml_of(rows, "modified", "singularity", [20, -35, 50, 0.1, 70]))
    out = tmp_path / "out"
    result = runner.invoke(app, ["report", str(tmp_path / "jacobian.yaml"), str(tmp_path / "singular.yaml"),
                                 "-o", str(out), "--format", "html"])
    assert result.exit_code == 0, result.output
    for name in ("jacobian", "singular"):
        assert "<svg" in (out / f"{name}.html").read_text()          # the arm, drawn inline
    assert "intermediate quantities" in (out / "singular.html").read_text()


def test_the_velocity_arrow_of_a_generic_arm_is_its_velocity(tmp_path, short_arms_named):
    from kinsolve.io.problems import load_problem
    from kinsolve.present.scene import arm_scene
    path = tmp_path / "velocity.yaml"
    path.write_text(GENERIC_3R.replace("task: jacobian", "task: velocity\njoint_velocities: [1, -0.5, 2]"))
    d = solve(load_problem(path))
    assert has_intermediates(d.results[-1].expression)
    (arrow,) = [a for a in arm_scene(d).arrows if a.what == "velocity"]
    q = np.radians([30, -45, 60])
    np.testing.assert_allclose(arrow.vector, numeric_jacobian(ROWS_3R, "standard", q)[:3] @ [1, -0.5, 2], atol=1e-6)
