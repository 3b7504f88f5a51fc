"""Singular configurations solved as a lecturer writes them, every claim checked against numpy.

An RPR arm (modified DH; a column at radius l1 on a turntable, an elbow about a horizontal axis on
it, the link l3) has det J = -l3·s3·(l1 + l3·c3) on its position rows. Nothing expected here comes
from kinsolve's output: the reference is the smallest singular value of central-difference
Jacobians of a numpy forward kinematics (``tests/conftest.py``), its left singular vector, and the
end point's position from the same forward kinematics.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy
import yaml
from typer.testing import CliRunner

from kinsolve.checking.answer_key import check_answers
from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.kinematics.roots import solve_factor
from kinsolve.model.robot import DHRow, Robot
from kinsolve.solvers.singularity import solve_singularity
from tests.conftest import ROOT, note_texts, numeric_frames, numeric_jacobian, result_json

PROBLEM = ROOT / "problems/robots/rpr_singularity.yaml"
HALF_PI = math.pi / 2


def _rows(l1: float, l3: float, row2_alpha: float = 0.0, offset: float = 0.0):
    """The arm's DH rows for the numpy reference: (joint, theta, d, a, alpha) as conftest reads them."""
    return [("revolute", 0.0, 0.0, 0.0, 0.0), ("prismatic", 0.0, 0.0, l1, row2_alpha),
            ("revolute", offset, 0.0, 0.0, -HALF_PI), ("fixed", 0.0, 0.0, l3, 0.0)]


def _sigma(rows, q) -> np.ndarray:
    """Singular values of the position rows (vx, vy, vz) of the base-frame Jacobian."""
    return np.linalg.svd(numeric_jacobian(rows, "modified", q)[:3], compute_uv=False)


def _lost(rows, q) -> np.ndarray:
    u, _, _ = np.linalg.svd(numeric_jacobian(rows, "modified", q)[:3])
    return u[:, -1]


def _end(rows, q) -> np.ndarray:
    return numeric_frames(rows, "modified", q)[-1][:3, 3]


def _zeros_of_sigma(rows, theta1: float, d2: float, n: int = 3601) -> list[float]:
    """The θ3 of one turn where σ_min vanishes: local minima of σ_min on a grid, refined, below 1e-6."""
    grid = np.linspace(-math.pi, math.pi, n, endpoint=False)
    s = np.array([_sigma(rows, [theta1, d2, t]).min() for t in grid])
    found = []
    for k in range(n):
        if s[k] <= s[k - 1] and s[k] <= s[(k + 1) % n]:
            a, b = grid[k] - 2 * math.pi / n, grid[k] + 2 * math.pi / n
            for _ in range(60):                       # golden-section search for the minimum
                m1, m2 = a + 0.382 * (b - a), a + 0.618 * (b - a)
                if _sigma(rows, [theta1, d2, m1]).min() < _sigma(rows, [theta1, d2, m2]).min():
                    b = m2
                else:
                    a = m1
            t = math.remainder((a + b) / 2, 2 * math.pi)
            if _sigma(rows, [theta1, d2, t]).min() < 1e-6 and not any(_same_angle(t, f) for f in found):
                found.append(t)
    return sorted(found)


def _same_angle(a: float, b: float, tol: float = 1e-5) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) < tol


def _problem_file(tmp_path: Path, parameters: dict | None = None, **extra) -> Path:
    data = yaml.safe_load(PROBLEM.read_text(encoding="utf-8"))
    data.pop("expected")
    if parameters:
        data["parameters"] = parameters
    data.update(extra)
    data = {k: v for k, v in data.items() if v is not None}
    path = tmp_path / "rpr.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return path


def _numbers(item, values: dict) -> list[float]:
    """A singular set's joint values, evaluated with ``values``."""
    return [float(sympy.N(v.xreplace(values))) for _, v in item.fixed]


# --- 1. a condition linear in one cosine is solved ---------------------------------------------------

def test_the_bundled_arm_is_singular_exactly_where_numpy_says_and_its_key_holds():
    """det J on the position rows against numpy's det at random configurations and lengths; each set's
    value makes σ_min vanish, and the sets cover every zero of σ_min over a turn of θ3 (l1 < l3)."""
    problem = load_problem(PROBLEM)
    d = solve_singularity(problem)
    l1, l3 = sympy.symbols("l1 l3")
    rng = np.random.default_rng(1)
    key = {item.name: item.value for item in problem.expected}
    det = sympy.lambdify([problem.robot.joint_variables, l1, l3], key["det"][0, 0])
    for _ in range(5):
        q, a, b = rng.uniform(-3, 3, 3), *rng.uniform(0.5, 1.5, 2)
        np.testing.assert_allclose(det(q, a, b), np.linalg.det(numeric_jacobian(_rows(a, b), "modified", q)[:3]),
                                   atol=1e-7)
    a, b, theta1, d2 = 0.6, 1.3, 0.4, 0.2
    reference = _zeros_of_sigma(_rows(a, b), theta1, d2)
    found = [v for item in d.result.singularities for v in _numbers(item, {l1: a, l3: b})]
    assert len(reference) == 4 and len(found) == 4
    assert all(any(_same_angle(v, r) for r in reference) for v in found)
    assert all(any(_same_angle(v, r) for v in found) for r in reference)
    conditions = [s["condition"] for s in result_json(d)["singularities"]]
    assert conditions[2:] == ["theta3 = acos(-l1/l3)", "theta3 = -acos(-l1/l3)"]
    assert all(c.passed for c in check_answers(problem, d))


def test_symbolic_lengths_state_where_the_closed_form_is_real():
    d = solve_singularity(load_problem(PROBLEM))
    data = result_json(d)["singularities"]
    assert [s.get("real_where") for s in data] == [None, None, "Abs(-l1/l3) <= 1", "Abs(-l1/l3) <= 1"]
    assert any("θ₃ = ±arccos(-l1/l3)" in t and "holds where |l1/l3| ≤ 1" in t for t in note_texts(d))


def test_given_lengths_with_l1_above_l3_have_no_real_solution(tmp_path):
    """l1 = 1, l3 = 0.5: numpy finds σ_min zero only at θ3 = 0 and π, and min |l1 + l3·c3| = 0.5 on a grid."""
    d = solve_singularity(load_problem(_problem_file(tmp_path, {"l1": 1, "l3": 0.5})))
    reference = _zeros_of_sigma(_rows(1.0, 0.5), 0.3, -0.4)
    assert len(reference) == 2 and all(min(abs(r), abs(abs(r) - math.pi)) < 1e-5 for r in reference)
    data = result_json(d)
    assert [s["condition"] for s in data["singularities"]] == ["theta3 = 0", "theta3 = pi"]
    (never,) = data["never_zero"]
    grid = np.linspace(-math.pi, math.pi, 100001)
    smallest = float(np.abs(1.0 + 0.5 * np.cos(grid)).min())
    assert never["no_real_solution"] == {"trig": "cos(theta3)", "ratio": "-l1/l3", "value": -2.0}
    assert never["lower_bound"] == pytest.approx(smallest, abs=1e-6) and never["smallest"] >= never["lower_bound"]
    text = " ".join(note_texts(d))
    assert "no real solution for the given lengths" in text and "c3 = -l1/l3 = -2 (l1 = 1, l3 = 0.5)" in text


@pytest.mark.parametrize("l1, l3, count", [(0.5, 1.0, 2), (1.0, 1.0, 1)])
def test_given_lengths_with_a_real_solution_give_its_values(tmp_path, l1, l3, count):
    """l1 < l3: two values of θ3, numpy's zeros of σ_min; l1 = l3: the two meet in one (θ3 = π)."""
    d = solve_singularity(load_problem(_problem_file(tmp_path, {"l1": l1, "l3": l3})))
    items = [s for s in d.result.singularities if s.factor.has(sympy.Symbol("l1"))]
    values = [v for item in items for v in _numbers(item, dict(zip(sympy.symbols("l1 l3"), (l1, l3))))]
    assert len(values) == count
    for v in values:
        assert _sigma(_rows(l1, l3), [0.3, 0.1, v]).min() < 1e-7
        assert np.linalg.norm(_end(_rows(l1, l3), [0.3, 0.1, v])[:2]) < 1e-9     # the end point on axis 1
    assert all(s.real_where is None for s in items)                            # the given lengths decide


def test_a_condition_linear_in_a_sine_has_arcsin_and_pi_minus_arcsin():
    """θ3 + 90° on the elbow row turns c3 into -s3: the factor l1 - l3·s3 vanishes at arcsin(l1/l3)
    and π - arcsin(l1/l3), which numpy confirms; directly, the closed form of 2 + 4·sin q is one turn's
    two values, -30° and -150°."""
    l1, l3, t3 = sympy.symbols("l1 l3 theta1")         # one joint: the closed form is the joint's
    robot = Robot.from_rows("r", "modified", [DHRow("revolute", t3, 0, 0, 0)])
    t3, = robot.joint_variables                         # the joint's own symbol, which the factors hold
    closed = solve_factor(robot, 2 + 4 * sympy.sin(t3))
    assert [float(v) for v in closed.values] == pytest.approx([-math.pi / 6, -5 * math.pi / 6])
    closed = solve_factor(robot, l1 - l3 * sympy.sin(t3))
    assert closed.bounded and len(closed.values) == 2
    a, b = 0.6, 1.3
    rows = _rows(a, b, offset=HALF_PI)
    for v in closed.values:
        x = float(sympy.N(v.xreplace({l1: a, l3: b})))
        assert _sigma(rows, [0.2, 0.3, x]).min() < 1e-7
    assert not _same_angle(*(float(sympy.N(v.xreplace({l1: a, l3: b}))) for v in closed.values))


def test_a_measure_that_is_identically_zero_is_singular_everywhere(tmp_path):
    """The rows of the lecture's first RPR arm (joint 2 with α = 90°, joint 3 with -90°) move the end point in
    a plane: numpy's σ_min of the position rows is 0 at random configurations, and the output says so."""
    data = yaml.safe_load(PROBLEM.read_text(encoding="utf-8"))
    data["robot"]["links"][1] = {"joint": "prismatic", "alpha": "90 deg", "a": "l1", "d": "d2", "theta": 0}
    data.pop("expected")
    data.pop("configuration")
    path = tmp_path / "planar.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    rows = _rows(0.7, 1.1, row2_alpha=HALF_PI)
    rng = np.random.default_rng(2)
    assert all(_sigma(rows, rng.uniform(-3, 3, 3)).min() < 1e-7 for _ in range(5))
    texts = note_texts(solve_singularity(load_problem(path)))
    assert any("identically zero" in t and "every configuration" in t for t in texts)
    assert not any("no configuration makes" in t for t in texts)


# --- 2. boundary singularities named ---------------------------------------------------------------------

@pytest.mark.parametrize("l1, l3", [(0.6, 1.3), (1.3, 0.6)])
def test_the_boundary_sets_are_stretched_and_folded_as_the_arm_reaches(tmp_path, l1, l3):
    """Along θ3 the end point's distance from the point of axis 1 at the elbow's height (the foot of the
    two axes' common normal) is largest at θ3 = 0 and smallest at π, whatever the lengths (numpy's forward
    kinematics); kinsolve names θ3 = 0 stretched and θ3 = π folded."""
    rows = _rows(l1, l3)
    def distance(t):
        frames = numeric_frames(rows, "modified", [0.4, 0.2, t])
        elbow = frames[3][:3, 3]
        return float(np.linalg.norm(frames[-1][:3, 3] - np.array([0, 0, elbow[2]])))
    grid = np.linspace(-math.pi, math.pi, 3601)
    distances = [distance(t) for t in grid]
    assert _same_angle(grid[int(np.argmax(distances))], 0.0, 2e-3)
    assert _same_angle(grid[int(np.argmin(distances))], math.pi, 2e-3)
    data = result_json(solve_singularity(load_problem(_problem_file(tmp_path, {"l1": l1, "l3": l3}))))
    shapes = {s["condition"]: (s["kind"], s["shape"]) for s in data["singularities"]}
    assert shapes["theta3 = 0"] == ("boundary", "stretched") and shapes["theta3 = pi"] == ("boundary", "folded")


# --- 3. the lost direction: symbolic where small, numbers only at a named configuration ------------------

def test_the_lost_direction_on_the_axis_is_symbolic_with_numbers_at_the_problems_configuration():
    """(-s1, c1, 0), and at θ1 = 30° (the problem's configuration, θ3 on the set) (-0.5, 0.866, 0): numpy's
    lost direction there (any lengths with l1 < l3), up to its sign."""
    d = solve_singularity(load_problem(PROBLEM))
    data = result_json(d)
    t1 = sympy.Symbol("theta1")
    for k in (3, 4):
        item = data["singularities"][k - 1]
        assert all(sympy.sympify(x) - y == 0 for x, y in zip(item["lost_direction"], [-sympy.sin(t1), sympy.cos(t1), 0]))
        assert item["at_chosen"] is False and item["at"]["theta1"] == pytest.approx(math.pi / 6)
        assert item["at"]["d2"] == 0.5 and item["at"]["theta3"] == ("acos(-l1/l3)" if k == 3 else "-acos(-l1/l3)")
        value = np.array(data[f"singularity_{k}"]["value"], dtype=float)
        a, b = 0.6, 1.3
        theta3 = (1 if k == 3 else -1) * math.acos(-a / b)
        u = _lost(_rows(a, b), [math.pi / 6, 0.5, theta3])
        assert abs(abs(float(u @ value)) - 1) < 1e-6
        np.testing.assert_allclose(value, [-0.5, math.sqrt(3) / 2, 0], atol=1e-12)


def test_without_a_configuration_a_symbolic_direction_has_no_numbers(tmp_path):
    data = result_json(solve_singularity(load_problem(_problem_file(tmp_path, configuration=None))))
    assert all("at" not in s for s in data["singularities"])
    assert all(v is None or isinstance(v, float) for k in (3, 4) for v in data[f"singularity_{k}"]["value"])
    assert data["singularity_3"]["value"][:2] == [None, None]


SCARA = {"title": "SCARA", "task": "singularity", "rows": ["vx", "vy", "vz", "wz"],
         "robot": {"convention": "standard", "links": [
             {"joint": "revolute", "theta": "theta1", "d": 0, "a": "a1", "alpha": 0},
             {"joint": "revolute", "theta": "theta2", "d": 0, "a": "a2", "alpha": "180 deg"},
             {"joint": "prismatic", "theta": 0, "d": "d3", "a": 0, "alpha": 0},
             {"joint": "revolute", "theta": "theta4", "d": 0, "a": 0, "alpha": 0}]}}


@pytest.mark.parametrize("configuration", [None, {"theta1": "30 deg", "theta2": "45 deg", "d3": 0.1, "theta4": 0}])
def test_a_numeric_direction_names_the_point_it_belongs_to(tmp_path, configuration):
    """A SCARA's four rows vx, vy, vz, ωz (no symbolic direction beyond three rows): without a configuration
    the numbers belong to a point of the set kinsolve chose and states, with one to the problem's
    configuration with θ2 on the set -- both with the lengths it drew and states. numpy's lost direction
    there, with those lengths, is the same up to its sign."""
    path = tmp_path / "scara.yaml"
    path.write_text(yaml.safe_dump({**SCARA, **({"configuration": configuration} if configuration else {})}))
    d = solve_singularity(load_problem(path))
    found = result_json(d)["singularities"]
    assert len(found) == 2
    for item in found:
        at, drawn = item["at"], item.get("drawn", {})
        assert item["at_chosen"] is (configuration is None)
        assert set(drawn) == {"a1", "a2"}                     # the problem gives no lengths
        a1, a2 = drawn.get("a1", 0.7), drawn.get("a2", 0.4)
        rows = [("revolute", 0.0, 0.0, a1, 0.0), ("revolute", 0.0, 0.0, a2, math.pi),
                ("prismatic", 0.0, 0.0, 0.0, 0.0), ("revolute", 0.0, 0.0, 0.0, 0.0)]
        if configuration is not None:
            assert (at["theta1"], at["d3"]) == (pytest.approx(math.pi / 6), 0.1)
            assert item["condition"] in ("theta2 = 0", "theta2 = pi")
        q = [at[name] for name in ("theta1", "theta2", "d3", "theta4")]
        J = numeric_jacobian(rows, "standard", q)[[0, 1, 2, 5]]
        u, sigma, _ = np.linalg.svd(J)
        assert sigma.min() < 1e-7
        given = np.array(item["lost_direction"], dtype=float)
        assert abs(abs(float(u[:, -1] @ given)) - 1) < 1e-6
    out = CliRunner().invoke(app, ["singularity", str(path), "--no-color"], env={"COLUMNS": "100"}).output
    flat = " ".join(out.split())
    assert ("(a point of the set; lengths drawn" in flat) is (configuration is None)
    assert ("numbers at the given configuration, θ₂ on the set (lengths drawn" in flat) is (configuration is not None)


def test_a_condition_without_a_closed_form_gets_a_symbolic_direction_from_adj_j():
    """Sheet 03's 3R arm, l1 + l2·c2 + l3·c23 = 0 in frame 4: the direction (0, 0, 1), and numpy's lost
    direction, turned into frame 4, at points where det J changes sign along θ2."""
    d = solve_singularity(load_problem(ROOT / "problems/p02_singularity.yaml"))
    item = d.result.singularities[2]
    assert item.fixed == () and [sympy.sympify(x) for x in item.lost_direction] == [0, 0, 1] and not item.at
    lengths = (0.9, 1.2, 0.7)
    rows = [("revolute", 0.0, 0.0, 0.0, 0.0), ("revolute", 0.0, 0.0, lengths[0], HALF_PI),
            ("revolute", 0.0, 0.0, lengths[1], 0.0), ("fixed", 0.0, 0.0, lengths[2], 0.0)]
    for theta1, theta3 in ((0.3, 1.1), (-1.2, 2.0)):
        det = lambda t: np.linalg.det(numeric_jacobian(rows, "modified", [theta1, t, theta3])[:3])  # noqa: E731
        grid = np.linspace(-math.pi, math.pi, 721)
        k = next(i for i in range(720) if det(grid[i]) * det(grid[i + 1]) < 0)
        a, b = grid[k], grid[k + 1]
        for _ in range(80):
            a, b = (a, (a + b) / 2) if det(a) * det((a + b) / 2) <= 0 else ((a + b) / 2, b)
        q = [theta1, (a + b) / 2, theta3]
        R = numeric_frames(rows, "modified", q)[4][:3, :3]
        u = R.T @ np.linalg.svd(numeric_jacobian(rows, "modified", q)[:3])[0][:, -1]
        assert abs(abs(u[2]) - 1) < 1e-6


# --- 4. numbers only at a configuration ----------------------------------------------------------------

def test_the_numeric_jacobian_is_shown_only_at_a_configuration(tmp_path):
    """Parameters without a configuration give no numbers (no "With the given values: ⁴J = (0 -- 0; …)"),
    in the report or the terminal; a configuration does."""
    problem = {"title": "J", "robot": "planar_2r", "task": "jacobian", "frame": 2, "parameters": {"a1": 1, "a2": 0.5}}
    path = tmp_path / "j.yaml"
    for configuration, shown in ((None, False), ({"theta1": "30 deg", "theta2": "45 deg"}, True)):
        path.write_text(yaml.safe_dump({**problem, **({"configuration": configuration} if configuration else {})}))
        markdown = CliRunner().invoke(app, ["report", str(path), "--stdout"]).output
        assert "With the given values" not in markdown and ("At the configuration:" in markdown) is shown
        header = next(line for line in CliRunner().invoke(app, ["jacobian", str(path), "--no-color"]).output
                      .splitlines() if "symbolic" in line)
        assert ("numeric" in header) is shown


# --- 6. the terminal -----------------------------------------------------------------------------------

@pytest.mark.parametrize("width", [60, 80])
def test_the_terminal_output_fits(width):
    out = CliRunner().invoke(app, ["singularity", str(PROBLEM), "--no-color"], env={"COLUMNS": str(width)}).output
    assert all(len(line) <= width for line in out.splitlines())
    flat = " ".join(out.split())
    assert "θ₃ = arccos(-l1/l3)" in flat and "(arm stretched)" in flat and "(arm folded)" in flat
    assert json.loads(CliRunner().invoke(app, ["singularity", str(PROBLEM), "--json"]).output)["result"]["rows"] \
        == ["vx", "vy", "vz"]
