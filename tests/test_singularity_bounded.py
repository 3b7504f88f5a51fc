"""Singularity analyses that end, and singular sets that exist.

Every symbolic part of the analysis has a time of its own and gives way to the numbers; a
factor of the rank measure without a real zero is reported as such, never as a singular set;
numeric lost directions keep their digits. The references are independent: numpy SVDs of
finite-difference Jacobians of ``tests/conftest.py``'s forward kinematics, over dense grids.
"""
import dataclasses
import json
import random
import textwrap
from io import StringIO

import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st
from rich.console import Console
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.derivation import NoteCode
from kinsolve.derivation.ids import Unfinished
from kinsolve.io.problems import load_problem
from kinsolve.kinematics import singular
from kinsolve.kinematics.zeros import Outcome, search, trig_form
from kinsolve.present.notation import number, text
from kinsolve.present.terminal import render_terminal
from kinsolve.solvers.registry import make_problem, solve
from kinsolve.symbolic.floats import exact_float
from tests.conftest import ROOT, float_rows, note_texts, numeric_jacobian, result_json, robot_from

# A symbolic part given up inside a finalizer (a garbage-collector callback during sympy's work)
# is dropped by Python with a warning and stopped 50 ms later (kinsolve/symbolic/deadline.py); not a failure.
pytestmark = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
runner = CliRunner()
DEG = np.pi / 180


def _arm_file(tmp_path, a: str, theta: str = "0", alpha2: str = "0") -> str:
    """The spatial 2R arm with a fixed end row: twist 90° on row 1, the fixed row's a and theta."""
    path = tmp_path / "arm.yaml"
    path.write_text(textwrap.dedent(f"""\
        title: 2R with a fixed end row
        robot:
          convention: standard
          links:
            - {{joint: revolute, theta: theta1, d: 0, a: 1, alpha: 90 deg}}
            - {{joint: revolute, theta: theta2, d: 0, a: 1, alpha: {alpha2}}}
            - {{joint: fixed, theta: {theta}, d: 0, a: {a}, alpha: 0}}
        task: singularity
        configuration: {{theta1: 30 deg, theta2: 40 deg}}
        """))
    return str(path)


def _rows(a: float, theta: float = 0.0, alpha2: float = 0.0):
    return [("revolute", 0.0, 0.0, 1.0, np.pi / 2), ("revolute", 0.0, 0.0, 1.0, alpha2), ("fixed", theta, 0.0, a, 0.0)]


def _sigma_min_over_a_grid(rows, n: int = 61) -> float:
    """The smallest σ_min of the 6x2 base Jacobian over a grid of one turn of both joints."""
    turn = np.linspace(-np.pi, np.pi, n)
    return min(np.linalg.svd(numeric_jacobian(rows, "standard", [t1, t2]), compute_uv=False).min()
               for t1 in turn[::6] for t2 in turn)


# --- the analysis ends, with the numbers and a note ------------------------------------------------

def test_a_closed_form_that_does_not_finish_gives_way_to_the_numbers(tmp_path):
    """The measure has a factor quadratic in c2 with √3 in it: solveset on it runs for many minutes.
    It is given up after its time, the factor is decided numerically (it has no real zero: the arm
    never loses rank, σ_min > 1 on a dense grid), and the configuration is analysed."""
    path = _arm_file(tmp_path, "-sqrt(3)/4")
    d = solve(load_problem(path))
    codes = {n.code: n for n in d.notes}
    assert (Unfinished.CLOSED_FORM, d.result.never_zero[0].factor) in codes[NoteCode.UNFINISHED]["parts"]
    assert NoteCode.NEVER_ZERO in codes and NoteCode.NO_SINGULARITY in codes
    assert NoteCode.PARAMETER_SINGULAR not in codes          # 8√3 - 35 is a number in front, no condition
    assert d.result.det is not None and d.result.singularities == ()
    rows = _rows(-np.sqrt(3) / 4)
    assert _sigma_min_over_a_grid(rows) > 1.0
    sigma = np.linalg.svd(numeric_jacobian(rows, "standard", [30 * DEG, 40 * DEG]), compute_uv=False)
    c = d.result.conditioning
    assert c.rank == 2 and c.sigma_min == pytest.approx(sigma.min(), rel=1e-6)
    assert c.sigma_max == pytest.approx(sigma.max(), rel=1e-6)
    out = StringIO()
    render_terminal(d, Console(file=out, width=100, color_system=None))
    shown = out.getvalue()
    assert "rank" in shown and "2 of 2" in shown and "not finished within" in shown
    assert number(sigma.min()) in shown


def test_a_measure_without_constant_angles_that_takes_too_long_is_analysed_numerically(monkeypatch):
    """A measure (or J⁻¹) that does not finish in its time -- here none at all -- leaves the
    configuration to the numbers, with a note that does not blame constant angles."""
    monkeypatch.setattr(singular, "EXACT_MEASURE_SECONDS", 0.0)
    rows = [("revolute", 0, 0, sympy.Rational(4, 5), 0), ("revolute", 0, 0, sympy.Rational(3, 5), 0)]
    robot = robot_from(rows, "standard")
    q = [0.4, 1.3]
    config = tuple(zip(robot.joint_variables, [sympy.Rational(str(x)) for x in q]))
    d = solve(make_problem("t", "t.yaml", robot, "singularity", configuration=config, rows=("vx", "vy")))
    J = numeric_jacobian(float_rows(rows), "standard", q)[:2]
    assert d.result.det is None and d.result.conditioning.sigma_min == pytest.approx(
        np.linalg.svd(J, compute_uv=False).min(), rel=1e-6)
    words = note_texts(d)
    assert any("too large to derive" in t and "constant angles" not in t for t in words)
    y = sympy.ImmutableMatrix([sympy.Rational(1, 10), -sympy.Rational(1, 5)])
    inverse = solve(make_problem("t", "t.yaml", robot, "inverse", configuration=config, rows=("vx", "vy"),
                                 cartesian_velocity=y))
    assert "J_inv" not in {s.name for s in inverse.steps}
    qd = np.array(inverse.quantity("joint_rates").value, dtype=float).ravel()
    np.testing.assert_allclose(J @ qd, [0.1, -0.2], atol=1e-9)


def test_factors_and_closed_forms_out_of_time_are_found_numerically_and_named(monkeypatch):
    """With no time for the symbolic parts, the lecture's planar arm still has its singular
    set sin θ2 = 0 (split from a1·a2·s2, not factored), found numerically and verified, and the
    note names each part that was not finished -- the set's symbolic lost direction too (a row of
    adj J), which is then numeric."""
    monkeypatch.setattr(singular, "PART_SECONDS", 0.0)
    d = solve(load_problem(ROOT / "problems/planar_2r_singularity.yaml"))
    note = next(n for n in d.notes if n.code is NoteCode.UNFINISHED)
    assert {part for part, _ in note["parts"]} == {Unfinished.FACTORS, Unfinished.CLOSED_FORM, Unfinished.DIRECTION}
    (item,) = d.result.singularities
    assert item.verified and item.fixed == () and item.factor.has(d.robot.joint_variables[1])
    assert any("not finished within 0 s" in t for t in note_texts(d))


# --- no singular set that does not exist --------------------------------------------------------

def test_a_condition_without_a_real_solution_is_no_singular_set(tmp_path):
    """a = -0.433 at 90° on the fixed row: det(JᵀJ) has a factor quadratic in s2, c2 that keeps
    its sign -- σ_min stays near 1 or above over every turn (numpy SVD of the finite-difference
    Jacobian), and the factor's own minimum lies within the bounds the result gives."""
    path = _arm_file(tmp_path, "-0.433", theta="90 deg")
    result = runner.invoke(app, ["singularity", path, "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    meta = data["result"]
    assert meta["singularities"] == [] and len(meta["never_zero"]) == 1
    (none,) = meta["never_zero"]
    assert none["factor"] in meta["factors"] and 0 < none["lower_bound"] <= none["smallest"]
    assert any(t.startswith("no configuration satisfies") for t in data["notes"])
    assert "no configuration makes the selected rows lose rank" in data["notes"]
    rows = _rows(-0.433, theta=np.pi / 2)
    assert _sigma_min_over_a_grid(rows, 121) > 0.99
    t2 = sympy.Symbol("theta2")
    f = sympy.lambdify(t2, sympy.sympify(none["factor"], locals={"theta2": t2}))
    values = np.abs(f(np.linspace(-np.pi, np.pi, 20001)))
    assert none["lower_bound"] <= values.min() <= none["smallest"] + 1e-9 * values.max()


@pytest.mark.parametrize("seed", [242, 253, 275, 280])
def test_spatial_arms_that_never_lose_rank_say_so_and_the_numbers_agree(seed):
    """Random spatial 2R arms with offsets, position rows: each factor reported without a zero
    leaves σ_min clearly positive over a grid of both joints; each reported set drops the rank."""
    rng = random.Random(seed)
    R = sympy.Rational
    rows = [("revolute", 0, R(rng.randint(-5, 5), 10), R(rng.randint(-9, 9), 10), sympy.pi * rng.choice([0, 1, -1]) / 2)
            for _ in range(2)]
    rows.append(("fixed", 0, R(rng.randint(-5, 5), 10), R(rng.randint(-9, 9), 10), 0))
    convention = rng.choice(["standard", "modified"])
    d = solve(make_problem("t", "t.yaml", robot_from(rows, convention), "singularity", rows=("vx", "vy", "vz")))
    assert d.result.never_zero and not d.result.singularities
    turn = np.linspace(-np.pi, np.pi, 73)
    smallest = min(np.linalg.svd(numeric_jacobian(float_rows(rows), convention, [a, b])[:3], compute_uv=False).min()
                   for a in turn[::8] for b in turn)
    assert smallest > 1e-3


def test_a_factor_that_only_touches_zero_is_a_singular_set():
    """1 - c2 never changes sign, and vanishes at θ2 = 0, where the planar arm is stretched: the
    analysis must find that point (not call the factor zero-free) and confirm the rank drop."""
    p = load_problem(ROOT / "problems/planar_2r_singularity.yaml")
    robot = p.robot
    t2 = robot.joint_variables[1]
    from kinsolve.kinematics.jacobian import velocity_jacobian
    from kinsolve.kinematics.taskspace import select_rows
    selection = select_rows(velocity_jacobian(robot, 0, None), ("vx", "vy"))
    found = singular.analyse(robot, None, selection, 0, [(1 - sympy.cos(t2), 1)],
                             singular.sample_values(robot, p.values))
    assert found.never_zero == () and len(found.found) == 1
    item = found.found[0]
    assert item.verified and str(item.kind) == "boundary"


# --- the zero search itself --------------------------------------------------------------------

t1, t2 = sympy.symbols("theta1 theta2")


def _search(f):
    return search(trig_form(f, sorted(f.free_symbols, key=str), {}))


def test_the_zero_search_tells_crossing_touching_and_none():
    c, s = sympy.cos, sympy.sin
    assert _search((1 - c(t2)) ** 2).outcome is Outcome.TOUCHES
    touch = _search(1 - c(t2) * c(sympy.Rational(3, 10)) - s(t2) * s(sympy.Rational(3, 10)))
    assert touch.outcome is Outcome.TOUCHES and touch.point[0] == pytest.approx(0.3, abs=1e-7)
    assert _search(1 - c(t1 - t2)).outcome is Outcome.TOUCHES
    none = _search(1 - c(t2) + sympy.Rational(1, 1000))
    assert none.outcome is Outcome.NONE and 0 < none.bound <= 1e-3 == pytest.approx(none.smallest)
    crossing = _search(s(t1) * s(t2) + c(t1) - sympy.Rational(1, 3))
    assert crossing.outcome is Outcome.CROSSES
    x1, x2 = crossing.point
    assert abs(np.sin(x1) * np.sin(x2) + np.cos(x1) - 1 / 3) < 1e-12


@settings(max_examples=60, deadline=None)
@given(st.integers(-6, 6), st.integers(-6, 6), st.integers(-6, 6), st.integers(-4, 4))
def test_no_zero_is_claimed_where_the_factor_reaches_zero(a, b, c, e):
    r"""$f = (a + b\cos\theta + c\sin\theta)^2 + e/4$: its minimum over a turn is known in closed
    form, $\max(0, |a| - \sqrt{b^2 + c^2})^2 + e/4$; NONE only when that is positive, with a bound
    below it, and never when it is zero (a touching root) or negative."""
    f = (a + b * sympy.cos(t2) + c * sympy.sin(t2)) ** 2 + sympy.Rational(e, 4)
    if f.is_number:
        return
    minimum = max(0.0, abs(a) - float(np.hypot(b, c))) ** 2 + e / 4
    found = _search(sympy.expand(f))
    if minimum > 1e-12:
        assert found.outcome is Outcome.NONE and found.bound <= minimum + 1e-12
    else:
        assert found.outcome in (Outcome.CROSSES, Outcome.TOUCHES)
        x = found.point[0]
        value = (a + b * np.cos(x) + c * np.sin(x)) ** 2 + e / 4
        assert abs(value) < 1e-6 * (1 + a * a + b * b + c * c + abs(e))


# --- numeric lost directions keep their digits ------------------------------------------------

def test_numeric_lost_directions_read_back_to_their_values():
    """PUMA 560, all six rows: each lost direction is numeric; its expression, read back, is its
    value to the last bit, a unit vector in double precision, and the same in `singularities`."""
    result = runner.invoke(app, ["singularity", str(ROOT / "problems/robots/puma560_singularity.yaml"), "--json"])
    assert result.exit_code == 0, result.output
    meta = json.loads(result.output)["result"]
    for k, item in enumerate(meta["singularities"], start=1):
        step = meta[f"singularity_{k}"]
        read = [float(sympy.sympify(e)) for e in step["expression"]]
        assert read == step["value"] == item["lost_direction"]
        assert abs(np.linalg.norm(read) - 1) < 1e-12


def test_a_computed_number_is_kept_exactly_and_shown_rounded():
    rng = np.random.default_rng(0)
    for x in rng.normal(size=200) * 10.0 ** rng.integers(-8, 4, size=200):
        e = exact_float(x)
        assert float(e) == x and float(sympy.sympify(sympy.sstr(e))) == x and float(sympy.sstr(e)) == x
        assert text(e) == number(x)


def test_damped_joint_rates_read_back_to_their_values():
    """At the planar arm's stretched configuration the rates are numeric (damped least squares)."""
    p = load_problem(ROOT / "problems/planar_2r_inverse.yaml")
    t1, t2 = p.robot.joint_variables
    d = solve(dataclasses.replace(p, configuration=((t1, sympy.pi / 6), (t2, sympy.Integer(0)))))
    rates = result_json(d)["joint_rates"]
    assert str(result_json(d)["method"]) == "damped least squares"
    assert [float(sympy.sympify(e)) for e in rates["expression"]] == rates["value"]
