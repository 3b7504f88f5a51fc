"""Who a grade goes to: the class list (``--class-list``), and platform ids no file can take from another.

The class lists below are written in the shapes Moodle and Canvas export (their documented
column names); what each test expects follows from the rules in docs/grading.md (*Class list*,
*grades.csv*), not from a run of kinsolve.
"""
from __future__ import annotations

import csv
import io
import subprocess
import sys
from pathlib import Path

import pytest

from kinsolve.errors import InputError
from kinsolve.grading.export import gradebook, grades_csv
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.results import CourseResult
from kinsolve.grading.roster import with_class_list
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import parse_submission
from kinsolve.grading.summary import summary_markdown
from kinsolve.grading.analytics import analyse
from kinsolve.io.classlist import parse_class_list, read_class_list

ROOT = Path(__file__).resolve().parent.parent
SHEET = ROOT / "sheets" / "sheet03.yaml"

MOODLE = ("\ufeffFirst name,Last name,ID number,Email address,Roles,Groups\n"
          "Alice,Adams,alice,alice@example.org,Student,Tutorial A\n"
          "Bob,Brown,bob,Bob@Example.org,Student,\n"
          "Hana,Ito,hana,hana@example.org,Student,Tutorial B\n")
CANVAS = ("Student,ID,SIS User ID,SIS Login ID,Section\n"
          "    Points Possible,,,,\n"
          '"Student, Test",52099,,,Tutorial A\n'
          ",,,,Manual Posting\n"
          '"Adams, Alice",52017,alice,aadams,Tutorial A\n'
          '"Brown, Bob",52018,bob,bbrown,Tutorial A\n')


@pytest.fixture(scope="module")
def key():
    return prepare(load_sheet(SHEET))


def _graded(key, texts: dict[str, str]) -> CourseResult:
    return CourseResult(tuple(grade_submission(key, parse_submission(text, file)) for file, text in texts.items()))


def _rows(text: str) -> list[list[str]]:
    return list(csv.reader(io.StringIO(text)))


# --- reading a class list ---------------------------------------------------------------------

def test_a_moodle_participants_export_gives_ids_names_and_emails():
    roster = parse_class_list(MOODLE, "participants.csv")
    assert roster.kind == "moodle"
    assert [(p.student, p.name, p.email, p.lms_id, p.line) for p in roster.participants] == [
        ("alice", "Alice Adams", "alice@example.org", "", 2), ("bob", "Bob Brown", "Bob@Example.org", "", 3),
        ("hana", "Hana Ito", "hana@example.org", "", 4)]
    by_email = parse_class_list(MOODLE, "p.csv", moodle_identifier="Email address")
    assert by_email.find("BOB@example.org").name == "Bob Brown"


def test_a_canvas_gradebook_export_gives_ids_names_and_canvas_user_ids_without_its_extra_rows():
    roster = parse_class_list(CANVAS, "grades.csv")
    assert roster.kind == "canvas"
    assert [(p.student, p.name, p.lms_id) for p in roster.participants] == [
        ("alice", "Adams, Alice", "52017"), ("bob", "Brown, Bob", "52018")]
    logins = parse_class_list(CANVAS, "grades.csv", canvas_identifier="SIS Login ID")
    assert [p.student for p in logins.participants] == ["aadams", "bbrown"]


def test_kinsolves_own_roster_and_a_semicolon_separated_file_are_read():
    roster = parse_class_list("student;name;email;lms_id\ns1;Ada;ada@example.org;7\n", "roster.csv")
    assert (roster.kind, roster.participants[0].lms_id, roster.participants[0].name) == ("kinsolve", "7", "Ada")


@pytest.mark.parametrize("text, line, words", [
    ("First name,ID number\nA,alice\nB,Alice\n", 3, "also on line 2"),
    ("student,lms_id\na,7\nb,7\n", 3, "platform user id of this row is also on line 2"),
    ("student,email\na,x@example.org\nb,X@example.org\n", 3, "email address of this row is also on line 2"),
    ("First name,ID number\nA,\n", 2, "no student id in column 'id number'"),
    ("student,email\na,not-an-address\n", 2, "not an email address"),
    ("Student,ID,SIS User ID\nA,12x,alice\n", 2, "up to 20 digits"),
    ("name,phone\nA,1\n", 1, "not a class list"),
    ("Student,ID,SIS Login ID\nA,1,a\n", 1, "no column 'sis user id'"),
])
def test_a_class_list_that_is_not_unambiguous_is_refused_naming_the_line(text, line, words):
    with pytest.raises(InputError) as caught:
        parse_class_list(text, "list.csv")
    assert caught.value.file == "list.csv" and caught.value.line == line
    assert words in caught.value.message()


def test_a_class_list_file_that_is_not_utf8_is_refused(tmp_path):
    path = tmp_path / "list.csv"
    path.write_bytes("student,name\ns1,Jos\u00e9\n".encode("latin-1"))
    with pytest.raises(InputError, match="not UTF-8"):
        read_class_list(path)


# --- grading with and without a class list ------------------------------------------------------

TAKEOVER = {
    "alice.yaml": "student: alice\nlms_id: 52017\nanswers: {p1: {tau_value: [18.707, 12.707, 16.485, 8]}}\n",
    "impostor.yaml": "student: alice\nanswers: {p1: {}}\n",                      # withholds Alice's own row
    "mallory2.yaml": "student: mallory2\nlms_id: 52017\nanswers: {p1: {}}\n",    # and takes her Canvas id
    "bob.yaml": "student: bob\nlms_id: 52018\nanswers: {p1: {tau_value: [18.707, 12.707, 16.485, 8]}}\n",
}


def test_without_a_class_list_an_lms_id_claimed_twice_is_nobodys_though_one_claimant_is_withheld(key):
    course = _graded(key, TAKEOVER)
    csv_text = grades_csv(key.sheet, course, "canvas")
    assert "52017" not in csv_text and "mallory2" not in csv_text
    assert [r[2] for r in _rows(csv_text)[2:]] == ["bob"]
    book = gradebook(key.sheet, course, "canvas")
    for file in ("alice.yaml", "mallory2.yaml"):
        assert "lms_id '52017' is given by 2 submissions ('alice.yaml', 'mallory2.yaml')" in book.left_out[file]
    summary = summary_markdown(key.sheet, course, analyse(key, course), book)
    assert "`mallory2.yaml` | `mallory2` | `lms_id '52017' is given by 2 submissions" in summary


def test_with_a_class_list_ids_emails_and_names_come_from_the_list_never_from_the_file(key):
    roster = parse_class_list(CANVAS, "grades.csv")
    course = with_class_list(_graded(key, {
        "alice.yaml": TAKEOVER["alice.yaml"],
        "mallory2.yaml": TAKEOVER["mallory2.yaml"],
        "bob.yaml": "student: bob\nlms_id: 52017\nname: Alice\nanswers: {p1: {}}\n"}), roster)
    rows = _rows(grades_csv(key.sheet, course, "canvas"))[2:]
    assert [(r[0], r[1], r[2]) for r in rows] == [("Adams, Alice", "52017", "alice"), ("Brown, Bob", "52018", "bob")]
    assert rows[0][5] == "2"                                   # Alice's τ values, her own row
    bob = next(r for r in course.results if r.student == "bob")
    assert any("the class list gives '52018'" in n for n in bob.notes)
    mallory = next(r for r in course.results if r.student == "mallory2")
    assert "not on the class list" in "; ".join(course.attention(mallory)) and mallory.lms_id == ""
    assert course.absent == ()


def test_students_of_the_class_list_without_a_submission_are_named_in_the_summary(key):
    roster = parse_class_list(MOODLE, "participants.csv")
    course = with_class_list(_graded(key, {"alice.yaml": TAKEOVER["alice.yaml"]}), roster)
    assert course.absent == ("bob", "hana")
    book = gradebook(key.sheet, course, "moodle")
    rows = _rows(grades_csv(key.sheet, course, "moodle"))
    assert rows[1][:2] == ["alice", "alice@example.org"]
    summary = summary_markdown(key.sheet, course, analyse(key, course), book)
    assert "2 students of it without a submission that could be read: `bob`, `hana`" in summary


def test_the_command_line_reads_the_example_class_list(tmp_path):
    out = tmp_path / "grades"
    run = subprocess.run([sys.executable, "-m", "kinsolve", "grade", str(SHEET), str(ROOT / "examples/submissions"),
                          "-o", str(out), "--lms", "canvas", "--class-list", str(ROOT / "examples/class-list.csv"),
                          "--workers", "0"], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    rows = _rows((out / "grades.csv").read_text(encoding="utf-8"))
    assert [(r[0], r[1], r[2]) for r in rows[2:]] == [
        ("Adams, Alice", "52017", "alice"), ("Brown, Bob", "52018", "bob"), ("Chen, Carol", "52019", "carol"),
        ("Diaz, Dave", "52020", "dave"), ("Evans, Erin", "52021", "erin")]
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "`mallory.yaml` | `mallory` | `student id 'mallory' is not on the class list" in summary
    broken = subprocess.run([sys.executable, "-m", "kinsolve", "grade", str(SHEET), str(ROOT / "examples/submissions"),
                             "--class-list", str(tmp_path / "missing.csv")], capture_output=True, text=True, cwd=ROOT)
    assert broken.returncode == 2 and "missing.csv: no such file" in broken.stderr
