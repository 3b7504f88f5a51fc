"""The checking core on its own: equivalent forms are equal by the exact test and at the random
points, perturbed ones are not, and the two orders (points first for grading, exact test first
for the answer key) reach the same verdict."""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st

from kinsolve.checking.entries import Entry, Target, check_entry, check_expected
from kinsolve.present.verdicts import FORM_WORDS, verdict_text
from kinsolve.checking.exact import Budget, Exact, Form, compare, decidable, forms
from kinsolve.checking.numeric import agree, entry, evaluate
from kinsolve.checking.points import ANGLES, LENGTHS, OTHERS, POINTS, problem_points, sample
from kinsolve.checking.verdicts import Reason, close
from kinsolve.model.problem import DEFAULT_TOLERANCE, Tolerance

T1, T2, T3 = sympy.symbols("theta1 theta2 theta3")
L1, L2 = sympy.symbols("l1 l2")
ANGLE_SUMS = (T1, T2, T3, T1 + T2, T2 + T3, T1 + T2 + T3, 2 * T2)
POINTS_HERE = sample((T1, T2, T3, L1, L2), {T1: ANGLES, T2: ANGLES, T3: ANGLES, L1: LENGTHS, L2: LENGTHS}, "test")
TOL = DEFAULT_TOLERANCE

coefficients = st.integers(-5, 5).filter(bool).map(sympy.Integer) | \
    st.sampled_from([sympy.Rational(1, 2), sympy.Rational(-3, 2), sympy.sqrt(2), 3 * sympy.sqrt(2)])
trig = st.builds(lambda f, a: f(a), st.sampled_from([sympy.sin, sympy.cos]), st.sampled_from(ANGLE_SUMS))
terms = st.builds(lambda c, lengths, factors: c * sympy.Mul(*lengths) * sympy.Mul(*factors), coefficients,
                  st.lists(st.sampled_from([L1, L2]), max_size=2), st.lists(trig, min_size=1, max_size=2))
formulas = st.lists(terms, min_size=1, max_size=4).map(lambda ts: sympy.Add(*ts)).filter(lambda e: e != 0)


def _pythagoras(e, t):
    """A term times s² + c² (one, written otherwise)."""
    head = sympy.Add.make_args(e)[0]
    return e - head + head * (sympy.sin(t) ** 2 + sympy.cos(t) ** 2)


REWRITES = {
    "angle sums expanded": lambda e, t: sympy.expand_trig(e),
    "expanded": lambda e, t: sympy.expand(e),
    "factored": lambda e, t: sympy.factor_terms(e),
    "s² + c² = 1": _pythagoras,
    "a zero added": lambda e, t: e + L1 * (sympy.sin(2 * t) - 2 * sympy.sin(t) * sympy.cos(t)),
    "cos² as 1 - sin²": lambda e, t: e + L2 * (sympy.cos(t) ** 2 - (1 - sympy.sin(t) ** 2)),
}


def _extra_term(e, size):
    return e + sympy.Rational(size) * L1 * L2 ** 2 * sympy.cos(T3)    # a monomial no formula above has


def _changed_coefficient(e, k):
    head = sympy.Add.make_args(e)[0]
    return e + k * head / head.as_coeff_Mul()[0]      # the first term's coefficient changed by k


def _budget() -> Budget:
    return Budget(per_check=30, total=math.inf)    # generous: these tests are about verdicts, not time


def _target(expr) -> Target:
    return Target(evaluate(expr, POINTS_HERE.env, POINTS_HERE.size), None, True, expr)


def _both(answer, expected) -> tuple:
    """The verdict by grading's order (points first) and by the answer key's (exact test first)."""
    first = check_entry(entry(answer, POINTS_HERE), _target(expected), "either", TOL, _budget())
    second = check_expected(answer, Target(None, None, True, expected), TOL, _budget(),
                            lambda: (entry(answer, POINTS_HERE), _target(expected)))
    return first, second


@settings(max_examples=60, deadline=None, database=None)
@given(formulas, st.sampled_from(sorted(REWRITES)), st.sampled_from([T1, T2, T3]))
def test_equivalent_forms_are_equal_exactly_and_at_the_points(e, how, t):
    other = REWRITES[how](e, t)
    assert compare(other, e, TOL) is Exact.EQUAL, (how, other, e)
    values = [evaluate(x, POINTS_HERE.env, POINTS_HERE.size) for x in (other, e)]
    assert agree(*values, TOL) is True, (how, other, e)
    for verdict in _both(other, e):
        assert (verdict.ok, verdict.reason) == (True, Reason.EXACT), (how, verdict)


@settings(max_examples=60, deadline=None, database=None)
@given(formulas, st.sampled_from(["1/1000", "1/100", "1/10", "1"]))
def test_a_small_extra_term_is_not_equal_whatever_the_points_say(e, size):
    other = _extra_term(e, size)
    assert compare(other, e, TOL) is Exact.DIFFERS
    for verdict in _both(other, e):
        assert (verdict.ok, verdict.reason) == (False, Reason.DIFFERS), verdict


@settings(max_examples=60, deadline=None, database=None)
@given(formulas, st.sampled_from([-2, -1, 1, 2]))
def test_a_changed_coefficient_is_not_equal(e, k):
    other = _changed_coefficient(e, k)
    if compare(other, e, TOL) is Exact.EQUAL:       # the change cancelled (e had the term twice over)
        return
    values = [evaluate(x, POINTS_HERE.env, POINTS_HERE.size) for x in (other, e)]
    assert agree(*values, TOL) is False              # off by a whole unit: a counterexample at the points
    # sin(theta1) - sin(theta1) leaves 0: an exact constant is a formula that is constant, not "a number"
    why = Reason.DIFFERS if other.free_symbols or other.is_Integer or not other.is_Rational \
        else Reason.FORMULA_EXPECTED
    for verdict in _both(other, e):
        assert (verdict.ok, verdict.reason) == (False, why), verdict


perturbed = st.one_of(
    st.tuples(formulas, st.sampled_from(sorted(REWRITES)), st.sampled_from([T1, T2, T3])).map(
        lambda x: (REWRITES[x[1]](x[0], x[2]), x[0])),
    st.tuples(formulas, st.sampled_from(["1/100000", "1/1000", "1/10"])).map(lambda x: (_extra_term(*x), x[0])),
    st.tuples(formulas, st.sampled_from([-1, 1])).map(lambda x: (_changed_coefficient(*x), x[0])),
    st.tuples(formulas, st.sampled_from(["1.0001", "1.0004", "1.01"])).map(
        lambda x: (sympy.expand(x[0] * sympy.Rational(x[1])), x[0])),     # every coefficient rounded
)


@settings(max_examples=120, deadline=None, database=None)
@given(perturbed)
def test_the_exact_test_and_the_points_agree_wherever_both_decide(pair):
    answer, expected = pair
    found = compare(answer, expected, TOL)
    values = [evaluate(x, POINTS_HERE.env, POINTS_HERE.size) for x in pair]
    agreed = agree(*values, TOL)
    if found is Exact.EQUAL:
        assert agreed is True
    if agreed is False:
        assert found in (Exact.DIFFERS, Exact.ROUNDED)   # ROUNDED only where rounding breaks the points
    first, second = _both(answer, expected)
    assert (first.ok, first.reason, first.why, first.values) == (second.ok, second.reason, second.why, second.values)


# --- the rules one by one -------------------------------------------------------------------------

def test_a_rounded_coefficient_is_equal_within_tolerance_by_both_orders():
    expected = 6 * sympy.sqrt(2) * sympy.cos(T3) + 8
    answer = sympy.Rational("8.4853") * sympy.cos(T3) + 8
    for verdict in _both(answer, expected):
        assert (verdict.ok, verdict.reason) == (True, Reason.NUMERIC)


def test_where_the_exact_test_cannot_decide_the_points_stand_for_forms_the_expected_formula_holds_too():
    expected = L2 * sympy.cos(T3 / 2) ** 2                            # a half angle: outside the exact test
    answer = L2 * (1 + sympy.cos(T3)) / 2                             # the same function, no form beyond it
    for verdict in _both(answer, expected):
        assert (verdict.ok, verdict.reason) == (True, Reason.UNCONFIRMED)
    wrong = answer + L1 / 10
    for verdict in _both(wrong, expected):
        assert (verdict.ok, verdict.reason) == (False, Reason.DIFFERS)


# Each form the exact test cannot settle, in a term that is zero at every random point (the angles
# lie in (-pi, pi), the lengths in (0.5, 2)), so l1*(zero + 1)/10000 stands for l1/10000 in disguise.
DISGUISED_ZEROS = {
    Form.ATAN2: sympy.atan2(sympy.sin(T2), sympy.cos(T2)) - T2,
    Form.INVERSE: sympy.acos(sympy.cos(T2)) ** 2 - T2 ** 2,
    Form.ANGLE: 1 - 2 * sympy.sin(T3 / 2) ** 2 - sympy.cos(T3),
    Form.TANGENT: sympy.tan(T2) * sympy.cos(T2) - sympy.sin(T2),
    Form.EXP_LOG: sympy.log(sympy.exp(L1)) - L1,
    Form.ABS: sympy.Abs(L1) - L1,
    Form.ROOT: sympy.sqrt(L1 ** 2) - L1,
    Form.IMAGINARY: sympy.I * (sympy.sin(T2) ** 2 + sympy.cos(T2) ** 2 - 1),
}


@pytest.mark.parametrize("form", sorted(DISGUISED_ZEROS, key=list(Form).index), ids=lambda f: f.value)
def test_an_answer_the_exact_test_cannot_settle_with_a_form_the_expected_lacks_is_for_a_person(form):
    expected = L2 * sympy.cos(T3) + L2
    answer = expected + L1 * (DISGUISED_ZEROS[form] + 1) / 10000     # within tolerance everywhere: l1/10000 more
    assert forms(answer) - forms(expected) == {form}
    for verdict in _both(answer, expected):
        assert (verdict.ok, verdict.reason) == (None, Reason.UNSETTLED), verdict
        assert FORM_WORDS[form] in verdict_text(verdict)
    plain = expected + L1 / 10000                                     # the same, written plainly: wrong
    for verdict in _both(plain, expected):
        assert (verdict.ok, verdict.reason) == (False, Reason.DIFFERS)


def test_a_high_power_is_settled_when_the_exact_test_has_the_time_and_for_a_person_when_not():
    expected = L2 * sympy.cos(T3) + L2
    one = (sympy.sin(T1) ** 2 + sympy.cos(T1) ** 2) ** 13
    assert forms(one) == {Form.HIGH_POWER}
    disguised, equal = expected + L1 * one / 10000, expected * one
    for answer in (disguised, equal):          # no time for the exact test (first: its results are kept)
        verdict = check_entry(entry(answer, POINTS_HERE), _target(expected), "either", TOL, Budget(total=0))
        assert (verdict.ok, verdict.reason) == (None, Reason.UNSETTLED)
    same_power = check_entry(entry(disguised, POINTS_HERE), _target(expected * one), "either", TOL, Budget(total=0))
    assert (same_power.ok, same_power.reason) == (True, Reason.UNCONFIRMED)    # the expected one has it too
    assert [v.reason for v in _both(disguised, expected)] == [Reason.DIFFERS, Reason.DIFFERS]
    assert [v.reason for v in _both(equal, expected)] == [Reason.EXACT, Reason.EXACT]


def test_the_forms_are_exactly_what_the_exact_test_cannot_decide():
    decided = [sympy.sin(2 * T1) * L1 ** 12, sympy.cos(T1 - T2 + sympy.pi / 3), sympy.sqrt(2) * L2 / L1,
               sympy.cos(sympy.Rational(5839, 36000) * sympy.pi)]
    undecided = [sympy.sin(T1 / 2), sympy.sin(1) * L1, sympy.tan(T1), sympy.sqrt(L1), sympy.Integer(2) ** sympy.Rational(1, 3),
                 sympy.atan2(L1, L2), sympy.asin(L1 / 2), sympy.exp(L1), sympy.E * L1, sympy.Abs(T1), sympy.I * L1,
                 sympy.Float(0.5) * L1]
    assert all(decidable(e) and not forms(e) for e in decided)
    assert all(not decidable(e) and forms(e) - {Form.HIGH_POWER} for e in undecided)
    assert decidable(L1 ** 13) and forms(L1 ** 13) == {Form.HIGH_POWER} == forms(L1 ** -13)


def test_an_exact_check_out_of_time_leaves_the_points_to_decide():
    expected, answer = L2 * sympy.cos(T3), L2 * sympy.cos(T3) + L1 * (sympy.sin(T1) ** 2 + sympy.cos(T1) ** 2 - 1)
    spent = Budget(total=0)
    verdict = check_entry(entry(answer, POINTS_HERE), _target(expected), "either", TOL, spent)
    assert (verdict.ok, verdict.reason) == (True, Reason.UNCONFIRMED)
    verdict = check_entry(Entry(answer, True, None, None), Target(None, None, True, expected), "either", TOL, spent)
    assert (verdict.ok, verdict.reason) == (None, Reason.TIMEOUT)      # and no points: for a person


def test_numbers_against_constants_and_values_at_the_configuration():
    def number(value, target_config, symbolic, accept="either"):
        return check_entry(Entry(sympy.Float(value), False, None, complex(value)),
                           Target(None, target_config, symbolic), accept, TOL, _budget())
    assert number(18.707, 18.70710678, True).reason is Reason.AT_CONFIGURATION
    assert number(8, 8.0, False).reason is Reason.NUMBER
    assert verdict_text(number(18.6, 18.70710678, True)) == "18.6 ≠ 18.7071"
    assert number(8, None, True).reason is Reason.FORMULA_EXPECTED            # no configuration
    assert number(8, 8.0, True, accept="formula").reason is Reason.FORMULA_EXPECTED


def test_a_value_with_an_imaginary_part_above_the_absolute_tolerance_is_not_a_real_number():
    eight = sympy.Integer(8)

    def number(imaginary_part, accept="either", symbolic=False):
        value = 8 + imaginary_part * 1j
        return check_entry(Entry(eight + sympy.I * sympy.nsimplify(imaginary_part), False, None, value),
                           Target(None, 8.0, symbolic), accept, TOL, _budget())
    assert (number(0.005).ok, number(0.005).reason, verdict_text(number(0.005))) == (False, Reason.NOT_REAL,
                                                                           "not a real number: 8 + 0.005i")
    assert number(0.005, "number", symbolic=True).reason is Reason.NOT_REAL       # at the configuration
    assert number(5 * TOL.absolute).reason is Reason.NOT_REAL
    assert (number(TOL.absolute / 2).ok, number(TOL.absolute / 2).reason) == (True, Reason.NUMBER)   # round-off
    expected = L2 * sympy.cos(T3) + L2
    for verdict in _both(expected + sympy.I * L1 / 10000, expected):            # within tolerance, not real
        assert (verdict.ok, verdict.reason, verdict_text(verdict)) == (False, Reason.NOT_REAL,
                                                                "not a real number at the random points")


def test_imaginary_round_off_at_the_points_is_fine_and_so_is_a_value_the_target_shares():
    expected = L2 * sympy.cos(T3) + L2
    values = evaluate(expected, POINTS_HERE.env, POINTS_HERE.size)
    for off, want in ((TOL.absolute / 10, (True, Reason.EXACT)), (TOL.absolute * 10, (False, Reason.NOT_REAL))):
        verdict = check_entry(Entry(expected, True, values + off * 1j, None), _target(expected), "either", TOL,
                              _budget())
        assert (verdict.ok, verdict.reason) == want
    at_configuration = check_entry(Entry(expected, True, values, 1 + 0.01j), Target(values, 1.0, True, expected),
                                   "either", TOL, _budget())
    assert (at_configuration.ok, at_configuration.reason) == (False, Reason.NOT_REAL)
    assert "at the configuration: 1 + 0.01i" in verdict_text(at_configuration)
    root = sympy.sqrt(T2)                                    # not real where theta2 < 0, for the key as well
    assert not all(abs(v.imag) < 1e-9 for v in evaluate(root, POINTS_HERE.env, POINTS_HERE.size))
    for verdict in _both(root, root):                        # not real where the target is not: no verdict on it
        assert (verdict.ok, verdict.reason) == (True, Reason.EXACT), verdict


def test_one_tolerance_default_three_digits_and_a_floor_near_zero():
    assert Tolerance() == DEFAULT_TOLERANCE == Tolerance(relative=1e-3, absolute=1e-6)
    assert close(12.707, 12.7071, TOL) and not close(12.69, 12.7071, TOL)
    assert close(0, 4e-7, TOL) and not close(0, 2e-6, TOL)


def test_the_random_points_give_each_kind_of_symbol_its_range(arm):
    problem = arm
    points = problem_points(problem, "seed", extra=[sympy.Symbol("zeta")])
    robot = problem.robot
    for s, values in points.env.items():
        assert values.shape == (POINTS,) and np.all(values.imag == 0)
        link = next((k for k in robot.joints if k.q == s), None)
        low, high = ANGLES if link is not None and link.joint == "revolute" else \
            LENGTHS if s in robot.symbols else OTHERS
        assert np.all((low <= values.real) & (values.real <= high)), s
    assert sympy.Symbol("zeta") in points.env
    again = problem_points(problem, "seed")
    assert all(np.array_equal(again.env[s], points.env[s]) for s in again.env)   # seeded: the same points
    other = problem_points(problem, "another seed")
    assert not np.array_equal(other.env[robot.joint_variables[0]], points.env[robot.joint_variables[0]])


@pytest.fixture
def arm():
    from kinsolve.model.problem import Problem
    from kinsolve.model.robot import DHRow, Robot
    t1, d2 = sympy.Symbol("theta1"), sympy.Symbol("d2")
    a1 = sympy.Symbol("a1")
    robot = Robot.from_rows("rp", "standard", [DHRow("revolute", t1, 0, a1, 0), DHRow("prismatic", 0, d2, 0, 0)])
    return Problem("t", "t.yaml", robot, "statics", symbols=(sympy.Symbol("F1"),))


@settings(max_examples=60, deadline=None, database=None)
@given(formulas, st.lists(st.tuples(st.sampled_from(["same", "rounded", "other", "number", "unknown"]), formulas),
                          min_size=1, max_size=6), st.sampled_from(["formula", "number", "either"]))
def test_one_entry_against_many_targets_gives_each_targets_own_verdict(e, targets, accept):
    """right_against is check_entry against each target, however the targets differ."""
    from kinsolve.checking.entries import right_against

    def target(how, other):
        expr = {"same": e, "rounded": e * 1.0001, "other": other, "number": sympy.Integer(3), "unknown": e}[how]
        values = entry(expr, POINTS_HERE)
        points = None if how == "unknown" else values.points
        return Target(points, values.config, bool(expr.free_symbols))
    answer = entry(e, POINTS_HERE)
    made = [target(how, other) for how, other in targets]
    assert right_against(answer, made, accept, TOL, Budget(enabled=False)) == \
        [check_entry(answer, t, accept, TOL, Budget(enabled=False)).ok for t in made]
