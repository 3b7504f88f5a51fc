"""Grading the equations of motion, with follow-through from a student's own wrong steps.

Craig's two-link arm (point masses m₁, m₂ at the link ends, gravity along −y₀; Introduction to
Robotics, Example 6.6), worked by hand below: the right steps, and a student who forgets θ̈₁ in
²ω̇₂ and carries the slip correctly through ²v̇_C₂, ²F₂, ²n₂, τ₂, τ and M (the coefficients of their
τ, no longer symmetric) to g and C (the Christoffel symbols of their M), which the slip leaves right.  The mass matrix, gravity
vector and Christoffel symbols are written here from the textbook formulas, not taken from kinsolve;
a small generated course then has every slip and the points it intends recomputed the same way.
"""
from __future__ import annotations

import random
from fractions import Fraction as F

import pytest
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
T1, T2 = sympy.symbols("theta1 theta2")
D1, D2, A1, A2 = sympy.symbols("dtheta1 dtheta2 ddtheta1 ddtheta2")
ITEMS = ("domega_2", "dvc_2", "F_2", "n_2", "tau_2", "tau", "M", "g", "C")


def _problem():
    t1, t2 = (joint_variable(i, "revolute") for i in (1, 2))
    arm = Robot.from_rows("craig", "modified", [DHRow("revolute", t1, 0, 0, 0), DHRow("revolute", t2, 0, L1, 0)],
                          inertias=[LinkInertia(M1, [L1, 0, 0]), LinkInertia(M2, [L2, 0, 0])])
    return make_problem("craig", "craig.yaml", arm, "equations_of_motion", gravity=sympy.ImmutableMatrix([0, -G, 0]))


def _key(problem, names=ITEMS):
    items = tuple(SheetItem(name, name, F(1), "formula", follow_through=F(1)) for name in names)
    return prepare(Sheet("Sheet", "sheet.yaml", (SheetProblem("p1", "p1", problem, items, "Sheet p1"),),
                         Export("Sheet total")))


def _text(value):
    rows = Matrix(value).tolist()
    return [str(r[0]) for r in rows] if Matrix(value).cols == 1 else [[str(e) for e in r] for r in rows]


def _grade(key, answers, student="s1"):
    text = yaml.safe_dump({"student": student, "answers": {"p1": {k: _text(v) for k, v in answers.items()}}})
    result = grade_submission(key, parse_submission(text, f"{student}.yaml"))
    assert result.error is None, result.error
    return {i.item: i for i in result.items}


def christoffel(M: Matrix) -> Matrix:
    """C_kj = Σᵢ ½(∂M_kj/∂qᵢ + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇ᵢ, written out here."""
    q, qd = (T1, T2), (D1, D2)
    return Matrix(2, 2, lambda k, j: sum((sympy.diff(M[k, j], q[i]) + sympy.diff(M[k, i], q[j])
                                          - sympy.diff(M[i, j], q[k])) * qd[i] for i in range(2)) / 2)


def by_hand(forget_dd1: bool = False, slip_g: bool = False, slip_tau2: bool = False) -> dict:
    """The student's answers: ²ω̇₂ (without θ̈₁ with ``forget_dd1``), then each step from their own
    previous one; τ₁ as Craig writes it; with ``slip_g`` a wrong sign of gravity in their g; with
    ``slip_tau2`` a term m₂l₁l₂c₂θ̈₁ too many in τ₂ (their M then varies with θ₂ otherwise than the key's)."""
    s2, c2, s12, c12, c1 = sin(T2), cos(T2), sin(T1 + T2), cos(T1 + T2), cos(T1)
    dw2 = Matrix([0, 0, A2 + (0 if forget_dd1 else A1)])
    w2 = Matrix([0, 0, D1 + D2])
    dv2 = Matrix([L1 * A1 * s2 - L1 * D1 ** 2 * c2 + G * s12, L1 * A1 * c2 + L1 * D1 ** 2 * s2 + G * c12, 0])
    pc = Matrix([L2, 0, 0])
    dvc2 = dw2.cross(pc) + w2.cross(w2.cross(pc)) + dv2
    F2 = M2 * dvc2
    n2 = pc.cross(F2)
    tau1 = (M2 * L2 ** 2 * (A1 + A2) + M2 * L1 * L2 * c2 * (2 * A1 + A2) + (M1 + M2) * L1 ** 2 * A1
            - M2 * L1 * L2 * s2 * D2 ** 2 - 2 * M2 * L1 * L2 * s2 * D1 * D2 + M2 * L2 * G * c12 + (M1 + M2) * L1 * G * c1)
    tau2 = n2[2] + (M2 * L1 * L2 * c2 * A1 if slip_tau2 else 0)
    tau = Matrix([tau1, tau2])
    M = tau.jacobian([A1, A2])
    g = tau.subs({D1: 0, D2: 0, A1: 0, A2: 0})
    if slip_g:
        g = -g
    return {"domega_2": dw2, "dvc_2": dvc2, "F_2": F2, "n_2": n2, "tau_2": Matrix([tau2]), "tau": tau,
            "M": M, "g": g, "C": christoffel(M)}


def test_the_right_answers_are_right():
    right = by_hand()
    got = _grade(_key(_problem()), right)
    assert {k: i.status for k, i in got.items()} == {k: "correct" for k in ITEMS}
    assert sympy.simplify(right["M"] - right["M"].T) == sympy.zeros(2, 2)     # the by-hand M is symmetric


def test_a_wrong_angular_acceleration_follows_through_to_m_g_and_c():
    wrong = by_hand(forget_dd1=True)
    assert sympy.simplify(wrong["M"] - wrong["M"].T) != sympy.zeros(2, 2)     # the slip breaks M's symmetry
    got = _grade(_key(_problem()), wrong)
    assert got["domega_2"].status == "partial" and got["domega_2"].points == F(2, 3)   # x, y right; z not
    for name, source in (("dvc_2", "domega_2"), ("F_2", "dvc_2"), ("n_2", "F_2"), ("tau_2", "n_2"),
                         ("tau", "tau_2"), ("M", "tau")):
        item = got[name]
        assert item.status == "follow_through" and item.points == item.max_points, (name, item.status, item.detail)
        assert source in item.follows_from, (name, item.follows_from)
    assert got["g"].status == "correct"                   # at rest the slip (a θ̈₁ term) is gone
    assert got["C"].status == "correct"                   # the slip changes M by a constant: no derivative sees it


def test_a_wrong_gravity_vector_from_a_right_tau_is_wrong():
    answers = by_hand(slip_g=True)
    got = _grade(_key(_problem()), answers)
    assert got["g"].status == "wrong" and got["g"].points == 0
    assert got["C"].status == "correct" and got["M"].status == "correct"


def test_a_wrong_torque_follows_through_to_m_and_c():
    got = _grade(_key(_problem()), by_hand(slip_tau2=True))
    assert got["tau_2"].status == "wrong" and got["n_2"].status == "correct"
    for name, source in (("tau", "tau_2"), ("M", "tau"), ("C", "M")):
        item = got[name]
        assert item.status == "follow_through" and item.points == item.max_points, (name, item.status, item.detail)
        assert source in item.follows_from, (name, item.follows_from)
    assert got["g"].status == "correct"


@pytest.mark.parametrize("seed", [1, 2])
def test_a_generated_course(seed):
    """Students with one of the slips each (or none), graded with one key: the points of each item as the
    slip intends them -- full where right or carried through correctly, entry by entry where the slip is
    made (g: both entries of the wrong sign)."""
    rng = random.Random(seed)
    key = _key(_problem())
    intended = {"none": {k: 1 for k in ITEMS},
                "forget_dd1": {**{k: 1 for k in ITEMS}, "domega_2": F(2, 3)},    # entry by entry: z wrong
                "slip_g": {**{k: 1 for k in ITEMS}, "g": 0},
                "slip_tau2": {**{k: 1 for k in ITEMS}, "tau_2": 0}}
    for k in range(8):
        slip = rng.choice(sorted(intended))
        answers = by_hand(forget_dd1=slip == "forget_dd1", slip_g=slip == "slip_g", slip_tau2=slip == "slip_tau2")
        got = _grade(key, answers, student=f"s{k}")
        assert {name: float(i.points) for name, i in got.items()} == {n: float(p) for n, p in intended[slip].items()}, slip
