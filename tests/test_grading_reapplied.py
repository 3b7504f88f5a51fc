"""Follow-through for the Jacobian's family: det J, J⁻¹ and the joint rates from a student's own
wrong J, and J from their own wrong ω's and v's.

The student's later answers are worked out here from their wrong earlier ones by hand-written
formulas -- the determinant of a 2x2 written out, the adjugate written out, J's columns as the
coefficients of the rates in the twist they wrote -- not by kinsolve's recursions.  Grading must give
follow-through exactly where an answer follows from the student's own earlier one, and none where
it follows from nothing they wrote.
"""
from __future__ import annotations

from fractions import Fraction as F

import pytest
import sympy
import yaml
from sympy import Matrix, cos, sin

from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.sheet import Export, Sheet, SheetItem, SheetProblem
from kinsolve.grading.submission import parse_submission
from kinsolve.solvers.registry import make_problem
from tests.conftest import robot_from

t1, t2, dt1, dt2, a1, a2 = sympy.symbols("theta1 theta2 dtheta1 dtheta2 a1 a2")
PLANAR = [("revolute", 0, 0, a1, 0), ("revolute", 0, 0, a2, 0)]
RIGHT_J = Matrix([[-a1 * sin(t1) - a2 * sin(t1 + t2), -a2 * sin(t1 + t2)],
                  [a1 * cos(t1) + a2 * cos(t1 + t2), a2 * cos(t1 + t2)]])
# the student's J: the last entry's a2 written as a1 (a slip that keeps every entry a formula)
WRONG_J = Matrix([[-a1 * sin(t1) - a2 * sin(t1 + t2), -a2 * sin(t1 + t2)],
                  [a1 * cos(t1) + a2 * cos(t1 + t2), a1 * cos(t1 + t2)]])


def _det(M: Matrix):
    return M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]


def _adjugate(M: Matrix) -> Matrix:
    return Matrix([[M[1, 1], -M[0, 1]], [-M[1, 0], M[0, 0]]])


def _key(task: str, items: dict[str, str], **fields):
    robot = robot_from(PLANAR, "standard")
    problem = make_problem("p", "p.yaml", robot, task, **fields)
    sheet_items = tuple(SheetItem(name, key, F(1), "formula", partial=False,
                                  follow_through=F(1, 2)) for name, key in items.items())
    return prepare(Sheet("Sheet", "sheet.yaml", (SheetProblem("p1", "p1", problem, sheet_items, "Sheet p1"),),
                         Export("Sheet total")))


def _grade(key, answers: dict) -> dict:
    written = {k: [[str(x) for x in v.row(r)] for r in range(v.rows)] if isinstance(v, Matrix) and v.cols > 1
               else ([str(x) for x in v] if isinstance(v, Matrix) else str(v)) for k, v in answers.items()}
    result = grade_submission(key, parse_submission(yaml.safe_dump({"student": "s", "answers": {"p1": written}}),
                                                    "s.yaml"))
    assert result.error is None, result.error
    return {i.item: i for i in result.items}


def _followed(item, *names) -> bool:
    """Follow-through from exactly the student's answers ``names`` (the right ones it read too)."""
    return item.status == "follow_through" and item.points == F(1, 2) and set(item.follows_from) == set(names)


def test_a_singularity_sheet_gives_follow_through_for_det_j_from_the_students_own_wrong_j():
    key = _key("singularity", {"J": "J", "det": "det"}, rows=("vx", "vy"))
    graded = _grade(key, {"J": WRONG_J, "det": sympy.expand(_det(WRONG_J))})
    assert graded["J"].status == "wrong" and graded["J"].points == 0
    assert _followed(graded["det"], "J")
    # a det that follows from nothing the student wrote earns nothing
    graded = _grade(key, {"J": WRONG_J, "det": a1 * a2 * sin(t2) + 1})
    assert graded["det"].status == "wrong" and graded["det"].points == 0
    # the right det beside a wrong J is simply right
    graded = _grade(key, {"J": WRONG_J, "det": a1 * a2 * sin(t2)})
    assert graded["det"].status == "correct" and graded["det"].points == 1


def test_an_inverse_sheet_follows_the_students_own_j_through_det_j_and_the_inverse():
    y = Matrix(sympy.symbols("y1 y2"))
    key = _key("inverse", {"J": "J", "det": "det", "J_inv": "J_inv"}, rows=("vx", "vy"), cartesian_velocity=y)
    det = _det(WRONG_J)
    graded = _grade(key, {"J": WRONG_J, "det": sympy.expand(det), "J_inv": _adjugate(WRONG_J) / det})
    assert graded["J"].status == "wrong"
    assert _followed(graded["det"], "J")
    assert _followed(graded["J_inv"], "J", "det")
    # no J given: J⁻¹ from the right J and the student's own (wrong) det follows from their det alone
    graded = _grade(key, {"det": sympy.expand(det), "J_inv": _adjugate(RIGHT_J) / det})
    assert graded["det"].status == "wrong" and _followed(graded["J_inv"], "det")
    # and one from their det and their J, with only J not given, follows from nothing they wrote
    graded = _grade(key, {"det": sympy.expand(det), "J_inv": _adjugate(WRONG_J) / det})
    assert graded["J_inv"].status == "wrong"


def test_a_jacobian_follows_from_the_students_own_wrong_velocities():
    """⁰J by the velocity method: column j is the coefficient of θ̇ⱼ in the twist of the end frame,
    here (²v₂; ²ω₂) turned into frame 0 -- worked out from the student's own ²v₂ and ²ω₂."""
    key = _key("jacobian", {"omega_2": "omega_2", "v_2": "v_2", "J": "J"}, frame=0, method="velocity")
    w2 = Matrix([0, 0, dt1 + dt2])
    v2 = Matrix([a1 * sin(t2) * dt1, a1 * cos(t2) * dt1 + a2 * (dt1 + dt2), 0])
    wrong_v2 = v2 + Matrix([0, 0, a2 * dt2])             # a slip: a z entry that is not there
    R02 = Matrix([[cos(t1 + t2), -sin(t1 + t2), 0], [sin(t1 + t2), cos(t1 + t2), 0], [0, 0, 1]])
    twist = Matrix.vstack(R02 * wrong_v2, R02 * w2)
    theirs = Matrix([[sympy.expand(twist[r]).coeff(rate) for rate in (dt1, dt2)] for r in range(6)])
    graded = _grade(key, {"omega_2": w2, "v_2": wrong_v2, "J": theirs})
    assert graded["omega_2"].status == "correct" and graded["v_2"].status == "wrong"
    assert _followed(graded["J"], "v_2", "omega_2")
    # numbers for v_2 are no formula to read the rates' coefficients from: nothing follows
    at = {t1: sympy.Rational(3, 10), t2: sympy.Rational(-7, 10), a1: 1, a2: 2, dt1: 1, dt2: 2}
    graded = _grade(key, {"omega_2": w2, "v_2": Matrix([float(x.xreplace(at)) for x in wrong_v2]), "J": theirs})
    assert graded["J"].status == "wrong"


@pytest.mark.parametrize("method, steps", [("force", {"tau": "tau"}), ("geometric", {"p": "p"})])
def test_a_jacobian_follows_from_the_students_own_torques_or_position(method, steps):
    """By forces, J's rows are the coefficients of the wrench in τ = JᵀF; by geometry, ⁰J_v = ∂⁰p/∂q."""
    F1, F2, F3, N1, N2, N3 = sympy.symbols("F1 F2 F3 N1 N2 N3")
    key = _key("jacobian", {**steps, "J": "J"}, frame=0, method=method)
    wrong = RIGHT_J.copy()
    wrong[1, 1] = a1 * cos(t1 + t2)                      # the same slip as above
    if method == "force":
        wrench = Matrix([F1, F2, F3, N1, N2, N3])
        J6 = Matrix.vstack(wrong, sympy.zeros(3, 2), Matrix([[1, 1]]))
        tau = J6.T * wrench
        theirs = Matrix([[sympy.expand(tau[j]).coeff(w) for j in range(2)] for w in wrench])
        answers = {"tau": tau, "J": theirs}
    else:
        p = Matrix([a1 * cos(t1) + a2 * cos(t1 + t2), a1 * sin(t1) + a1 * sin(t1 + t2), 0])   # a2 -> a1 in y
        Jv = Matrix([[sympy.diff(p[r], q) for q in (t1, t2)] for r in range(3)])
        theirs = Matrix.vstack(Jv, sympy.zeros(2, 2), Matrix([[1, 1]]))
        answers = {"p": p, "J": theirs}
    graded = _grade(key, answers)
    first = next(iter(steps))
    assert graded[first].status == "wrong"
    assert _followed(graded["J"], first)
