"""Sheet items that grade a singular set (``singularity_<k>_at``), to the points numpy says.

The RPR arm of ``problems/robots/rpr_singularity.yaml``; the intended credit comes from the rules of
docs/grading.md (*Singular sets*) applied to numpy's own findings: the zeros of σ_min of
central-difference Jacobians over a turn of θ3, told apart by where the forward kinematics puts the end
point (on the axis of joint 1, or not), and for a condition its ratio to a reference condition read off
the same forward kinematics. Nothing expected here is kinsolve's output.
"""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import sympy
import yaml

from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import parse_submission
from tests.conftest import numeric_frames
from tests.test_singularity_solved import PROBLEM, _end, _rows, _same_angle, _zeros_of_sigma

SHEET = """\
title: Sheet S
problems:
  p1:
    file: {problem}
    items:
      axis: {{key: singularity_3_at, points: 3}}
      flat: {{key: singularity_1_at, points: 2}}
"""
ANSWERS = {
    "values": {"axis": {"theta3": ["-acos(-l1/l3)", "acos(-l1/l3)"]}, "flat": {"theta3": [0, "pi"]}},
    "turned": {"axis": {"theta3": ["pi - acos(l1/l3)", "2*pi - acos(-l1/l3)"]}, "flat": {"theta3": ["-pi"]}},
    "extra": {"axis": {"theta3": ["acos(-l1/l3)", "acos(l1/l3)", "1"]}, "flat": {"theta3": [0, "pi", "pi/2"]}},
    "twice": {"axis": {"theta3": ["acos(-l1/l3)", "acos(-l1/l3) + 2*pi"]}, "flat": {"theta3": "pi"}},
    "condition": {"axis": "l1 + l3*cos(theta3)", "flat": "sin(theta3)"},
    "equation": {"axis": "cos(theta3) = -l1/l3", "flat": "2*l3*s3 = 0"},
    "too much": {"axis": "(l1 + l3*c3)*s3", "flat": "l1 + l3*cos(theta3)"},
    "squared": {"axis": "(l1 + l3*c3)^2", "flat": "0"},
    "one branch": {"axis": "theta3 - acos(-l1/l3)", "flat": "cos(theta3)"},
}
L1, L3 = sympy.symbols("l1 l3")
T3 = sympy.Symbol("theta3")


@functools.lru_cache(maxsize=None)
def _reference_sets(a: float, b: float) -> dict[str, tuple[float, ...]]:
    """One turn's zeros of σ_min (numpy) split by where the end point is: on axis 1 ('axis'), else ('flat')."""
    zeros = _zeros_of_sigma(_rows(a, b), 0.5, 0.3)
    on_axis = tuple(z for z in zeros if np.linalg.norm(_end(_rows(a, b), [0.5, 0.3, z])[:2]) < 1e-6)
    return {"axis": on_axis, "flat": tuple(z for z in zeros if z not in on_axis)}


def _branch(name: str, z: float) -> bool:
    """Which of a set's two zeros ``z`` is, the same at every length: above or below the turntable's
    plane through the axis ('axis': sin z > 0), stretched or folded ('flat': cos z > 0)."""
    return math.sin(z) > 0 if name == "axis" else math.cos(z) > 0


def _value_credit(name: str, values: list[str], lengths) -> float:
    """k/(n + extra): n numpy zeros of the set per turn, k of them matched by a given value at every drawn
    length (each by one value), every other given value one more entry."""
    n = len(_reference_sets(*lengths[0])[name])
    matched, extra = set(), 0
    for value in values:
        branches = set()
        for a, b in lengths:
            g = float(sympy.N(sympy.sympify(value).subs({L1: a, L3: b})))
            hit = [z for z in _reference_sets(a, b)[name] if _same_angle(g, z)]
            branches.add(_branch(name, hit[0]) if hit else None)
        if len(branches) == 1 and None not in branches and not branches & matched:
            matched |= branches
        else:
            extra += 1
    return len(matched) / (n + extra)


def _condition_right(text: str, name: str, lengths) -> bool:
    """Right when the expression vanishes at numpy's zeros of the set, is not zero at random points, and
    its ratio to the set's reference condition from the forward kinematics -- the end point's distance from
    axis 1 ('axis'), the link's rise ('flat') -- is the same at two configurations with the same lengths."""
    s3, c3 = sympy.sin(T3), sympy.cos(T3)
    expr = sympy.sympify(text.replace("^", "**").split("=")[0]) - (sympy.sympify(text.split("=")[1])
                                                                   if "=" in text else 0)
    expr = expr.subs({sympy.Symbol("s3"): s3, sympy.Symbol("c3"): c3})
    f = sympy.lambdify([T3, L1, L3], expr)
    rng = np.random.default_rng(5)
    for a, b in lengths:
        rows = _rows(a, b)
        if any(abs(f(z, a, b)) > 1e-9 for z in _reference_sets(a, b)[name]):
            return False
        def reference(t):
            end, elbow = _end(rows, [0.0, 0.0, t]), numeric_frames(rows, "modified", [0.0, 0.0, t])[3][:3, 3]
            return end[0] if name == "axis" else end[2] - elbow[2]
        t = rng.uniform(-3, 3, 2)
        ratios = [f(x, a, b) / reference(x) for x in t]
        if abs(f(t[0], a, b)) < 1e-9 or abs(ratios[0] - ratios[1]) > 1e-6 * abs(ratios[0]):
            return False
    return True


def test_sheet_items_grade_the_singular_sets_as_numpy_says(tmp_path):
    problem = tmp_path / "rpr.yaml"
    problem.write_text(PROBLEM.read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "sheet.yaml").write_text(SHEET.format(problem="rpr.yaml"), encoding="utf-8")
    key = prepare(load_sheet(tmp_path / "sheet.yaml"))
    lengths = [(0.6, 1.3), (0.9, 1.1)]
    assert all(len(_reference_sets(a, b)[name]) == 2 for a, b in lengths for name in ("axis", "flat"))
    points = {"axis": 3, "flat": 2}
    for student, answers in ANSWERS.items():
        text = yaml.safe_dump({"student": student.replace(" ", "-"), "answers": {"p1": answers}})
        result = grade_submission(key, parse_submission(text, f"{student}.yaml"))
        for item in result.items:
            answer = answers[item.item]
            if isinstance(answer, dict):
                given = answer["theta3"] if isinstance(answer["theta3"], list) else [answer["theta3"]]
                expected = _value_credit(item.item, [str(v) for v in given], lengths)
            else:
                expected = 1.0 if _condition_right(answer, item.item, lengths) else 0.0
            assert float(item.points) == pytest.approx(points[item.item] * expected, abs=0.006), \
                (student, item.item, item.detail)


def test_a_set_answer_of_the_wrong_form_is_not_read(tmp_path):
    (tmp_path / "rpr.yaml").write_text(PROBLEM.read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "sheet.yaml").write_text(SHEET.format(problem="rpr.yaml"), encoding="utf-8")
    key = prepare(load_sheet(tmp_path / "sheet.yaml"))
    for answer, words in (({"theta1": [0]}, "give the values of theta3"), ([0, "pi"], "a list")):
        text = yaml.safe_dump({"student": "x", "answers": {"p1": {"flat": answer}}})
        (item,) = [i for i in grade_submission(key, parse_submission(text, "x.yaml")).items if i.item == "flat"]
        assert item.status == "invalid" and words in item.detail


def test_a_set_item_of_another_task_or_number_is_a_sheet_error(tmp_path):
    (tmp_path / "rpr.yaml").write_text(PROBLEM.read_text(encoding="utf-8"), encoding="utf-8")
    sheet = SHEET.format(problem="rpr.yaml").replace("singularity_1_at", "singularity_9_at")
    (tmp_path / "sheet.yaml").write_text(sheet, encoding="utf-8")
    with pytest.raises(Exception, match="has 4 singular sets"):
        prepare(load_sheet(tmp_path / "sheet.yaml"))
