"""Grading dynamics steps, with follow-through from a student's own wrong angular acceleration.

The student's answers are worked by hand below for Craig's two-link arm (point masses m₁, m₂ at
the link ends, gravity along −y₀; Introduction to Robotics, Example 6.6): a student who forgets
θ̈₁ in ²ω̇₂ and carries that slip through ²v̇_C₂, ²F₂, ²n₂ and τ₂ correctly.  Nothing here comes
from kinsolve's derivation.
"""
from __future__ import annotations

from fractions import Fraction as F

import sympy
import yaml
from sympy import Matrix, cos, sin

from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.sheet import Export, Sheet, SheetItem, SheetProblem
from kinsolve.grading.submission import parse_submission
from kinsolve.model.inertia import LinkInertia
from kinsolve.model.robot import DHRow, Robot, joint_variable
from kinsolve.solvers.registry import make_problem

L1, L2, M1, M2, G = sympy.symbols("l1 l2 m1 m2 g")


def _problem():
    t1, t2 = (joint_variable(i, "revolute") for i in (1, 2))
    arm = Robot.from_rows("craig", "modified", [DHRow("revolute", t1, 0, 0, 0), DHRow("revolute", t2, 0, L1, 0)],
                          inertias=[LinkInertia(M1, [L1, 0, 0]), LinkInertia(M2, [L2, 0, 0])])
    return arm, make_problem("craig", "craig.yaml", arm, "dynamics", gravity=sympy.ImmutableMatrix([0, -G, 0]))


def _key(problem, names):
    items = tuple(SheetItem(name, name, F(1), "formula", follow_through=F(1)) for name in names)
    return prepare(Sheet("Sheet", "sheet.yaml", (SheetProblem("p1", "p1", problem, items, "Sheet p1"),),
                         Export("Sheet total")))


def _grade(key, answers):
    text = yaml.safe_dump({"student": "s1", "answers": {"p1": {k: [str(x) for x in v] for k, v in answers.items()}}})
    result = grade_submission(key, parse_submission(text, "s1.yaml"))
    assert result.error is None, result.error
    return {i.item: i for i in result.items}


def _by_hand(wrong: bool):
    """The student's steps, by hand: ²ω̇₂ (without θ̈₁ when ``wrong``), ²v̇_C₂, ²F₂, ²n₂, τ₂."""
    t1, t2 = sympy.symbols("theta1 theta2")
    d1, d2, a1, a2 = sympy.symbols("dtheta1 dtheta2 ddtheta1 ddtheta2")
    s2, c2, s12, c12 = sin(t2), cos(t2), sin(t1 + t2), cos(t1 + t2)
    dw2 = Matrix([0, 0, a2 + (0 if wrong else a1)])
    w2 = Matrix([0, 0, d1 + d2])
    dv2 = Matrix([L1 * a1 * s2 - L1 * d1 ** 2 * c2 + G * s12, L1 * a1 * c2 + L1 * d1 ** 2 * s2 + G * c12, 0])
    pc = Matrix([L2, 0, 0])
    dvc2 = dw2.cross(pc) + w2.cross(w2.cross(pc)) + dv2
    F2 = M2 * dvc2
    n2 = pc.cross(F2)
    return {"domega_2": dw2, "dvc_2": dvc2, "F_2": F2, "n_2": n2, "tau_2": Matrix([n2[2]])}


def test_the_right_steps_are_right():
    arm, problem = _problem()
    answers = _by_hand(wrong=False)
    got = _grade(_key(problem, answers), answers)
    assert {k: i.status for k, i in got.items()} == {k: "correct" for k in answers}


def test_a_wrong_angular_acceleration_earns_follow_through_down_to_the_torque():
    arm, problem = _problem()
    answers = _by_hand(wrong=True)
    got = _grade(_key(problem, answers), answers)
    assert got["domega_2"].status in ("partial", "wrong") and got["domega_2"].follows_from == ()
    for name, source in (("dvc_2", "domega_2"), ("F_2", "dvc_2"), ("n_2", "F_2"), ("tau_2", "n_2")):
        item = got[name]
        assert item.status == "follow_through" and item.points == item.max_points, (name, item.status, item.detail)
        assert source in item.follows_from, (name, item.follows_from)


def test_a_wrong_torque_from_right_steps_is_wrong():
    arm, problem = _problem()
    answers = _by_hand(wrong=False)
    answers["tau_2"] = answers["tau_2"] + Matrix([M2 * L2 * G])
    got = _grade(_key(problem, answers), answers)
    assert got["tau_2"].status == "wrong" and got["tau_2"].points == 0
