r"""Cheap, exact simplification of the trigonometric polynomials kinematics produces.

sympy's ``simplify``/``trigsimp`` are slow on propagated expressions and pick
forms nobody writes by hand (``sin(theta2 - theta4)`` pieces).  Here an
expression is brought into a canonical form and then recombined the way a
lecture writes it:

1. :func:`trig_normal` -- expand sines and cosines of sums into products of
   $s_i = \sin\theta_i$, $c_i = \cos\theta_i$, expand, and reduce modulo
   $s_i^2 + c_i^2 - 1$ (replace $c_i^2$ by $1 - s_i^2$).  The polynomials
   $c_i^2 + s_i^2 - 1$ for distinct angles form a Groebner basis, so this normal
   form is canonical: an expression is zero exactly when its normal form is
   (:func:`is_zero`).
2. :func:`compact` -- from the normal form, recombine pairs of terms into
   sines and cosines of angle sums ($s_ac_b + c_as_b \to s_{ab}$,
   $c_ac_b - s_as_b \to c_{ab}$), preferring sums of consecutive joints, group
   equal trigonometric monomials and pull out common factors.

>>> t2, t3 = sympy.symbols("theta2 theta3")
>>> e = sympy.sin(t2)*sympy.cos(t3) + sympy.cos(t2)*sympy.sin(t3)
>>> compact(e)
sin(theta2 + theta3)
>>> is_zero(sympy.sin(t2 + t3) - e)
True
"""
from __future__ import annotations

import math
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Iterable, Sequence

import sympy
from sympy import cos, sin

from . import deadline
from .constants import has_atoms, holds_atom, may_hide_zero, terms_constant, vanishes
from .intermediates import Intermediate, current, has_intermediates, jacobian, name_part, naming
from .nesting import nested_sum
from .polyvalues import P, Ring, Unsupported as _NotPolynomial
from .sizes import count_ops
from .trigpoly import Unsupported, trig_expand, trig_terms

__all__ = ["trig_normal", "is_zero", "compact", "compact_matrix", "compact_formula", "compact_product",
           "compact_jacobian", "compact_det", "common_factor", "group_on_sums", "group_matrix_on_sums", "time_budget"]


# --- a time budget per simplification ---------------------------------------------------------

@dataclass
class _Budget:
    seconds: float
    fallbacks: list = field(default_factory=list)   # the expressions left as derived
    running: bool = False
    memo: dict = field(default_factory=dict)        # results within this block (expressions are immutable)
    ring: Ring | None = None                        # the polynomials of this block's formulas
    normal: dict = field(default_factory=dict)      # result -> its canonical terms, to expand it no more


_BUDGET: ContextVar[_Budget | None] = ContextVar("kinsolve_simplify_budget", default=None)


class _OverBudget(Exception):
    pass


@contextmanager
def time_budget(seconds: float, name_parts: bool = True):
    """Within this block every :func:`compact` may take at most ``seconds``.

    One that takes longer is abandoned and its expression kept as derived -- exact, only
    not simplified; the block yields the list of those expressions so the caller can say
    so. (The limit is a timer signal, so it applies in the main thread of a process on
    systems that have ``setitimer``; elsewhere simplification is unlimited.)  The block is one
    derivation: with ``name_parts``, long parts of an arm with atoms become intermediates
    (:mod:`.intermediates`).
    """
    budget = _Budget(seconds)
    token = _BUDGET.set(budget)
    try:
        with naming(simplify=compact, enabled=name_parts):
            yield budget.fallbacks
    finally:
        _BUDGET.reset(token)


def _can_time(budget: _Budget | None) -> bool:
    return budget is not None and not budget.running and deadline.available()



def _reduce_cos_squares(expr: sympy.Expr) -> sympy.Expr:
    def is_cos_power(e):
        return (e.is_Pow and isinstance(e.base, cos) and e.exp.is_Integer and e.exp >= 2)

    def reduce(e):
        k = int(e.exp)
        return cos(e.base.args[0]) ** (k % 2) * (1 - sin(e.base.args[0]) ** 2) ** (k // 2)

    return expr.replace(is_cos_power, reduce)


def trig_normal(expr) -> sympy.Expr:
    r"""Canonical polynomial form in single-angle sines and cosines, modulo $s^2+c^2=1$.

    >>> t = sympy.Symbol("theta1")
    >>> trig_normal(sympy.cos(t)**2 + sympy.sin(t)**2)
    1
    >>> trig_normal(sympy.cos(2*t))
    1 - 2*sin(theta1)**2
    """
    expr = sympy.sympify(expr)
    try:
        return trig_expand(expr)         # the same form, computed on coefficient dictionaries
    except Unsupported:
        return trig_normal_sympy(expr)


def trig_normal_sympy(expr: sympy.Expr) -> sympy.Expr:
    """:func:`trig_normal` by sympy's ``expand_trig`` and ``expand``: any expression, but slower.

    >>> trig_normal_sympy(sympy.cos(sympy.Symbol("x") + sympy.pi/4)**2)
    -sin(x)*cos(x) + 1/2
    """
    trig = expr.atoms(sin, cos)
    if not trig:
        return sympy.expand(expr)
    if any(not f.args[0].is_Symbol for f in trig):
        expr = sympy.expand_trig(expr)
    expr = sympy.expand(expr)
    while _has_cos_square(expr):
        expr = sympy.expand(_reduce_cos_squares(expr))
    return expr


def _has_cos_square(expr) -> bool:
    return any(isinstance(p.base, cos) and p.exp.is_Integer and p.exp >= 2 for p in expr.atoms(sympy.Pow))


def is_zero(expr) -> bool:
    """Exact zero test for rational functions of joint sines and cosines.

    >>> t = sympy.Symbol("theta1")
    >>> is_zero(sympy.sin(t)**2 - (1 - sympy.cos(t))*(1 + sympy.cos(t)))
    True
    >>> is_zero(sympy.sin(t))
    False
    """
    expr = sympy.sympify(expr)
    if _has_symbolic_denominator(expr):
        expr, _ = sympy.fraction(sympy.together(expr))
    normal = trig_normal(expr)
    if normal == 0:
        return True
    return may_hide_zero(normal) and vanishes(expr)


# --- recombination -------------------------------------------------------------------------

def _split(term: sympy.Expr) -> tuple[sympy.Expr, dict]:
    """A product term -> (numeric coefficient, {factor base: exponent})."""
    coeff, rest = term.as_coeff_Mul()
    factors: dict = {}
    for base, exp in rest.as_powers_dict().items():
        if base.is_number:
            coeff *= base ** exp
        else:
            factors[base] = factors.get(base, 0) + exp
    return coeff, factors


def _key(factors: dict) -> frozenset:
    if all(factors.values()):          # the usual case: no zero exponent to leave out
        return frozenset(factors.items())
    return frozenset((b, e) for b, e in factors.items() if e != 0)


def _angle_rank(angle: sympy.Expr, order: Sequence[sympy.Symbol]) -> tuple:
    """Sort key for a combined angle: sums of consecutive joints first, shorter first."""
    syms = sorted((order.index(s) if s in order else len(order) for s in angle.free_symbols))
    gaps = sum(b - a - 1 for a, b in zip(syms, syms[1:]))
    negative = any(c.could_extract_minus_sign() for c in sympy.Add.make_args(angle))
    return (negative, gaps, len(syms), syms)


def _candidates(factors: dict, order, ranks: dict | None = None):
    """Pairs (a, b) of single-power trig factors in one term, best combined angle first.

    Constant angles (atoms) are never combined: $s_{\alpha_2}$ stays an abbreviation of its own.
    """
    trig = [b for b, e in factors.items() if e == 1 and isinstance(b, (sin, cos)) and not holds_atom(b)]
    pairs = []
    for i, f in enumerate(trig):
        for g in trig[i + 1:]:
            if f.args[0] != g.args[0]:
                pairs.append((f, g))
    if len(pairs) < 2:
        return pairs
    ranks = {} if ranks is None else ranks

    def rank(fg):
        angles = (fg[0].args[0], fg[1].args[0])
        if angles not in ranks:
            ranks[angles] = _angle_rank(angles[0] + angles[1], order)
        return ranks[angles]
    return sorted(pairs, key=rank)


def _flip(f, memo: dict | None):
    """cos of a sine's angle, sin of a cosine's (remembered in ``memo`` under the factor)."""
    if memo is not None and ("flip", f) in memo:
        return memo[("flip", f)]
    flipped = cos(f.args[0]) if isinstance(f, sin) else sin(f.args[0])
    if memo is not None:
        memo[("flip", f)] = flipped
    return flipped


def _partner(f, g):
    """For factors f(A) g(B): the partner factors, the sign relation and the combined factor."""
    A, B = f.args[0], g.args[0]
    if isinstance(f, sin) and isinstance(g, cos):      # sA cB + cA sB = s(A+B); sA cB - cA sB = s(A-B)
        return cos(A), sin(B), {1: sin(A + B), -1: sin(A - B)}
    if isinstance(f, cos) and isinstance(g, sin):      # cA sB + sA cB = s(A+B); cA sB - sA cB = s(B-A)
        return sin(A), cos(B), {1: sin(A + B), -1: sin(B - A)}
    if isinstance(f, cos) and isinstance(g, cos):      # cA cB - sA sB = c(A+B); cA cB + sA sB = c(A-B)
        return sin(A), sin(B), {-1: cos(A + B), 1: cos(A - B)}
    return cos(A), cos(B), {-1: cos(A + B), 1: cos(A - B)}   # sA sB (+/-) cA cB, from the other side


def _same(a, b) -> bool:
    """Exact equality of two numeric coefficients (structural first, then by expansion)."""
    if a == b:
        return True
    if a.is_Rational and b.is_Rational:
        return False
    return sympy.expand(a - b) == 0


def _angle_degrees(factors: dict) -> frozenset:
    """What a recombination leaves unchanged in a term: its factors, with the sines and cosines
    of one angle counted together ($s_ac_b$ and $c_as_b$ give the same) -- except those of a
    constant angle, which are never recombined (:func:`_candidates`)."""
    out: dict = {}
    for b, e in factors.items():
        k = b.args[0] if isinstance(b, (sin, cos)) and not holds_atom(b) else b
        out[k] = out.get(k, 0) + e
    return frozenset(out.items())


def _combine_pass(terms: dict, order, ranks: dict | None = None) -> bool:
    """One greedy pass of angle-sum recombination over {key: (coeff, factors)}; True if changed.

    A term and its partner share :func:`_angle_degrees` and, when every coefficient is rational
    (then equal up to sign means equal as numbers), the coefficient's magnitude; a term that
    shares them with no other has no partner and is passed over (until the first change of the
    pass adds a term).
    """
    changed = False
    rational = all(c.is_Rational for c, _ in terms.values())
    degrees = {key: (abs(c) if rational else None, _angle_degrees(factors)) for key, (c, factors) in terms.items()}
    shared: dict = {}
    for d in degrees.values():
        shared[d] = shared.get(d, 0) + 1
    for key in list(terms):
        if key not in terms or not changed and shared[degrees[key]] < 2:
            continue
        coeff, factors = terms[key]
        for f, g in _candidates(factors, order, ranks):
            pf, pg = _flip(f, ranks), _flip(g, ranks)
            other = dict(factors)
            del other[f], other[g]
            partner_factors = dict(other)
            partner_factors[pf] = partner_factors.get(pf, 0) + 1
            partner_factors[pg] = partner_factors.get(pg, 0) + 1
            pkey = _key(partner_factors)
            if pkey not in terms or pkey == key:
                continue
            pcoeff = terms[pkey][0]
            results = _partner(f, g)[2]
            match = next((sign for sign in results if _same(pcoeff, sign * coeff)), None)
            if match is None:
                continue
            del terms[key], terms[pkey]
            other[results[match]] = other.get(results[match], 0) + 1
            # for sA sB (+/-) cA cB the cos-cos partner carries the sign of the result
            _add(terms, pcoeff if isinstance(f, sin) and isinstance(g, sin) else coeff, other)
            changed = True
            break
    return changed


def _add(terms: dict, coeff, factors: dict) -> None:
    key = _key(factors)
    if key in terms:
        total = terms[key][0] + coeff
        if not total.is_Rational:
            total = sympy.expand(total)
        if total == 0:
            del terms[key]
        else:
            terms[key] = (total, terms[key][1])
    else:
        terms[key] = (coeff, {b: e for b, e in factors.items() if e != 0})


def _angle_order(symbols: Iterable[sympy.Symbol]) -> list[sympy.Symbol]:
    def index(s):
        digits = "".join(ch for ch in s.name if ch.isdigit())
        return (int(digits) if digits else 0, s.name)
    return sorted(symbols, key=index)


def _has_symbolic_denominator(expr: sympy.Expr) -> bool:
    """True when ``expr`` holds a negative power of a symbolic base.

    Each distinct subexpression is looked at once, and none that is a polynomial result of
    this budget block (its canonical terms are remembered): those have no denominator.
    """
    budget = _BUDGET.get()
    known = budget.normal if budget is not None else {}
    todo, seen = [expr], set()
    while todo:
        e = todo.pop()
        if e.is_Atom or e in seen or e in known:
            continue
        seen.add(e)
        if e.is_Pow and e.exp.is_negative and e.base.free_symbols:
            return True
        todo.extend(e.args)
    return False


def compact(expr, collect_on: Iterable[sympy.Symbol] = ()) -> sympy.Expr:
    """The lecture's compact form (see :func:`_compact`), within the current :func:`time_budget`.

    Within a budget block, results are remembered for the block's length: a derivation
    meets the same entries again (the same transform in several methods, a result
    compacted twice), and an immutable expression always compacts to the same form.
    """
    budget = _BUDGET.get()
    key = (sympy.sympify(expr), tuple(collect_on))
    if budget is not None and key in budget.memo:
        return budget.memo[key]
    if not _can_time(budget):
        result = _compact(*key)
        if budget is not None:
            budget.memo[key] = budget.memo[(result, key[1])] = result
        return result
    budget.running = True
    try:
        with deadline.deadline(budget.seconds, _OverBudget):
            result = _compact(*key)
        budget.memo[key] = budget.memo[(result, key[1])] = result
        return result
    except _OverBudget:
        budget.fallbacks.append(expr)
        return sympy.sympify(expr)
    finally:
        budget.running = False


def _compact(expr, collect_on: Iterable[sympy.Symbol] = ()) -> sympy.Expr:
    r"""The lecture's compact form: angle sums recombined, like terms grouped, factors pulled out.

    ``collect_on`` names symbols (joint rates, wrench components) to collect the
    result on, as in $\dot\theta_1(\dots) + \dot\theta_2(\dots)$.

    >>> t1, t2, t3, l1, l2, l3 = sympy.symbols("theta1 theta2 theta3 l1 l2 l3")
    >>> c = sympy.cos
    >>> compact(-l1 - l2*c(t2) - l3*(c(t2)*c(t3) - sympy.sin(t2)*sympy.sin(t3)))
    -(l1 + l2*cos(theta2) + l3*cos(theta2 + theta3))
    """
    expr = sympy.sympify(expr)
    if expr.is_number:
        return sympy.nsimplify(expr) if expr.has(sympy.Float) else sympy.radsimp(expr)
    if not expr.has(sympy.Add) and not _has_cos_square(expr):
        return expr                      # a single product of atoms: nothing to combine
    if not _has_symbolic_denominator(expr):
        return _compact_polynomial(expr, collect_on)
    numerator, denominator = sympy.fraction(sympy.together(expr))
    if denominator.has(sin, cos):
        return _compact_polynomial(numerator, collect_on) / _compact_polynomial(denominator, ())
    return _compact_polynomial(numerator, collect_on) / denominator


def _normal_terms(expr: sympy.Expr) -> list[tuple[sympy.Expr, dict]]:
    """The terms of :func:`trig_normal` as (numeric coefficient, {factor: exponent}) pairs."""
    budget = _BUDGET.get()
    try:
        return trig_terms(expr, budget.normal if budget is not None else None)
    except Unsupported:
        return [_split(term) for term in sympy.Add.make_args(trig_normal_sympy(expr))]


def _compact_polynomial(expr: sympy.Expr, collect_on) -> sympy.Expr:
    return _compact_terms(_normal_terms(expr), collect_on, remember=True)


def _compact_terms(normal: list, collect_on, remember: bool = False) -> sympy.Expr:
    """The compact form of the canonical terms ``normal``; ``remember``: note them as the
    result's own, so that the next product does not expand the result again."""
    canonical = normal if remember and all(_is_generator(b) for _, f in normal for b in f) else None
    if any(isinstance(b, (sin, cos)) for _, f in normal for b in f):
        order = _angle_order(set().union(*(b.free_symbols for _, f in normal for b in f)))
        terms: dict = {}
        for coeff, factors in normal:
            _add(terms, coeff, factors)
        ranks: dict = {}
        while _combine_pass(terms, order, ranks):
            pass
        normal = list(terms.values())
    if any(holds_atom(b) for _, f in normal for b in f):
        parts: list = []
        result = nested_sum(normal, collect_on, parts, name=name_part, constant=_hidden_constant)
        budget = _BUDGET.get()
        # the terms are the result's own only without intermediates: with them, a part that
        # vanishes is left out of the result, and a long one is written as a new u_k
        named = any(isinstance(part, Intermediate) for part, _ in parts)
        if budget is not None and canonical is not None and not _holds_intermediate(normal) and not named:
            budget.normal[result] = canonical           # the next product expands it no more
            for part, terms in parts:                   # nor a rate's coefficient read off it
                if not part.is_number and all(_is_generator(b) for _, f in terms for b in f):
                    budget.normal[part] = terms
        return result
    result = sympy.Add(*(c * sympy.Mul(*(b ** e for b, e in f.items())) for c, f in normal))
    collect_on = [s for s in collect_on if result.has(s)]
    budget = _BUDGET.get()
    named = budget is not None and budget.ring is not None   # an arm with atoms: long parts are named
    if collect_on:
        collected = sympy.collect(result, collect_on, evaluate=False)
        return sympy.Add(*(_shown(_pull_common_factor(v), named, len(sympy.Add.make_args(v))) * k
                           for k, v in collected.items()))
    return _shown(_pull_common_factor(result), named, len(normal))


def _shown(part: sympy.Expr, named: bool, terms: int) -> sympy.Expr:
    """A part of a result as written: named when long on an arm with atoms (its products with
    the atoms' expressions would otherwise be written out), else as it is."""
    return name_part(part, terms) if named else part


def _hidden_constant(terms: list):
    """The number the terms of a part that holds intermediates equal (0, 1, ...), or None: the
    names hide a cancellation the canonical form cannot see (decided at the derivation's
    seeded points, :func:`~kinsolve.symbolic.constants.terms_constant`)."""
    return terms_constant(terms) if _holds_intermediate(terms) else None


def _holds_intermediate(terms: list) -> bool:
    """True when a factor of the (coefficient, {factor: exponent}) terms is an intermediate."""
    return any(isinstance(b, Intermediate) for _, f in terms for b in f)


def group_on_sums(expr, symbols: Sequence[sympy.Symbol]) -> sympy.Expr:
    r"""A compacted expression, collected on each of ``symbols`` (joint rates), regrouped on the
    sums of them that its terms share -- the lecture's $a_1c_2\dot\theta_1 + a_2(\dot\theta_1 +
    \dot\theta_2)$ for $a_2\dot\theta_2 + \dot\theta_1(a_1c_2 + a_2)$ -- when that is no longer
    (``count_ops``); else ``expr`` as it is.  An expression that holds constant-angle atoms is
    left in its nested form (:mod:`.nesting`): regrouping would expand it first, which on the
    long sums of a generic arm costs more than the rest of the derivation.

    >>> a1, a2, c2, w1, w2 = sympy.symbols("a1 a2 c2 w1 w2")
    >>> group_on_sums(a2*w2 + w1*(a1*c2 + a2), [w1, w2])
    a1*c2*w1 + a2*(w1 + w2)
    >>> group_on_sums(c2*w2 + w1*(a1 + a2), [w1, w2])
    c2*w2 + w1*(a1 + a2)
    """
    expr = sympy.sympify(expr)
    symbols = [s for s in symbols if expr.has(s)]
    if len(symbols) < 2 or has_atoms(expr):
        return expr
    grouped = _group_by_sums(sympy.expand(expr), symbols)
    if grouped is not None and sympy.count_ops(grouped) <= sympy.count_ops(expr):
        return grouped
    return expr


def group_matrix_on_sums(M, symbols: Sequence[sympy.Symbol]) -> sympy.ImmutableMatrix:
    """:func:`group_on_sums` applied to every entry of a matrix."""
    return sympy.ImmutableMatrix(sympy.Matrix(M).applyfunc(lambda e: group_on_sums(e, symbols)))


def _group_by_sums(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> sympy.Expr | None:
    r"""Terms linear in ``symbols`` grouped by the combination of symbols each monomial multiplies,
    e.g. $a_2\dot\theta_1 + a_2\dot\theta_2 \to a_2(\dot\theta_1 + \dot\theta_2)$; None when no
    monomial multiplies more than one symbol, or a term is not linear in them."""
    combinations: dict = {}           # monomial -> {symbol: numeric coefficient}
    rest = []
    for term in sympy.Add.make_args(expr):
        coeff, factors = _split(term)
        present = [s for s in symbols if s in factors]
        if not present:
            rest.append(term)
            continue
        if len(present) > 1 or factors[present[0]] != 1:
            return None
        monomial = sympy.Mul(*(b ** e for b, e in factors.items() if b != present[0]))
        row = combinations.setdefault(monomial, {})
        row[present[0]] = row.get(present[0], 0) + coeff
    groups: dict = {}                 # normalised combination -> the monomials (scaled) it multiplies
    for monomial, row in combinations.items():
        for scale, combination in _normal_combinations(row, symbols):
            groups.setdefault(combination, []).append(scale * monomial)
    if all(len(combination) == 1 for combination in groups):
        return None
    return sympy.Add(*rest, *(_pull_common_factor(sympy.Add(*monomials))
                              * sympy.Add(*(c * s for s, c in combination))
                              for combination, monomials in groups.items()))


def _normal_combinations(row: dict, symbols) -> list[tuple[sympy.Expr, tuple]]:
    """{symbol: coefficient} as scale * (combination with coprime integer coefficients, the first
    positive); with irrational ratios between the coefficients, one combination per symbol."""
    items = [(s, row[s]) for s in symbols if s in row and row[s] != 0]
    if not items:
        return []
    first = items[0][1]
    ratios = [c / first for _, c in items]
    if not all(r.is_Rational for r in ratios):
        return [(c, ((s, sympy.Integer(1)),)) for s, c in items]
    g = sympy.Rational(math.gcd(*(int(r.p) for r in ratios)), math.lcm(*(int(r.q) for r in ratios)))
    return [(first * g, tuple((s, r / g) for (s, _), r in zip(items, ratios)))]


def _is_generator(b) -> bool:
    """A factor the dictionary expansion uses as it is: a symbol, or a sine/cosine of one."""
    return b.is_Symbol or isinstance(b, (sin, cos)) and b.args[0].is_Symbol


def _pull_common_factor(expr: sympy.Expr) -> sympy.Expr:
    """Factor out what all terms share -- symbols, or a minus sign -- but not a bare number.

    >>> l1, l2, c = sympy.symbols("l1 l2 c")
    >>> _pull_common_factor(-l1*c - l2*c**2)
    -c*(c*l2 + l1)
    """
    terms = sympy.Add.make_args(expr)
    if len(terms) < 2:
        return expr
    split = [_split(t) for t in terms]
    common = dict(split[0][1])
    for _, factors in split[1:]:
        common = {b: min(e, factors[b]) for b, e in common.items()
                  if b in factors and e.is_Integer and factors[b].is_Integer}
    common = {b: e for b, e in common.items() if e > 0}
    negative = all(c.as_coeff_Mul()[0] < 0 for c, _ in split)
    if not common and not negative:
        return _group_by_joint_trig(split, expr)
    sign = -1 if negative else 1
    inner = sympy.Add(*(sign * c * sympy.Mul(*(b ** (e - common.get(b, 0)) for b, e in f.items()))
                        for c, f in split))
    factored = sympy.Mul(*(b ** e for b, e in common.items())) * inner
    return sympy.Mul(-1, factored, evaluate=False) if negative else factored


def _group_by_joint_trig(split, expr):
    r"""Group the terms that share the sine or cosine of one joint angle, as the sheet's
    ${}^1n_1 = ((6 - \tfrac{7\sqrt2}{2})s_{34} + 6c_4 + 4\sqrt2)\,s_2 + (7 - 6\sqrt2)\,c_2c_{34}$:
    the factor found in most terms (at least two, not all), when that makes the expression smaller.

    >>> t2, t4, a, b = sympy.symbols("theta2 theta4 a b")
    >>> s2 = sympy.sin(t2)
    >>> terms = (a*s2, b*s2*sympy.cos(t4), sympy.cos(t2))
    >>> _group_by_joint_trig([_split(t) for t in terms], sympy.Add(*terms))
    (a + b*cos(theta4))*sin(theta2) + cos(theta2)
    """
    counts: dict = {}
    for _, factors in split:
        for b, e in factors.items():
            if e == 1 and isinstance(b, (sin, cos)) and b.args[0].is_Symbol:
                counts[b] = counts.get(b, 0) + 1
    best = [b for b, k in counts.items() if 2 <= k < len(split)]
    if not best:
        return expr
    b = max(best, key=lambda f: (counts[f], -len(str(f))))
    inside = [c * sympy.Mul(*(g ** e for g, e in f.items() if g != b)) for c, f in split if f.get(b) == 1]
    outside = [c * sympy.Mul(*(g ** e for g, e in f.items())) for c, f in split if f.get(b) != 1]
    grouped = _pull_common_factor(sympy.Add(*inside)) * b + sympy.Add(*outside)
    if count_ops(grouped) >= count_ops(expr):
        return expr
    return grouped


def compact_formula(formula, inputs: Sequence, operands: dict, collect_on: Iterable[sympy.Symbol] = ()
                    ) -> sympy.ImmutableMatrix:
    """``compact_matrix(formula(*inputs, **operands))``; on an arm with constant-angle atoms the
    formula runs on exact polynomials (:mod:`.polyvalues`) rather than on sympy expressions,
    and only the compacted result is built in sympy."""
    collect_on = tuple(collect_on)
    budget = _BUDGET.get()
    if budget is None:
        return compact_matrix(formula(*inputs, **operands), collect_on)
    if budget.ring is None:        # the first formula with atoms starts the ring; textbook arms never do
        matrices = [sympy.ImmutableMatrix(x) for x in inputs] + list(operands.values())
        if not any(has_atoms(M) for M in matrices):
            return compact_matrix(formula(*inputs, **operands), collect_on)
        budget.ring = Ring()
    ring = budget.ring
    try:
        value = formula(*(ring.array(x) for x in inputs), **{k: ring.array(v) for k, v in operands.items()})
        return sympy.ImmutableMatrix([[_compact_value(ring, e, collect_on) for e in row] for row in value])
    except _NotPolynomial:
        return compact_matrix(formula(*inputs, **operands), collect_on)


def compact_jacobian(exprs, variables) -> sympy.ImmutableMatrix:
    r"""$\partial e_r/\partial q_c$ of a column of expressions, compacted: on polynomials (the
    chain rule through intermediates, each $\partial u_k/\partial q_c$ compacted and remembered)
    once the derivation has started its ring (:func:`compact_formula`), else by
    :func:`~kinsolve.symbolic.intermediates.jacobian`."""
    budget = _BUDGET.get()
    exprs, variables = list(exprs), list(variables)
    if budget is None or budget.ring is None:
        return compact_matrix(jacobian(exprs, variables))
    ring = budget.ring
    try:
        through = {q: _through(ring, q) for q in variables}
        return sympy.ImmutableMatrix([[_compact_value(ring, ring.derivative(p, q, through[q]), ()) for q in variables]
                                      for p in (ring.lift(e) for e in exprs)])
    except _NotPolynomial:
        return compact_matrix(jacobian(exprs, variables))


def _through(ring: Ring, q):
    r"""$u \mapsto$ the polynomial of $\partial u/\partial q$, compacted (so named when long) and
    remembered with the derivation's other derivatives."""
    table = current()

    def through(u) -> P:
        key = (u, q)
        if table is not None and key in table.derivatives:
            return ring.lift(table.derivatives[key])
        d = _compact_value(ring, ring.derivative(ring.lift(u.definition), q, through), ())
        if table is not None:
            table.derivatives[key] = d
        return ring.lift(d)
    return through


def compact_product(A, B, collect_on: Iterable[sympy.Symbol] = ()) -> sympy.ImmutableMatrix:
    """``compact_matrix(A * B)``, by :func:`compact_formula`."""
    return compact_formula(_matmul, (A, B), {}, collect_on)


def _matmul(A, B):
    return A @ B


def _compact_value(ring: Ring, p: P, collect_on) -> sympy.Expr:
    """The compact form of a polynomial value; the result is remembered as that polynomial (or,
    where parts were named, as the polynomial of what is written)."""
    if not p.terms:
        return sympy.S.Zero
    normal = ring.terms(p)
    if len(normal) == 1 and not normal[0][1]:
        return normal[0][0]
    result = _compact_terms(normal, collect_on)
    plain = not has_intermediates(result) and not _holds_intermediate(normal)
    # with intermediates the result may leave out parts that vanish or name long ones: its own
    # polynomial is then not p (equal in value only), and would carry p's size into every product
    ring.cache[result] = p if plain else ring.lift(result)
    return result


def compact_matrix(M, collect_on: Iterable[sympy.Symbol] = ()) -> sympy.ImmutableMatrix:
    """:func:`compact` applied to every entry of a matrix."""
    collect_on = tuple(collect_on)
    return sympy.ImmutableMatrix(sympy.Matrix(M).applyfunc(lambda e: compact(e, collect_on)))


def common_factor(M) -> tuple[sympy.Expr, sympy.ImmutableMatrix] | None:
    r"""``(c, N)`` with ``M = c·N``: the denominator the entries share and the symbolic factors of
    all their numerators pulled out, as the lecture writes $J^{-1} = \frac{1}{a_1a_2s_2}(\dots)$;
    None when nothing symbolic is left to pull out or fewer than two entries are non-zero.

    >>> a1, a2, t1, t2 = sympy.symbols("a1 a2 theta1 theta2")
    >>> s12, s2 = sympy.sin(t1 + t2), sympy.sin(t2)
    >>> factor, inner = common_factor(sympy.Matrix([s12 / (a1 * s2), -(a1 + a2 * s12) / (a1 * a2 * s2)]))
    >>> factor, list(inner)
    (1/(a1*a2*sin(theta2)), [a2*sin(theta1 + theta2), -(a1 + a2*sin(theta1 + theta2))])
    """
    M = sympy.Matrix(M)
    fractions = [sympy.fraction(sympy.together(e)) for e in M]
    if sum(1 for n, _ in fractions if n != 0) < 2:
        return None
    denominator = sympy.lcm_list([d for n, d in fractions if n != 0])
    numerators = [n * sympy.cancel(denominator / d) if n != 0 else n for n, d in fractions]
    shared = None
    for n in numerators:
        if n != 0:
            factors = _split(n)[1]
            shared = factors if shared is None else {b: min(e, factors[b]) for b, e in shared.items()
                                                     if b in factors and e.is_Integer and factors[b].is_Integer}
    common = sympy.Mul(*(b ** e for b, e in shared.items() if e > 0 and b.free_symbols))
    factor = common / denominator
    if factor == 1 or not factor.free_symbols:
        return None
    inner = sympy.Matrix(M.rows, M.cols, [n / common for n in numerators])
    return factor, compact_matrix(inner)


def compact_det(M) -> sympy.Expr:
    r"""$\det M$ in compact form, keeping the products that the matrix's zeros give.

    A block-triangular matrix gives the product of its diagonal blocks' determinants,
    a row or column with one non-zero entry gives that entry times its minor
    (Laplace); only where neither applies are terms summed. So a wrist-partitioned
    arm's $\det J$ comes out as a product of its singularity factors.

    >>> t2, t3, a, b = sympy.symbols("theta2 theta3 a b")
    >>> compact_det(sympy.Matrix([[a*sympy.cos(t2), 0], [1, b*sympy.sin(t3)]]))
    a*b*sin(theta3)*cos(theta2)
    """
    M = sympy.Matrix(M)
    n = M.rows
    if n == 1:
        return compact(M[0, 0])
    for k in range(1, n):
        if all(x == 0 for x in M[:k, k:]) or all(x == 0 for x in M[k:, :k]):
            return compact_det(M[:k, :k]) * compact_det(M[k:, k:])
    lines = [(sum(1 for x in M.row(i) if x != 0), "row", i) for i in range(n)] + \
            [(sum(1 for x in M.col(j) if x != 0), "col", j) for j in range(n)]
    count, kind, index = min(lines)
    if count == 0:
        return sympy.Integer(0)
    if count == 1:
        j = next(j for j in range(n) if (M[index, j] if kind == "row" else M[j, index]) != 0)
        i, j = (index, j) if kind == "row" else (j, index)
        minor = M.copy()
        minor.row_del(i)
        minor.col_del(j)
        return (-1) ** (i + j) * compact(M[i, j]) * compact_det(minor)
    return compact(M.det(method="berkowitz"))
