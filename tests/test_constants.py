"""Constant angles that are not special angles: atoms, their zero test, and random arms that use
them, against an independent numpy forward kinematics and its finite differences."""
import json
import math
import random

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from kinsolve.symbolic.constants import ConstantAngle, atomize_rows, is_special, with_atoms
from kinsolve.symbolic.evaluation import vanishes
from kinsolve.io.problems import load_problem
from kinsolve.model.robot import DHRow
from kinsolve.symbolic.nesting import nested_sum
from kinsolve.model.problem import Tool, Wrench
from kinsolve.symbolic.normal import is_zero
from kinsolve.symbolic.sizes import count_ops
from kinsolve.solvers.jacobian import solve_jacobian
from kinsolve.solvers.statics import solve_statics
from kinsolve.solvers.registry import make_problem, solve
from tests.conftest import ROOT, float_rows, numeric_frames, numeric_jacobian, robot_from

DEG = sympy.pi / 180


def generic_rows(rng: random.Random, n: int):
    """Rows with twists and offsets in degrees with three decimals, lengths with four, some special."""
    rows = []
    for i in range(n):
        joint = rng.choice(["revolute", "revolute", "prismatic"] + (["fixed"] if i == n - 1 and n > 1 else []))
        alpha = sympy.Rational(rng.randint(-180000, 180000), 1000) * DEG if rng.random() < 0.7 \
            else rng.choice([0, 90, -90]) * DEG
        theta = sympy.Rational(rng.randint(-40000, 40000), 1000) * DEG if rng.random() < 0.5 else 0
        rows.append((joint, theta, sympy.Rational(rng.randint(-9999, 9999), 10000),
                     sympy.Rational(rng.randint(-9999, 9999), 10000), alpha))
    return rows


def at(M, robot, q):
    """A symbolic matrix of the robot at joint values q (atoms at their values) as floats."""
    return np.array(sympy.Matrix(M).xreplace({**robot.constant_values, **dict(zip(robot.joint_variables, q))})
                    .evalf(), dtype=float)


# --- atoms ------------------------------------------------------------------------------------

def test_special_angles_keep_their_closed_form():
    assert all(is_special(k * sympy.pi / 12) for k in range(-24, 25))        # multiples of 15°
    assert all(is_special(k * sympy.pi / 10) for k in range(-20, 21))        # multiples of 18°
    assert not any(is_special(x) for x in (sympy.pi / 60, sympy.pi / 8, 5839 * sympy.pi / 36000,
                                           sympy.Rational(13, 10)))


def test_related_angles_share_one_atom():
    a = 5839 * sympy.pi / 36000
    rows = [DHRow("revolute", sympy.Symbol("theta1"), 0, 1, a),
            DHRow("revolute", sympy.Symbol("theta2"), 0, 1, -a),
            DHRow("revolute", sympy.Symbol("theta3"), 0, 1, a + sympy.pi / 2),
            DHRow("fixed", a, 0, 1, sympy.pi / 4)]
    out, table = atomize_rows(rows, "standard")
    (atom,) = [c.symbol for c in table]
    assert [r.alpha for r in out[:3]] == [atom, -atom, atom + sympy.pi / 2] and out[3].theta == atom
    assert out[3].alpha == sympy.pi / 4


def test_textbook_arm_has_no_atoms():
    problem = load_problem(ROOT / "problems/p02.yaml")
    assert problem.robot.constants == ()


def test_atoms_are_distinct_from_plain_symbols_and_pickle():
    import pickle
    a = ConstantAngle("alpha2", 5839 * sympy.pi / 36000)
    assert a != sympy.Symbol("alpha2") and a != ConstantAngle("alpha2", sympy.pi / 7)
    back = pickle.loads(pickle.dumps(sympy.sin(a)))
    assert back == sympy.sin(a) and back.args[0].value == a.value


# --- the zero test ------------------------------------------------------------------------------

def test_zero_test_knows_the_pythagorean_identity_and_the_values():
    a = ConstantAngle("alpha2", -5839 * sympy.pi / 36000)
    t = sympy.Symbol("theta1")
    assert is_zero(sympy.sin(a) ** 2 + sympy.cos(a) ** 2 - 1)
    assert is_zero((sympy.cos(a) * sympy.cos(t) - sympy.sin(a) * sympy.sin(t)) - sympy.cos(t + a))
    assert not is_zero(sympy.cos(a) - sympy.Rational(8729, 10000))          # close, not equal
    assert not is_zero(sympy.cos(a) - sympy.Rational(872965, 1000000) * sympy.cos(t) ** 0)
    assert is_zero(sympy.cos(a) - sympy.cos(5839 * sympy.pi / 36000))        # the value written out
    assert not is_zero(sympy.cos(a) - sympy.sin(5839 * sympy.pi / 36000))


def test_relations_between_atoms_are_found_by_their_values():
    a, b = ConstantAngle("alpha1", sympy.pi / 18), ConstantAngle("alpha2", sympy.pi / 9)    # 10° and 20°
    t = sympy.Symbol("theta1")
    assert is_zero(sympy.sin(b) * sympy.cos(t) - 2 * sympy.sin(a) * sympy.cos(a) * sympy.cos(t))
    assert not is_zero(sympy.sin(b) - 2 * sympy.sin(a))
    assert not vanishes(sympy.sin(b) * t - sympy.sin(b) * t ** 2)


def test_written_out_trig_of_constants_becomes_atoms():
    a = ConstantAngle("alpha2", -5839 * sympy.pi / 36000)
    e = sympy.cos(5839 * sympy.pi / 36000) * sympy.Symbol("x") + sympy.sin(-5839 * sympy.pi / 36000 + sympy.pi)
    assert with_atoms(e, [a]) == sympy.cos(a) * sympy.Symbol("x") - sympy.sin(a)


# --- random arms against the independent reference ------------------------------------------------

@settings(max_examples=10, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 4), convention=st.sampled_from(["standard", "modified"]))
def test_random_generic_arms_match_finite_differences(seed, n, convention):
    rng = random.Random(seed)
    rows = generic_rows(rng, n)
    robot = robot_from(rows, convention)
    frame = rng.choice([0, robot.n])
    q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
    configuration = tuple(zip(robot.joint_variables, [sympy.Rational(str(round(x, 6))) for x in q]))
    q = [float(v) for _, v in configuration]
    d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=frame, configuration=configuration))
    assert not d.failures, d.failures                       # the three methods agree exactly
    frames = numeric_frames(float_rows(rows), convention, q)
    for k in (0, robot.n):                                  # the forward kinematics, atoms substituted
        np.testing.assert_allclose(at(robot.transform(0, k), robot, q), frames[k], atol=1e-9)
    J0 = numeric_jacobian(float_rows(rows), convention, q)
    R = frames[frame][:3, :3]
    expected = np.vstack([R.T @ J0[:3], R.T @ J0[3:]])
    np.testing.assert_allclose(at(d.quantity("J").expression, robot, q), expected, atol=1e-6)
    # the numbers the derivation reports come from the same expression
    np.testing.assert_allclose(np.array(d.quantity("J").value, dtype=float), expected, atol=1e-6)


@settings(max_examples=6, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), convention=st.sampled_from(["standard", "modified"]))
def test_random_generic_arms_statics_is_jacobian_transpose(seed, convention):
    rng = random.Random(seed)
    rows = generic_rows(rng, rng.randint(2, 4))
    robot = robot_from(rows, convention)
    f = [sympy.Rational(rng.randint(-9, 9), 3) for _ in range(3)]
    n = [sympy.Rational(rng.randint(-9, 9), 3) for _ in range(3)]
    wrench = Wrench(robot.n, sympy.ImmutableMatrix(f), sympy.ImmutableMatrix(n))
    d = solve_statics(make_problem("t", "t.yaml", robot, "statics", wrench=wrench))
    q = [rng.uniform(-3, 3) for _ in robot.joint_variables]
    frames = numeric_frames(float_rows(rows), convention, q)
    R = frames[-1][:3, :3]
    F = np.concatenate([R @ np.array(f, dtype=float), R @ np.array(n, dtype=float)])
    tau = at(d.quantity("tau").expression, robot, q).ravel()
    np.testing.assert_allclose(tau, numeric_jacobian(float_rows(rows), convention, q).T @ F, atol=1e-6)


@settings(max_examples=5, deadline=None, database=None)
@given(seed=st.integers(0, 10_000), convention=st.sampled_from(["standard", "modified"]))
def test_random_generic_arms_with_a_tool(seed, convention):
    rng = random.Random(seed)
    rows = generic_rows(rng, 3)
    robot = robot_from(rows, convention)
    q = np.array([rng.uniform(-3, 3) for _ in robot.joint_variables])
    h = 1e-6
    for k in (rng.randint(1, robot.n - 1), robot.n):      # a tool on an inner frame, and on the last
        P = sympy.Matrix([sympy.Rational(rng.randint(-9, 9), 10) for _ in range(3)])
        R = sympy.Matrix(sympy.rot_axis3(sympy.Rational(rng.randint(-30, 30), 10)).T)   # a generic rotation
        tool = Tool(k, sympy.ImmutableMatrix(P), sympy.ImmutableMatrix(R))
        d = solve_jacobian(make_problem("t", "t.yaml", robot, "jacobian", frame=0, tool=tool))
        assert not d.failures, d.failures
        point = np.r_[np.array(P, dtype=float).ravel(), 1]

        def tip(x):
            return (numeric_frames(float_rows(rows), convention, x)[k] @ point)[:3]
        Jv = np.column_stack([(tip(q + h * e) - tip(q - h * e)) / (2 * h) for e in np.eye(len(q))])
        numeric = at(d.quantity("J").expression, robot, q)
        np.testing.assert_allclose(numeric[:3], Jv, atol=1e-6)
        # joints after frame k move neither the tool point nor its frame: their columns are zero
        np.testing.assert_allclose(numeric[3:], numeric_jacobian(float_rows(rows), convention, q, frame=k)[3:],
                                   atol=1e-6)


# --- problem files, answer keys and outputs ---------------------------------------------------------

def test_generic_problem_key_in_either_form_and_the_legend(tmp_path):
    problem = load_problem(ROOT / "problems/generic_3r.yaml")
    assert [c.symbol.name for c in problem.robot.constants] == ["alpha1", "alpha2", "phi2", "phi4"]
    d = solve(problem)
    from kinsolve.checking.answer_key import check_answers
    checks = check_answers(problem, d)
    assert len(checks) == 2 and all(c.passed for c in checks), [c.detail for c in checks]
    # the same key with a slightly different angle written out is refused
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text((ROOT / "problems/generic_3r.yaml").read_text().replace("cos(-29.195 deg)", "cos(-29.19 deg)"))
    bad = load_problem(wrong)
    verdicts = {c.name: c.passed for c in check_answers(bad, solve(bad))}
    assert verdicts == {"T_0_1": False, "position": True}


def test_a_rounded_value_of_a_constant_angle_counts_as_a_rounded_coefficient(tmp_path):
    from kinsolve.checking.answer_key import check_answers
    from kinsolve.checking.exact import Exact, compare
    from kinsolve.model.problem import Tolerance
    a = ConstantAngle("alpha1", -5839 * sympy.pi / 36000)
    s1 = sympy.sin(sympy.Symbol("theta1"))
    rounded = sympy.Rational(f"{math.cos(math.radians(-29.195)):.6f}")        # 0.872965, from math alone
    assert compare(-rounded * s1, -s1 * sympy.cos(a), Tolerance()) is Exact.ROUNDED
    assert compare(-sympy.Rational("0.8729") * s1, -s1 * sympy.cos(a), Tolerance(1e-6, 1e-9)) is Exact.DIFFERS
    assert compare(-sympy.Rational("0.8") * s1, -s1 * sympy.cos(a), Tolerance()) is Exact.DIFFERS
    other = sympy.cos(-sympy.Rational("29.19") * DEG)          # another angle: not a rounding, though as close
    assert compare(-other * s1, -s1 * sympy.cos(a), Tolerance()) is Exact.DIFFERS
    # the same in a problem file's key: T_0_1[0][1] = -s1*cos(alpha1) written with the number
    key = (ROOT / "problems/generic_3r.yaml").read_text()
    for written, passed in ((f"-{rounded}*s1", True), ("-0.8*s1", False)):
        file = tmp_path / "k.yaml"
        file.write_text(key.replace("-s1*cos(alpha1)", written))
        problem = load_problem(file)
        verdict = {c.name: (c.passed, c.reason) for c in check_answers(problem, solve(problem))}["T_0_1"]
        assert verdict == ((True, "numeric") if passed else (False, "differs"))


def test_cli_prints_the_legend_and_json_constants(root):
    from typer.testing import CliRunner

    from kinsolve.cli.commands import app
    runner = CliRunner()
    out = runner.invoke(app, ["fk", str(ROOT / "problems/generic_3r.yaml"), "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    alpha1 = next(c for c in data["constants"] if c["name"] == "alpha1")
    assert alpha1["degrees"] == -29.195 and abs(alpha1["cos"]["value"] - 0.8729651) < 1e-6
    text = runner.invoke(app, ["fk", str(ROOT / "problems/generic_3r.yaml"), "--no-steps"]).output
    assert "-29.195° (twist of row 1)" in text and "cα₁ = 0.872965" in text and "sα₁ = -0.487783" in text
    assert "α1 = -5839" not in text                         # not listed among the given values


def test_robots_command_lists_the_legend_of_a_robot_with_constant_angles(tmp_path):
    from typer.testing import CliRunner

    from kinsolve.cli.commands import app
    (tmp_path / "robots.yaml").write_text(
        "calibrated:\n  convention: modified\n  links:\n"
        "    - {joint: revolute, theta: theta1, d: 0, a: 0, alpha: 0}\n"
        "    - {joint: revolute, theta: theta2 + 12.5 deg, d: 0, a: 0.4318, alpha: -29.195 deg}\n"
        "plain:\n  convention: standard\n  links:\n"
        "    - {joint: revolute, theta: theta1, d: 0, a: 1, alpha: 90 deg}\n")
    out = CliRunner().invoke(app, ["robots", "--robots", str(tmp_path / "robots.yaml"), "--no-color"])
    assert out.exit_code == 0, out.output
    cos = f"{math.cos(math.radians(-29.195)):.6f}"                  # 0.872965, from math alone
    assert "-29.195° (twist of row 2)" in out.output and f"cα₁ = {cos}" in out.output   # modified: α_{i-1}
    assert "12.5° (offset of joint 2)" in out.output
    assert out.output.count("constant angles") == 1                 # the plain robot has none


# --- the pieces the speed rests on ------------------------------------------------------------------

_x, _y, _z = sympy.symbols("x y z")
_leaves = st.sampled_from([_x, _y, _z, sympy.sin(_x), sympy.cos(_y), sympy.sqrt(2), sympy.Integer(-1),
                           sympy.Rational(3, 7), sympy.Rational(-5, 2), sympy.Integer(4)])
_expressions = st.recursive(_leaves, lambda inner: st.one_of(
    st.builds(lambda a, b: a + b, inner, inner), st.builds(lambda a, b: a * b, inner, inner),
    st.builds(lambda a, b: a - b, inner, inner), st.builds(lambda a, b: a / b, inner, st.sampled_from([_x, _y + 1])),
    st.builds(lambda a: a ** 2, inner), st.builds(lambda a: -a, inner)), max_leaves=12)


@settings(max_examples=200, deadline=None, database=None)
@given(_expressions)
def test_count_ops_equals_sympys(expr):
    assert count_ops(expr) == sympy.count_ops(expr)


@settings(max_examples=60, deadline=None, database=None)
@given(st.lists(st.tuples(st.sampled_from([sympy.Integer(1), sympy.Rational(-3, 5), sympy.Rational(7, 10), 2]),
                          st.dictionaries(st.sampled_from([_x, _y, _z, sympy.sin(_x)]), st.integers(1, 2),
                                          max_size=3)), min_size=1, max_size=8))
def test_nested_sum_is_the_same_polynomial(terms):
    flat = sympy.Add(*(sympy.sympify(c) * sympy.Mul(*(b ** e for b, e in f.items())) for c, f in terms))
    nested = nested_sum([(sympy.sympify(c), dict(f)) for c, f in terms], (_z,))
    assert sympy.expand(nested - flat) == 0


def test_grading_accepts_the_atom_or_the_angle_written_out(tmp_path):
    from kinsolve.grading.key import prepare
    from kinsolve.grading.sheet import load_sheet
    from kinsolve.grading.grade import grade_submission
    from kinsolve.grading.submission import parse_submission
    (tmp_path / "problems").mkdir()
    (tmp_path / "problems" / "g.yaml").write_text((ROOT / "problems/generic_3r.yaml").read_text())
    (tmp_path / "sheet.yaml").write_text("title: t\nproblems:\n  g:\n    file: problems/g.yaml\n"
                                         "    items:\n      T_0_1: {points: 4, accept: formula}\n")
    key = prepare(load_sheet(tmp_path / "sheet.yaml"))
    rows = ["[c1, -s1*cos(alpha1), s1*sin(alpha1), 0.0305*c1]",
            "[s1, c1*cos(-29.195 deg), -c1*sin(-29.195 deg), 0.0305*s1]",
            "[0, sin(alpha1), cos(alpha1), 0.2892]", "[0, 0, 0, 1]"]
    right = "student: r\nanswers:\n  g:\n    T_0_1: [" + ", ".join(rows) + "]\n"
    wrong = right.replace("cos(-29.195 deg)", "cos(29.95 deg)")
    assert grade_submission(key, parse_submission(right, "r.yaml")).items[0].points == 4
    got = grade_submission(key, parse_submission(wrong, "w.yaml")).items[0]
    assert 0 < got.points < 4


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_inverse_and_singularity_on_a_generic_arm(convention):
    R = sympy.Rational
    rows = [("revolute", 0, R(3, 10), R(1, 2), R(29195, 1000) * DEG),
            ("revolute", R(25, 2) * DEG, R(1, 10), R(2, 5), R(-98488, 1000) * DEG),
            ("revolute", 0, R(1, 5), R(3, 10), R(5588, 1000) * DEG),
            ("fixed", R(-5588, 1000) * DEG, R(1, 10), R(1, 4), 0)]       # the end point off the last axis
    robot = robot_from(rows, convention)
    rng = random.Random(3)
    for _ in range(100):                         # a configuration well away from singularities
        q = [round(rng.uniform(-3, 3), 3) for _ in range(3)]
        sigma = np.linalg.svd(numeric_jacobian(float_rows(rows), convention, q)[:3], compute_uv=False)
        if sigma.min() > 0.05 * sigma.max():
            break
    else:
        pytest.fail("no regular configuration found")
    config = tuple(zip(robot.joint_variables, [sympy.Rational(str(x)) for x in q]))
    y = sympy.ImmutableMatrix([sympy.Rational(1, 10), -sympy.Rational(1, 5), sympy.Rational(1, 20)])
    d = solve(make_problem("t", "t.yaml", robot, "inverse", configuration=config, rows=("vx", "vy", "vz"),
                      cartesian_velocity=y))
    qd = np.array(d.quantity("joint_rates").value, dtype=float).ravel()
    J = numeric_jacobian(float_rows(rows), convention, q)[:3]
    assert str(d.result.method) == "inverse"
    np.testing.assert_allclose(J @ qd, np.array(y, dtype=float).ravel(), atol=1e-7)
    s = solve(make_problem("t", "t.yaml", robot, "singularity", configuration=config, rows=("vx", "vy", "vz")))
    sigma = np.linalg.svd(J, compute_uv=False)
    assert s.result.conditioning.sigma_min == pytest.approx(sigma.min(), rel=1e-6)


def test_expansion_reuses_the_polynomial_the_ring_keeps_for_a_part():
    from kinsolve.symbolic.normal import trig_terms
    from kinsolve.symbolic.ring import Ring
    t = sympy.Symbol("theta1")
    a = ConstantAngle("alpha1", sympy.pi / 7)
    part = sympy.cos(a) * sympy.sin(t) + sympy.Rational(1, 2)
    ring = Ring()
    ring.cache[part] = ring.from_terms([(sympy.Integer(1), {sympy.sin(t): 1, sympy.cos(a): 1}),
                                        (sympy.Rational(1, 2), {})])
    got = trig_terms(sympy.sqrt(2) / 2 * part * sympy.cos(t), ring)
    flat = sympy.Add(*(c * sympy.Mul(*(b ** e for b, e in f.items())) for c, f in got))
    assert sympy.expand(flat - sympy.sqrt(2) / 2 * part * sympy.cos(t)) == 0
    assert got == trig_terms(sympy.sqrt(2) / 2 * part * sympy.cos(t))


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_a_measure_or_inverse_too_large_gives_way_to_the_numbers_with_a_note(convention, monkeypatch):
    """When the symbolic det or J⁻¹ of an arm with constant angles does not finish in its time
    (here: no time at all), the configuration is still analysed and solved, numerically, and the
    output says why the symbolic part is missing -- it never pretends there is no singularity."""
    import kinsolve.kinematics.singular as singular
    import kinsolve.symbolic.intermediates as intermediates
    from tests.conftest import note_texts, result_json
    monkeypatch.setattr(singular, "MEASURE_SECONDS", 0.0)       # the singularity's and the inverse's budget
    monkeypatch.setattr(intermediates, "LIMIT", 10 ** 9)    # J written out: the timed attempt, not the u's, decides
    R = sympy.Rational
    rows = [("revolute", 0, R(3, 10), R(1, 2), R(29195, 1000) * DEG),
            ("revolute", 0, R(1, 10), R(2, 5), R(-98488, 1000) * DEG),
            ("revolute", 0, R(1, 5), R(3, 10), 0),
            ("fixed", 0, R(1, 10), R(1, 4), 0)]          # the end point off the last axis (both conventions)
    robot = robot_from(rows, convention)
    q = [0.4, -0.7, 1.1]
    config = tuple(zip(robot.joint_variables, [sympy.Rational(str(x)) for x in q]))
    J = numeric_jacobian(float_rows(rows), convention, q)[:3]
    sigma = np.linalg.svd(J, compute_uv=False)
    assert sigma.min() > 0.05 * sigma.max()                 # a regular configuration: J⁻¹ applies
    s = solve(make_problem("t", "t.yaml", robot, "singularity", configuration=config, rows=("vx", "vy", "vz")))
    data = result_json(s)
    assert "det" not in data and "factors" not in data and data["singularities"] == []
    assert data["sigma_min"] == pytest.approx(sigma.min(), rel=1e-6)
    assert any("too large to derive" in t and "not derived" in t for t in note_texts(s))
    y = sympy.ImmutableMatrix([R(1, 10), -R(1, 5), R(1, 20)])
    d = solve(make_problem("t", "t.yaml", robot, "inverse", configuration=config, rows=("vx", "vy", "vz"),
                           cartesian_velocity=y))
    assert "J_inv" not in {step.name for step in d.steps} and str(d.result.method) == "inverse"
    qd = np.array(d.quantity("joint_rates").value, dtype=float).ravel()
    np.testing.assert_allclose(J @ qd, np.array(y, dtype=float).ravel(), atol=1e-7)
    assert any("J⁻¹" in t and "solved numerically" in t for t in note_texts(d))
