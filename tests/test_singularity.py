"""Singularities and inverse velocities: the lecture's results, and every claim checked numerically."""
import dataclasses
import json
import random

import numpy as np
import pytest
import sympy

from kinsolve.io.problems import load_problem
from kinsolve.model.problem import Tool
from kinsolve.solvers.inverse import solve_inverse
from kinsolve.kinematics.singular import sample_values
from kinsolve.solvers.singularity import solve_singularity
from kinsolve.kinematics.taskspace import conditioning
from kinsolve.solvers.registry import make_problem
from tests.conftest import (LIBRARY, ROOT, float_rows, float_table, fold_kind, note_texts, numeric_frames,
                            numeric_jacobian, result_json, robot_from)


def test_lecture_planar_2r_singularities():
    d = solve_singularity(load_problem(ROOT / "problems/planar_2r_singularity.yaml"))
    a1, a2 = sympy.symbols("a1 a2")
    t2 = d.robot.joint_variables[1]
    assert sympy.simplify(d.quantity("det").expression[0] - a1 * a2 * sympy.sin(t2)) == 0
    meta = result_json(d)
    found = {s["condition"]: s for s in meta["singularities"]}
    assert set(found) == {"theta2 = 0", "theta2 = pi"}
    assert found["theta2 = 0"]["kind"] == "boundary" and found["theta2 = 0"]["shape"] == "stretched"
    assert found["theta2 = pi"]["shape"] == "folded"
    assert all(s["verified"] for s in meta["singularities"])
    # a1 = 0 and a2 = 0 are parameter conditions, not configurations
    assert any("a1 = 0" in n for n in note_texts(d)) and not any("a1" in c for c in found)


def test_lecture_planar_2r_inverse_equals_the_slide():
    p = load_problem(ROOT / "problems/planar_2r_inverse.yaml")
    d = solve_inverse(p)
    (t1, t2), (a1, a2) = p.robot.joint_variables, sympy.symbols("a1 a2")
    s, c = sympy.sin, sympy.cos
    slide = sympy.Matrix([[a2 * c(t1 + t2), a2 * s(t1 + t2)],
                          [-a1 * c(t1) - a2 * c(t1 + t2), -a1 * s(t1) - a2 * s(t1 + t2)]]) / (a1 * a2 * s(t2))
    assert (d.quantity("J_inv").expression - slide).applyfunc(sympy.simplify) == sympy.zeros(2, 2)
    assert result_json(d)["method"] == "inverse"


def test_tum_3r_singularities_each_drop_the_rank():
    p = load_problem(ROOT / "problems/p02.yaml", task="singularity")
    d = solve_singularity(p)
    conditions = [s["condition"] for s in result_json(d)["singularities"]]
    assert "theta3 = 0" in conditions and "theta3 = pi" in conditions
    assert any("l1 + l2*cos(theta2)" in c for c in conditions)
    kinds = {s["condition"]: s["kind"] for s in result_json(d)["singularities"]}
    assert kinds["theta3 = 0"] == "boundary"
    assert kinds[next(c for c in conditions if c.startswith("l1"))] == "interior"
    # substitute back: theta3 = 0 and pi make the position Jacobian rank-deficient for any theta1, theta2
    J = d.steps[0].expression
    rng = np.random.default_rng(0)
    l = dict(zip(sympy.symbols("l1 l2 l3"), (0.7, 1.1, 0.9)))
    t1, t2, t3 = p.robot.joint_variables
    for value in (0, np.pi):
        for _ in range(5):
            x = {t1: rng.uniform(-3, 3), t2: rng.uniform(-3, 3), t3: value, **l}
            sigma = np.linalg.svd(np.array(J.xreplace(x).evalf(), dtype=float), compute_uv=False)
            assert sigma.min() < 1e-9


@pytest.mark.parametrize("seed", range(6))
def test_random_arms_reported_singularities_drop_rank_and_random_points_do_not(seed):
    rng = random.Random(seed)
    n = rng.choice([2, 3])
    rows = [(rng.choice(["revolute", "revolute", "prismatic"]), 0, sympy.Rational(rng.randint(1, 9), 10),
             sympy.Rational(rng.randint(1, 9), 10), sympy.pi * rng.choice([0, 1, -1]) / 2) for _ in range(n)]
    robot = robot_from(rows, rng.choice(["standard", "modified"]))
    d = solve_singularity(make_problem("t", "t.yaml", robot, "singularity", rows=("vx", "vy", "vz")[:n]
                                  if n == 3 else ("vx", "vy")))
    J = d.steps[0].expression
    q = robot.joint_variables
    for item in result_json(d)["singularities"]:
        assert item["verified"], item
        cond = item["condition"]
        if "=" in cond and cond.split(" = ")[0] in {v.name for v in q}:
            name, value = cond.split(" = ")
            var = next(v for v in q if v.name == name)
            for _ in range(3):
                x = {v: rng.uniform(-3, 3) for v in q}
                x[var] = sympy.sympify(value)
                sigma = np.linalg.svd(np.array(J.xreplace(x).evalf(), dtype=float), compute_uv=False)
                assert sigma.min() < 1e-9
    measure = sympy.lambdify([q], d.quantity("det").expression[0], "numpy")
    regular = 0
    for _ in range(20):
        x = [rng.uniform(-3, 3) for _ in q]
        if abs(measure(x)) > 1e-6:
            regular += 1
            sigma = np.linalg.svd(np.array(J.xreplace(dict(zip(q, x))).evalf(), dtype=float), compute_uv=False)
            assert sigma.min() > 1e-9
    if result_json(d)["factors"]:
        assert regular > 0


def _inverse_problem(robot, rows, y, configuration):
    return make_problem("t", "t.yaml", robot, "inverse", rows=rows, cartesian_velocity=sympy.ImmutableMatrix(y),
                   configuration=tuple(zip(robot.joint_variables, configuration)))


@pytest.mark.parametrize("seed", range(4))
def test_inverse_solutions_satisfy_the_equations(seed):
    rng = random.Random(seed)
    lengths = [sympy.Rational(rng.randint(3, 9), 10) for _ in range(3)]
    q = [sympy.Rational(rng.randint(5, 25), 10) * rng.choice([-1, 1]) for _ in range(3)]
    arm3 = [("revolute", 0, 0, a, 0) for a in lengths]
    # square: vx, vy, wz of a planar 3R -> J^-1, exact
    y = [sympy.Rational(rng.randint(-9, 9), 10) for _ in range(3)]
    d = solve_inverse(_inverse_problem(robot_from(arm3, "standard"), ("vx", "vy", "wz"), y, q))
    J = numeric_jacobian(float_rows(arm3), "standard", [float(v) for v in q])[[0, 1, 5]]
    qd = np.array([v[0] for v in d.quantity("joint_rates").value])
    assert result_json(d)["method"] == "inverse"
    np.testing.assert_allclose(J @ qd, np.array(y, float), atol=1e-9)
    # wide: vx, vy of the same arm -> minimum norm: J qd = y and qd = pinv(J) y
    d = solve_inverse(_inverse_problem(robot_from(arm3, "standard"), ("vx", "vy"), y[:2], q))
    qd = np.array([v[0] for v in d.quantity("joint_rates").value])
    assert result_json(d)["method"] == "minimum norm"
    np.testing.assert_allclose(J[:2] @ qd, np.array(y[:2], float), atol=1e-9)
    np.testing.assert_allclose(qd, np.linalg.pinv(J[:2]) @ np.array(y[:2], float), atol=1e-9)
    assert any("null space" in n for n in note_texts(d))
    # tall: vx, vy, wz of a planar 2R -> least squares: the normal equations hold
    arm2 = arm3[:2]
    d = solve_inverse(_inverse_problem(robot_from(arm2, "standard"), ("vx", "vy", "wz"), y, q[:2]))
    qd = np.array([v[0] for v in d.quantity("joint_rates").value])
    J2 = numeric_jacobian(float_rows(arm2), "standard", [float(v) for v in q[:2]])[[0, 1, 5]]
    assert result_json(d)["method"] == "least squares"
    np.testing.assert_allclose(J2.T @ (J2 @ qd - np.array(y, float)), 0, atol=1e-9)
    assert result_json(d)["residual"] == pytest.approx(np.linalg.norm(J2 @ qd - np.array(y, float)), abs=1e-8)


def test_near_singular_request_warns_and_stays_finite():
    rows = [("revolute", 0, 0, 1, 0), ("revolute", 0, 0, 1, 0)]
    robot = robot_from(rows, "standard")
    for theta2 in (0, sympy.Rational(1, 10**8)):
        d = solve_inverse(_inverse_problem(robot, ("vx", "vy"), [1, 0], [sympy.Rational(3, 10), theta2]))
        assert result_json(d)["method"] == "damped least squares"
        assert any("refused the plain inverse" in n and "λ" in n for n in note_texts(d))
        values = [v[0] for v in d.quantity("joint_rates").value]
        assert all(v is not None and np.isfinite(v) for v in values)


def test_conditioning_numbers():
    c = conditioning(np.array([[2.0, 0.0], [0.0, 0.5]]), 1e-2)
    assert (c.rank, c.sigma_min, c.sigma_max, c.condition_number) == (2, 0.5, 2.0, 4.0)
    assert c.manipulability == pytest.approx(1.0) and c.det_value == pytest.approx(1.0) and not c.near_singular


def test_sample_values_use_the_problems_numbers():
    p = load_problem(ROOT / "problems/planar_2r_inverse.yaml")
    values = sample_values(p.robot, p.values)
    assert values[sympy.Symbol("a1")] == 1


def test_puma_position_rows_give_elbow_and_shoulder():
    """Wrist joints do not move the wrist centre: their zero columns are left out of det."""
    from kinsolve.io.robots import load_robots
    puma = load_robots(LIBRARY, only="puma560")["puma560"]
    d = solve_singularity(make_problem("t", "t.yaml", puma, "singularity", rows=("vx", "vy", "vz")))
    t2, t3 = puma.joint_variables[1:3]
    a2, a3, d4 = sympy.symbols("a2 a3 d4")
    s, c = sympy.sin, sympy.cos
    expected = a2 * (a3 * s(t3) + d4 * c(t3)) * (a2 * c(t2) + a3 * c(t2 + t3) - d4 * s(t2 + t3))
    det = d.quantity("det").expression[0]
    assert sympy.simplify(det - expected) == 0 or sympy.simplify(det + expected) == 0
    found = result_json(d)["singularities"]
    assert len(found) == 3 and all(x["verified"] for x in found)
    # the elbow in closed form: two angles half a turn apart where a3 s3 + d4 c3 vanishes
    numbers = {a3: 0.0203, d4: 0.4318}
    angles = [float(sympy.sympify(x["condition"].split("=")[1]).xreplace(numbers))
              for x in found if x["condition"].startswith("theta3 =")]
    assert len(angles) == 2 and abs(abs(angles[0] - angles[1]) - np.pi) < 1e-12
    for angle in angles:
        assert abs(0.0203 * np.sin(angle) + 0.4318 * np.cos(angle)) < 1e-12
    # the wrist joints never move the wrist centre: they must not hide the stretched elbow's fold
    kinds = {x["condition"]: x["kind"] for x in found}
    assert kinds["theta3 = atan2(-d4, a3)"] == "boundary"
    # with all six rows, the elbow angle near -90 degrees stretches the arm (Craig's frames)
    full = solve_singularity(load_problem(ROOT / "problems/robots/puma560_singularity.yaml"))
    shapes = {x["condition"]: x["shape"] for x in result_json(full)["singularities"]}
    assert shapes["theta3 = atan2(-d4, a3)"] == "stretched" and shapes["theta3 = atan2(d4, -a3)"] == "folded"


# --- classification in one frame, at the tool point, checked against the forward kinematics -------

def _library(name):
    from kinsolve.io.robots import load_robots
    return load_robots(LIBRARY, only=name)[name]


LIBRARY_CASES = {   # robot -> (joint, angle, kind by the kinematics)
    "ur5": [(5, 0.0, "interior"), (5, np.pi, "interior")],
    "puma560": [(5, 0.0, "interior"), (5, np.pi, "interior"),
                (3, float(np.arctan2(-0.4318, 0.0203)), "boundary")],     # the elbow stretched
    "stanford": [(5, 0.0, "interior"), (5, np.pi, "interior"), (2, 0.0, "boundary")],
}


@pytest.mark.parametrize("frame", ["base", "end"])
@pytest.mark.parametrize("name", sorted(LIBRARY_CASES))
def test_library_singularities_are_classified_as_the_kinematics_say(name, frame):
    """Wrist singularities inside the workspace, a stretched arm on its boundary, whatever frame
    the file asks for (the lost direction is found there and turned into the base)."""
    robot = _library(name)
    frame = 0 if frame == "base" else robot.n
    d = solve_singularity(make_problem("t", "t.yaml", robot, "singularity", frame=frame))
    found = result_json(d)["singularities"]
    for joint, angle, kind in LIBRARY_CASES[name]:
        item = next(v for v in found if v["condition"].startswith(f"theta{joint} = ") and abs(float(
            sympy.sympify(v["condition"].split(" = ")[1]).xreplace(robot.parameter_values)) - angle) < 1e-9)
        # the reference: finite differences of an independent FK at configurations on the same set
        rng = np.random.default_rng(joint)
        for _ in range(2):
            q0 = rng.uniform(-3, 3, len(robot.joints))
            q0[joint - 1] = angle
            assert fold_kind(float_table(robot), robot.convention.name, q0, range(6)) == kind
        assert (item["kind"], item["verified"]) == (kind, True), (item["condition"], frame)
        if (name, joint) == ("puma560", 3):
            assert item["shape"] == "stretched"


def test_the_pumas_folded_elbow_is_a_shallow_fold():
    """The wrist centre comes within 0.5 mm of joint 2's axis: the fold curves by about 7e-7 only."""
    robot = _library("puma560")
    d = solve_singularity(make_problem("t", "t.yaml", robot, "singularity", frame=0))
    item = next(v for v in result_json(d)["singularities"] if v["condition"] == "theta3 = atan2(d4, -a3)")
    q0 = np.array([0.4, -1.1, float(np.arctan2(0.4318, -0.0203)), 0.3, 0.9, -0.2])
    assert fold_kind(float_table(robot), "modified", q0, range(6), eps=1e-2, tol=1e-8) == "boundary"
    assert (item["kind"], item["shape"]) == ("boundary", "folded")


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_a_tool_point_is_what_is_classified_and_directions_come_in_the_asked_frame(convention):
    rows = [("revolute", 0, 0, 1, 0), ("revolute", 0, 0, sympy.Rational(4, 5), 0)]
    robot = robot_from(rows, convention)
    tool = Tool(2, sympy.ImmutableMatrix([sympy.Rational(1, 2), 0, 0]))
    for frame in (0, 2):
        d = solve_singularity(make_problem("t", "t.yaml", robot, "singularity", frame=frame, tool=tool, rows=("vy", "vx")))
        meta = result_json(d)
        assert meta["frame"] == frame and meta["rows"] == ["vy", "vx"]
        found = {item["condition"]: item for item in meta["singularities"]}
        assert (found["theta2 = 0"]["kind"], found["theta2 = 0"]["shape"]) == ("boundary", "stretched")
        assert (found["theta2 = pi"]["kind"], found["theta2 = pi"]["shape"]) == ("boundary", "folded")
        # the reference lost direction: the left null vector of the finite-difference J in that frame
        q = np.array([0.7, 0.0])
        J0 = numeric_jacobian(float_rows(rows), convention, q, frame=2, point=[0.5, 0, 0])
        R = numeric_frames(float_rows(rows), convention, q)[frame][:3, :3]
        J = (R.T @ J0[:3])[[1, 0]]
        step = d.quantity("singularity_1")
        u = np.array(step.expression.xreplace({robot.joint_variables[0]: q[0]}).evalf(), dtype=float).ravel()
        np.testing.assert_allclose(J.T @ u, 0, atol=1e-6)
        assert np.linalg.norm(u) > 0.5
        assert fold_kind(float_rows(rows), convention, q, (0, 1), frame=2, point=[0.5, 0, 0]) == "boundary"


# --- rows: in the user's order -------------------------------------------------------------------

@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_rows_keep_their_order_in_the_inverse(convention):
    rows = [("revolute", 0, sympy.Rational(3, 10), 1, sympy.pi / 2),
            ("prismatic", sympy.pi / 2, 0, sympy.Rational(1, 2), 0)]
    robot = robot_from(rows, convention)
    q = [sympy.Rational(3, 10), sympy.Rational(2, 5)]
    d = solve_inverse(_inverse_problem(robot, ("vy", "vx"), [1, 0], q))
    assert result_json(d)["method"] == "inverse"
    J = numeric_jacobian(float_rows(rows), convention, [float(x) for x in q])
    qd = np.array([v[0] for v in d.quantity("joint_rates").value])
    np.testing.assert_allclose(J[1] @ qd, 1, atol=1e-9)      # vy = 1
    np.testing.assert_allclose(J[0] @ qd, 0, atol=1e-9)      # vx = 0
    assert result_json(d)["rows"] == ["vy", "vx"]
    assert d.quantity("y").components == ("vy", "vx")


def test_rows_keep_their_order_from_the_file_and_the_command_line(tmp_path):
    from typer.testing import CliRunner

    from kinsolve.cli.commands import app
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    text = (ROOT / "problems/planar_2r_inverse.yaml").read_text()
    text = text[:text.index("expected:")].replace("rows: [vx, vy]", "rows: [vy, vx]")
    (tmp_path / "p.yaml").write_text(text)
    q = [np.pi / 6, np.pi / 3]
    J = numeric_jacobian([("revolute", 0, 0, 1.0, 0), ("revolute", 0, 0, 1.0, 0)], "standard", q)
    for extra, wanted in (((), [0, 1]), (("--rows", "vy,vx"), [0, 1]), (("--rows", "vx,vy"), [1, 0])):
        result = CliRunner().invoke(app, ["inverse", str(tmp_path / "p.yaml"), "--json", *extra])
        assert result.exit_code == 0, result.output
        data = json.loads(result.output)
        assert data["result"]["rows"] == (["vx", "vy"] if wanted == [1, 0] else ["vy", "vx"])
        qd = np.array(data["result"]["joint_rates"]["value"], dtype=float)
        np.testing.assert_allclose(J[:2] @ qd, wanted, atol=1e-9)   # cartesian_velocity [1, 0] on those rows


def test_a_symbolic_lost_direction_is_turned_into_the_asked_frame():
    """Sheet 03's arm, rows vx, vy, vz in the base: the measure is taken in a frame with more zeros,
    the lost direction at θ3 = 0 comes back in base axes (the reference: ⁰J_vᵀu = 0 by finite
    differences of the FK)."""
    p = load_problem(ROOT / "problems/p02.yaml", task="singularity")
    p = dataclasses.replace(p, spec=dataclasses.replace(p.spec, frame=0, rows=("vx", "vy", "vz")))
    d = solve_singularity(p)
    meta = result_json(d)
    assert meta["frame"] == 0 and meta["measure_frame"] != 0
    item = next(v for v in meta["singularities"] if v["condition"] == "theta3 = 0")
    t1, t2 = sympy.symbols("theta1 theta2")            # sympify reads JSON's names as plain symbols
    rows = [("revolute", 0, 0, 0, 0), ("revolute", 0, 0, 0.7, np.pi / 2), ("revolute", 0, 0, 1.1, 0),
            ("fixed", 0, 0, 0.9, 0)]
    rng = np.random.default_rng(2)
    for _ in range(3):
        q = np.array([rng.uniform(-3, 3), rng.uniform(-3, 3), 0.0])
        u = np.array([float(sympy.sympify(x).xreplace({t1: q[0], t2: q[1]})) for x in item["lost_direction"]])
        J = numeric_jacobian(rows, "modified", q)[:3]
        np.testing.assert_allclose(J.T @ u, 0, atol=1e-6)
        assert np.linalg.norm(u) == pytest.approx(1)
