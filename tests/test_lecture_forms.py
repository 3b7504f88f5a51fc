"""The forms a student compares line by line with the lecture and the sheet: the standard-DH
bracket before the rotation, the factor (θ̇₁ + θ̇₂), 1/(a1·a2·s2) in front of J⁻¹, the geometric
route's blocks, each quantity once. Values are checked against an independent numpy FK."""
import json
import random
from io import StringIO

import numpy as np
import pytest
import sympy
from rich.console import Console
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.present.formulas import formula
from kinsolve.present.labels import group_title, label
from kinsolve.present.notation import text
from kinsolve.present.markdown import Part, render_report
from kinsolve.present.terminal import render_terminal
from kinsolve.solvers.inverse import solve_inverse
from kinsolve.solvers.jacobian import solve_jacobian
from kinsolve.solvers.velocity import solve_velocity
from kinsolve.solvers.registry import make_problem
from tests.conftest import LIBRARY, ROOT, float_rows, numeric_frames, numeric_jacobian, robot_from



def _markdown(problem, derivation) -> str:
    return render_report([Part(problem, derivation)], name="p", problem_link="p.yaml")


def _terminal(derivation, steps=True) -> str:
    out = StringIO()
    render_terminal(derivation, Console(file=out, width=120, color_system=None), steps=steps)
    return out.getvalue()


def test_the_lectures_velocities_keep_the_rate_sum():
    problem = load_problem(ROOT / "problems/planar_2r_velocity.yaml")
    d = solve_velocity(problem)
    joints = problem.robot
    assert text(d.quantity("v").expression[1], joints) == "a1·θ̇₁·c2 + a2·(θ̇₁ + θ̇₂)"
    assert [text(x, joints) for x in d.quantity("v_0").expression[:2]] == [
        "-a1·θ̇₁·s1 - a2·s12·(θ̇₁ + θ̇₂)", "a1·θ̇₁·c1 + a2·c12·(θ̇₁ + θ̇₂)"]
    assert r"a_{2} \left(\dot{\theta}_{1} + \dot{\theta}_{2}\right)" in _markdown(problem, d)


def test_the_standard_bracket_comes_before_the_rotation():
    problem = load_problem(ROOT / "problems/planar_2r_velocity.yaml")
    d = solve_velocity(problem)
    names = [s.name for s in d.steps]
    assert names == ["omega_0_0", "v_0_0", "omega_0_1", "omega_1", "v_0_1", "v_1",
                     "omega_1_2", "omega_2", "v_1_2", "v_2"]
    by_name = {s.name: s for s in d.steps}
    assert formula(by_name["v_1_2"], d).text == "¹v₂ = ¹v₁ + ¹ω₂ × ¹u₂"
    assert formula(by_name["omega_1_2"], d).text == "¹ω₂ = ¹ω₁ + θ̇₂·¹ẑ₁"
    assert formula(by_name["v_2"], d).text == "²v₂ = ²₁R·¹v₂"
    joints = problem.robot
    assert [text(x, joints) for x in by_name["v_1_2"].expression] == [
        "-a2·s2·(θ̇₁ + θ̇₂)", "a1·θ̇₁ + a2·c2·(θ̇₁ + θ̇₂)", "0"]


@pytest.mark.parametrize("seed", range(3))
def test_the_bracket_is_the_velocity_of_the_next_origin_in_the_previous_frame(seed):
    """¹v₂, ¹ω₂ ... against differentiating an independent FK: ⁱv_j = ⁱR₀·ṗ_j, ⁱω_j = ⁱR₀·⁰ω_j."""
    rng = random.Random(seed)
    rows = [(rng.choice(["revolute", "prismatic", "fixed"]) if i else "revolute",
             sympy.pi * rng.choice([0, 1]) / 2 if i else 0, sympy.Rational(rng.randint(-9, 9), 10),
             sympy.Rational(rng.randint(-9, 9), 10), sympy.pi * rng.choice([0, 1, -1]) / 2) for i in range(4)]
    rows = [(j, 0 if j == "revolute" else t, d, a, al) for j, t, d, a, al in rows]
    robot = robot_from(rows, "standard")
    d = solve_velocity(make_problem("t", "t.yaml", robot, "velocity"))
    q = np.array([rng.uniform(-3, 3) for _ in robot.joint_variables])
    qd = np.array([rng.uniform(-2, 2) for _ in robot.joint_variables])
    subs = {**dict(zip(robot.joint_variables, q)), **dict(zip(robot.joint_rates, qd))}
    frames = numeric_frames(float_rows(rows), "standard", q)
    for j in range(1, robot.n + 1):
        J = numeric_jacobian(float_rows(rows), "standard", q, frame=j)
        R = frames[j - 1][:3, :3].T
        value = np.array(d.quantity(f"v_{j - 1}_{j}").expression.xreplace(subs).evalf(), dtype=float).ravel()
        np.testing.assert_allclose(value, R @ (J[:3] @ qd), atol=1e-6)
        omega = d.quantity(f"omega_{j - 1}_{j}")
        if robot.link(j).joint == "revolute":
            np.testing.assert_allclose(np.array(omega.expression.xreplace(subs).evalf(), dtype=float).ravel(),
                                       R @ (J[3:] @ qd), atol=1e-6)
        else:
            assert omega is None          # no new quantity: ⁱω_j = ⁱω_i, shown once


def test_the_inverse_jacobian_has_the_lectures_factor_in_front():
    problem = load_problem(ROOT / "problems/planar_2r_inverse.yaml")
    d = solve_inverse(problem)
    a1, a2 = sympy.symbols("a1 a2")
    t1, t2 = problem.robot.joint_variables
    s, c = sympy.sin, sympy.cos
    step = d.quantity("J_inv")
    assert step.factored.factor == 1 / (a1 * a2 * s(t2))
    slide = sympy.Matrix([[a2 * c(t1 + t2), a2 * s(t1 + t2)],
                          [-a1 * c(t1) - a2 * c(t1 + t2), -a1 * s(t1) - a2 * s(t1 + t2)]])
    assert (step.factored.matrix - slide).applyfunc(sympy.expand) == sympy.zeros(2, 2)
    # the values: the inverse of the finite-difference Jacobian at (30°, 60°), a1 = a2 = 1
    J = numeric_jacobian([("revolute", 0, 0, 1.0, 0), ("revolute", 0, 0, 1.0, 0)], "standard",
                         [np.pi / 6, np.pi / 3])[:2]
    np.testing.assert_allclose(np.array(step.value, dtype=float), np.linalg.inv(J), atol=1e-6)
    np.testing.assert_allclose(step.factored.factor_value * np.array(step.factored.matrix_value, dtype=float),
                               np.linalg.inv(J), atol=1e-6)
    assert r"J^{-1} = \frac{1}{\det J}\operatorname{adj}J = \frac{1}{a_{1} a_{2} s_{2}} \begin{pmatrix}a_{2} c_{12}" \
        in _markdown(problem, d)
    assert "1/(a1·a2·s2) ·" in _terminal(d)


def test_the_geometric_route_shows_the_sheets_blocks():
    problem = load_problem(ROOT / "problems/p02.yaml")
    d = solve_jacobian(problem)
    by_name = {s.name: s for s in d.steps if group_title(s.method) == "geometric"}
    assert list(by_name) == ["T_0_4", "p", "J_v", "J_w", "R_4_0", "J_v_4", "J_w_4", "J_geometric"]
    assert label(by_name["T_0_4"]).text == "⁰₄T" and label(by_name["R_4_0"]).text == "⁴₀R"
    lengths = dict(zip(sympy.symbols("l1 l2 l3"), (0.7, 1.1, 0.9)))
    rows = [("revolute", 0, 0, 0, 0), ("revolute", 0, 0, 0.7, np.pi / 2), ("revolute", 0, 0, 1.1, 0),
            ("fixed", 0, 0, 0.9, 0)]
    q = np.array([0.3, -0.8, 1.2])
    subs = {**lengths, **dict(zip(problem.robot.joint_variables, q))}
    value = {name: np.array(s.expression.xreplace(subs).evalf(), dtype=float) for name, s in by_name.items()}
    T = numeric_frames(rows, "modified", q)[4]
    J = numeric_jacobian(rows, "modified", q)
    np.testing.assert_allclose(value["T_0_4"], T, atol=1e-12)
    np.testing.assert_allclose(value["R_4_0"], T[:3, :3].T, atol=1e-12)
    np.testing.assert_allclose(value["J_v_4"], T[:3, :3].T @ J[:3], atol=1e-6)
    np.testing.assert_allclose(value["J_w_4"], T[:3, :3].T @ J[3:], atol=1e-6)


def test_a_velocity_in_frame_0_is_shown_once(tmp_path):
    text_ = (ROOT / "problems/planar_2r_velocity.yaml").read_text().replace("frame: 2", "frame: 0")
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "p.yaml").write_text(text_[:text_.index("expected:")] + "expected:\n"
                                     "  omega_0: [0, 0, dtheta1 + dtheta2]\n  omega: [0, 0, dtheta1 + dtheta2]\n")
    problem = load_problem(tmp_path / "p.yaml")
    d = solve_velocity(problem)
    for steps in (True, False):
        result = _terminal(d, steps=steps).split("result")[-1]
        assert result.count("⁰ω₂") == 1 and result.count("⁰v₂") == 1
    result = _markdown(problem, d).split("## Result")[1]
    assert result.count(r"{}^{0}\omega_{2} =") == 1 and result.count(r"{}^{0}v_{2} =") == 1
    cli = CliRunner().invoke(app, ["velocity", str(tmp_path / "p.yaml"), "--json"])
    assert cli.exit_code == 0, cli.output
    data = json.loads(cli.output)["result"]
    assert data["omega"]["expression"] == data["omega_0"]["expression"] == ["0", "0", "dtheta1 + dtheta2"]
