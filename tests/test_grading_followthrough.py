"""Follow-through credit from the step graph, for velocity and statics steps, both DH conventions,
prismatic rows and a tool.

A student's answers are built here from a wrong earlier value by an independent propagation:
rigid-body formulas written out below from the DH table (an axis through a point, the moment of
a force about a point), not kinsolve's recursions -- and that propagation is itself checked
against a differentiated forward kinematics (velocities) and virtual work, τ = Jᵀ𝓕 with J from
the forward kinematics (statics).  The grade must then give follow-through exactly where a
value follows from the student's own input steps.
"""
from __future__ import annotations

import dataclasses
from fractions import Fraction as F

import numpy as np
import pytest
import sympy
import yaml
from sympy import Matrix, cos, pi, sin

from kinsolve.checking.points import sample
from kinsolve.grading.followthrough import OwnSteps, step_graph
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.sheet import Export, Sheet, SheetItem, SheetProblem
from kinsolve.grading.submission import parse_submission
from kinsolve.model.problem import Tool, Wrench
from kinsolve.solvers.registry import make_problem
from tests.conftest import robot_from
from tests.reference_arm import Arm

# (joint, theta, d, a, alpha): a revolute, a prismatic and a revolute joint; alphas that twist
ARMS = {"revolute": [("revolute", 0, sympy.Rational(1, 2), 1, pi / 2), ("revolute", 0, 0, sympy.Rational(3, 4), 0),
                     ("revolute", 0, sympy.Rational(1, 4), sympy.Rational(1, 2), -pi / 2)],
        "prismatic": [("revolute", 0, sympy.Rational(1, 2), 1, pi / 2), ("prismatic", pi / 2, 0, sympy.Rational(1, 2), -pi / 2),
                      ("revolute", 0, 0, sympy.Rational(3, 4), 0)]}
CASES = [(c, arm) for c in ("standard", "modified") for arm in ARMS]


# --- the independent reference: tests/reference_arm.py ----------------------------------------


def _at(M: Matrix, point: dict) -> np.ndarray:
    return np.array(M.xreplace(point).evalf(), dtype=float)


@pytest.mark.parametrize("convention, arm", CASES)
def test_the_reference_propagations_agree_with_the_forward_kinematics(convention, arm):
    """Outward: ʲωⱼ, ʲvⱼ are the derivatives of ⁰Rⱼ, ⁰Pⱼ; inward: τ = Jᵀ𝓕 (virtual work)."""
    a = Arm(convention, ARMS[arm])
    rng = np.random.default_rng(3)
    point = {s: sympy.Float(x) for s, x in zip((*a.q, *a.dq), rng.uniform(-1.5, 1.5, 6))}
    w, v = Matrix([0, 0, 0]), Matrix([0, 0, 0])
    for j in (1, 2, 3):
        w, v = a.outward(j, w, v)
        R, P = a.forward(j)
        dR = sum((R.diff(q) * dq for q, dq in zip(a.q, a.dq)), sympy.zeros(3, 3))
        dP = sum((P.diff(q) * dq for q, dq in zip(a.q, a.dq)), sympy.zeros(3, 1))
        W = _at(R.T * dR, point)                       # ʲω× in frame j
        np.testing.assert_allclose(_at(w, point).ravel(), [W[2, 1], W[0, 2], W[1, 0]], atol=1e-9)
        np.testing.assert_allclose(_at(v, point), _at(R.T * dP, point), atol=1e-9)
    f, n = Matrix([1, -2, 3]), Matrix([0, 1, -1])        # at the origin of frame 3, in frame 3
    wrenches = {3: (f, n)}
    for j in (3, 2, 1):
        wrenches[j - 1] = a.inward(j, *wrenches[j])
    R3, P3 = a.forward(3)
    for j in (1, 2, 3):
        k = a.axis_frame(j)
        tau = wrenches[k][1 if a.rows[j - 1][0] == "revolute" else 0][2]
        q = a.q[j - 1]
        twist_w = (R3.T * R3.diff(q))                   # frame-3 angular rate per unit q̇ⱼ, as a skew matrix
        work = (R3.T * P3.diff(q)).dot(f) + Matrix([twist_w[2, 1], twist_w[0, 2], twist_w[1, 0]]).dot(n)
        assert float(tau.xreplace(point)) == pytest.approx(float(work.xreplace(point)), abs=1e-9)


# --- grading a sheet of one problem -----------------------------------------------------------

def _key(problem, items: dict[str, dict], accept: str = "formula"):
    sheet_items = tuple(SheetItem(name, spec.get("key", name), F(spec.get("points", 1)), spec.get("accept", accept),
                                  follow_through=F(spec.get("follow_through", 1))) for name, spec in items.items())
    sp = SheetProblem("p1", "p1", problem, sheet_items, "Sheet p1")
    return prepare(Sheet("Sheet", "sheet.yaml", (sp,), Export("Sheet total")))


FORMS = ("formula", "number", "mixed")


def _written(value: Matrix, number: bool, point: dict | None) -> list:
    """A vector as a student writes it: formulas, or (``number``) its numbers at ``point`` to six digits."""
    if not number:
        return [str(x) for x in value]
    return [float(f"{float(x.xreplace(point)):.6g}") for x in value]


def _grade(key, answers: dict[str, Matrix], form: str = "formula", point: dict | None = None) -> dict:
    """Grade ``answers`` written as formulas, as numbers at the configuration ``point``, or mixed (every
    other answer as numbers, in the order given)."""
    written = {k: _written(v, form == "number" or (form == "mixed" and i % 2 == 1), point)
               for i, (k, v) in enumerate(answers.items())}
    text = yaml.safe_dump({"student": "s1", "answers": {"p1": written}})
    result = grade_submission(key, parse_submission(text, "s1.yaml"))
    assert result.error is None, result.error
    return {i.item: i for i in result.items}


def _follows(item, *names) -> bool:
    return item.status == "follow_through" and item.points == item.max_points and item.follows_from == names


WRONG_W = Matrix([2, -1, 3])          # what the student adds to ²ω₂, times θ̇1 (no entry left constant)


CONFIGURATION = (sympy.Rational(3, 10), sympy.Rational(-7, 10), sympy.Rational(1, 2), sympy.Rational(11, 10))
RATES = (sympy.Rational(3, 5), sympy.Rational(-2, 5), sympy.Rational(9, 10))


def _point(a: "Arm") -> dict:
    """The problems' configuration and joint rates: where answers written as numbers are evaluated."""
    return {**dict(zip(a.q, CONFIGURATION)), **dict(zip(a.dq, RATES))}


def _velocity(convention: str, arm: str, tool: bool = False):
    a = Arm(convention, ARMS[arm])
    spec = dict(frame=0, tool=Tool(3, sympy.ImmutableMatrix([sympy.Rational(1, 2), 0, sympy.Rational(1, 4)]),
                                   sympy.ImmutableMatrix(sympy.eye(3)))) if tool else {}
    problem = make_problem("velocity", "v.yaml", a.robot, "velocity", configuration=tuple(zip(a.q, CONFIGURATION)),
                           joint_velocities=tuple(zip(a.dq, RATES)), **spec)
    twists = {0: (Matrix([0, 0, 0]), Matrix([0, 0, 0]))}
    for j in (1, 2, 3):
        twists[j] = a.outward(j, *twists[j - 1])
    return a, problem, twists


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("convention, arm", CASES)
def test_a_wrong_omega_2_earns_follow_through_for_omega_3_and_v_3(convention, arm, form):
    """The same credit whether the slip and what follows are written as formulas, as numbers at the
    configuration (with the problem's joint rates), or mixed."""
    a, problem, right = _velocity(convention, arm)
    key = _key(problem, {"omega_2": {}, "v_2": {}, "omega_3": {}, "v_3": {}}, accept="either")
    w2 = right[2][0] + a.dq[0] * WRONG_W
    w3, v3 = a.outward(3, w2, right[2][1])
    assert sympy.simplify(w3 - right[3][0]) != sympy.zeros(3, 1) and sympy.simplify(v3 - right[3][1]) != sympy.zeros(3, 1)
    got = _grade(key, {"omega_2": w2, "v_2": right[2][1], "omega_3": w3, "v_3": v3}, form, _point(a))
    assert got["omega_2"].status in ("partial", "wrong") and got["omega_2"].follows_from == ()
    assert got["v_2"].status == "correct"
    assert _follows(got["omega_3"], "omega_2")
    assert _follows(got["v_3"], "v_2", "omega_2")
    assert "follows from your ²ω₂" in got["omega_3"].detail


@pytest.mark.parametrize("convention, arm", CASES[:2])
def test_the_velocity_follow_through_earns_the_sheets_share(convention, arm):
    a, problem, right = _velocity(convention, arm)
    key = _key(problem, {"omega_2": {}, "omega_3": {"points": 3, "follow_through": F(1, 2)}})
    w2 = right[2][0] + a.dq[0] * WRONG_W
    got = _grade(key, {"omega_2": w2, "omega_3": a.outward(3, w2, right[2][1])[0]})["omega_3"]
    right_as_given = sum(1 for x in sympy.simplify(a.outward(3, w2, right[2][1])[0] - right[3][0]) if x == 0)
    assert got.status == "follow_through"
    assert got.points == 3 * (right_as_given + F(1, 2) * (3 - right_as_given)) / 3
    assert "follow-through earns 50 % of the credit" in got.detail


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("convention, arm", CASES)
def test_the_tool_points_velocity_follows_from_the_students_own_omega_3_and_v_3(convention, arm, form):
    """⁰v of a tool point P on frame 3 is ⁰₃R (³v₃ + ³ω₃ × P), from the student's wrong ³ω₃, ³v₃: a
    frame change of a result, as formulas, numbers or mixed."""
    a, problem, right = _velocity(convention, arm, tool=True)
    key = _key(problem, {"omega_2": {}, "omega_3": {}, "v_3": {}, "v": {}, "omega": {}}, accept="either")
    w2 = right[2][0] + a.dq[0] * WRONG_W
    w3, v3 = a.outward(3, w2, right[2][1])
    R = a.rotation(0, 3)
    P = Matrix([sympy.Rational(1, 2), 0, sympy.Rational(1, 4)])
    got = _grade(key, {"omega_2": w2, "omega_3": w3, "v_3": v3, "v": R * (v3 + w3.cross(P)), "omega": R * w3},
                 form, _point(a))
    assert _follows(got["omega_3"], "omega_2") and _follows(got["v_3"], "omega_2")
    assert _follows(got["v"], "v_3", "omega_3") and _follows(got["omega"], "omega_3")


@pytest.mark.parametrize("convention, arm", CASES[:2])
def test_a_later_value_copied_from_the_key_is_right_not_follow_through(convention, arm):
    a, problem, right = _velocity(convention, arm)
    key = _key(problem, {"omega_2": {}, "omega_3": {}, "v_3": {}})
    got = _grade(key, {"omega_2": right[2][0] + a.dq[0] * WRONG_W, "omega_3": right[3][0], "v_3": right[3][1]})
    for name in ("omega_3", "v_3"):
        assert (got[name].status, got[name].points, got[name].follows_from) == ("correct", 1, ()), name
        assert got[name].code != "follow_through"


# --- statics ------------------------------------------------------------------------------------

STATICS_ARMS = {"revolute": ARMS["revolute"] + [("revolute", 0, 0, sympy.Rational(1, 2), pi / 2)],
                "prismatic": ARMS["prismatic"] + [("revolute", 0, 0, sympy.Rational(1, 2), pi / 2)]}
WRONG_F = Matrix([2, 1, -1])           # what the student adds to ³f₃, times 1 + c4² (no entry made constant)
TOOL = Tool(2, sympy.ImmutableMatrix([sympy.Rational(1, 4), 0, sympy.Rational(1, 2)]),
            sympy.ImmutableMatrix(sympy.rot_axis1(pi / 2)))


def _statics(convention: str, arm: str):
    a = Arm(convention, STATICS_ARMS[arm])
    f4, n4 = Matrix([0, 2, -1]), Matrix([1, 0, 3])
    problem = make_problem("statics", "s.yaml", a.robot, "statics", configuration=tuple(zip(a.q, CONFIGURATION)),
                           wrench=Wrench(4, sympy.ImmutableMatrix(f4), sympy.ImmutableMatrix(n4)), tool=TOOL)
    return a, problem, f4, n4


def _slip(a: Arm) -> Matrix:
    return (1 + cos(a.q[3]) ** 2) * WRONG_F


def _torque(a: Arm, j: int, wrenches: dict):
    f, n = wrenches[a.axis_frame(j)]
    return (n if a.rows[j - 1][0] == "revolute" else f)[2]


def _tool(f: Matrix, n: Matrix) -> tuple[Matrix, Matrix]:
    """The wrench at the tool point P of frame 2, in the tool frame: Rᵀf, Rᵀ(n − P × f)."""
    R, P = Matrix(TOOL.rotation), Matrix(TOOL.position)
    return R.T * f, R.T * (n - P.cross(f))


STATICS_ITEMS = {"f_3": {}, "n_3": {}, "f_2": {}, "n_2": {}, "tau_2": {}, "tau": {},
                 "tool_force": {}, "tool_moment": {}, "tool_force_z": {}}


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("convention, arm", CASES)
def test_a_wrong_f_3_earns_follow_through_for_f_2_n_2_and_tau_2(convention, arm, form):
    """f, n, τⱼ, τ and the tool wrench from a slip in ³f₃, as formulas, numbers or mixed."""
    a, problem, f4, n4 = _statics(convention, arm)
    key = _key(problem, STATICS_ITEMS, accept="either")
    f3 = a.inward(4, f4, n4)[0] + _slip(a)
    n3 = a.links[3][0] * n4 + a.links[3][1].cross(f3)     # ³n₃ from the student's ³f₃
    wrenches = {3: (f3, n3)}
    for j in (3, 2, 1):
        wrenches[j - 1] = a.inward(j, *wrenches[j])
    wrenches[4] = (f4, n4)
    tau = Matrix([_torque(a, j, wrenches) for j in (1, 2, 3, 4)])
    ft, nt = _tool(*wrenches[2])
    got = _grade(key, {"f_3": f3, "n_3": n3, "f_2": wrenches[2][0], "n_2": wrenches[2][1], "tau_2": Matrix([tau[1]]),
                       "tau": tau, "tool_force": ft, "tool_moment": nt, "tool_force_z": Matrix([ft[2]])},
                 form, _point(a))
    assert got["f_3"].status in ("partial", "wrong")
    assert _follows(got["n_3"], "f_3")
    assert _follows(got["f_2"], "f_3")
    assert _follows(got["n_2"], "n_3", "f_2")
    # τ₂ reads the moment (force, prismatic) at joint 2's axis frame: ²n₂ (modified), or ¹n₁ (standard),
    # which the sheet does not ask for and is recomputed from the student's ²n₂ and ¹f₁ = ¹₂R ²f₂
    two = {("modified", "revolute"): ("n_2",), ("standard", "revolute"): ("n_2", "f_2")}.get((convention, arm), ("f_2",))
    assert _follows(got["tau_2"], *two)
    assert got["tau"].status == "follow_through" and got["tau"].points == 1
    assert _follows(got["tool_force"], "f_2") and _follows(got["tool_moment"], "n_2", "f_2")
    assert _follows(got["tool_force_z"], "tool_force")


@pytest.mark.parametrize("convention, arm", CASES[:2])
def test_wrong_twice_in_a_row_follows_only_from_the_students_own_input(convention, arm):
    """³f₃ wrong, ²f₂ wrong again (not R·³f₃): ²f₂ earns nothing; ¹f₁ = R·²f₂ follows from their ²f₂,
    and ²n₂ from their ²f₂ too -- but a ¹f₁ that skips their own ²f₂ (R·R·³f₃) does not follow."""
    a, problem, f4, n4 = _statics(convention, arm)
    key = _key(problem, {"f_3": {}, "n_3": {}, "f_2": {}, "n_2": {}, "f_1": {}})
    f3 = a.inward(4, f4, n4)[0] + _slip(a)
    n3 = a.links[3][0] * n4 + a.links[3][1].cross(f3)
    f2_theirs = a.inward(3, f3, n3)[0]
    f2 = f2_theirs + sin(a.q[3]) * Matrix([1, 2, 3])
    n2 = a.links[2][0] * n3 + a.links[2][1].cross(f2)
    got = _grade(key, {"f_3": f3, "n_3": n3, "f_2": f2, "n_2": n2, "f_1": a.links[1][0] * f2})
    assert got["f_2"].follows_from == () and got["f_2"].status in ("partial", "wrong")
    assert _follows(got["f_1"], "f_2")
    assert _follows(got["n_2"], "n_3", "f_2")
    skipped = _grade(key, {"f_3": f3, "n_3": n3, "f_2": f2, "f_1": a.links[1][0] * f2_theirs})["f_1"]
    assert skipped.status != "follow_through" and skipped.follows_from == ()


def test_a_step_left_out_is_the_expected_one_and_a_step_never_asked_is_the_students():
    """²f₂ asked for but not given: ²n₂ is recomputed with the expected ²f₂, not with one made from the
    student's wrong ³f₃; the torques, which the sheet does not ask for one by one, are recomputed
    from the student's moments for τ."""
    a, problem, f4, n4 = _statics("modified", "revolute")
    key = _key(problem, {"f_3": {}, "n_3": {}, "f_2": {}, "n_2": {}, "tau": {}})
    right = {4: (f4, n4)}
    for j in (4, 3, 2, 1):
        right[j - 1] = a.inward(j, *right[j])
    n3 = right[3][1] + Matrix([0, 0, 1])                           # a slip in ³n₃ only
    n2 = a.links[2][0] * n3 + a.links[2][1].cross(right[2][0])     # with the right ²f₂
    wrenches = {**right, 3: (right[3][0], n3), 2: (right[2][0], n2)}
    wrenches[1] = a.inward(2, *wrenches[2])
    tau = Matrix([_torque(a, j, wrenches) for j in (1, 2, 3, 4)])
    got = _grade(key, {"f_3": right[3][0] + _slip(a), "n_3": n3, "n_2": n2, "tau": tau})
    assert _follows(got["n_2"], "n_3")
    assert got["tau"].status == "follow_through" and set(got["tau"].follows_from) == {"n_2", "n_3"}


def test_a_step_whose_recursion_does_not_reproduce_it_is_left_out():
    """A node is kept only where its recursion, fed the expected inputs, gives the expected step:
    with a corrupted constant, ²f₂ falls back to the expected value and nothing follows from ³f₃."""
    from kinsolve.solvers.statics import solve_statics
    a, problem, f4, n4 = _statics("standard", "revolute")
    derivation = solve_statics(problem)
    points = sample((*a.q,), {}, "seed")
    graph = step_graph(derivation, ["f_3", "f_2"], ["f_2"], points)
    k2, k3 = graph.positions["f_2"], graph.positions["f_3"]
    assert k2 in graph.nodes
    wrong = graph.expected[k3]
    wrong = dataclasses.replace(wrong, points=wrong.points + 1)
    values, used = OwnSteps(graph, {k3: wrong}).recomputed(k2)
    assert used == (k3,) and not np.allclose(values.points, graph.expected[k2].points)
    steps = list(derivation.steps)
    i = next(i for i, s in enumerate(steps) if s.name == "f_2")
    R = dict(steps[i].operands)["R"]
    steps[i] = dataclasses.replace(steps[i], operands=(("R", R * 2),))
    broken = step_graph(dataclasses.replace(derivation, steps=tuple(steps)), ["f_3", "f_2"], ["f_2"], points)
    assert k2 not in broken.nodes
    assert OwnSteps(broken, {k3: wrong}).recomputed(k2) is None


def test_a_result_in_the_base_frame_is_not_read_as_the_bases_step():
    """``omega_0`` of a velocity problem is the end's ⁰ω (a result), not the base's ⁰ω₀ (the step
    ``omega_0_0``) that ¹ω₁ is computed from: a ¹ω₁ made from the student's ⁰ω does not follow."""
    a, problem, right = _velocity("modified", "revolute")
    key = _key(problem, {"omega_0": {}, "omega_1": {}})
    end = a.rotation(0, 3) * right[3][0]
    got = _grade(key, {"omega_0": end, "omega_1": a.outward(1, end, Matrix([0, 0, 0]))[0]})
    assert got["omega_0"].status == "correct"
    assert got["omega_1"].status in ("partial", "wrong") and got["omega_1"].follows_from == ()


def test_the_first_wrong_step_is_the_first_in_derivation_order_and_results_come_last():
    """A student wrong at ²ω₂ and so at everything after it: the first wrong step is ²ω₂, not the end's
    ⁰ω -- a result, computed last, though its name ``omega_0`` reads like the base's."""
    a, problem, right = _velocity("standard", "revolute")
    key = _key(problem, {"omega_0": {}, "omega_2": {}, "omega_3": {}}, accept="either")
    w2 = right[2][0] + a.dq[0] * WRONG_W
    w3 = a.outward(3, w2, right[2][1])[0]
    text = yaml.safe_dump({"student": "s1", "answers": {"p1": {
        "omega_0": [str(x) for x in a.rotation(0, 3) * w3 * 2], "omega_2": [str(x) for x in w2],
        "omega_3": [str(x) for x in w3 * 2]}}})
    result = grade_submission(key, parse_submission(text, "s1.yaml"))
    assert [fw.item for fw in result.first_wrong] == ["omega_2"]
    order = {i.item: i.order for i in result.items}
    assert order["omega_2"] < order["omega_3"] < order["omega_0"]


@pytest.mark.parametrize("form", FORMS)
def test_nothing_follows_from_an_input_that_vanishes_where_the_key_does_not(form):
    """³f₃ given as zeros (written ``s1^2 + c1^2 - 1`` or ``0``): ³n₃ = ³₄R ⁴n₄ + ³P₄ × ³f₃ computed from
    it is not follow-through, nor is anything else computed from zeros."""
    a, problem, f4, n4 = _statics("modified", "revolute")
    key = _key(problem, {"f_3": {}, "n_3": {}, "f_2": {}}, accept="either")
    zero = Matrix([sin(a.q[0]) ** 2 + cos(a.q[0]) ** 2 - 1] * 3)
    got = _grade(key, {"f_3": zero, "n_3": a.links[3][0] * n4, "f_2": a.links[2][0] * zero}, form, _point(a))
    assert got["f_3"].status == "wrong"
    for name in ("n_3", "f_2"):
        assert got[name].status in ("partial", "wrong") and got[name].follows_from == (), name


def test_an_entry_recomputed_as_zero_where_the_key_is_not_zero_does_not_follow():
    """The rule on one entry (``followthrough.follows``): a recomputed zero says nothing of the work
    where the key's entry is not zero; where the key's entry is zero too, it is compared as usual."""
    from kinsolve.checking.entries import Entry
    from kinsolve.grading.followthrough import follows
    from kinsolve.model.problem import Tolerance
    tol = Tolerance()
    zeros, ones = np.zeros(10, dtype=complex), np.ones(10, dtype=complex)
    given = Entry(sympy.Integer(0), False, zeros, 0j)
    assert not follows(given, (zeros, 0j), (ones, 1 + 0j), True, "either", tol)
    assert follows(given, (zeros, 0j), (zeros, 0j), False, "either", tol)
    formula = Entry(sympy.Symbol("x"), True, ones, 1 + 0j)
    assert follows(formula, (ones, 1 + 0j), (2 * ones, 2 + 0j), True, "either", tol)
    assert follows(formula, (None, 1 + 0j), (2 * ones, 2 + 0j), True, "either", tol)    # inputs were numbers
    number = Entry(sympy.Integer(1), False, ones, 1 + 0j)
    assert not follows(number, (ones, 1 + 0j), (2 * ones, 2 + 0j), True, "formula", tol)  # the form asked for
