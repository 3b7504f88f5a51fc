"""A course graded as a lecturer would grade it: every student gets the points the rules intend.

A sheet of three problems -- the Stanford arm's statics with a sensor wrench and a rotated tool, an
own modified-DH RPR arm's ⁴J and singularities, the SCARA's velocities with joint rates given as
decimals -- and a generated course: each student makes one slip (or none, or writes zeros
throughout) and works on consistently from it, writing formulas, numbers at the configuration, or
one and then the other.

The intended points are computed here, not by kinsolve: every quantity comes from the independent
reference arm (``tests/reference_arm.py``: the DH links written out, rigid-body propagation), the
Jacobian from differentiating its forward kinematics, and the credit from the rules as
docs/grading.md states them (*Checking*, *Follow-through*): an entry right as given earns its share
of the item; one that follows from the student's own earlier answers -- the same recursion
applied to their values, as functions where every input and the answer are formulas, else at the
configuration, never from zeros -- earns the item's follow-through share; formulas are compared
here at random points of this test's own.
"""
from __future__ import annotations

import csv
import io
import random
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
import sympy
import yaml
from sympy import Matrix, Rational, pi

from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import parse_submission
from tests.reference_arm import Arm

ROOT = Path(__file__).resolve().parent.parent
DEG = pi / 180

ROBOTS = """\
rpr:
  title: RPR arm (modified DH)
  convention: modified
  links:
    - {joint: revolute,  alpha: 0,       a: 0,  d: 0,  theta: theta1}
    - {joint: prismatic, alpha: 90 deg,  a: l1, d: d2, theta: 0}
    - {joint: revolute,  alpha: -90 deg, a: 0,  d: 0,  theta: theta3}
    - {joint: fixed,     alpha: 0,       a: l3, d: 0,  theta: 0}
"""
PROBLEMS = {
    "stanford_statics.yaml": """\
title: Stanford arm — joint loads from a wrist sensor, and a rotated tool
robot: stanford
task: statics
configuration: {theta1: 30 deg, theta2: 60 deg, d3: 0.5, theta4: 20 deg, theta5: 45 deg, theta6: -30 deg}
wrench: {frame: 6, force: [1, 2, 3], moment: [0.1, 0.2, 0.3]}
tool: {frame: 6, position: [0, 0, 0.1], rotation: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}
""",
    "rpr_jacobian.yaml": """\
title: RPR arm — its Jacobian in frame 4
robot: rpr
task: jacobian
frame: 4
configuration: {theta1: 30 deg, d2: 0.5, theta3: 45 deg}
parameters: {l1: 1, l3: 0.5}
""",
    "rpr_singularity.yaml": """\
title: RPR arm — singularities
robot: rpr
task: singularity
rows: [vx, vy, wz]
""",
    "scara_velocity.yaml": """\
title: SCARA — velocities, link by link
robot: scara
task: velocity
configuration: {theta1: 30 deg, theta2: 45 deg, d3: 0.1, theta4: 20 deg}
joint_velocities: {dtheta1: 0.5, dtheta2: -0.2, dd3: 0.05, dtheta4: 0.1}
""",
}
SHEET = """\
title: Sheet 05
problems:
  p1:
    file: stanford_statics.yaml
    items:
      f_5: {points: 1}
      n_5: {points: 1}
      f_3: {points: 1}
      n_3: {points: 2}
      tau: {points: 2, accept: number}
      tool_force: {points: 1}
      tool_moment: {points: 1}
  p2:
    file: rpr_jacobian.yaml
    items:
      J: {points: 6, accept: formula}
  p3:
    file: rpr_singularity.yaml
    items:
      det: {points: 1, accept: formula}
  p4:
    file: scara_velocity.yaml
    items:
      omega_2: {points: 1}
      v_2: {points: 1}
      omega_4: {points: 1}
      v_4: {points: 2}
      omega_0: {points: 1}
      v_0: {points: 2, follow_through: 0.5}
"""
ITEMS = {pid: spec["items"] for pid, spec in yaml.safe_load(SHEET)["problems"].items()}
TOLERANCE = (1e-3, 1e-6)          # the sheet's default: relative, absolute

# --- the reference arms and their values ----------------------------------------------------------

d = Rational
STANFORD = Arm("standard", [("revolute", 0, d("0.412"), 0, -pi / 2), ("revolute", 0, d("0.154"), 0, pi / 2),
                            ("prismatic", -pi / 2, 0, d("0.0203"), 0), ("revolute", 0, 0, 0, -pi / 2),
                            ("revolute", 0, 0, 0, pi / 2), ("revolute", 0, 0, 0, 0)])
SCARA = Arm("standard", [("revolute", 0, d("0.387"), d("0.325"), 0), ("revolute", 0, 0, d("0.275"), pi),
                         ("prismatic", 0, 0, 0, 0), ("revolute", 0, 0, 0, 0)])
L1, L3 = sympy.symbols("l1 l3")
RPR = Arm("modified", [("revolute", 0, 0, 0, 0), ("prismatic", 0, 0, L1, pi / 2), ("revolute", 0, 0, 0, -pi / 2),
                       ("fixed", 0, 0, L3, 0)])
F6, N6 = Matrix([1, 2, 3]), Matrix([d(1, 10), d(2, 10), d(3, 10)])
TOOL_P, TOOL_R = Matrix([0, 0, d(1, 10)]), Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])


def _config(arm: Arm, q, rates=()) -> dict:
    return {**dict(zip(arm.q, q)), **dict(zip(arm.dq, rates))}


CONFIG = {"p1": _config(STANFORD, (30 * DEG, 60 * DEG, d(1, 2), 20 * DEG, 45 * DEG, -30 * DEG)),
          "p2": {**_config(RPR, (30 * DEG, d(1, 2), 45 * DEG)), L1: 1, L3: d(1, 2)},
          "p3": None,
          "p4": _config(SCARA, (30 * DEG, 45 * DEG, d(1, 10), 20 * DEG), (d(1, 2), d(-2, 10), d(5, 100), d(1, 10)))}


class Graph:
    """The steps of a derivation as the documents name them: step -> (function of the inputs, inputs)."""

    def __init__(self) -> None:
        self.nodes: dict[str, tuple] = {}

    def add(self, name: str, function, *inputs: str) -> None:
        self.nodes[name] = (function, inputs)

    def evaluate(self, overrides: dict[str, Matrix] | None = None) -> dict[str, Matrix]:
        """Every step from the givens, in order -- with ``overrides`` standing for the computed values
        (a student's slip, from which they work on)."""
        values: dict[str, Matrix] = {}
        for name, (function, inputs) in self.nodes.items():
            values[name] = (overrides or {}).get(name, function(*(values[i] for i in inputs)))
        return values


def _statics() -> Graph:
    """Stanford arm (standard DH), the wrench at frame 6: ⁱfᵢ = ⁱᵢ₊₁R ⁱ⁺¹fᵢ₊₁, ⁱnᵢ = ⁱᵢ₊₁R ⁱ⁺¹nᵢ₊₁ +
    ⁱPᵢ₊₁ × ⁱfᵢ; τⱼ the moment (force: the prismatic joint 3) along ẑ of frame j - 1; the tool's wrench
    Rᵀf, Rᵀ(n - P × f)."""
    g, arm = Graph(), STANFORD
    g.add("f_6", lambda: F6)
    g.add("n_6", lambda: N6)
    for i in range(5, -1, -1):
        R, P = arm.links[i]
        g.add(f"f_{i}", lambda f, R=R: R * f, f"f_{i + 1}")
        g.add(f"n_{i}", lambda n, f, R=R, P=P: R * n + P.cross(f), f"n_{i + 1}", f"f_{i}")
    for j in range(1, 7):
        source = f"{'f' if arm.rows[j - 1][0] == 'prismatic' else 'n'}_{j - 1}"
        g.add(f"tau_{j}", lambda x: Matrix([x[2]]), source)
    g.add("tau", lambda *t: Matrix([x[0] for x in t]), *(f"tau_{j}" for j in range(1, 7)))
    g.add("tool_force", lambda f: TOOL_R.T * f, "f_6")
    g.add("tool_moment", lambda n, f: TOOL_R.T * (n - TOOL_P.cross(f)), "n_6", "f_6")
    return g


def _velocity() -> Graph:
    """SCARA (standard DH): ⁱωⱼ = ⁱωᵢ + θ̇ⱼ ẑ, ⁱvⱼ = ⁱvᵢ + ⁱωⱼ × ⁱPⱼ (+ ḋⱼ ẑ), each turned into frame j;
    the end's twist turned into the base (the results ``omega_0``, ``v_0``)."""
    g, arm, zero = Graph(), SCARA, Matrix([0, 0, 0])
    g.add("omega_0_0", lambda: zero)
    g.add("v_0_0", lambda: zero)
    for j in range(1, 5):
        i, (R, P) = j - 1, arm.links[j - 1]
        w_i, v_i = ("omega_0_0", "v_0_0") if i == 0 else (f"omega_{i}", f"v_{i}")
        rate, z = arm.rates[j - 1], Matrix([0, 0, 1])
        if arm.rows[j - 1][0] == "revolute":
            g.add(f"omega_{i}_{j}", lambda w, rate=rate: w + rate * z, w_i)
            w_ij, slide = f"omega_{i}_{j}", zero
        else:
            w_ij, slide = w_i, rate * z
        g.add(f"omega_{j}", lambda w, R=R: R.T * w, w_ij)
        g.add(f"v_{i}_{j}", lambda v, w, P=P, slide=slide: v + w.cross(P) + slide, v_i, w_ij)
        g.add(f"v_{j}", lambda v, R=R: R.T * v, f"v_{i}_{j}")
    R04 = arm.rotation(0, 4)
    g.add("omega_0", lambda w: R04 * w, "omega_4")
    g.add("v_0", lambda v: R04 * v, "v_4")
    return g


def _rpr() -> Graph:
    """⁴J from ∂⁰p/∂q and the joint axes (modified DH: joint j turns about ẑ of frame j), both blocks
    turned into frame 4; the singularity problem's rows vx, vy, wz of ⁰J and their determinant."""
    g, arm = Graph(), RPR
    R04, p = arm.forward(4)
    Jv = p.jacobian(list(arm.q))
    axes = [arm.forward(j)[0] * Matrix([0, 0, 1]) if arm.rows[j - 1][0] == "revolute" else Matrix([0, 0, 0])
            for j in (1, 2, 3)]
    Jw = Matrix.hstack(*axes)
    g.add("J", lambda: Matrix.vstack(R04.T * Jv, R04.T * Jw))
    g.add("det", lambda: Matrix([Matrix.vstack(Jv[:2, :], Jw[2:, :]).det()]))
    return g


GRAPHS = {"p1": _statics(), "p2": _rpr(), "p3": _rpr(), "p4": _velocity()}
TRUTH = {pid: g.evaluate() for pid, g in GRAPHS.items()}

# --- how this test compares -----------------------------------------------------------------------

RNG = random.Random(5)
POINTS = [{**{s: RNG.uniform(-3, 3) for s in (*STANFORD.q, *SCARA.q, *RPR.q)},
           **{s: RNG.uniform(-2, 2) for s in (*STANFORD.dq, *SCARA.dq, *RPR.dq)},
           L1: RNG.uniform(0.5, 2), L3: RNG.uniform(0.5, 2)} for _ in range(6)]


def _number(x, point) -> complex:
    return complex(sympy.N(sympy.sympify(x).xreplace(point), 20))


def _close(a: complex, b: complex) -> bool:
    relative, absolute = TOLERANCE
    return abs(a - b) <= max(relative * max(abs(a), abs(b)), absolute)


def _same_function(a, b) -> bool:
    return all(abs(_number(a, p) - _number(b, p)) <= 1e-9 * max(1.0, abs(_number(b, p))) for p in POINTS)


def _constant(x) -> bool:
    """The same value at every one of this test's points (``sin(θ)² + cos(θ)²`` is the constant 1)."""
    values = [_number(x, p) for p in POINTS]
    return all(abs(v - values[0]) <= 1e-12 * max(1.0, abs(values[0])) for v in values)


def _zero(x, point: dict | None) -> bool:
    """Zero within the absolute tolerance: at this test's points (a function), or at the configuration."""
    return all(abs(_number(x, p)) <= TOLERANCE[1] for p in ([point] if point is not None else POINTS))


# --- a student --------------------------------------------------------------------------------

class Answer:
    """One answer: the value the student worked out, written as formulas or as numbers at the configuration."""

    def __init__(self, value: Matrix, number: bool, config: dict | None) -> None:
        self.value, self.number = value, number and config is not None
        self.entries = [sympy.Float(f"{float(_number(x, config).real):.6g}") if self.number else x for x in value]

    def written(self) -> list:
        """As a submission holds it: a list for a vector, a list of rows for a matrix."""
        flat = [float(x) if self.number else str(x) for x in self.entries]
        rows, cols = self.value.shape
        return flat if cols == 1 else [flat[i * cols:(i + 1) * cols] for i in range(rows)]


def _own(pid: str, answers: dict[str, Answer], name: str, memo: dict) -> tuple[Matrix, tuple, bool]:
    """The student's value of a step (docs/grading.md, *Follow-through*): their answer; the expected one for
    a step the sheet asks for and they left out; any other step recomputed from their values of its
    inputs, or the expected one when none is theirs.  With the answers it comes from, and whether it is
    known as a function (else at the configuration only)."""
    if name in answers:
        a = answers[name]
        return Matrix(a.entries), (name,), not a.number
    if name in ITEMS[pid]:
        return TRUTH[pid][name], (), True
    if name not in memo:
        memo[name] = _recomputed(pid, answers, name, memo) or (TRUTH[pid][name], (), True)
    return memo[name]


def _recomputed(pid: str, answers: dict[str, Answer], name: str, memo: dict):
    function, inputs = GRAPHS[pid].nodes[name]
    if not inputs:
        return None
    values = [_own(pid, answers, i, memo) for i in inputs]
    used = tuple(dict.fromkeys(u for _, own, _ in values for u in own))
    config = CONFIG[pid]
    for i, (value, own, formula) in zip(inputs, values):      # nothing follows from zeros
        if own and all(_zero(x, None if formula else config) for x in value) and \
                not all(_zero(x, None) for x in TRUTH[pid][i]):
            return None
    if not used:
        return None
    return function(*(v for v, _, _ in values)), used, all(f for _, _, f in values)


def _entry_right(given, number: bool, truth, accept: str, config) -> bool:
    if not number and accept == "number":
        return _close(_number(given, config), _number(truth, config))
    if not number:
        return _same_function(given, truth)
    if _constant(truth):
        return _close(_number(given, {}), _number(truth, POINTS[0]))
    return accept != "formula" and config is not None and _close(_number(given, {}), _number(truth, config))


def _entry_follows(given, number: bool, target, as_function: bool, truth, accept: str, config) -> bool:
    if accept == "formula" and number and not _constant(truth):
        return False
    at_points = accept != "number" and not number and as_function
    where = None if at_points else config
    if _zero(target, where) and not _zero(truth, where if where is not None else None):
        return False
    if at_points:
        return _same_function(given, target)
    return _close(_number(given, config), _number(target, config))


def intended(answers: dict[str, dict[str, Answer]]) -> Fraction:
    """The points the rules give these answers, item by item."""
    total = Fraction(0)
    for pid, items in ITEMS.items():
        own, memo, config = answers.get(pid, {}), {}, CONFIG[pid]
        for name, spec in items.items():
            if name not in own:
                continue
            a, truth = own[name], TRUTH[pid][name]
            accept, share = spec.get("accept", "either"), Fraction(spec.get("follow_through", 1))
            found = _recomputed(pid, own, name, memo)
            credit = Fraction(0)
            for k, (given, right) in enumerate(zip(a.entries, truth)):
                if _entry_right(given, a.number, right, accept, config):
                    credit += 1
                elif share and found and _entry_follows(given, a.number, found[0][k], found[2], right, accept, config):
                    credit += share
            total += Fraction(spec["points"]) * credit / len(truth)
    return total


# --- the course ---------------------------------------------------------------------------------

c4, c6, s5 = sympy.cos(STANFORD.q[3]), sympy.cos(STANFORD.q[5]), sympy.sin(STANFORD.q[4])
SLIPS = {   # a student's one slip: (problem, step) -> what they added to it; then they work on from it
    "right": {},
    "f5_sign": {("p1", "f_5"): lambda v: Matrix([-2 * v[0], 0, 0])},
    "n5_lever": {("p1", "n_5"): lambda v: Matrix([0, c6 / 5, -s5 / 10])},
    "f3_and_on": {("p1", "f_3"): lambda v: Matrix([c4, 0, 1])},
    "v2_sign": {("p4", "v_2"): lambda v: Matrix([-2 * v[0], 0, 0])},
    "omega2": {("p4", "omega_2"): lambda v: Matrix([0, 0, SCARA.dq[0]])},
    "v4_only": {("p4", "v_4"): lambda v: Matrix([0, SCARA.dq[1] / 4, 0])},
    "jacobian_entry": {("p2", "J"): lambda v: Matrix(6, 3, lambda i, j: RPR.q[1] if (i, j) == (0, 1) else 0)},
}
FORMS = ("formula", "number", "mixed")


def _worked(slip: dict) -> dict[str, dict[str, Matrix]]:
    """Every item's value as the student works it out: the slip, and everything after it computed from it."""
    out = {}
    for pid, graph in GRAPHS.items():
        overrides = {}
        for (p, step), wrong in slip.items():
            if p == pid:
                right = graph.evaluate(overrides)[step]
                overrides[step] = right + wrong(right)
        values = graph.evaluate(overrides)
        out[pid] = {name: values[name] for name in ITEMS[pid]}
    return out


def _answers(worked: dict, form: str) -> dict[str, dict[str, Answer]]:
    """Written as formulas, as numbers (τ, asked for as numbers, always is), or every other item as numbers."""
    answers = {}
    for pid, items in worked.items():
        answers[pid] = {name: Answer(value, form == "number" or name == "tau" or (form == "mixed" and k % 2 == 1),
                                     CONFIG[pid]) for k, (name, value) in enumerate(items.items())}
    return answers


def _zeros(form: str) -> dict[str, dict[str, Answer]]:
    zero = sympy.sin(STANFORD.q[0]) ** 2 + sympy.cos(STANFORD.q[0]) ** 2 - 1      # zero, written as a formula
    return {pid: {name: Answer(TRUTH[pid][name].applyfunc(lambda _: zero), form != "formula" or name == "tau",
                               CONFIG[pid]) for name in items} for pid, items in ITEMS.items()}


def _course() -> dict[str, dict[str, dict[str, Answer]]]:
    students = {f"{slip}-{form}": _answers(_worked(SLIPS[slip]), form) for slip in SLIPS for form in FORMS}
    students.update({f"zeros-{form}": _zeros(form) for form in ("formula", "number")})
    return students


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sheet05")
    (folder / "robots.yaml").write_text(ROBOTS)
    for name, text in PROBLEMS.items():
        (folder / name).write_text(text)
    (folder / "sheet.yaml").write_text(SHEET)
    students = _course()
    (folder / "submissions").mkdir()
    for student, answers in students.items():
        body = {"student": student, "answers": {pid: {k: a.written() for k, a in items.items()}
                                                for pid, items in answers.items()}}
        (folder / "submissions" / f"{student}.yaml").write_text(yaml.safe_dump(body))
    return folder, students


def test_the_reference_agrees_with_the_documents_physics():
    """The reference itself: the tool's moment is ⁶n₆ moved to the tool point; ⁴J, by differentiating the
    forward kinematics, maps joint rates to the end's twist (the SCARA's ⁰v₄ is ∂⁰p/∂q · q̇ too)."""
    scara_p = SCARA.forward(4)[1]
    dp = scara_p.jacobian(list(SCARA.q)) * Matrix(SCARA.dq)
    point = POINTS[0]
    assert all(abs(_number(a - b, point)) < 1e-12 for a, b in zip(dp, TRUTH["p4"]["v_0"]))
    assert TRUTH["p1"]["tool_moment"] == TOOL_R.T * (N6 - TOOL_P.cross(F6))


def test_every_student_gets_the_intended_points(course):
    folder, students = course
    key = prepare(load_sheet(folder / "sheet.yaml"))
    wrong = {}
    for student in students:
        text = (folder / "submissions" / f"{student}.yaml").read_text()
        result = grade_submission(key, parse_submission(text, f"{student}.yaml"))
        assert result.error is None, (student, result.error)
        want = intended(students[student])
        if result.total != want:
            wrong[student] = (float(result.total), float(want),
                              [(i.problem, i.item, str(i.points), i.status, i.detail) for i in result.items])
    assert not wrong, wrong


def test_the_slips_earn_follow_through_the_same_in_every_form(course):
    """Formulas, numbers or both: where every item accepts either, a slip costs the same points."""
    _, students = course
    for slip in ("f5_sign", "n5_lever", "f3_and_on", "v2_sign", "omega2", "v4_only"):
        totals = {form: intended(students[f"{slip}-{form}"]) for form in FORMS}
        right = {form: intended(students[f"right-{form}"]) for form in FORMS}
        assert len({right[f] - totals[f] for f in FORMS}) == 1, (slip, totals, right)
        assert totals["formula"] < right["formula"]


def test_the_zeros_earn_only_the_entries_whose_key_is_zero(course):
    _, students = course
    zero_entries = sum(Fraction(spec["points"]) * sum(1 for x in TRUTH[pid][name] if _zero(x, None))
                       / len(TRUTH[pid][name]) for pid, items in ITEMS.items() for name, spec in items.items())
    for form in ("formula", "number"):
        assert intended(students[f"zeros-{form}"]) <= zero_entries


def test_the_command_line_writes_the_intended_points_into_the_gradebook(course):
    folder, students = course
    out = folder / "out"
    run = subprocess.run([sys.executable, "-m", "kinsolve", "grade", str(folder / "sheet.yaml"),
                          str(folder / "submissions"), "-o", str(out), "--workers", "2"],
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    rows = list(csv.reader(io.StringIO((out / "grades.csv").read_text(encoding="utf-8"))))
    totals = {row[0]: row[-1] for row in rows[1:]}
    for student, answers in students.items():
        want = intended(answers)
        assert abs(float(totals[student]) - float(want)) < 0.006, (student, totals[student], float(want))
