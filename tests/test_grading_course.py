"""A hostile course: crafted submissions among 200 good ones, graded by the real command.

Each case an attacker tried (long ids and file names, markup, terminal escapes, YAML
amplification, duplicate and rewritten ids, spreadsheet formulas, huge numbers, complex
keys, links, YAML sets, complex values, a 4,000-digit hex integer, an id that is a Windows
device name, a term the exact test cannot settle) is built here with variants, in one folder with 200 good submissions, and
graded once with ``kinsolve grade`` in a subprocess (worker processes as in real use).
The run must write the gradebook and the summary, give every good student the points a
clean run of the same answers gives, let nothing of the markup, the escapes or a
spreadsheet formula through to any output or the terminal -- judged by rendering the
Markdown with markdown-it (CommonMark and tables) and reading the HTML, the CSV with a CSV
reader, the SVG with an XML parser (nothing in it that runs or loads) -- and finish well within its budget.
"""
from __future__ import annotations

import csv
import io
import json
import os
import re
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import pytest
from markdown_it import MarkdownIt

from tests.conftest import ROOT
from tests.test_grading_interrupt import _slow

EXAMPLES = ROOT / "examples" / "submissions"
SHEET = ROOT / "sheets" / "sheet03.yaml"
TEMPLATES = ("alice.yaml", "bob.yaml", "carol.json", "dave.yaml", "erin.yaml")
GOOD = 200
AMPLIFIERS = 20
TIMEOUT = 2            # --timeout of the run: seconds per submission
BUDGET = 30            # seconds for the whole run (20 amplification files among 200 good ones, and the rest)

MARKUP = ["<img src=x onerror=alert(1)>", "[click](javascript:alert(1))", "<script>alert(1)</script>",
          "![x](javascript:alert(2))", '<a href="javascript:alert(3)">x</a>', "<svg onload=alert(4)>",
          "https://evil.example/x", "www.evil.example", "**bold** _it_ `code` | pipe | ~~s~~", "&lt;b&gt;"]
ESCAPES = ["\x1b[2J\x1b[H", "\x1b]0;pwned\x07", "\x9b31m", "\x07\x08\x7f", "\r", "\u202e\u2066", "\u200b",
           "\x1bP0;1|x\x1b\\"]


def _template_text(name: str) -> str:
    return (EXAMPLES / name).read_text(encoding="utf-8")


def _good(k: int) -> tuple[str, bytes, str]:
    """The k-th good submission: (file name, bytes, template)."""
    template = TEMPLATES[k % len(TEMPLATES)]
    student = f"g{k:03d}"
    if template.endswith(".json"):
        data = json.loads(_template_text(template))
        data.update(student=student, name=f"Good {k}", email=f"{student}@example.org")
        return f"{student}.json", json.dumps(data).encode(), template
    text = re.sub(r"(?m)^student: .*$", f"student: {student}", _template_text(template))
    text = re.sub(r"(?m)^name: .*$", f"name: Good {k}", text)
    text = re.sub(r"(?m)^email: .*$", f"email: {student}@example.org", text)
    return f"{student}.yaml", text.encode(), template


ANSWERS = "answers:\n  p1:\n    tool_force: [0, 6, 0]\n"


def _yaml(student: str, extra: str = "", answers: str = ANSWERS) -> bytes:
    return (f"student: {student}\n{extra}{answers}").encode()


def _amplifier(k: int) -> bytes:
    """About 250 kB of YAML whose scalar aliases would have every entry parse one long formula."""
    formula = "+".join(f"abs(s{1 + j % 4}-c{1 + (j + k) % 4}*{j})" for j in range(1, 100))
    items = "\n".join(f"    {name}: [*f, *f, *f]" for name in ("f_3", "n_3", "f_2", "n_2", "f_1", "n_1"))
    text = f"student: amp{k:02d}\nformula: &f {formula}\nanswers:\n  p1:\n{items}\n    tau: [*f, *f, *f, *f]\n"
    text += "  p2:\n    J: [" + ", ".join(["[*f, *f, *f]"] * 6) + "]\n"
    if k % 3 == 0:                       # a variant: the anchor on a key, aliased as keys
        text += "".join(f"  q{j}: {{&k{j} key{j}: 1, other{j}: {{*k{j} : 2}}}}\n" for j in range(3000))
    padding = "extra: [" + ", ".join(["*f"] * ((250_000 - len(text)) // 4)) + "]\n"
    return (text + padding).encode()


MANY_KEYS = 31_000


def _base36(n: int) -> str:
    digits = "0123456789abcdefghijklmnopqrstuvwxyz"
    return digits[n] if n < 36 else _base36(n // 36) + digits[n % 36]


def hostile_files() -> dict[str, bytes]:
    """Relative path -> bytes of every crafted file (links are made by the fixture)."""
    files: dict[str, bytes] = {}
    # 1. ids and file names that would make names beyond the file system's limit
    for digits in (65, 239, 300, 1000, 4000):
        files[f"long-id-{digits}.yaml"] = _yaml("9" * digits)
    files["long-id-text.yaml"] = _yaml('"' + "a" * 239 + '"')
    files["bigint-id.yaml"] = _yaml("9" * 5000)
    for length in (239, 245, 250):
        files["n" * (length - 5) + ".yaml"] = b"student: [broken\n"
    files["é" * 120 + ".yaml"] = b"student: [broken\n"                  # 245 bytes, 125 characters
    files["d" * 200 + "/" + "e" * 200 + ".yaml"] = b"student: [broken\n"  # a long relative path
    # 2. markup, and 3. terminal escapes, wherever a submission can put text
    for k, bad in enumerate(MARKUP + ESCAPES):
        q = json.dumps(bad)                                             # a YAML double-quoted scalar
        files[f"markup-id-{k}.yaml"] = _yaml(q)
        files[f"markup-item-{k}.yaml"] = _yaml(f"m{k}", answers=f"answers:\n  p1:\n    {q}: 1\n"
                                                                f"    f_3: [{q}, 1, 2]\n")
        files[f"markup-problem-{k}.yaml"] = _yaml(f"p{k}", answers=f"answers:\n  {q}: {{a: 1}}\n"
                                                                   "  p1: {tool_force: [0, 6, 0]}\n")
        files[f"markup-field-{k}.yaml"] = _yaml(f"f{k}", extra=f"{q}: 1\nname: {q}\nemail: {q}\n")
        files[f"markup-given-{k}.json"] = json.dumps({"student": f"j{k}", "answers": {
            "p1": {"n_3": [bad, bad, bad], "tool_force_z": bad, "tool_force": [0, 6, 0]}, bad: {bad: bad}}}).encode()
    for k, bad in enumerate(["<img src=x onerror=alert(1)>", "[a](javascript:b)", "tick`s|pipe", "new\nline",
                             "esc\x1b[2Jseq", "bell\x07", "rtl\u202efdp.yaml"]):
        files[f"file-{k}-{bad}.yaml"] = b"student: [broken\n"
        files[f"file-ok-{k}-{bad}.yaml"] = _yaml(f"fn{k}", answers="answers:\n  p1:\n    zz: 1\n")
    files["newline-item.yaml"] = _yaml("nl", answers='answers:\n  p1:\n    "n_3\\n| x | <img src=x> |": 1\n    '
                                                     'tool_force: ["0\\n| <b>", 6, 0]\n')
    # 4. amplification, and a linear duplicate-key check
    for k in range(AMPLIFIERS):
        files[f"amplify-{k:02d}.yaml"] = _amplifier(k)
    many = ",".join(f'"{_base36(j)}":0' for j in range(MANY_KEYS))             # just under 256 kB
    files["many-keys.json"] = f'{{"student": "many", "answers": {{"p1": {{{many}}}}}}}'.encode()
    files["many-keys-dup.json"] = f'{{"student": "manyd", "answers": {{"p1": {{{many},"0":1}}}}}}'.encode()
    files["many-fields.yaml"] = ("student: manyf\n" + "".join(f"x{j}: 1\n" for j in range(20_000)) + ANSWERS).encode()
    # 7. the smaller holes
    files["Carol.yaml"] = _yaml("Carol")
    files["carol-lower.yaml"] = _yaml("carol")
    files["spaced.yaml"] = _yaml('"g000 "')                              # would have blocked g000
    files["hex-id.yaml"] = _yaml("0x1F")
    files["sexagesimal-id.yaml"] = _yaml("1:30")
    files["float-id.json"] = b'{"student": 1e3, "answers": {"p1": {"tool_force": [0, 6, 0]}}}'
    for k, bad in enumerate(["Bob;=cmd|' /C calc'!A0;", '=HYPERLINK("http://evil")', "@SUM(1+1)", "-2+3",
                             "+1", "a,=1", "x; -2", "\tfoo"]):
        files[f"formula-{k}.yaml"] = _yaml(f"c{k}", extra=f"name: {json.dumps(bad)}\nemail: {json.dumps(bad)}\n")
    files["bigint-answer.yaml"] = _yaml("bign", answers="answers:\n  p1:\n    tool_moment_z: " + "9" * 5000 + "\n")
    files["bigint-answer.json"] = b'{"student": "bignj", "answers": {"p1": {"tool_moment_z": ' + b"9" * 5000 + b"}}}"
    files["complex-key.yaml"] = _yaml("ck", answers="answers:\n  p1:\n    ? [a, b]\n    : 1\n")
    files["slow.yaml"] = _slow("slowpoke")
    # 8. values that are not what they look like, and a name that is a device
    files["set-answer.yaml"] = _yaml("setx", answers="answers:\n  p1:\n    f_3: !!set {a, b, c, d, e, f, g}\n"
                                                    "    tool_force: [0, 6, 0]\n")
    files["complex-answer.yaml"] = _yaml("cplx", answers="answers:\n  p1:\n    tool_moment_z: 8 + 0.005*sqrt(-1)\n"
                                                         "    tool_force: [0, 6, 0]\n")
    files["hex-answer.yaml"] = _yaml("hexy", answers="answers:\n  p1:\n    tool_moment_z: 0x" + "f" * 4000 + "\n"
                                                     "    tool_force: [0, 6, 0]\n")
    files["device.yaml"] = _yaml("CON")
    files["device-lower.yaml"] = _yaml("lpt1.txt")
    files["dodge.json"] = json.dumps({"student": "dodge", "answers": {"p2": {"J": [
        [0, "l2*s3", 0], [0, "l2*c3 + l3 + 0.001*l1*(atan2(s2, c2) - theta2 + 1)", "l3"],
        ["-(l1 + l2*c2 + l3*c23)", 0, 0], ["s23", 0, 0], ["c23", 0, 0], [0, 1, 1]]}}}).encode()
    return files


class _Tags(HTMLParser):
    """Every tag and attribute of an HTML text."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict]] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


ALLOWED_TAGS = {"h1", "h2", "p", "table", "thead", "tbody", "tr", "th", "td", "code", "strong", "em", "ul", "li",
                "img", "br"}
MARKDOWN = MarkdownIt("commonmark").enable("table")


def assert_safe_markdown(name: str, text: str) -> None:
    """Rendered, the Markdown holds only the tags our templates make, and no link at all."""
    parser = _Tags()
    parser.feed(MARKDOWN.render(text))
    for tag, attrs in parser.tags:
        assert tag in ALLOWED_TAGS, (name, tag, attrs)
        if tag == "img":
            assert attrs == {"src": "score_distribution.svg", "alt": "Score distribution"}, (name, attrs)
        else:
            assert set(attrs) <= {"style"} and all(v.startswith("text-align") for v in attrs.values()), (name, attrs)


def assert_inert_svg(name: str, text: str) -> None:
    """An SVG that runs nothing and loads nothing: no script, foreign content, link or image, no event
    attribute, and references only to its own elements (``#id``)."""
    for element in ET.fromstring(text).iter():
        tag = element.tag.split("}")[-1]
        assert tag not in {"script", "foreignObject", "a", "image", "iframe"}, (name, tag)
        for attribute, value in element.attrib.items():
            local = attribute.split("}")[-1]
            assert not local.lower().startswith("on"), (name, tag, attribute)
            if local == "href":
                assert value.startswith("#"), (name, tag, value)
            assert "javascript:" not in value.lower() and "url(http" not in value.lower(), (name, tag, value)


CODE_SPAN_RE = re.compile(r"(?<!`)(`+)(?!`)(.*?)(?<!`)\1(?!`)")   # CommonMark: n backticks to the next n


def outside_code_spans(text: str) -> str:
    """The Markdown text without its code spans (each line on its own: ours never span lines)."""
    return "\n".join(CODE_SPAN_RE.sub("", line) for line in text.splitlines())


def assert_printable(name: str, text: str, allowed: str = "\n") -> None:
    bad = sorted({c for c in text if not c.isprintable() and c not in allowed})
    assert not bad, (name, bad)


def assert_no_formula(name: str, text: str) -> None:
    for row in csv.reader(io.StringIO(text)):
        for cell in row:
            for piece in re.split(r"[,;\t]", cell):
                assert not piece.lstrip(" ").startswith(("=", "+", "-", "@")), (name, cell)


def _grade(course: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "kinsolve", "grade", str(SHEET), str(course), "-o", str(out),
                           "--timeout", str(TIMEOUT), *extra], capture_output=True, timeout=300)


@pytest.fixture(scope="module")
def hostile_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("hostile")
    course, out, clean = base / "course", base / "out", base / "clean"
    # a clean run of the templates alone: their points, and a previous run's outputs in the folder
    clean.mkdir()
    for name in TEMPLATES:
        (clean / name).write_bytes((EXAMPLES / name).read_bytes())
    previous = _grade(clean, out, "--workers", "0")
    assert previous.returncode == 0, previous.stderr
    rows = list(csv.reader(io.StringIO((out / "grades.csv").read_text())))
    clean_points = {row[0]: row[2:] for row in rows[1:]}
    (out / "feedback" / ".alice.md.abcd1234.tmp").write_text("half")    # an interrupted older write
    (out / ".grades.csv.zz99xx11.tmp").write_text("half")
    course.mkdir()
    templates = {}
    for k in range(GOOD):
        name, data, template = _good(k)
        (course / name).write_bytes(data)
        templates[name.split(".")[0]] = clean_points[template.split(".")[0]]
    for relative, data in hostile_files().items():
        (course / relative).parent.mkdir(parents=True, exist_ok=True)
        (course / relative).write_bytes(data)
    os.link(course / "g001.yaml", course / "hardlink.yaml")              # g001 has two names now
    (base / "elsewhere").mkdir()
    (base / "elsewhere" / "x.yaml").write_bytes(_yaml("outside"))
    (course / "linked-folder").symlink_to(base / "elsewhere", target_is_directory=True)
    start = time.perf_counter()
    proc = _grade(course, out)
    seconds = time.perf_counter() - start
    return dict(course=course, out=out, proc=proc, seconds=seconds, points=templates)


def test_the_gradebook_and_summary_are_written_and_every_good_student_keeps_the_clean_points(hostile_run):
    proc, out = hostile_run["proc"], hostile_run["out"]
    assert proc.returncode == 0, proc.stderr.decode()[-2000:]
    rows = list(csv.reader(io.StringIO((out / "grades.csv").read_text(encoding="utf-8"))))
    by_id = {row[0]: row[2:] for row in rows[1:]}
    for student, points in hostile_run["points"].items():
        if student == "g001":                                    # its file has a second name: refused
            assert student not in by_id
            continue
        assert by_id.get(student) == points, student
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "students in grades.csv" in summary
    assert (out / "score_distribution.svg").is_file()
    assert (out / "score_distribution.png").read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert (out / "summary.csv").is_file()


def test_the_course_finishes_within_its_budget(hostile_run):
    assert hostile_run["seconds"] < BUDGET, hostile_run["seconds"]


def test_no_markup_escape_or_formula_reaches_any_output_or_the_terminal(hostile_run):
    out, proc = hostile_run["out"], hostile_run["proc"]
    files = [p for p in out.rglob("*") if p.is_file() and not p.name.startswith(".kinsolve")]
    assert len(files) > GOOD
    for path in files:
        name = path.relative_to(out).as_posix()
        if path.suffix == ".png":               # drawn from the scores and the sheet's title only
            continue
        text = path.read_text(encoding="utf-8")
        if path.suffix == ".md":
            assert_printable(name, text)
            assert_safe_markdown(name, text)
            prose = outside_code_spans(text)                      # what is not shown literally
            assert "<" not in prose and "](javascript:" not in prose, name
        elif path.suffix == ".csv":
            assert "<" not in text and "](javascript:" not in text, name
            assert_printable(name, text, "\r\n")
            assert_no_formula(name, text)
        elif path.suffix == ".svg":
            assert_printable(name, text)
            assert_inert_svg(name, text)
    terminal = proc.stdout.decode() + proc.stderr.decode()
    assert_printable("terminal", terminal)
    for bad in ESCAPES:
        assert bad not in terminal


def test_output_names_are_bounded_and_nothing_old_or_half_written_remains(hostile_run):
    out = hostile_run["out"]
    names = [p.relative_to(out / "feedback").as_posix() for p in (out / "feedback").rglob("*.md")]
    assert all(len(n.encode()) <= 120 for n in names), max(names, key=len)
    assert "alice.md" not in names and "bob.md" not in names        # the previous run's students
    assert not list(out.rglob("*.tmp")) and not (out / ".kinsolve-staging").exists()
    unidentified = [n for n in names if n.startswith("unidentified/")]
    assert len(unidentified) >= 5 + 7 + 5                              # long names, odd names, long ids


def _feedback(hostile_run, student: str) -> str:
    return (hostile_run["out"] / "feedback" / f"{student}.md").read_text(encoding="utf-8")


def test_ids_are_text_checked_alike_and_compared_without_case(hostile_run):
    out = hostile_run["out"]
    rows = {row[0]: row for row in csv.reader(io.StringIO((out / "grades.csv").read_text()))}
    assert "0x1F" in rows and "1000" not in rows and "1e3" in rows     # as written, not 31 or 1000.0
    assert "90" not in rows and "1:30" not in rows
    assert "Carol" not in rows and "carol" not in rows                 # one student claimed twice: not exported
    assert "g000" in rows                                              # "g000 " is refused, not trimmed into it
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "claimed by 2 files" in summary and "as 'carol'" in summary
    assert "'1:30' is not allowed" in summary and "'g000 ' is not allowed" in summary
    for digits in (65, 239, 300, 1000, 4000):
        assert f"long-id-{digits}.yaml" in summary
    assert "bigint-id.yaml" in summary                                 # 5,000 digits: an id as written, too long
    for student in ("bign", "bignj"):                                  # a 5,000-digit answer costs that answer only
        assert student in rows and "an integer of 5,000 digits" in _feedback(hostile_run, student)
    assert "internal error" not in summary


def test_each_smaller_hole_is_reported_for_its_file(hostile_run):
    out = hostile_run["out"]
    summary = (out / "summary.md").read_text(encoding="utf-8")
    for fragment in ("hardlink.yaml", "names (hard links)", "linked-folder", "symbolic link",
                     "a key must be a plain value", "aliases", "duplicate key '0'"):
        assert fragment in summary, fragment
    slow = _feedback(hostile_run, "slowpoke")                         # stopped, but under its own id
    assert f"took longer than {TIMEOUT} s" in slow
    many = _feedback(hostile_run, "many")
    assert len(many) < 5_000 and f"{MANY_KEYS} in all" in many          # one note for 31,000 unknown items
    assert len(_feedback(hostile_run, "manyf")) < 5_000
    rows = {row[0]: row for row in csv.reader(io.StringIO((out / "grades.csv").read_text()))}
    assert not any(name.startswith("amp") for name in rows)            # every amplifier refused
    assert "field 'name' ignored" in _feedback(hostile_run, "c0")     # | is no part of a name
    assert '`=HYPERLINK("http://evil")`' in _feedback(hostile_run, "c1")  # a name, shown as written


def test_markup_in_feedback_is_shown_as_text(hostile_run):
    """The student still sees what they wrote: in code spans, with control characters as escapes."""
    text = _feedback(hostile_run, "j0")
    html = MARKDOWN.render(text)
    assert "&lt;img src=x onerror=alert(1)&gt;" in html
    esc = _feedback(hostile_run, f"j{len(MARKUP)}")
    assert "\\x1b[2J\\x1b[H" in esc


def test_values_that_are_not_what_they_seem_and_device_names_get_what_the_rules_say(hostile_run):
    out = hostile_run["out"]
    rows = {row[0]: row for row in csv.reader(io.StringIO((out / "grades.csv").read_text()))}
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "setx" not in rows and "set-answer.yaml" in summary and "'!!set' is not supported" in summary
    complex_value = _feedback(hostile_run, "cplx")      # 8 + 0.005i is within 1e-3 of 8, but not a number of ours
    assert "not a real number" in complex_value and "**Total: 1 / 22 points**" in complex_value
    hexadecimal = _feedback(hostile_run, "hexy")        # only that answer is lost, and it is never printed
    assert "an integer of 4,002 digits (hexadecimal)" in hexadecimal and "**Total: 1 / 22 points**" in hexadecimal
    assert "f" * 50 not in hexadecimal and "internal error" not in hexadecimal
    feedback = {p.name for p in (out / "feedback").iterdir()}
    assert "CON.md" not in feedback and "_CON.md" in feedback and "CON" in rows
    assert "lpt1.txt.md" not in feedback and "_lpt1.txt.md" in feedback
    assert "**Total: 1 / 22 points**" in _feedback(hostile_run, "_CON")
    dodge = _feedback(hostile_run, "dodge")             # agrees at the points, atan2 hides 0.001*l1: a person's
    assert "left for a person to check" in dodge and "uses atan2" in dodge and "dodge" in summary
