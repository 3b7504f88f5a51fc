"""Numbers as the file writes them, units where it names them, one notation for every symbol.

A file that writes its numbers as decimals (0.325, 0.05) gets its results' terminating fractions as
decimals too (0.325·θ̇₁·s2, never 13·θ̇₁·s2/40); one that writes fractions keeps them.  With
``units: SI`` every given and every value at the configuration carries its unit -- τ in N·m at a
revolute joint and in N at a prismatic one.  The expected texts below come from the files' own
numbers and from the rules of docs/conventions.md, not from kinsolve's output.
"""
from __future__ import annotations

import json
import random
import re

import pytest
import sympy
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.present.notation import decimal, latex, text

SCARA = """title: SCARA — velocities at given joint rates
robot: scara
task: velocity
{units}configuration: {{theta1: 30 deg, theta2: 45 deg, d3: 0.1, theta4: 20 deg}}
joint_velocities: {{dtheta1: 0.5, dtheta2: -0.2, dd3: 0.05, dtheta4: 0.1}}
"""
STANFORD = """title: Stanford arm — loads
robot: stanford
task: statics
units: SI
configuration: {theta1: 30 deg, theta2: 60 deg, d3: 0.5, theta4: 20 deg, theta5: 45 deg, theta6: -30 deg}
wrench: {frame: 6, force: [1, 2, 3], moment: [0.1, 0.2, 0.3]}
"""
FRACTIONS = """title: a planar arm written in fractions
robot:
  convention: standard
  links:
    - {joint: revolute, theta: theta1, d: 0, a: 1/2, alpha: 0}
    - {joint: revolute, theta: theta2, d: 0, a: 3/4, alpha: 0}
task: velocity
"""


def _run(tmp_path, text_: str, *args: str):
    path = tmp_path / "p.yaml"
    path.write_text(text_, encoding="utf-8")
    return CliRunner().invoke(app, [*args, str(path)], env={"COLUMNS": "120"})


def test_a_decimal_robot_shows_its_results_in_decimals(tmp_path):
    out = _run(tmp_path, SCARA.format(units=""), "velocity", "--no-steps").output
    assert "0.325·θ̇₁" in out and "0.275·" in out            # a₁ = 0.325, a₂ = 0.275 of the table
    assert not re.search(r"\d/40\b|/40\b", out)              # 13/40, 11/40: the same numbers as fractions
    report = _run(tmp_path, SCARA.format(units=""), "report", "--stdout").output
    assert r"d_{3} = 0.1" in report and r"\dot{d}_{3} = 0.05" in report and r"\frac{1}{20}" not in report
    assert r"\frac{13" not in report


def test_a_robot_written_in_fractions_keeps_its_fractions(tmp_path):
    out = _run(tmp_path, FRACTIONS, "velocity", "--no-steps").output
    assert "/2" in out and "/4" in out and "0.5" not in out and "0.75" not in out


def test_a_terminating_fraction_is_the_decimal_that_gives_it_back():
    rng = random.Random(1)
    for _ in range(200):
        value = sympy.Rational(rng.randint(-10 ** 6, 10 ** 6), 2 ** rng.randint(0, 6) * 5 ** rng.randint(0, 6))
        shown = decimal(value)
        assert shown is None if value.is_Integer else sympy.Rational(shown) == value


def test_the_json_expressions_stay_exact(tmp_path):
    data = json.loads(_run(tmp_path, SCARA.format(units=""), "velocity", "--json").output)
    v = [sympy.sympify(x) for x in data["result"]["v"]["expression"]]
    assert any(sympy.Rational(13, 40) in e.atoms(sympy.Rational) for e in v)


def test_with_units_every_given_and_result_carries_its_unit(tmp_path):
    terminal = _run(tmp_path, SCARA.format(units="units: SI\n"), "velocity", "--no-steps").output
    assert re.search(r"-?0\.2 rad/s", terminal) and re.search(r"0\.05 m/s", terminal)
    report = _run(tmp_path, SCARA.format(units="units: SI\n"), "report", "--stdout").output
    given = report.split("## Given", 1)[1].split("## Notation", 1)[0]
    assert r"$d_i$ (m)" in given and r"$a_i$ (m)" in given
    assert r"d_{3} = 0.1\,\mathrm{m}" in given
    for rate, unit in ((r"\dot{\theta}_{1} = 0.5", "rad/s"), (r"\dot{d}_{3} = 0.05", "m/s")):
        assert f"{rate}\\,\\mathrm{{{unit}}}" in given
    data = json.loads(_run(tmp_path, SCARA.format(units="units: SI\n"), "velocity", "--json").output)
    assert [data["result"][k]["unit"] for k in ("omega", "v", "omega_0", "v_0")] == ["rad/s", "m/s"] * 2


def test_a_joints_load_is_in_n_m_where_it_turns_and_in_n_where_it_slides(tmp_path):
    data = json.loads(_run(tmp_path, STANFORD, "statics", "--json").output)
    assert data["result"]["tau"]["unit"] == ["N·m", "N·m", "N", "N·m", "N·m", "N·m"]   # joint 3 is prismatic
    steps = {s["name"]: s for s in data["steps"]}
    assert steps["f_5"]["unit"] == "N" and steps["n_5"]["unit"] == "N·m" and steps["tau_3"]["unit"] == "N"


def test_without_units_nothing_is_printed(tmp_path):
    data = json.loads(_run(tmp_path, STANFORD.replace("units: SI\n", ""), "statics", "--json").output)
    assert "unit" not in data["result"]["tau"] and all("unit" not in s for s in data["steps"])
    assert "N·m" not in _run(tmp_path, STANFORD.replace("units: SI\n", ""), "statics").output


@pytest.mark.parametrize("units, words", [("units: imperial\n", "unknown system of units 'imperial'"),
                                          ("units: {length: ft}\n", "unknown length unit 'ft'")])
def test_unknown_units_are_refused_naming_the_field(tmp_path, units, words):
    result = _run(tmp_path, SCARA.format(units=units), "velocity")
    assert result.exit_code == 2 and words in result.output and "units" in result.output


def test_joint_variables_print_as_the_lecture_writes_them_everywhere(tmp_path):
    """d₃ as θ₁ is written (a joint variable's number is a subscript), ⁰J for the Jacobian in frame 0,
    an inline robot named as such; in ASCII the names a file writes (d3, theta1), and indices of kinds
    (θᵢ) with an underscore."""
    from kinsolve.io.problems import load_problem
    path = tmp_path / "p.yaml"
    path.write_text(SCARA.format(units=""), encoding="utf-8")
    robot = load_problem(path).robot
    d3 = robot.joint_variables[2]
    assert text(d3, robot) == "d₃" and latex(d3, robot) == "d_{3}" and text(sympy.Symbol("l1"), robot) == "l1"
    header = _run(tmp_path, SCARA.format(units=""), "velocity", "--no-steps").output
    assert "d₃ = 0.1" in header and "θ₁ = 30°" in header
    singular = _run(tmp_path, FRACTIONS.replace("task: velocity", "task: singularity"), "singularity").output
    assert "of ⁰J" in singular and "an inline robot" in singular and "inline (inline)" not in singular
    from kinsolve.present.notation import ascii_notation
    assert ascii_notation("θᵢ, dᵢ, d₃, θ₁, ḋ₃") == "theta_i, d_i, d3, theta1, dd3"


@pytest.mark.parametrize("joints", [4, 12])
def test_an_abbreviation_reads_back_as_the_sum_it_abbreviates(joints):
    """s23 is sin(θ2 + θ3) on an arm of fewer than ten joints; on one with a joint numbered 10 or more
    the joints of a sum are separated (s1_10, LaTeX s_{1,10}) and s12 is sin θ12 -- never misread."""
    from kinsolve.io.expressions import parse_expression
    angles = {i: sympy.Symbol(f"theta{i}") for i in range(1, joints + 1)}
    names = {s.name: s for s in angles.values()}
    rng = random.Random(joints)
    for _ in range(60):
        picked = rng.sample(sorted(angles), rng.randint(1, 3))
        expr = rng.choice([sympy.sin, sympy.cos])(sum(angles[j] for j in picked))
        shown = text(expr, angles)
        assert sympy.simplify(parse_expression(shown, names, joint_angles=angles) - expr) == 0, shown
        assert re.fullmatch(r"[sc]\d+(_\d+)*", shown) and ("_" in shown) == (joints >= 10 and len(picked) > 1)


def test_latex_keeps_a_constant_angles_subscript_and_separates_joints_numbered_ten():
    """A constant angle's sine is s_{\\alpha_{1}} (the atom's own subscript kept), a sum of joints 1 and
    10 is s_{1,10}; the inverse functions are written as the lecture writes them, arccos and \\arccos."""
    from kinsolve.symbolic.constants import ConstantAngle
    alpha = ConstantAngle("alpha1", sympy.Rational(-5839, 36000) * sympy.pi)
    assert latex(sympy.sin(alpha), {1: sympy.Symbol("theta1")}) == r"s_{\alpha_{1}}"
    angles = {i: sympy.Symbol(f"theta{i}") for i in range(1, 11)}
    assert latex(sympy.sin(angles[1] + angles[10]), angles) == "s_{1,10}"
    l1, l3 = sympy.symbols("l1 l3")
    assert text(sympy.acos(-l1 / l3)) == "arccos(-l1/l3)" and latex(sympy.asin(l1)).startswith(r"\arcsin")


def test_the_bundled_sheets_scara_shows_decimals_units_and_its_column(tmp_path):
    """Sheet 05, problem 3: joint rates given as decimals and ``units: SI``: the table's a₁ = 0.325 and the
    rate ḋ₃ = 0.05 stay decimals in the givens, the steps and the results, every given and every value at
    the configuration has its unit, and the picture draws the SCARA's column (0.387 up the base z axis
    before the first link)."""
    from kinsolve.app.pipeline import solve_file
    from kinsolve.app.report import build_report
    from kinsolve.present.scene import arm_scene
    from tests.conftest import ROOT
    path = ROOT / "problems/sheet05.yaml"
    report = build_report(path, tmp_path, pictures=False).markdown
    part = report.split("## Problem 3", 1)[1]
    given = part.split("### Given", 1)[1].split("### Notation", 1)[0]
    assert r"\dot{d}_{3} = 0.05\,\mathrm{m/s}" in given and r"$a_i$ (m)" in given and "| $0.325$ |" in given
    assert "0.325" in part.split("### Solution", 1)[-1] and r"\frac{13" not in part and r"\frac{1}{20}" not in part
    for block in re.findall(r"At the configuration:\n\n\$\$\n(.*?)\n\$\$", part, re.S):
        assert r"\mathrm{" in block, block
    scara = [s for s in solve_file(path) if s.problem.part == "3"][0].derivation
    column = arm_scene(scara).stick[1]                      # e₁: the column's top, above the base origin
    assert column == pytest.approx((0.0, 0.0, 0.387), abs=1e-9)
