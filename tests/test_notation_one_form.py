"""One symbol for one quantity in the terminal, JSON and Markdown; rates with subscripts in
expressions as in formulas; values a file writes as decimals shown as those decimals."""
from __future__ import annotations

import json
import re

from typer.testing import CliRunner

from kinsolve.cli.commands import app
from tests.conftest import ROOT

runner = CliRunner()
# a rotation or transform written the other way round: ³R₄, ⁰T₄
SUPER_LETTER_SUB = re.compile(r"[⁰¹²³⁴⁵⁶⁷⁸⁹][RT][₀₁₂₃₄₅₆₇₈₉]")


def run(*args):
    result = runner.invoke(app, [str(a) for a in args], env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    return result.output


def test_a_rotation_has_one_symbol_in_the_terminal_json_and_markdown():
    p01 = ROOT / "problems/p01.yaml"
    terminal = run("statics", p01)
    assert "³f₃ = ³₄R·⁴f₄" in terminal and not SUPER_LETTER_SUB.search(terminal)
    steps = {s["name"]: s for s in json.loads(run("statics", p01, "--json"))["steps"]}
    assert steps["f_3"]["formula"] == r"{}^{3}f_{3} = {}^{3}_{4}R\,{}^{4}f_{4}"
    markdown = run("report", p01, "--stdout")
    assert r"{}^{3}_{4}R\,{}^{4}f_{4}" in markdown
    assert "⁰₄T" in run("fk", ROOT / "problems/tum_3r_fk.yaml")


def test_joint_rates_have_subscripts_in_expressions_as_in_formulas():
    out = run("velocity", ROOT / "problems/planar_2r_velocity.yaml")
    assert "¹ω₂ = ¹ω₁ + θ̇₂·¹ẑ₁" in out                   # the formula
    assert "a1·θ̇₁·c2 + a2·(θ̇₁ + θ̇₂)" in out              # an expression
    assert not re.search(r"θ̇\d", out)


def test_values_written_as_decimals_are_shown_as_those_decimals():
    puma = run("jacobian", ROOT / "problems/robots/puma560_jacobian.yaml", "--method", "geometric", "--no-steps")
    assert "a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318" in puma
    assert "/5000" not in puma and "/10000" not in puma
    planar = ROOT / "problems/robots/planar_3r_jacobian.yaml"
    assert "a1 = 1, a2 = 0.8, a3 = 0.5" in run("jacobian", planar, "--method", "geometric", "--no-steps")
    markdown = run("report", planar, "--stdout")
    assert "a_{2} = 0.8" in markdown and r"a_{2} = \frac{4}{5}" not in markdown
