"""The one polynomial ring and the normal form on it, against sympy's expansion, trigsimp and numbers."""
import random

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from kinsolve.errors import Unsupported
from kinsolve.symbolic.calculus import compact_jacobian, derivative
from kinsolve.symbolic.context import SolveContext
from kinsolve.symbolic.normal import is_zero, trig_expand, trig_normal, trig_normal_sympy
from kinsolve.symbolic.ring import Ring
from kinsolve.symbolic.simplify import compact

t1, t2, t3, l1, l2 = sympy.symbols("theta1 theta2 theta3 l1 l2")
ANGLES = [t1, t2, t3, t1 + t2, t2 + t3, t1 + t2 + t3, 2 * t1, t2 - t3, -t1, 3 * t2 - t1]
ATOMS = ([sympy.sin(a) for a in ANGLES] + [sympy.cos(a) for a in ANGLES]
         + [l1, l2, sympy.sqrt(2), sympy.sqrt(3), sympy.sqrt(6), sympy.Rational(3, 7), sympy.Integer(-2)])


def expressions(max_leaves: int = 12):
    leaf = st.sampled_from(ATOMS)
    return st.recursive(leaf, lambda inner: st.one_of(
        st.tuples(inner, inner).map(lambda ab: ab[0] + ab[1]),
        st.tuples(inner, inner).map(lambda ab: ab[0] * ab[1]),
        st.tuples(inner, inner).map(lambda ab: ab[0] - ab[1]),
        st.tuples(inner, st.integers(2, 3)).map(lambda ak: ak[0] ** ak[1])), max_leaves=max_leaves)


def at(expr, point):
    """The value at ``point``, evaluated adaptively (substituting 30-digit floats first lets a long
    expansion's cancellation eat the digits: 3e-10 off on a degree-18 one)."""
    exact = {s: sympy.Rational(v) for s, v in point.items()}
    return complex(sympy.N(expr.xreplace(exact), 30))


@settings(max_examples=200, deadline=None)
@given(expressions())
def test_the_same_expression_as_sympys_expansion(expr):
    assert trig_expand(expr) == trig_normal_sympy(expr)


@settings(max_examples=100, deadline=None)
@given(expressions(), st.integers(0, 10_000))
def test_the_same_function(expr, seed):
    rng = random.Random(seed)
    point = {s: sympy.Float(rng.uniform(-3, 3), 30) for s in (t1, t2, t3, l1, l2)}
    assert at(trig_expand(expr), point) == pytest.approx(at(expr, point), rel=1e-12, abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(expressions(max_leaves=8))
def test_sympy_finds_the_normal_form_equal_to_the_expression(expr):
    """sympy's own complete test: written with exponentials and expanded, an expression and its
    normal form are one Laurent polynomial in the exp(i*theta)."""
    assert sympy.expand((expr - trig_expand(expr)).rewrite(sympy.exp)) == 0


@settings(max_examples=100, deadline=None)
@given(expressions(), expressions())
def test_one_polynomial_whatever_the_route(a, b):
    """The canonical form: an expression, its sympy expansion and its trigsimp lift to one polynomial,
    in one ring or in another, and so do a product built in the ring and lifted whole."""
    ring, other = Ring(), Ring()
    terms = ring.terms(ring.lift(a))
    assert terms == ring.terms(ring.lift(sympy.expand(sympy.expand_trig(a)))) == other.terms(other.lift(a))
    assert ring.terms(ring.lift(a) * ring.lift(b)) == other.terms(other.lift(sympy.expand(a * b)))


@settings(max_examples=40, deadline=None)
@given(expressions(max_leaves=6))
def test_trigsimps_form_lifts_to_the_same_polynomial(expr):
    simplified = sympy.trigsimp(expr)
    ring = Ring()
    try:
        other = ring.lift(simplified)
    except Unsupported:              # trigsimp may write a form outside the ring (tan, a half angle)
        return
    assert ring.terms(other) == ring.terms(ring.lift(expr))


@settings(max_examples=100, deadline=None)
@given(expressions(), expressions())
def test_polynomial_values_multiply_as_the_normal_form_does(a, b):
    """A product of lifted expressions, written out, is the normal form of the product (sqrt(6) and
    sqrt(2)·sqrt(3) alike), and so is a sum."""
    ring = Ring()
    pa, pb = ring.lift(a), ring.lift(b)
    assert sympy.expand(ring.expression(pa * pb) - trig_normal_sympy(a * b)) == 0
    assert sympy.expand(ring.expression(pa - pb) - trig_normal_sympy(a - b)) == 0


@settings(max_examples=100, deadline=None)
@given(expressions())
def test_polynomial_derivatives_are_sympys(expr):
    context = SolveContext.new(polynomial=True)
    J = compact_jacobian([expr], [t1, t2, l1], context)
    for x, d in zip((t1, t2, l1), J):
        assert trig_normal(d - sympy.diff(expr, x)) == 0
        assert trig_normal(derivative(expr, x) - sympy.diff(expr, x)) == 0


def test_the_normal_form_has_no_cosine_squares_and_no_root_squares():
    e = trig_expand((sympy.cos(t1) + sympy.sqrt(2) * sympy.sin(t2 + t3)) ** 4)
    assert not any(p.exp >= 2 for p in e.atoms(sympy.Pow) if isinstance(p.base, sympy.cos))
    assert all(p.exp == sympy.S.Half for p in e.atoms(sympy.Pow) if p.base == 2)


def test_the_pythagorean_identity_and_double_angles_vanish():
    assert trig_expand(sympy.sin(t1) ** 2 + sympy.cos(t1) ** 2 - 1) == 0
    assert trig_expand(sympy.sin(2 * t1) - 2 * sympy.sin(t1) * sympy.cos(t1)) == 0
    assert trig_expand(sympy.cos(t1 - t2) - sympy.cos(t1) * sympy.cos(t2) - sympy.sin(t1) * sympy.sin(t2)) == 0
    assert trig_expand(sympy.sqrt(6) - sympy.sqrt(2) * sympy.sqrt(3)) == 0


@pytest.mark.parametrize("expr", [
    sympy.sin(t1 + sympy.pi / 5), sympy.sin(t1 / 2), sympy.Float(0.5) * t1, 1 / l1, sympy.exp(t1),
    sympy.sqrt(l1), sympy.cos(sympy.sin(t1)), sympy.I * t1, sympy.pi * l1, sympy.sin(13 * t1),
])
def test_outside_the_class_it_refuses_and_trig_normal_falls_back(expr):
    with pytest.raises(Unsupported):
        trig_expand(expr)
    assert trig_normal(expr) == trig_normal_sympy(expr)


def test_is_zero_of_a_long_identity():
    lhs = sympy.cos(t1 + t2 + t3) ** 3
    c, s = sympy.cos, sympy.sin
    rhs = (c(t1) * c(t2 + t3) - s(t1) * s(t2 + t3)) ** 3
    assert is_zero(lhs - rhs)
    assert not is_zero(lhs - rhs + sympy.Rational(1, 10**9))


@settings(max_examples=100, deadline=None)
@given(expressions())
def test_the_compact_form_of_a_sum_does_not_depend_on_how_it_was_written(expr):
    u = sympy.Symbol("u")     # a sum for certain: compact leaves a lone product as written
    assert compact(expr + u) == compact(sympy.expand(sympy.expand_trig(expr)) + u)


@settings(max_examples=60, deadline=None)
@given(expressions(), expressions())
def test_a_derivations_ring_gives_the_forms_of_a_ring_of_their_own(a, b):
    """Compacting within a derivation (its ring remembers every polynomial) gives the same forms as
    compacting each expression alone."""
    context = SolveContext.new(20.0)
    for e in (a, b, a * b, a + b, a * b - a):
        assert compact(e, context=context) == compact(e)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.lists(st.sampled_from(ATOMS[:8] + [l1, l2, sympy.Rational(3, 7)]), min_size=1,
                                   max_size=3),
                          st.sampled_from(["none", "x", "y", "xy", "x2", "sin x"])), min_size=1, max_size=8),
       st.sampled_from([["x"], ["y"], ["x", "y"], ["y", "x"]]))
def test_a_sum_read_off_by_symbol_is_sympys_collect(terms, names):
    """The compact form's collection on rates: the same coefficients, in the same order, as
    sympy.collect, whatever the terms hold (fallback included)."""
    from kinsolve.symbolic.simplify import on_symbols
    x, y = sympy.symbols("x y")
    extra = {"none": 1, "x": x, "y": y, "xy": x * y, "x2": x ** 2, "sin x": sympy.sin(x)}
    expr = sympy.Add(*(sympy.Mul(*factors) * extra[kind] for factors, kind in terms))
    symbols = [sympy.Symbol(n) for n in names]
    assert list(on_symbols(expr, symbols).items()) == list(sympy.collect(expr, symbols, evaluate=False).items())
