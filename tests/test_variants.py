"""Variants of a randomised sheet: the draw, the constraints, the keys, the files, the grading, Moodle.

References are independent of kinsolve: the draw re-implemented from its documented scheme
(docs/variants.md), the tool wrench of problem 1 and the Jacobian of problem 2 by their textbook
formulas with numpy.
"""
from __future__ import annotations

import base64
import hashlib
import random
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import yaml

from kinsolve.errors import GradingError, InputError
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading import variants as V

ROOT = Path(__file__).resolve().parents[1]
SHEET = ROOT / "sheets" / "sheet03-variants.yaml"


def kinsolve(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "kinsolve", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=600)


def documented_draw(seed, problem, student, attempt, grid):
    """The documented draw: sha256 of seed, problem, student (casefolded, no spaces), attempt joined by
    U+001F, its first 16 bytes big-endian seeding random.Random; one randrange per quantity."""
    text = "\x1f".join((seed, problem, "".join(student.split()).casefold(), str(attempt)))
    rng = random.Random(int.from_bytes(hashlib.sha256(text.encode()).digest()[:16], "big"))
    return [g[rng.randrange(len(g))] for g in grid]


def grid(start, stop, step):
    start, stop, step = Fraction(start), Fraction(stop), Fraction(step)
    return [start + k * step for k in range(int((stop - start) / step) + 1)]


P1_GRID = [[Fraction(60), Fraction(90), Fraction(120)], grid(-120, -60, 15), grid(2, 9, 1), grid(3, 9, 1),
           grid(4, 10, 2)]


def tool_wrench(fy, mx, mz):
    """Problem 1: the sensor's wrench in {4} moved to the tip 9 along z4: f, n - p x f."""
    f, n = np.array([0, fy, 0.0]), np.array([mx, 0, mz], dtype=float)
    return f, n - np.cross([0, 0, 9.0], f)


def jacobian_3r(l1, l2, l3, t2, t3):
    """Problem 2: the 3R arm's J in frame {4} (the sheet's textbook result)."""
    s3, c3, c2, s23, c23 = np.sin(t3), np.cos(t3), np.cos(t2), np.sin(t2 + t3), np.cos(t2 + t3)
    return np.array([[0, l2 * s3, 0], [0, l2 * c3 + l3, l3], [-(l1 + l2 * c2 + l3 * c23), 0, 0],
                     [s23, 0, 0], [c23, 0, 0], [0, 1, 1]], dtype=float)


def drawn_wrench(d):
    return tool_wrench(float(d["force_y"]), float(d["moment_x"]), float(d["moment_z"]))


def drawn_jacobian(d):
    return jacobian_3r(*(float(d[n]) for n in ("l1", "l2", "l3")),
                       *(float(d[n]) * np.pi / 180 for n in ("theta2", "theta3")))


@pytest.fixture(scope="module")
def sheet():
    return load_sheet(SHEET)


@pytest.fixture(scope="module")
def keys(sheet):
    return V.prepare_keys(sheet)


def test_the_draw_is_the_documented_function_of_seed_problem_and_student(sheet):
    ts = V.templates(sheet)
    for student in ("s1", "S 1", "alice", "0123"):
        pv = V.variant(sheet, ts, student).problems[0]
        expected = documented_draw(sheet.seed, "p1", student, pv.attempt, P1_GRID)
        assert [v for _, v in pv.drawn] == expected
    # stable when the roster changes: a student's variant does not depend on the others
    a = V.course_variants(sheet, ["x1", "x2", "x3"], checked=0)
    b = V.course_variants(sheet, ["x3", "y9"], checked=0)
    assert a[2].problems[0].text == b[0].problems[0].text and a[2].id == b[0].id


@pytest.mark.slow
def test_substituted_keys_equal_fresh_derivations_and_a_difference_fails_loudly(sheet):
    vs = V.course_variants(sheet, [f"t{i}" for i in range(4)], checked=4)     # check_fresh on every one
    pv = vs[0].problems[0]
    wrong = pv.derivation.quantity("tool_moment")
    import dataclasses
    import sympy
    bad_steps = tuple(dataclasses.replace(s, expression=s.expression + sympy.ones(*s.expression.shape))
                      if s.name == "n_3" else s for s in pv.derivation.steps)
    tampered = dataclasses.replace(pv, derivation=dataclasses.replace(pv.derivation, steps=bad_steps))
    with pytest.raises(GradingError, match="differs from a fresh derivation"):
        V.check_fresh(tampered, ["n_3"])
    assert wrong is not None


def test_keys_are_the_independent_values(keys):
    for student in ("k1", "k2", "k3"):
        v = keys.variant(student)
        d1, d2 = dict(v.problems[0].drawn), dict(v.problems[1].drawn)
        f, m = drawn_wrench(d1)
        key = keys.key_for(student)
        p1 = key.problem("p1").references
        assert np.allclose(np.ravel(p1["tool_force"].values.config).real, f)
        assert np.allclose(np.ravel(p1["tool_moment"].values.config).real, m)
        J = drawn_jacobian(d2)
        assert np.allclose(np.ravel(key.problem("p2").references["J_value"].values.config).real, J.ravel())


@pytest.mark.slow
def test_300_students_300_variants_none_near_singular(tmp_path):
    from kinsolve.course.variants import write_variants
    roster = tmp_path / "participants.csv"          # Moodle's participants export
    roster.write_text("First name,Last name,ID number,Email address\n"
                      + "".join(f"Student,No{i},s{i:04d},s{i:04d}@example.org\n" for i in range(300)))
    done = write_variants(SHEET, roster, tmp_path / "out", reports=False)
    vs = done.variants
    assert len(vs) == 300 and len({v.student for v in vs}) == 300
    rows = (tmp_path / "out" / "manifest.csv").read_text().splitlines()
    assert len(rows) == 301 and rows[1].startswith("s0000,")
    assert all((tmp_path / "out" / f"s{i:04d}" / "p2.yaml").is_file() for i in range(300))
    same = {who for _, who in done.same}
    assert all(r.rsplit(",", 1)[1] == "" for r in rows[1:]) == (not same)
    for v in vs:
        d2 = dict(v.problems[1].drawn)
        J = drawn_jacobian(d2)
        sigma = np.linalg.svd(J, compute_uv=False)
        assert sigma.min() / sigma.max() >= 0.1


SINGLE = """title: One choice
seed: 7
problems:
  p1:
    problem:
      robot: planar_2r
      task: statics
      parameters: {{a1: 0.5, a2: 0.3}}
      configuration: {{theta1: 0, theta2: 30 deg}}
      wrench: {{frame: 2, force: [0, -10, 0], moment: [0, 0, 0]}}
    randomize:
      theta2: {{choices: [60 deg]}}
{extra}    items:
      tau: {{points: 2, accept: number}}
"""


def single_sheet(tmp_path, extra=""):
    path = tmp_path / "single.yaml"
    path.write_text(SINGLE.format(extra=extra))
    return path


def test_two_students_with_the_same_draw_are_reported(tmp_path):
    sheet = single_sheet(tmp_path)
    roster = tmp_path / "roster.csv"
    roster.write_text("student,name\nu1,A\nu2,B\n")
    done = kinsolve("variants", str(sheet), "--roster", str(roster), "-o", str(tmp_path / "out"), "--no-reports")
    assert done.returncode == 0, done.stderr
    assert "students u1, u2 drew the same values" in done.stderr
    rows = (tmp_path / "out" / "manifest.csv").read_text().splitlines()
    assert rows[1].endswith(",u2") and rows[2].endswith(",u1")


def test_digits_refuses_after_bounded_attempts_and_accepts_exact_keys(tmp_path):
    s = single_sheet(tmp_path, "      digits: 4\n      attempts: 5\n").read_text()
    (tmp_path / "exact.yaml").write_text(s)
    assert load_sheet(tmp_path / "exact.yaml")     # tau = -(10 a1 c2 + 10 a2) at 60 deg: exact
    V.course_variants(load_sheet(tmp_path / "exact.yaml"), ["d1"], checked=1)
    (tmp_path / "irrational.yaml").write_text(s.replace("[60 deg]", "[45 deg]"))
    with pytest.raises(InputError) as err:
        V.course_variants(load_sheet(tmp_path / "irrational.yaml"), ["d1"])
    message = err.value.message()
    assert "irrational.yaml" in message and "problems.p1.randomize" in message and "5 attempts" in message


@pytest.mark.parametrize("block, field, words", [
    ("      theta9: {from: 0, to: 1, step: 1}\n", "theta9", "can draw theta1, theta2, a1, a2"),
    ("      theta1: {from: 0 deg, to: 90 deg, step: 7 deg}\n", "step", "does not divide"),
    ("      theta1: {from: 90 deg, to: 0 deg, step: 1 deg}\n", "to", "below"),
    ("      theta1: {choices: [30]}\n", "choices", "degrees"),
    ("      well_conditioned: 2\n", "well_conditioned", "(0, 1]"),
])
def test_bad_randomize_input_is_one_message_with_file_field_line_and_status_2(tmp_path, block, field, words):
    sheet = single_sheet(tmp_path, block)
    done = kinsolve("grade", str(sheet), str(tmp_path))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert re.search(r"single\.yaml:\d+: problems\.p1\.randomize", done.stderr) and field in done.stderr
    assert words in done.stderr


def test_a_randomised_sheet_needs_a_seed(tmp_path):
    path = single_sheet(tmp_path)
    path.write_text(path.read_text().replace("seed: 7\n", ""))
    with pytest.raises(InputError, match="needs a seed"):
        load_sheet(path)


@pytest.mark.slow
def test_a_rerun_writes_the_same_bytes(tmp_path):
    roster = tmp_path / "roster.csv"
    roster.write_text("student\nr1\nr2\n")
    out = tmp_path / "out"
    assert kinsolve("variants", str(SHEET), "--roster", str(roster), "-o", str(out)).returncode == 0
    first = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert kinsolve("variants", str(SHEET), "--roster", str(roster), "-o", str(out)).returncode == 0
    assert first == {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    names = {p.relative_to(out).as_posix() for p in first}
    assert {"manifest.csv", "r1/p1.yaml", "r1/student/p1.md", "r1/student/p1.html", "r1/solution/p2.html",
            "r1/student/index.md", "r1/solution/index.html"} <= names
    index = (out / "r1" / "student" / "index.md").read_text()
    assert "p1.md" in index and "p2.md" in index
    # a variant's report is what kinsolve report gives for its problem file
    again = kinsolve("report", str(out / "r1" / "p1.yaml"), "-o", str(tmp_path / "again"), "--audience", "student")
    assert again.returncode == 0
    assert (tmp_path / "again" / "p1.md").read_text().split("\n", 1)[1] == \
        (out / "r1" / "student" / "p1.md").read_text().split("\n", 1)[1]


@pytest.mark.slow
def test_a_generated_course_grades_to_the_intended_points_and_copies_are_flagged(tmp_path, keys):
    students = [f"c{i:02d}" for i in range(12)]
    subs = tmp_path / "subs"
    subs.mkdir()
    intended, copier = {}, {}
    for i, who in enumerate(students):
        source = students[(i + 1) % len(students)] if i % 4 == 3 else who      # every fourth copies a neighbour
        v = keys.variant(source)
        d1, d2 = dict(v.problems[0].drawn), dict(v.problems[1].drawn)
        f, m = drawn_wrench(d1)
        J = drawn_jacobian(d2)
        answers = {"tool_force": [round(float(x), 4) for x in f], "tool_moment": [round(float(x), 4) for x in m]}
        points = Fraction(3) if source == who else Fraction(0)
        if i % 4 == 1:                                   # one wrong entry of three in the tool moment
            answers["tool_moment"][0] += 5
            points = Fraction(1) + Fraction(2) * Fraction(2, 3)
        if i % 4 == 2:                                   # follow-through: f_2 rotated from a wrong f_3
            fy = int(d1["force_y"]) + 1                  # f_3 = Rz(theta4) f_4; f_2 = Rx(45 deg) Rz(theta3) f_3
            answers["f_3"] = [f"-{fy}*s4", f"{fy}*c4", 0]
            answers["f_2"] = [f"-{fy}*s34", f"{fy}/sqrt(2)*c34", f"{fy}/sqrt(2)*c34"]
            points += Fraction(1, 3) + 1                 # f_3: only its zero entry right; f_2 follows in full
        own = keys.variant(who)
        if source != who:                                 # a copy: right where the two variants agree
            o1 = dict(own.problems[0].drawn)
            fo, mo = drawn_wrench(o1)
            points = Fraction(sum(np.isclose(f, fo)), 3) + 2 * Fraction(sum(np.isclose(m, mo)), 3)
            copier[who] = source
        p2 = {"J_value": [[round(float(x), 5) for x in row] for row in J.tolist()]}
        if source == who:
            points += 2
        else:
            o2 = dict(own.problems[1].drawn)
            Jo = drawn_jacobian(o2)
            points += 2 * Fraction(int(np.isclose(J, Jo, rtol=1e-3, atol=1e-6).sum()), 18)
        intended[who] = points
        (subs / f"{who}.yaml").write_text(yaml.safe_dump({"student": who, "answers": {"p1": answers, "p2": p2}}))
    out = tmp_path / "grades"
    done = kinsolve("grade", str(SHEET), str(subs), "-o", str(out), "-w", "0")
    assert done.returncode == 0, done.stderr
    rows = [line.split(",") for line in (out / "grades.csv").read_text().splitlines()[1:]]
    got = {r[0]: Fraction(r[-1]) for r in rows}
    for who, points in intended.items():
        assert abs(got[who] - points) <= Fraction(1, 100), who
    import csv
    items = {(r["problem"], r["item"]): r for r in csv.DictReader((out / "summary.csv").open())}
    assert set(items) == {(p.id, i.name) for p in keys.sheet.problems for i in p.items}   # one row per item
    assert items[("p1", "tool_force")]["graded"] == str(len(students))      # across every variant
    right = sum(1 for who in students if who not in copier)                 # the copies are wrong in x or y
    assert int(items[("p1", "tool_force")]["full_marks"]) >= right
    feedback = (out / "feedback" / "c02.md").read_text()
    assert "follow" in feedback.lower()
    summary = (out / "summary.md").read_text()
    assert all(f"({who}) matches the variant of student {source}" in done.stdout.replace("\n", " ")
               for who, source in copier.items())
    table = summary.split("another student's numbers")[1]
    flagged = dict(re.findall(r"\| `[^`]+` \| `([^`]+)` \| `([^`]+)` \|", table))
    assert flagged == copier


@pytest.mark.slow
def test_moodle_quiz_structure(tmp_path, keys):
    out = tmp_path / "quiz.xml"
    done = kinsolve("export", "moodle", str(SHEET), "-o", str(out), "--count", "3")
    assert done.returncode == 0, done.stderr
    root = ET.parse(out).getroot()
    questions = [q for q in root if q.get("type") == "cloze"]
    names = [q.find("name/text").text for q in questions]
    assert len(questions) == 6 and len(set(names)) == 6
    for q in questions:
        text = q.find("questiontext/text").text
        pictures = re.findall(r'src="data:image/svg\+xml;base64,([A-Za-z0-9+/=]+)"', text)
        assert pictures and all(base64.b64decode(p).startswith(b"<svg") for p in pictures)
        assert "<svg" not in text
        values = [float(v) for v in re.findall(r"\{1:NUMERICAL:=([-0-9.]+):[0-9.]+\}", text)]
        name = q.find("name/text").text
        who = re.search(r"(variant-\d+)", name).group(1)
        v = keys.variant(who)
        if " p2 " in name:
            d2 = dict(v.problems[1].drawn)
            J = drawn_jacobian(d2)
            assert np.allclose(values, J.ravel(), atol=1e-9)
        else:
            d1 = dict(v.problems[0].drawn)
            f, m = drawn_wrench(d1)
            assert np.allclose(values[-6:], np.concatenate([f, m]), atol=1e-9)


from decimal import Decimal, localcontext  # noqa: E402

from hypothesis import given, settings, strategies as st  # noqa: E402

from kinsolve.grading.randomize import Range, represented, value_text  # noqa: E402

fractions = st.builds(Fraction, st.integers(-10 ** 6, 10 ** 6), st.sampled_from([1, 2, 3, 4, 5, 8, 10, 7, 100, 1000]))


@settings(database=None, max_examples=200)
@given(fractions, st.booleans())
def test_a_drawn_value_written_reads_back_exactly(value, angle):
    text = value_text(value, angle)
    number = text.removesuffix(" deg")
    assert (" deg" in text) == angle
    assert Fraction(number) == value          # Fraction reads both "0.125" and "1/3"
    if "/" not in number:
        assert Decimal(number) == Decimal(value.numerator) / Decimal(value.denominator)


@settings(database=None, max_examples=200)
@given(fractions, st.integers(1, 8))
def test_significant_digits_against_decimal(value, digits):
    with localcontext() as context:
        context.prec = 60
        d = Decimal(value.numerator) / Decimal(value.denominator)
    if Fraction(d) != value:                  # no finite decimal
        assert not represented(value, digits)
        return
    significant = len(d.normalize().as_tuple().digits) if value else 0
    assert represented(value, digits) == (significant <= digits)


@settings(database=None, max_examples=100)
@given(st.integers(-50, 50), st.integers(1, 40), st.integers(1, 20), st.sampled_from([1, 2, 5, 10]))
def test_a_grid_is_every_step_from_start_to_stop(a, n, k, den):
    start, step = Fraction(a, den), Fraction(k, den)
    points = Range(start, start + n * step, step).points()
    assert len(points) == n + 1 and points[0] == start and points[-1] == start + n * step
    assert all(q - p == step for p, q in zip(points, points[1:]))


@pytest.mark.slow
def test_moodle_escapes_titles_and_texts(tmp_path):
    sheet = single_sheet(tmp_path)
    sheet.write_text(sheet.read_text().replace("title: One choice", 'title: "A <b> & ]]> sheet"')
                     .replace("      robot: planar_2r", '      description: "x < y & ]]> z"\n      robot: planar_2r'))
    out = tmp_path / "quiz.xml"
    done = kinsolve("export", "moodle", str(sheet), "-o", str(out), "--count", "2")
    assert done.returncode == 0, done.stderr
    root = ET.parse(out).getroot()                  # parses: every text escaped or in CDATA
    category = root[0].find("category/text").text
    assert category == "$course$/A <b> & ]]> sheet/p1"
    questions = [q for q in root if q.get("type") == "cloze"]
    assert len({q.find("name/text").text for q in questions}) == 2
    texts = [q.find("questiontext/text").text for q in questions]
    assert all("x &lt; y &amp; ]]&gt; z" in t for t in texts), texts[0][:2000]
    assert "<b> &" not in out.read_text().split("<category>")[1].split("</category>")[0]


RATES = """title: Rates
seed: 3
problems:
  p1:
    problem:
      robot: planar_2r
      task: velocity
      frame: 2
      parameters: {a1: 0.5, a2: 0.3}
      configuration: {theta1: 0, theta2: 30 deg}
      joint_velocities: {dtheta1: 1, dtheta2: 2}
    randomize:
      dtheta1: {from: -2, to: 2, step: 0.5}
      dtheta2: {from: 0.5, to: 2, step: 0.5}
      theta2: {from: 15 deg, to: 165 deg, step: 15 deg}
      a1: {from: 0.3, to: 0.9, step: 0.1}
    items:
      v_2: {points: 3, accept: number}
"""


def test_drawn_joint_rates_give_the_lecture_tip_velocity(tmp_path):
    path = tmp_path / "rates.yaml"
    path.write_text(RATES)
    sheet = load_sheet(path)
    keys = V.prepare_keys(sheet)
    for student in ("a", "b", "c", "d"):
        d = {n: float(v) for n, v in keys.variant(student).problems[0].drawn}
        s2, c2 = np.sin(np.radians(d["theta2"])), np.cos(np.radians(d["theta2"]))
        a1, a2, r1, r2 = d["a1"], 0.3, d["dtheta1"], d["dtheta2"]
        v2 = [s2 * a1 * r1, a1 * c2 * r1 + a2 * (r1 + r2), 0]     # the lecture's ²v₂ of the planar 2R arm
        got = keys.key_for(student).problem("p1").references["v_2"].values.config.ravel().real
        assert np.allclose(got, v2)
        text = keys.variant(student).problems[0].text
        assert yaml.safe_load(text)["joint_velocities"] == {"dtheta1": d["dtheta1"], "dtheta2": d["dtheta2"]}


def test_a_robot_found_next_to_the_sheet_is_written_into_the_variant(tmp_path):
    (tmp_path / "robots.yaml").write_text(
        "arm2:\n  convention: standard\n  parameters: {b1: 0.5, b2: 0.3}\n  links:\n"
        "    - {joint: revolute, theta: theta1, d: 0, a: b1, alpha: 0}\n"
        "    - {joint: revolute, theta: theta2, d: 0, a: b2, alpha: 0}\n")
    sheet = single_sheet(tmp_path).read_text().replace("robot: planar_2r", "robot: arm2") \
        .replace("parameters: {a1: 0.5, a2: 0.3}", "parameters: {b1: 0.5, b2: 0.3}")
    (tmp_path / "near.yaml").write_text(sheet.replace("theta2: {choices: [60 deg]}", "b1: {choices: [0.7]}"))
    near = load_sheet(tmp_path / "near.yaml")
    pv = V.variant(near, V.templates(near), "z1").problems[0]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "p1.yaml").write_text(pv.text)
    from kinsolve.io.problems import load_problem
    problem = load_problem(elsewhere / "p1.yaml")       # no robots.yaml here: the robot is in the file
    assert {s.name: v for s, v in problem.parameters}["b1"] == Fraction(7, 10)
    from kinsolve.solvers.registry import solve
    tau = [float(x) for row in solve(problem).quantity("tau").value for x in row]
    # planar 2R, force (0, -10) at the tip in frame 2, theta2 = 30 deg: tau = -(10 b1 c2 + 10 b2), -10 b2
    assert np.allclose(tau, [-(10 * 0.7 * np.cos(np.radians(30)) + 3), -3])


@pytest.mark.slow
def test_a_student_without_an_admissible_draw_does_not_stop_the_batch(tmp_path):
    sheet = single_sheet(tmp_path, "      digits: 4\n      attempts: 1\n")
    sheet.write_text(sheet.read_text().replace("[60 deg]", "[45 deg, 60 deg]"))
    loaded = load_sheet(sheet)
    ts = V.templates(loaded)
    ok, refused = [], []
    for k in range(12):
        try:
            d = dict(V.variant(loaded, ts, f"w{k}").problems[0].drawn)
            ok.append((f"w{k}", d))
        except InputError:
            refused.append(f"w{k}")
    assert ok and refused                      # 45 deg never gives exact torques; 60 deg does
    subs = tmp_path / "subs"
    subs.mkdir()
    for who in [w for w, _ in ok] + refused:
        (subs / f"{who}.yaml").write_text(yaml.safe_dump({"student": who, "answers": {"p1": {"tau": [0, 0]}}}))
    done = kinsolve("grade", str(sheet), str(subs), "-o", str(tmp_path / "out"), "-w", "0")
    assert done.returncode == 0, done.stderr
    grades = (tmp_path / "out" / "grades.csv").read_text()
    assert all(f"\n{w}," in grades for w, _ in ok)
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert all(f"`{w}.yaml`" in summary for w in refused) and "no variant for this student" in summary
