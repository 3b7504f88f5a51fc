"""The answer key (``expected:``) on the checking core: the same rules, tolerance and points as grading."""
from __future__ import annotations

import pytest
from typer.testing import CliRunner

from kinsolve.checking.answer_key import check_answers
from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.model.problem import DEFAULT_TOLERANCE
from kinsolve.solvers.registry import solve
from tests.conftest import LIBRARY, ROOT

JACOBIAN = """title: Planar 2R, a key to check
robot: planar_2r
task: jacobian
frame: 0
expected:
  J:
    - [-s1*a1 - s12*a2, -s12*a2]
    - [{entry}, c12*a2]
    - [0, 0]
    - [0, 0]
    - [0, 0]
    - [1, 1]
"""


def _check(tmp_path, entry: str, text: str = JACOBIAN):
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "p.yaml").write_text(text.replace("{entry}", entry))
    problem = load_problem(tmp_path / "p.yaml")
    (check,) = check_answers(problem, solve(problem))
    return check


HALF_ANGLE = "a2*(1 - 2*sin((theta1 + theta2)/2)^2)"      # c12*a2 outside the exact test


@pytest.mark.parametrize("entry, passed, reason, detail", [
    ("c1*a1 + c12*a2", True, "exact", "matches"),
    ("c1*a1 + s12*a2", False, "differs", "entry 3: formula differs"),
    # within the tolerance at every random point, but the exact test proves it is another formula
    ("c1*a1 + c12*a2 + 1e-4*a1", False, "differs",
     "entry 3: agrees within tolerance at the random points, but is not the expected formula (checked exactly)"),
    # rounded coefficients; a coefficient below the absolute tolerance
    ("c1*a1 + 1.0004*c12*a2", True, "numeric", "matches (entry 3: equal within tolerance)"),
    ("c1*a1 + c12*a2 + 1e-7*a1", True, "numeric", "matches (entry 3: equal within tolerance)"),
    ("c1*a1 + " + HALF_ANGLE, True, "unconfirmed", "matches (entry 3: equal at the random points; the exact "
     "check did not finish, so this is not confirmed)"),
    ("c1*a1 + a1/100 + " + HALF_ANGLE, False, "differs", "entry 3: formula differs"),
])
def test_a_formula_in_a_key_is_checked_by_the_core_rules(tmp_path, entry, passed, reason, detail):
    check = _check(tmp_path, entry)
    assert (check.passed, check.reason, check.detail) == (passed, reason, detail)
    assert check.mismatches == (() if passed else ((1, 0),))


def test_a_number_for_a_symbolic_result_needs_a_configuration(tmp_path):
    check = _check(tmp_path, "1.5")
    assert (check.passed, check.reason) == (False, "formula_expected")
    assert check.detail == "entry 3: the result is symbolic here (no configuration); the key gives a number"
    with_configuration = JACOBIAN.replace("frame: 0\n", "frame: 0\nconfiguration: {theta1: 0, theta2: 0}\n"
                                          "parameters: {a1: 1, a2: 0.5}\n")
    check = _check(tmp_path, "1.5", with_configuration)
    assert (check.passed, check.reason) == (True, "at_configuration")
    check = _check(tmp_path, "1.51", with_configuration)
    assert (check.passed, check.detail) == (False, "entry 3: 1.51 ≠ 1.5")


def test_a_key_of_the_wrong_shape_is_bad_input(tmp_path):
    (tmp_path / "robots.yaml").write_text((LIBRARY).read_text())
    (tmp_path / "p.yaml").write_text(JACOBIAN.replace("{entry}", "c1*a1 + c12*a2").replace("    - [1, 1]\n", ""))
    result = CliRunner().invoke(app, ["jacobian", str(tmp_path / "p.yaml")])
    assert result.exit_code == 2
    assert "expected a 6x2 matrix, got a 5x2 matrix" in result.output and "Traceback" not in result.output


def test_answer_keys_and_sheets_share_one_default_tolerance(tmp_path):
    from kinsolve.grading.sheet import load_sheet
    problem = load_problem(ROOT / "problems/planar_2r_statics.yaml")
    assert problem.tolerance == DEFAULT_TOLERANCE
    (tmp_path / "sheet.yaml").write_text(f"title: S\nproblems:\n  q:\n    file: {ROOT / 'problems/p02.yaml'}\n"
                                         "    items: {J: {points: 1}}\n")
    (item,) = load_sheet(tmp_path / "sheet.yaml").problems[0].items
    assert item.tolerance == DEFAULT_TOLERANCE


@pytest.mark.parametrize("file", ["p01.yaml", "p02.yaml", "planar_2r_inverse.yaml", "planar_2r_velocity.yaml",
                                  "tum_3r_fk.yaml"])
def test_the_bundled_keys_are_confirmed_exactly_or_as_numbers(file):
    problem = load_problem(ROOT / "problems" / file)
    checks = check_answers(problem, solve(problem))
    assert checks and all(c.passed and c.detail == "matches" for c in checks), [(c.name, c.detail) for c in checks]
    assert {c.reason for c in checks} <= {"exact", "number", "at_configuration"}


@pytest.mark.parametrize("entry, passed, reason", [("c1*a1 + c12*a2", True, "exact"),
                                                   ("c1*a1 + 1.0004*c12*a2", True, "numeric"),
                                                   ("c1*a1 + s12*a2", False, "differs")])
def test_the_json_output_shows_each_checks_reason(tmp_path, entry, passed, reason):
    import json
    (tmp_path / "robots.yaml").write_text(LIBRARY.read_text())
    (tmp_path / "p.yaml").write_text(JACOBIAN.replace("{entry}", entry))
    result = CliRunner().invoke(app, ["jacobian", str(tmp_path / "p.yaml"), "--json", "--no-steps"])
    assert result.exit_code == (0 if passed else 1), result.output
    (check,) = json.loads(result.stdout)["checks"]
    assert (check["name"], check["passed"], check["reason"]) == ("J", passed, reason)


def test_a_skipped_check_has_no_reason_in_the_json_output():
    import json
    result = CliRunner().invoke(app, ["jacobian", str(ROOT / "problems" / "p02.yaml"), "--method", "geometric",
                                      "--json", "--no-steps"])
    assert result.exit_code == 0, result.output
    checks = json.loads(result.stdout)["checks"]
    skipped = [c for c in checks if c.get("skipped")]
    assert skipped and all("reason" not in c for c in skipped)
    assert all(c["reason"] for c in checks if not c.get("skipped"))
