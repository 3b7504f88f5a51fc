"""Grading sheet 03: the example course, equivalence, partial and follow-through credit, exports.

Expected scores come from the sheet's points and the documented rules (docs/grading.md),
worked out by hand per item; follow-through answers are checked against an independent
sympy propagation written out below from the DH table, not against kinsolve's solver.
"""
from __future__ import annotations

import csv
import io
import json
import shutil
from fractions import Fraction as F
from functools import lru_cache

import pytest
import sympy
from sympy import Matrix, cos, pi, sin, sqrt
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.errors import InputError
from kinsolve.io.expressions import parse_expression
from kinsolve.grading.export import gradebook, grades_csv
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.results import CourseResult
from kinsolve.grading.run import outputs
from kinsolve.grading.runner import grade_files
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import find_submissions, parse_submission
from tests.conftest import LIBRARY, ROOT

EXAMPLES = ROOT / "examples" / "submissions"
SHEET = ROOT / "sheets" / "sheet03.yaml"
runner = CliRunner()


@lru_cache(maxsize=1)
def key():
    return prepare(load_sheet(SHEET))


@lru_cache(maxsize=1)
def course() -> CourseResult:
    files, skipped = find_submissions(EXAMPLES)
    return CourseResult(tuple(grade_files(key(), files, workers=0)), tuple(skipped))


def result(file: str):
    return next(r for r in course().results if r.file == file)


def items(file: str) -> dict:
    return {i.item: i for i in result(file).items}


# --- the example course, as docs/grading.md documents it ----------------------------------------

def test_example_course_totals():
    totals = {r.student: r.total for r in course().exported()}
    assert totals == {"alice": 22, "bob": F(64, 3), "carol": 22, "dave": F(17, 2), "erin": F(29, 6),
                      "mallory": 1}


def test_sheet_points():
    sheet = key().sheet
    assert sheet.points == 22
    assert [p.points for p in sheet.problems] == [16, 6]


def test_alice_writes_the_worked_solution_and_gets_everything_exactly():
    got = items("alice.yaml")
    assert all(i.status == "correct" for i in got.values())
    assert {i.code for i in got.values()} <= {"exact", "number", "at_configuration"}
    assert result("alice.yaml").first_wrong == ()


def test_carol_writes_other_but_equivalent_forms_and_gets_full_credit():
    got = items("carol.json")
    assert all(i.status == "correct" for i in got.values()), {k: i.detail for k, i in got.items()}
    assert got["n_3"].code == "numeric"          # 8.4853 for 6*sqrt(2): equal within tolerance
    assert got["J"].code == "exact"
    assert got["tau_value"].code == "at_configuration"


def test_dave_partial_credit_entry_by_entry():
    got = items("dave.yaml")
    # 3f3 with the wrong sign in x: 2 of 3 entries
    assert (got["f_3"].status, got["f_3"].points) == ("partial", F(2, 3))
    assert "x:" in got["f_3"].detail
    # numbers where formulas are asked: only the constant entry tau_4 = 8 counts
    assert got["tau"].points == F(1, 2) and "formula is asked" in got["tau"].detail
    # 7 - 54 instead of 7 + 54 in the tool moment's x entry: 2 of 3 entries of 2 points
    assert got["tool_moment"].points == F(4, 3) and "-47 ≠ 61" in got["tool_moment"].detail
    assert got["J"].status == "invalid" and "transposed" in got["J"].detail
    assert got["n_2"].status == "missing"
    assert [fw.item for fw in result("dave.yaml").first_wrong] == ["f_3", "J"]


def test_erin_numbers_for_formulas_and_unknown_names_are_noted():
    r = result("erin.yaml")
    got = items("erin.yaml")
    assert got["f_3"].points == F(1, 3)     # only the constant 0 entry
    assert got["n_3"].points == 0
    assert got["tool_force_z"].status == "invalid" and "unknown name 'zero'" in got["tool_force_z"].detail
    notes = " ".join(r.notes)
    assert "matrikel" in notes and "'p3'" in notes and "p1.n_9" in notes


def test_mallory_hostile_answers_are_refused_one_by_one(tmp_path):
    got = items("mallory.yaml")
    for name in ("f_3", "n_3", "f_2", "n_2", "f_1", "n_1", "tau_value", "tool_moment"):
        assert got[name].status == "invalid", name
    assert got["n_3"].code == "too_large" and got["n_2"].code == "too_deep"
    assert got["f_3"].code == "syntax" and "unexpected character" in got["f_3"].detail
    assert got["tool_force"].status == "correct"
    assert result("mallory.yaml").total == 1


def test_malformed_files_are_reported_and_the_batch_completes():
    errors = {r.file: r.error for r in course().results if r.error}
    assert set(errors) == {"broken.yaml", "empty.yaml", "latin1.yaml", "python-tag.yaml"}
    assert "invalid YAML" in errors["broken.yaml"] and "line 5" in errors["broken.yaml"]
    assert errors["empty.yaml"] == "empty file"
    assert "not UTF-8" in errors["latin1.yaml"]
    assert "python/object/apply" in errors["python-tag.yaml"]
    assert course().duplicates() == {"frank": ("frank-resubmitted.yaml", "frank.yaml")}
    assert course().skipped == ("README.txt",)
    assert [r.student for r in course().exported()] == ["alice", "bob", "carol", "dave", "erin", "mallory"]


# --- follow-through, checked against an independent propagation ---------------------------------

T1, T2, T3, T4 = sympy.symbols("theta1:5")


def _link(alpha, a, d, theta) -> Matrix:
    """Modified DH, written out: Rx(alpha) Tx(a) Rz(theta) Tz(d)."""
    ca, sa, ct, st = cos(alpha), sin(alpha), cos(theta), sin(theta)
    return Matrix([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


SHEET03_ROWS = [(0, 0, 0, T1), (0, 1, 0, T2), (pi / 4, 0, sqrt(2), T3), (0, sqrt(2), 0, T4)]


def _inward(i: int, f: Matrix, n: Matrix) -> tuple[Matrix, Matrix]:
    T = _link(*SHEET03_ROWS[i])            # (i)T(i+1), frames 0-based as rows 1..4
    R, P = T[:3, :3], T[:3, 3]
    return R * f, R * n + P.cross(R * f)


def _parse_vector(values) -> Matrix:
    names = {f"theta{k}": s for k, s in enumerate((T1, T2, T3, T4), start=1)}
    return Matrix([parse_expression(v, names, joint_angles={1: T1, 2: T2, 3: T3, 4: T4}) for v in values])


def _same(a: Matrix, b: Matrix) -> bool:
    return all(sympy.simplify(x) == 0 for x in sympy.expand_trig(a - b))


def test_bob_example_really_follows_from_his_wrong_n3():
    """The example data is right: bob's later steps are the propagation of his own 3n3."""
    import yaml
    answers = yaml.safe_load((EXAMPLES / "bob.yaml").read_text())["answers"]["p1"]
    f3, n3 = _parse_vector(answers["f_3"]), _parse_vector(answers["n_3"])
    f2, n2 = _inward(2, f3, n3)
    f1, n1 = _inward(1, f2, n2)
    assert _same(_parse_vector(answers["n_2"]), n2) and _same(_parse_vector(answers["n_1"]), n1)
    assert _same(_parse_vector(answers["tau"]), Matrix([n1[2], n2[2], n3[2], 8]))
    at = {T1: 0, T2: pi / 2, T3: -pi / 2, T4: 0}
    assert [float(x.subs(at)) for x in (n1[2], n2[2], n3[2])] == pytest.approx([16.95, 10.95, 14], abs=1e-3)
    # and his 3n3 is not the right one: the sheet has 8 + 6*sqrt(2)*c4
    assert not _same(n3, _inward(3, Matrix([0, 6, 0]), Matrix([7, 0, 8]))[1])


def test_bob_gets_follow_through_credit_and_the_first_wrong_step_is_named():
    got = items("bob.yaml")
    assert (got["n_3"].status, got["n_3"].points) == ("partial", F(2, 3))
    for name in ("n_2", "n_1", "tau", "tau_value"):
        assert (got[name].status, got[name].points) == ("follow_through", got[name].max_points), name
    assert "³n₃" in got["n_2"].detail and "follows from your" in got["n_2"].detail
    assert got["f_2"].status == "correct"       # f does not depend on n
    assert got["J"].points == F(17, 3)           # c3 for c23 in one of 18 entries
    (p1, p2) = result("bob.yaml").first_wrong
    assert (p1.item, p1.label) == ("n_3", "³n₃") and "6·√2·c4 + 8" in p1.expected
    assert p2.item == "J"


def test_follow_through_only_when_it_really_follows():
    """A later step that neither matches the key nor follows from the student's value gets nothing."""
    text = (EXAMPLES / "bob.yaml").read_text().replace("- (7 - 6*sqrt(2))*c34\n", "- (7 - 5*sqrt(2))*c34\n")
    r = grade_submission(key(), parse_submission(text, "bob2.yaml"))
    n2 = next(i for i in r.items if i.item == "n_2")
    assert n2.status == "partial" and n2.points == F(4, 3)       # y and z still follow, x does not
    assert "x: right at the configuration, but not as a formula" in n2.detail   # c34 = 0 there


def test_follow_through_can_be_switched_off(tmp_path):
    sheet = SHEET.read_text().replace("n_2: {points: 2, accept: formula}",
                                      "n_2: {points: 2, accept: formula, follow_through: false}")
    r = _grade_with_sheet(tmp_path, sheet, (EXAMPLES / "bob.yaml").read_text())
    n2 = next(i for i in r.items if i.item == "n_2")
    assert (n2.status, n2.points) == ("partial", F(2, 3))     # only x, which does not depend on 3n3z


def _bob_items(tmp_path, sheet_text: str) -> dict:
    r = _grade_with_sheet(tmp_path, sheet_text, (EXAMPLES / "bob.yaml").read_text())
    return {i.item: i for i in r.items}


def test_follow_through_earns_the_share_the_sheet_gives(tmp_path):
    """Bob's 2n2: x right as given, y and z follow from his 3n3; tau: tau_4 = 8 right, tau_1..3 follow."""
    got = _bob_items(tmp_path, SHEET.read_text().replace(
        "n_2: {points: 2, accept: formula}", "n_2: {points: 2, accept: formula, follow_through: 0.5}"))
    assert (got["n_2"].status, got["n_2"].points) == ("follow_through", 2 * (1 + F(1, 2) + F(1, 2)) / 3)
    assert "follow-through earns 50 % of the credit" in got["n_2"].detail
    assert got["tau"].points == 2                 # other items keep the default: full credit
    # a sheet-wide share, and an item that overrides it
    text = SHEET.read_text().replace("tolerance: {relative", "follow_through: 1/4\ntolerance: {relative", 1)
    text = text.replace("tau: {points: 2, accept: formula}", "tau: {points: 2, accept: formula, follow_through: true}")
    got = _bob_items(tmp_path, text)
    assert got["n_2"].points == 2 * (1 + F(1, 4) + F(1, 4)) / 3
    assert got["tau"].points == 2
    assert got["tau_value"].points == 2 * (1 + 3 * F(1, 4)) / 4      # tau_4 = 8 is right as given
    assert got["n_3"].points == F(2, 3)          # wrong as given and nothing before it to follow from


def test_follow_through_share_of_a_problem_and_all_or_nothing(tmp_path):
    text = SHEET.read_text().replace("    file: ../problems/p01.yaml\n", "    file: ../problems/p01.yaml\n"
                                     "    follow_through: 0.5\n")
    text = text.replace("n_1: {points: 2, accept: formula}", "n_1: {points: 2, accept: formula, partial: false}")
    got = _bob_items(tmp_path, text)
    assert got["n_1"].points == 1                  # every entry right or following: all of it, at half
    assert got["n_2"].points == 2 * (1 + F(1, 2) + F(1, 2)) / 3
    zero = _bob_items(tmp_path, SHEET.read_text().replace("n_2: {points: 2, accept: formula}",
                                                          "n_2: {points: 2, accept: formula, follow_through: 0}"))
    assert (zero["n_2"].status, zero["n_2"].points) == ("partial", F(2, 3))     # 0 is the same as false


@pytest.mark.parametrize("value, message", [("1.5", "follow_through must be true, false or a number in [0, 1], got a number 1.5"),
                                            ("half", "follow_through must be true, false or a number in [0, 1], got the text 'half'")])
def test_a_follow_through_share_outside_0_to_1_is_refused(tmp_path, value, message):
    text = SHEET.read_text().replace("n_2: {points: 2, accept: formula}",
                                     f"n_2: {{points: 2, accept: formula, follow_through: {value}}}")
    with pytest.raises(InputError) as info:
        load_sheet(_sheet_file(tmp_path, text))
    assert message in info.value.message() and "sheet.yaml" in info.value.message()


def _sheet_file(tmp_path, sheet_text: str):
    """A sheet next to copies of the bundled problems and robots."""
    (tmp_path / "sheets").mkdir(exist_ok=True)
    shutil.copytree(ROOT / "problems", tmp_path / "problems", dirs_exist_ok=True)
    shutil.copy(LIBRARY, tmp_path / "robots.yaml")
    path = tmp_path / "sheets" / "sheet.yaml"
    path.write_text(sheet_text)
    return path


def _grade_with_sheet(tmp_path, sheet_text: str, submission_text: str, name: str = "s.yaml"):
    sheet = load_sheet(_sheet_file(tmp_path, sheet_text))
    return grade_submission(prepare(sheet), parse_submission(submission_text, name))


# --- equivalence of formulas -----------------------------------------------------------------------

def _j_answer(entry: str) -> str:
    return json.dumps({"student": "x", "answers": {"p2": {"J": [
        [0, "l2*s3", 0], [0, "l2*c3 + l3", "l3"], [entry, 0, 0], ["s23", 0, 0], ["c23", 0, 0], [0, 1, 1]]}}})


@pytest.mark.parametrize("entry", [
    "-(l1 + l2*c2 + l3*c23)",
    "-l1 - l2*cos(theta2) - l3*(cos(theta2)*cos(theta3) - sin(theta2)*sin(theta3))",
    "-l1 - l2*C2 - l3*cos(theta3 + theta2)",
    "(-1)*(l3*c23 + l2*c2) - l1",
])
def test_equivalent_formulas_get_full_credit(entry):
    r = grade_submission(key(), parse_submission(_j_answer(entry), "x.json"))
    J = next(i for i in r.items if i.item == "J")
    assert (J.status, J.points) == ("correct", 6), J.detail


def test_an_equivalent_formula_with_a_half_angle_the_key_lacks_is_left_for_a_person():
    """Equal, but in a form the exact test cannot settle, which could as well hide a small term."""
    r = grade_submission(key(), parse_submission(_j_answer("-(l1 + l2*c2 + l3*(1 - 2*sin((theta2 + theta3)/2)^2))"),
                                                 "x.json"))
    J = next(i for i in r.items if i.item == "J")
    assert (J.status, J.code, J.points) == ("review", "unsettled", F(17, 3)), J.detail
    assert "row 3, column 1" in J.detail and "half angle" in J.detail


@pytest.mark.parametrize("entry", ["-(l1 + l2*c2 + l3*c3)", "l1 + l2*c2 + l3*c23", "-(l1 + l2*s2 + l3*c23)",
                                   "-(l1 + l2*c2 + l3*c23) + 0.01*l1"])
def test_different_formulas_lose_that_entry(entry):
    r = grade_submission(key(), parse_submission(_j_answer(entry), "x.json"))
    J = next(i for i in r.items if i.item == "J")
    assert J.points == F(17, 3) and "row 3, column 1" in J.detail


def test_numbers_rounded_within_tolerance_and_not():
    def tau_value(values):
        text = json.dumps({"student": "x", "answers": {"p1": {"tau_value": values}}})
        return next(i for i in grade_submission(key(), parse_submission(text, "x.json")).items
                    if i.item == "tau_value")
    # the sheet's own rounding (18.707, 12.707, 16.485), and 18.7 (relative error 3.8e-4 < 1e-3)
    assert tau_value([18.707, 12.707, 16.485, 8]).points == 2
    assert tau_value([18.7, "12.707", "8 + 6*sqrt(2)", "2^3"]).points == 2
    # 18.6 is 5.7e-3 off: one entry of four is lost
    assert tau_value([18.6, 12.707, 16.485, 8]).points == F(3, 2)


# --- exports -----------------------------------------------------------------------------------------

def _rows(text: str) -> list[list[str]]:
    return list(csv.reader(io.StringIO(text)))


def test_moodle_csv_headers_and_rows():
    rows = _rows(grades_csv(key().sheet, course(), "moodle"))
    assert rows[0] == ["ID number", "Email address", "Sheet 03 p1", "Sheet 03 p2", "Sheet 03 total"]
    assert rows[1] == ["alice", "alice@example.org", "16", "6", "22"]
    assert rows[2] == ["bob", "bob@example.org", "15.67", "5.67", "21.33"]
    assert [r[0] for r in rows[1:]] == ["alice", "bob", "carol", "dave", "erin", "mallory"]


CANVAS_STUDENT_HEADERS = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]   # DESIGN.md, section 4


def test_canvas_csv_headers_points_possible_ids_and_no_total_by_default(tmp_path):
    rows = _rows(grades_csv(key().sheet, course(), "canvas"))
    # Canvas computes its own totals: by default no total column (it would become a new assignment)
    assert rows[0] == CANVAS_STUDENT_HEADERS + ["Sheet 03 p1", "Sheet 03 p2"]
    assert rows[1] == ["Points Possible", "", "", "", "", "16", "6"]
    # ID is Canvas's user id, from the submission's lms_id (alice, bob and carol give one); the student
    # id goes to SIS User ID
    assert rows[2] == ["Alice Adams", "52017", "alice", "", "", "16", "6"]
    assert rows[3] == ["Bob Brown", "52018", "bob", "", "", "15.67", "5.67"]
    assert rows[5] == ["Dave Diaz", "", "dave", "", "", "8.5", "0"]
    sheet = SHEET.read_text().replace("    file: ../problems/p01.yaml\n",
                                      "    file: ../problems/p01.yaml\n    canvas_id: 4711\n    column: Statics\n")
    sheet += "export: {canvas_identifier: SIS Login ID, canvas_total_id: 99, total_column: Sheet 3, total: true}\n"
    loaded = load_sheet(_sheet_file(tmp_path, sheet))
    rows = _rows(grades_csv(loaded, course(), "canvas"))
    assert rows[0][5:] == ["Statics (4711)", "Sheet 03 p2", "Sheet 3 (99)"]
    assert rows[1][5:] == ["16", "6", "22"]
    assert rows[2][:5] == ["Alice Adams", "52017", "", "alice", ""]


def test_canvas_ids_can_be_the_student_ids_and_a_shared_lms_id_is_left_out(tmp_path):
    sheet = load_sheet(_sheet_file(tmp_path, SHEET.read_text() + "export: {canvas_identifier: ID}\n"))
    rows = _rows(grades_csv(sheet, course(), "canvas"))
    assert rows[2][:5] == ["Alice Adams", "alice", "", "", ""]
    twice = [grade_submission(key(), parse_submission(f"student: {s}\nlms_id: 7\nanswers: {{}}\n", f"{s}.yaml"))
             for s in ("u1", "u2")] + [grade_submission(key(), parse_submission("student: u3\nanswers: {}\n", "u3.yaml"))]
    shared = CourseResult(tuple(twice))
    book = gradebook(key().sheet, shared, "canvas")
    assert [r.student for r in book.rows] == ["u3"]
    assert "lms_id '7' is given by 2 submissions ('u1.yaml', 'u2.yaml')" in book.left_out["u1.yaml"]
    summary = outputs(key(), shared, "canvas")["summary.md"]
    assert "`u1.yaml` | `u1` | `lms_id '7' is given by 2 submissions ('u1.yaml', 'u2.yaml')" in summary


def test_moodle_can_key_on_username_or_email(tmp_path):
    def export(identifier):
        text = SHEET.read_text() + f"export: {{moodle_identifier: {identifier}}}\n"
        return load_sheet(_sheet_file(tmp_path, text))
    rows = _rows(grades_csv(export("Username"), course(), "moodle"))
    assert rows[0] == ["Username", "Email address", "Sheet 03 p1", "Sheet 03 p2", "Sheet 03 total"]
    assert [r[0] for r in rows[1:]] == ["alice", "bob", "carol", "dave", "erin", "mallory"]
    by_email = export("Email address")
    rows = _rows(grades_csv(by_email, course(), "moodle"))
    assert rows[0][:2] == ["ID number", "Email address"]
    assert [r[1] for r in rows[1:]] == ["alice@example.org", "bob@example.org", "carol@example.org"]
    left = gradebook(by_email, course(), "moodle").left_out
    assert set(left) == {"dave.yaml", "erin.yaml", "mallory.yaml"}
    assert "no email address" in left["dave.yaml"]
    same = [grade_submission(key(), parse_submission(f"student: {s}\nemail: A@x.org\nanswers: {{}}\n", f"{s}.yaml"))
            for s in ("v1", "v2")]
    assert gradebook(by_email, CourseResult(tuple(same)), "moodle").rows == ()     # one address, two students
    with pytest.raises(InputError) as info:
        export("Matrikel")
    assert "expected one of ID number, Username, Email address" in info.value.message()


def test_names_that_would_start_a_spreadsheet_formula_are_defused():
    r = grade_submission(key(), parse_submission('student: z1\nname: "=HYPERLINK(1)"\nanswers: {}\n', "z.yaml"))
    rows = _rows(grades_csv(key().sheet, CourseResult((r,)), "canvas"))
    assert rows[2][0] == "'=HYPERLINK(1)"


def test_outputs_are_identical_on_a_rerun_and_stale_feedback_is_removed(tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    for folder in (first, second):
        assert runner.invoke(app, ["grade", str(SHEET), str(EXAMPLES), "-o", str(folder), "--workers", "0"]).exit_code == 0
    listing = sorted(p.relative_to(first).as_posix() for p in first.rglob("*") if p.is_file())
    assert listing == sorted(p.relative_to(second).as_posix() for p in second.rglob("*") if p.is_file())
    for name in listing:
        assert (first / name).read_bytes() == (second / name).read_bytes(), name
    assert "feedback/bob.md" in listing and "feedback/unidentified/broken.yaml.md" in listing
    (first / "feedback" / "old-student.md").write_text("stale")
    runner.invoke(app, ["grade", str(SHEET), str(EXAMPLES), "-o", str(first), "--workers", "0"])
    assert not (first / "feedback" / "old-student.md").exists()
    assert not list(first.rglob("*.tmp"))


def test_feedback_names_the_first_wrong_step_and_escapes_student_text():
    files = outputs(key(), course(), "moodle")
    bob = files["feedback/bob.md"]
    assert "**First wrong step** in p1: ³n₃ (`n_3`)" in bob and "correct: (7·c4, 7·s4, 6·√2·c4 + 8)" in bob
    assert "follows from your ³n₃" in bob
    frank = files["feedback/frank.md"]
    assert "2 files claim this student id" in frank
    summary = files["summary.md"]
    assert "frank" in summary and "README.txt" in summary
    r = grade_submission(key(), parse_submission('student: z2\nanswers: {p1: {f_3: "<script>|x`"}}\n', "z.yaml"))
    md = outputs(key(), CourseResult((r,)), "moodle")["feedback/z2.md"]
    assert "`` <script>\\|x` ``" in md


# --- the command line ---------------------------------------------------------------------------------

def test_one_submission_in_the_terminal():
    result = runner.invoke(app, ["grade", str(SHEET), str(EXAMPLES / "bob.yaml"), "--no-color"])
    assert result.exit_code == 0, result.output
    assert "total 21.33 / 22 points" in result.output and "first wrong step in p1: ³n₃" in result.output


def test_bad_paths_and_options_exit_2_with_a_message(tmp_path):
    cases = [
        (["grade", str(tmp_path / "nope.yaml"), str(EXAMPLES)], "nope.yaml: no such file"),
        (["grade", str(SHEET), str(tmp_path / "missing")], "missing: no such file or folder"),
        (["grade", str(SHEET), str(EXAMPLES), "--lms", "blackboard"], "--lms: expected one of moodle, canvas"),
        (["grade", str(SHEET), str(EXAMPLES / "broken.yaml")], "invalid YAML"),
    ]
    for args, message in cases:
        result = runner.invoke(app, args)
        assert result.exit_code == 2, (args, result.output)
        assert message in result.output and "Traceback" not in result.output


def test_sheet_errors_name_the_sheet_field_and_line(tmp_path):
    cases = {
        "unknown key": (SHEET.read_text().replace("f_3: {points: 1", "f_9: {points: 1"), "unknown result or step 'f_9'"),
        "number without configuration": (SHEET.read_text().replace("J: {points: 6, accept: formula}",
                                                                   "J: {points: 6, accept: number}"),
                                         "accept: number needs a value at the configuration"),
        "bad accept": (SHEET.read_text().replace("accept: formula}", "accept: words}", 1), "expected one of formula"),
        "bad points": (SHEET.read_text().replace("points: 1,", "points: -1,", 1), "points must be"),
        "missing problem file": (SHEET.read_text().replace("p01.yaml", "p99.yaml"), "no problem file"),
        "unknown field": (SHEET.read_text() + "colour: red\n", "unknown field 'colour'"),
    }
    for case, (text, message) in cases.items():
        with pytest.raises(InputError) as info:
            _grade_with_sheet(tmp_path, text, "student: x\nanswers: {}\n")
        assert message in info.value.message() and "sheet.yaml" in info.value.message(), case
    result = runner.invoke(app, ["grade", str(tmp_path / "sheets" / "sheet.yaml"), str(EXAMPLES)])
    assert result.exit_code == 2 and "sheet.yaml:" in result.output


def test_inline_problem_in_a_sheet(tmp_path):
    sheet = """title: Inline
problems:
  q1:
    problem:
      robot: planar_2r
      task: statics
      symbols: [f2x, f2y]
      wrench: {frame: 2, force: [f2x, f2y, 0], moment: [0, 0, 0]}
    items:
      tau: {points: 2, accept: formula}
"""
    r = _grade_with_sheet(tmp_path, sheet, "student: x\nanswers: {q1: {tau: [a2*f2y + a1*(s2*f2x + c2*f2y), a2*f2y]}}\n")
    assert r.total == 2


def test_accept_either_checks_a_number_at_the_configuration(tmp_path):
    sheet = SHEET.read_text().replace("n_3: {points: 1, accept: formula}", "n_3: {points: 1}")
    r = _grade_with_sheet(tmp_path, sheet, "student: x\nanswers: {p1: {n_3: [7, 0, 16.485], f_3: [0, 6, 0]}}\n")
    got = {i.item: i for i in r.items}
    assert (got["n_3"].points, got["n_3"].code) == (1, "at_configuration")
    assert got["f_3"].points == F(1, 3)      # accept: formula -- only the constant entry


def test_carol_example_really_is_equivalent_to_the_worked_solution():
    """Independent of the grader: carol's formulas against the sheet's answer key, with sympy."""
    import yaml
    carol = json.loads((EXAMPLES / "carol.json").read_text())["answers"]
    key_p1 = yaml.safe_load((ROOT / "problems" / "p01.yaml").read_text())["expected"]
    key_p2 = yaml.safe_load((ROOT / "problems" / "p02.yaml").read_text())["expected"]
    l1, l2, l3 = sympy.symbols("l1 l2 l3")
    names = {"theta1": T1, "theta2": T2, "theta3": T3, "theta4": T4, "l1": l1, "l2": l2, "l3": l3}
    joints = {1: T1, 2: T2, 3: T3, 4: T4}

    def read(v):
        return parse_expression(v, names, joint_angles=joints)

    pairs = [(carol["p1"][k], key_p1[k]) for k in ("f_3", "n_3", "f_2", "n_2", "f_1")]
    pairs.append((carol["p1"]["tau"], [str(key_p1[f"tau_{j}"]) for j in (1, 2, 3, 4)]))
    pairs.append((sum(carol["p2"]["J"], []), sum(key_p2["J"], [])))
    for mine, sheet in pairs:
        for a, b in zip(mine, sheet):
            difference = sympy.expand(sympy.expand_trig(read(a) - read(b)))
            at = {s: v for s, v in zip((T1, T2, T3, T4, l1, l2, l3), (0.3, -1.1, 0.7, 2.0, 1.2, 0.8, 1.5))}
            assert abs(float(difference.subs(at))) < 1e-4, (a, b)
