"""The answer key (``expected:``) on the checking core: the same rules, tolerance and points as grading."""
from __future__ import annotations

import pytest
from typer.testing import CliRunner

from kinsolve.checking.answer_key import check_answers
from kinsolve.cli.commands import app
from kinsolve.io.problems import load_problem
from kinsolve.model.problem import DEFAULT_TOLERANCE
from kinsolve.present.labels import check_detail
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


def check_robot(tmp_path):
    return load_problem(tmp_path / "p.yaml").robot


HALF_ANGLE = "a2*(1 - 2*sin((theta1 + theta2)/2)^2)"      # c12*a2 outside the exact test


@pytest.mark.parametrize("entry, passed, reason, detail", [
    ("c1*a1 + c12*a2", True, "exact", "matches"),
    ("c1*a1 + s12*a2", False, "differs",
     "row 2, column 1: formula differs: expected a1·c1 + a2·s12, got a1·c1 + a2·c12"),
    # within the tolerance at every random point, but the exact test proves it is another formula
    ("c1*a1 + c12*a2 + 1e-4*a1", False, "differs",
     "row 2, column 1: agrees within tolerance at the random points, but is not the expected formula (checked "
     "exactly): expected a1·c1 + a1/10000 + a2·c12, got a1·c1 + a2·c12"),
    # rounded coefficients; a coefficient below the absolute tolerance
    ("c1*a1 + 1.0004*c12*a2", True, "numeric", "matches (row 2, column 1: equal within tolerance)"),
    ("c1*a1 + c12*a2 + 1e-7*a1", True, "numeric", "matches (row 2, column 1: equal within tolerance)"),
    # equal at the points, not settled exactly, and with a form the derived formula does not have: for a person
    ("c1*a1 + " + HALF_ANGLE, False, "unsettled", "row 2, column 1: agrees at the random points, but uses a half "
     "angle (or another angle the exact check cannot expand), which the expected formula does not, and the exact "
     "check cannot settle it: expected a1·c1 + a2·(1 - 2·sin(θ₁/2 + θ₂/2)^2), got a1·c1 + a2·c12"),
    ("c1*a1 + a1/100 + " + HALF_ANGLE, False, "differs", "row 2, column 1: formula differs: expected "
     "a1·c1 + a1/100 + a2·(1 - 2·sin(θ₁/2 + θ₂/2)^2), got a1·c1 + a2·c12"),
])
def test_a_formula_in_a_key_is_checked_by_the_core_rules(tmp_path, entry, passed, reason, detail):
    check = _check(tmp_path, entry)
    assert (check.passed, check.reason, check_detail(check, check_robot(tmp_path))) == (passed, reason, detail)
    assert check.mismatches == (() if passed else ((1, 0),))


def test_a_key_that_is_not_real_is_wrong_also_within_tolerance(tmp_path):
    check = _check(tmp_path, "c1*a1 + c12*a2 + 1e-4*a1*sqrt(-1)")     # an imaginary part above 1e-6
    assert (check.passed, check.reason, check.mismatches) == (False, "not_real", ((1, 0),))
    detail = check_detail(check, check_robot(tmp_path))
    assert detail.startswith("row 2, column 1: not a real number at the random points: expected ")
    assert detail.endswith(", got a1·c1 + a2·c12")
    # below the tolerance it is not "not real"; but sqrt(-1) is a form the derived formula lacks: for a person
    assert _check(tmp_path, "c1*a1 + c12*a2 + 1e-9*a1*sqrt(-1)").reason == "unsettled"


def test_a_number_for_a_symbolic_result_needs_a_configuration(tmp_path):
    check = _check(tmp_path, "1.5")
    assert (check.passed, check.reason) == (False, "formula_expected")
    assert check_detail(check, check_robot(tmp_path)) == (
        "row 2, column 1: expected 1.5, a number, but the result is a formula here (no configuration to "
        "evaluate it at): got a1·c1 + a2·c12")
    with_configuration = JACOBIAN.replace("frame: 0\n", "frame: 0\nconfiguration: {theta1: 0, theta2: 0}\n"
                                          "parameters: {a1: 1, a2: 0.5}\n")
    check = _check(tmp_path, "1.5", with_configuration)
    assert (check.passed, check.reason) == (True, "at_configuration")
    check = _check(tmp_path, "1.51", with_configuration)
    assert (check.passed, check_detail(check, check_robot(tmp_path))) == (
        False, "row 2, column 1: expected 1.51, got 1.5 (the value of a1·c1 + a2·c12 at the configuration)")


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
                                  "tum_3r_fk.yaml", "craig_two_link_dynamics.yaml", "planar_2r_gravity.yaml"])
def test_the_bundled_keys_are_confirmed_exactly_or_as_numbers(file):
    problem = load_problem(ROOT / "problems" / file)
    checks = check_answers(problem, solve(problem))
    assert checks and all(c.passed and check_detail(c) == "matches" for c in checks), checks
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


def test_an_exact_zero_in_a_key_is_a_formula_not_a_number(tmp_path):
    check = _check(tmp_path, "0")
    assert (check.passed, check.reason, check.mismatches) == (False, "differs", ((1, 0),))
    detail = check_detail(check, check_robot(tmp_path))
    assert detail == "row 2, column 1: formula differs: expected 0, got a1·c1 + a2·c12"
    assert "number" not in detail


def _jacobian(*args):
    return CliRunner().invoke(app, ["jacobian", str(ROOT / "problems/p02.yaml"), *args])


def _details(result) -> dict:
    import json
    return {c["name"]: (c["passed"], c.get("skipped", False), c["detail"]) for c in json.loads(result.output)["checks"]}


def test_the_readme_command_with_another_frame_skips_the_key_of_frame_4_and_exits_0():
    result = _jacobian("--frame", "0", "--method", "geometric")
    assert result.exit_code == 0, result.output
    assert "MISMATCH" not in result.output
    checks = _details(_jacobian("--frame", "0", "--method", "geometric", "--json"))
    assert checks["J"] == (True, True, "not checked: the key answers the file's question (frame 4); "
                                       "--frame 0 asks for another quantity")
    assert checks["omega_4"] == (True, True, "not checked: not derived with --method geometric")


def test_quantities_another_frame_leaves_as_they_are_are_still_checked():
    """⁴ω₄ and ⁴v₄ of the velocity propagation do not depend on the frame J is asked in; ⁰J and
    τ = ⁰Jᵀ·(F, N) for a wrench given in frame 0 do."""
    checks = _details(_jacobian("--frame", "0", "--json"))
    assert checks["omega_4"] == checks["v_4"] == (True, False, "matches")
    assert checks["J"][1] and checks["tau"][1]
    assert checks["tau"][2].endswith("--frame 0 asks for another quantity")
    # the file's own frame asked again: the whole key applies
    assert all(v == (True, False, "matches") for v in _details(_jacobian("--frame", "4", "--json")).values())


def _wrong_key_by_one_method(tmp_path):
    """p02 with a wrong key entry (row 6, column 3: 0 for 1), solved by the geometric method alone."""
    (tmp_path / "robots.yaml").write_text(LIBRARY.read_text())
    text = (ROOT / "problems/p02.yaml").read_text().replace("[0,                           1,          1]",
                                                            "[0,                           1,          0]")
    (tmp_path / "p.yaml").write_text(text)
    return CliRunner().invoke(app, ["jacobian", str(tmp_path / "p.yaml"), "--method", "geometric", "--json"])


def test_a_wrong_key_under_a_method_option_is_still_a_mismatch_named_by_row_and_column(tmp_path):
    result = _wrong_key_by_one_method(tmp_path)
    assert result.exit_code == 1
    assert _details(result)["J"] == (False, False, "row 6, column 3: expected 0, got 1")
    solved = CliRunner().invoke(app, ["solve", str(tmp_path / "p.yaml")])
    assert solved.exit_code == 1 and "p.yaml: J: MISMATCH: row 6, column 3: expected 0, got 1" in solved.output


def test_a_file_of_another_task_names_why_its_key_is_not_checked():
    result = CliRunner().invoke(app, ["singularity", str(ROOT / "problems/p02.yaml"), "--json"])
    assert result.exit_code == 0, result.output
    assert set(_details(result).values()) == {
        (True, True, "not checked: the key answers the file's task (jacobian), not this command's")}


def test_other_rows_change_the_question_and_the_same_rows_do_not():
    singularity = str(ROOT / "problems/planar_2r_singularity.yaml")
    result = CliRunner().invoke(app, ["singularity", singularity, "--rows", "vx,wz", "--json"])
    assert result.exit_code == 0, result.output
    assert _details(result)["det"] == (True, True, "not checked: the key answers the file's question (rows vx,vy); "
                                                   "--rows vx,wz asks for another quantity")
    same = CliRunner().invoke(app, ["singularity", singularity, "--rows", "vx,vy", "--json"])
    assert same.exit_code == 0 and _details(same)["det"] == (True, False, "matches")


def test_json_names_a_wrong_entry_by_row_and_column_and_a_skip_by_its_code(tmp_path):
    import json
    result = _wrong_key_by_one_method(tmp_path)
    checks = {c["name"]: c for c in json.loads(result.output)["checks"]}
    assert checks["J"]["entries"] == [{"row": 6, "column": 3, "reason": "differs", "expected": "0", "got": "1"}]
    assert checks["omega_4"]["skip"] == "not_derived" and "entries" not in checks["omega_4"]
