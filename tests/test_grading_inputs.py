"""The pieces that keep untrusted text harmless and its cost bounded, one by one: escaping for
each output format (judged by a real Markdown renderer, a CSV reader and the rules OWASP
gives), student ids, what YAML and JSON may hold, and exact inequality over numeric luck."""
from __future__ import annotations

import csv
import io
import json
import os
import time
from fractions import Fraction
from functools import lru_cache
from html.parser import HTMLParser

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from markdown_it import MarkdownIt

from typer.testing import CliRunner

from kinsolve.checking.exact import Budget
from kinsolve.cli.commands import app
from kinsolve.errors import InputError
from kinsolve.present.escape import code_span, csv_cell, markdown_text, terminal_text, visible, xml_text
from kinsolve.grading.export import grades_csv
from kinsolve.grading.feedback import feedback_files, safe_name
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.results import CourseResult, SubmissionResult
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import parse_submission, read_submission
from kinsolve.io.yamlsource import loads
from tests.conftest import ROOT
from tests.test_problem_limits import big_arm

MARKDOWN = MarkdownIt("commonmark").enable("table")


@lru_cache(maxsize=1)
def key():
    return prepare(load_sheet(ROOT / "sheets" / "sheet03.yaml"))


class _Html(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.text = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)

    def handle_data(self, data):
        self.text.append(data)


def rendered(markdown: str) -> tuple[list[str], str]:
    """The tags and the text a CommonMark renderer makes of ``markdown``."""
    parser = _Html()
    parser.feed(MARKDOWN.render(markdown))
    parser.close()
    return parser.tags, "".join(parser.text)


HOSTILE_TEXT = ["<img src=x onerror=alert(1)>", "[x](javascript:alert(1))", "![i](http://e/x.png)", "*a* _b_ `c`",
                "a | b", "<script>x</script>", "&lt;b&gt; &amp;", "\\*not\\*", "# head", "~~s~~", "$x^2$", "{{t}}"]


@pytest.mark.parametrize("text", HOSTILE_TEXT)
def test_markdown_text_renders_as_exactly_the_text(text):
    tags, shown = rendered(f"before {markdown_text(text)} after")
    assert tags == ["p"] and shown.strip() == f"before {text} after"


@pytest.mark.parametrize("text", HOSTILE_TEXT + ["a`b", "``", "` lead", "trail `", " sp "])
def test_a_code_span_shows_the_text_literally_also_in_a_table_cell(text):
    tags, shown = rendered(f"| a | b |\n|---|---|\n| {code_span(text)} | z |\n")
    assert tags == ["table", "thead", "tr", "th", "th", "tbody", "tr", "td", "code", "td"]
    assert shown.replace("\n", "") == f"ab{text}z"


class _Code(HTMLParser):
    def __init__(self):
        super().__init__()
        self.inside, self.code = False, []

    def handle_starttag(self, tag, attrs):
        self.inside = tag == "code"

    def handle_endtag(self, tag):
        self.inside = False

    def handle_data(self, data):
        if self.inside:
            self.code.append(data)


@settings(max_examples=200, deadline=None, database=None)
@given(st.text(max_size=60))
def test_any_text_stays_inside_its_code_span_and_cell_and_shows_as_written(text):
    html = MARKDOWN.render(f"| a |\n|---|\n| {code_span(text)} |\n")
    tags, _ = rendered(f"| a |\n|---|\n| {code_span(text)} |\n")
    if visible(text).strip(" "):
        assert tags == ["table", "thead", "tr", "th", "tbody", "tr", "td", "code"], (text, tags)
        parser = _Code()
        parser.feed(html)
        assert "".join(parser.code) == visible(text), (text, html)


@settings(max_examples=200, deadline=None, database=None)
@given(st.text(max_size=60))
def test_any_text_as_markdown_text_makes_no_tag_and_no_link(text):
    tags, _ = rendered("x " + markdown_text(text))
    assert set(tags) <= {"p"}, (text, tags)


@pytest.mark.parametrize("char", ["\x1b", "\x07", "\x08", "\x00", "\x7f", "\x9b", "\u202e", "\u2066", "\u200b",
                                  "\u2028", "\ufeff", "\r", "\n", "\t"])
def test_control_characters_become_visible_escapes_everywhere(char):
    for escape in (terminal_text, markdown_text, code_span, csv_cell, xml_text):
        out = escape(f"a{char}b")
        assert char not in out and all(c.isprintable() for c in out), (escape.__name__, repr(char))
    assert terminal_text("\x1b[2J") == "\\x1b[2J" and terminal_text("\u202e") == "\\u202e"


@pytest.mark.parametrize("cell, want", [
    ("=1+1", "'=1+1"), ("+1", "'+1"), ("-2+3", "'-2+3"), ("@SUM(1)", "'@SUM(1)"), ("\tx", "\\tx"), ("\r=1", "\\r=1"),
    ("Bob;=cmd|' /C calc'!A0;", "Bob;'=cmd|' /C calc'!A0;"), ("a,=1", "a,'=1"), ("x; -2", "x; '-2"),
    ("Ada Lovelace", "Ada Lovelace"), ("O'Neil", "O'Neil"), ("a=b", "a=b"),
])
def test_csv_cells_are_neutralised_as_owasp_recommends(cell, want):
    assert csv_cell(cell) == want
    for piece in csv_cell(cell).replace(";", ",").split(","):      # a spreadsheet splitting on ; or ,
        assert not piece.lstrip(" ").startswith(("=", "+", "-", "@", "\t", "\r"))


def test_the_gradebook_defuses_every_text_cell():
    text = "student: c1\nname: \"=HYPERLINK(\\\"x\\\")\"\nanswers: {}\n"
    r = grade_submission(key(), parse_submission(text, "c.yaml"))
    rows = list(csv.reader(io.StringIO(grades_csv(key().sheet, CourseResult((r,)), "canvas"))))
    assert rows[2][0] == "'=HYPERLINK(\"x\")"


# --- student ids ----------------------------------------------------------------------------------

@pytest.mark.parametrize("written, student", [
    ("0x1F", "0x1F"), ('"0x1F"', "0x1F"), ("0123", "0123"), ("1_000", "1_000"), ("1.50", "1.50"),
    ("s1234567", "s1234567"), ("'007'", "007"), ("yes", "yes"), ("1e3", "1e3"),
])
def test_an_id_is_the_text_as_written_whatever_yaml_makes_of_it(written, student):
    assert parse_submission(f"student: {written}\nanswers: {{}}\n", "x.yaml").student == student


@pytest.mark.parametrize("written, fragment", [
    ("1:30", "'1:30' is not allowed"), ('"alice "', "'alice ' is not allowed"), ('" alice"', "is not allowed"),
    ("9" * 239, "is not allowed"), ("9" * 5000, "is not allowed"), ("~", "missing field 'student'"),
    ("null", "missing field 'student'"), ("[a]", "must be an id"), ("-5", "is not allowed"),
])
def test_ids_are_checked_alike_and_never_trimmed(written, fragment):
    s = parse_submission(f"student: {written}\nanswers: {{}}\n", "x.yaml")
    assert s.error and fragment in s.error and len(s.error) <= 300


def test_json_ids_keep_their_text_too():
    assert parse_submission('{"student": 1e3, "answers": {}}', "x.json").student == "1e3"
    assert parse_submission('{"student": 12, "answers": {}}', "x.json").student == "12"
    assert parse_submission('{"student": 1.5e-3, "answers": {}}', "x.json").student == "1.5e-3"
    assert "is not allowed" in parse_submission('{"student": -1.5, "answers": {}}', "x.json").error


@pytest.mark.parametrize("written, lms_id", [("52017", "52017"), ("0123", "0123"), ('"0042"', "0042"),
                                             ("~", ""), ("1" * 20, "1" * 20)])
def test_a_platform_user_id_is_digits_as_written(written, lms_id):
    s = parse_submission(f"student: x\nlms_id: {written}\nanswers: {{}}\n", "x.yaml")
    assert (s.lms_id, s.notes, s.error) == (lms_id, (), None)


def test_a_platform_user_id_in_json_keeps_its_text():
    assert parse_submission('{"student": "x", "lms_id": 52017, "answers": {}}', "x.json").lms_id == "52017"
    assert parse_submission('{"student": "x", "lms_id": "0042", "answers": {}}', "x.json").lms_id == "0042"
    assert parse_submission('{"student": "x", "lms_id": 1e3, "answers": {}}', "x.json").lms_id == ""


@pytest.mark.parametrize("written", ["abc", "12a", "-5", "1" * 21, "[1]", "1.5", '"=1+1"'])
def test_anything_else_as_a_platform_user_id_is_ignored_with_a_note(written):
    s = parse_submission(f"student: x\nlms_id: {written}\nanswers: {{}}\n", "x.yaml")
    assert s.error is None and s.lms_id == ""
    assert [n.kind for n in s.notes] == ["field 'lms_id'"] and "lms_id' ignored" in s.notes[0]


def test_ids_that_differ_only_in_case_are_one_student_and_none_is_exported():
    results = tuple(grade_submission(key(), parse_submission(f"student: {s}\nanswers: {{}}\n", f"{n}.yaml"))
                    for s, n in (("Carol", "a"), ("carol", "b"), ("dave", "c")))
    course = CourseResult(results)
    assert [r.student for r in course.exported()] == ["dave"]
    assert course.duplicates() == {"Carol": ("a.yaml", "b.yaml")}
    assert "b.yaml as 'carol'" in course.attention(results[0])[0]
    assert sorted(feedback_files(key().sheet, course)) == ["Carol.md", "dave.md"]


def test_feedback_names_from_file_names_are_safe_and_bounded():
    assert safe_name("../x<y>.yaml") == "_x_y_.yaml"
    long = [safe_name("n" * 240 + ".yaml"), safe_name("n" * 240 + ".yml"), safe_name("é" * 200)]
    assert all(len(n) == 100 for n in long) and len(set(long)) == 3
    results = tuple(SubmissionResult(f, None, error="x") for f in ("a b.yaml", "a_b.yaml", "a?b.yaml"))
    names = sorted(feedback_files(key().sheet, CourseResult(results)))
    assert names == ["unidentified/a_b.yaml-2.md", "unidentified/a_b.yaml-3.md", "unidentified/a_b.yaml.md"]


WINDOWS_DEVICES = ["CON", "PRN", "AUX", "NUL"] + [f"COM{n}" for n in range(1, 10)] + [f"LPT{n}" for n in range(1, 10)]


@pytest.mark.parametrize("student", WINDOWS_DEVICES + ["con", "Nul", "lpt1", "CON.x", "aux.tar.gz", "com9.md"])
def test_a_windows_device_name_is_never_an_output_name(student):
    results = tuple(grade_submission(key(), parse_submission(f"student: {s}\nanswers: {{}}\n", f"{n}.yaml"))
                    for s, n in ((student, "a"), ("_" + student, "b"), ("x" + student, "c")))
    assert results[1].error and results[0].error is None                  # no id starts with "_" ...
    names = sorted(feedback_files(key().sheet, CourseResult(results)))
    assert names == sorted([f"_{student}.md", f"x{student}.md", "unidentified/b.yaml.md"])   # "_CON.md": CON's
    assert all(n.split("/")[-1].split(".")[0].upper() not in WINDOWS_DEVICES for n in names)


@pytest.mark.parametrize("student", ["CONSOLE", "COM0", "COM10", "LPT", "NULLS", "s.CON", "CON_"])
def test_names_that_only_look_like_devices_are_kept(student):
    r = grade_submission(key(), parse_submission(f"student: {student}\nanswers: {{}}\n", "a.yaml"))
    assert sorted(feedback_files(key().sheet, CourseResult((r,)))) == [f"{student}.md"]


def test_a_file_name_that_is_a_device_name_is_renamed_and_kept_apart():
    results = tuple(SubmissionResult(f, None, error="x") for f in ("CON.yaml", "_CON.yaml", "nul", "com1.json"))
    names = sorted(feedback_files(key().sheet, CourseResult(results)))
    assert names == ["unidentified/_CON.yaml-2.md", "unidentified/_CON.yaml.md", "unidentified/_com1.json.md",
                     "unidentified/_nul.md"]


# --- what YAML and JSON may hold ------------------------------------------------------------------

@pytest.mark.parametrize("text, fragment", [
    ("a: &x 1\nb: *x\n", "aliases"), ("a: &x [1]\nb: *x\n", "aliases"), ("&k a: 1\nb: {*k : 2}\n", "aliases"),
    ("? [a, b]\n: 1\n", "a key must be a plain value"), ("? {a: 1}\n: 1\n", "a key must be a plain value"),
    ("1: a\n0x1: b\n", "duplicate key 1"), ("a: 1\na: 2\n", "duplicate key 'a'"),
    ("a: " + "9" * 5000 + "\n", "an integer of 5,000 digits: numbers of at most 60 digits are read"),
    ("a: 0x" + "f" * 4000 + "\n", "an integer of 4,002 digits (hexadecimal)"),
    ("d: 2021-02-30\n", "a date or time"), ("d: !!int 1x\n", "cannot be read"),
    ("s: !!set {a, b}\n", "tag '!!set' is not supported"),
])
def test_yaml_that_could_amplify_or_break_the_grader_is_refused_with_a_message(text, fragment):
    with pytest.raises(InputError) as info:
        loads(text, "x.yaml")
    assert fragment in info.value.message()


def test_a_file_of_scalar_aliases_is_refused_at_once():
    text = "a: &a " + "s1+" * 600 + "1\nanswers: {p1: {f_3: [" + ", ".join(["*a"] * 3) + "]}}\nx: [" + \
        ", ".join(["*a"] * 50_000) + "]\nstudent: s\n"
    start = time.perf_counter()
    s = parse_submission(text, "x.yaml")
    assert time.perf_counter() - start < 1 and "aliases" in s.error


def test_duplicate_keys_in_json_are_found_in_one_pass():
    keys = ",".join(f'"k{j}":0' for j in range(30_000))
    start = time.perf_counter()
    s = parse_submission(f'{{"student": "x", "answers": {{"p1": {{{keys},"k29999":1}}}}}}', "x.json")
    assert time.perf_counter() - start < 1
    assert s.error == "duplicate key 'k29999'"


def test_many_unknown_names_make_one_note_per_kind():
    answers = {"p1": {f"x{j}": 1 for j in range(5_000)}, **{f"q{j}": {} for j in range(5_000)}}
    data = {"student": "x", "answers": answers, **{f"f{j}": 1 for j in range(5_000)}}
    r = grade_submission(key(), parse_submission(json.dumps(data), "x.json"))
    assert len(r.notes) == 3 and all(len(n) < 400 for n in r.notes)
    assert "(5000 in all)" in r.notes[0] and "unknown fields" in r.notes[0]


def test_hard_links_and_symbolic_links_are_not_read(tmp_path):
    (tmp_path / "a.yaml").write_text("student: a\nanswers: {}\n")
    assert read_submission(tmp_path / "a.yaml").student == "a"
    os.link(tmp_path / "a.yaml", tmp_path / "b.yaml")
    assert "2 names (hard links)" in read_submission(tmp_path / "b.yaml").error
    assert "2 names (hard links)" in read_submission(tmp_path / "a.yaml").error   # either name
    (tmp_path / "c.yaml").symlink_to(tmp_path / "elsewhere.yaml")
    assert "symbolic link" in read_submission(tmp_path / "c.yaml").error


# --- exact inequality wins over numeric agreement -------------------------------------------------

def _J(entry: str):
    text = json.dumps({"student": "x", "answers": {"p2": {"J": [
        [0, "l2*s3", 0], [0, entry, "l3"], ["-(l1 + l2*c2 + l3*c23)", 0, 0], ["s23", 0, 0], ["c23", 0, 0],
        [0, 1, 1]]}}})
    return next(i for i in grade_submission(key(), parse_submission(text, "x.json")).items if i.item == "J")


def test_a_formula_off_by_a_small_term_is_wrong_whatever_the_random_points_say():
    item = _J("l2*c3 + l3 + 0.001*l1")          # within 1e-3 of l2*c3 + l3 at every random point
    assert item.points == Fraction(17, 3) and "row 2, column 2" in item.detail
    assert "not the expected formula (checked exactly)" in item.detail


@pytest.mark.parametrize("entry, code", [
    ("l2*c3 + l3", "exact"),
    ("l2*cos(theta3) + l3*1.0004", "numeric"),                 # a rounded coefficient: within tolerance
])
def test_equal_or_rounded_formulas_keep_their_credit(entry, code):
    item = _J(entry)
    assert (item.status, item.code) == ("correct", code), item.detail


def test_a_term_the_exact_test_cannot_settle_that_the_key_lacks_is_for_a_person():
    """The provably-different rule cannot be dodged with a form outside the exact test's reach."""
    item = _J("l2*c3 + l3 + 0.001*l1*(atan2(s2,c2) - theta2 + 1)")   # atan2(s2, c2) = theta2 at every point
    assert (item.status, item.code) == ("review", "unsettled") and "row 2, column 2" in item.detail
    assert "uses atan2, which the expected formula does not" in item.detail
    assert item.points == Fraction(17, 3)                               # that entry earns nothing meanwhile
    for entry in ("l2*(1 - 2*sin(theta3/2)^2) + l3",                  # equal, but a half angle
                  "l2*(1 - 2*sin(theta3/2)^2) + l3 + 1e-9*l1"):       # ... where "differs" would be no proof
        assert (_J(entry).status, _J(entry).code) == ("review", "unsettled")
    r = grade_submission(key(), parse_submission(json.dumps({"student": "x", "answers": {"p2": {"J": [
        [0, "l2*s3", 0], [0, "l2*(1 - 2*sin(theta3/2)^2) + l3", "l3"], ["-(l1 + l2*c2 + l3*c23)", 0, 0],
        ["s23", 0, 0], ["c23", 0, 0], [0, 1, 1]]}}}), "x.json"))
    text = feedback_files(key().sheet, CourseResult((r,)))["x.md"]
    assert "left for a person to check" in text and "a half angle" in text


def test_an_ordinary_formula_whose_exact_check_ran_out_of_time_keeps_its_credit_and_says_so():
    answer = json.dumps({"student": "x", "answers": {"p2": {"J": [
        [0, "l2*s3", 0], [0, "l2*c3 + l3*(s1^2 + c1^2)^2", "l3"], ["-(l1 + l2*c2 + l3*c23)", 0, 0],
        ["s23", 0, 0], ["c23", 0, 0], [0, 1, 1]]}}})
    r = grade_submission(key(), parse_submission(answer, "x.json"), Budget(total=0))   # no time for exact checks
    item = next(i for i in r.items if i.item == "J")
    assert (item.status, item.code, item.points) == ("correct", "unconfirmed", 6)
    assert "not confirmed" in feedback_files(key().sheet, CourseResult((r,)))["x.md"]


# --- the sheet's own files ------------------------------------------------------------------------

SECRET = "SECRET-TOKEN-8f3a hunter2"


def _cli(*args):
    return CliRunner().invoke(app, [str(a) for a in args])


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")   # see test_problem_limits
def test_the_answer_key_of_a_sheet_has_a_time_limit(tmp_path):
    big_arm(tmp_path / "j12.yaml")
    (tmp_path / "sheet.yaml").write_text("title: Big\nproblems:\n  q:\n    file: j12.yaml\n"
                                         "    items: {J: {points: 1}}\n")
    (tmp_path / "subs").mkdir()
    result = _cli("grade", tmp_path / "sheet.yaml", tmp_path / "subs", "--key-timeout", "1")
    assert result.exit_code == 2 and "j12.yaml: stopped after 1 s" in result.output
    assert "Traceback" not in result.output


def test_a_sheet_names_only_yaml_problem_files_and_never_echoes_them(tmp_path):
    (tmp_path / "id_rsa").write_text(f"-----BEGIN KEY-----\n{SECRET}\n")
    (tmp_path / "key.yaml").write_text(f"{SECRET}\n")
    (tmp_path / "subs").mkdir()
    for target, message in (("id_rsa", "a problem file is a .yaml or .yml file"), ("key.yaml", "got a text")):
        (tmp_path / "sheet.yaml").write_text(f"title: T\nproblems:\n  q:\n    file: {target}\n"
                                             "    items: {tau: {points: 1}}\n")
        result = _cli("grade", tmp_path / "sheet.yaml", tmp_path / "subs")
        assert result.exit_code == 2 and message in result.output, result.output
        assert "hunter2" not in result.output and "BEGIN" not in result.output
