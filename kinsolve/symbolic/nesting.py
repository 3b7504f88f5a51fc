r"""Nested (Horner) form of a long sum: the factor most terms share taken out first, recursively.

The expressions of an arm with generic twists are sums of many products of $s_i$, $c_i$,
$s_{\alpha_k}$, $c_{\alpha_k}$ and decimal lengths.  Written out they are long; nested by the
factor that most terms share, then again inside and outside, they shrink to about half
(as $c_1(a + b\,s_2) + s_1(\dots)$ does), and a common numeric factor
($\tfrac{77}{125}(\dots)$) or minus sign is pulled out of each group.

>>> x, y, z = sympy.symbols("x y z")
>>> nested_sum([(sympy.Rational(3, 5), {x: 1, y: 1}), (sympy.Rational(6, 5), {x: 1, z: 1}),
...             (sympy.Integer(1), {z: 1})], ())
(3*x*(y + 2*z) + 5*z)/5
"""
from __future__ import annotations

import math
from typing import Iterable

import sympy
from sympy.core.sorting import default_sort_key

Term = tuple  # (numeric coefficient, {factor: exponent})


def collected(terms: list[Term], collect_on: Iterable[sympy.Symbol] = ()) -> dict:
    """{symbol of ``collect_on`` (a rate), or 1: the terms it multiplies, without it}: a term that
    holds exactly one of the symbols, to the first power, goes with it; any other with 1."""
    groups: dict = {}
    for coeff, factors in terms:
        keys = [k for k in collect_on if factors.get(k) == 1]
        key = keys[0] if len(keys) == 1 else sympy.S.One
        rest = {b: e for b, e in factors.items() if b != key}
        groups.setdefault(key, []).append((coeff, rest))
    return groups


def nested_sum(terms: list[Term], collect_on: Iterable[sympy.Symbol] = (), parts: list | None = None) -> sympy.Expr:
    """The sum of ``terms``, collected on the symbols ``collect_on`` (rates, :func:`collected`),
    each part nested; ``parts``, when given, receives (nested part, its terms) for every part."""
    nested = {key: (nest(group), group) for key, group in collected(terms, collect_on).items()}
    if parts is not None:
        parts.extend(nested.values())
    return sympy.Add(*(part * key for key, (part, _) in nested.items()))


def _split_rational(coeff) -> tuple[int, int]:
    """(p, q) of the rational part of a numeric coefficient: a pair of ints, or a sympy number."""
    if isinstance(coeff, tuple):
        return coeff
    r = coeff if coeff.is_Rational else coeff.as_coeff_Mul()[0]
    if not r.is_Rational:                 # a float (numbers put into a recursion): only its sign
        return (-1 if r.is_negative else 1), 1
    return int(r.p), int(r.q)


def _divided(coeff, p: int, q: int):
    """``coeff`` / (p/q): exact rationals stay pairs of ints, anything else is divided by sympy."""
    if not isinstance(coeff, tuple):
        return coeff / sympy.Rational(p, q)
    num, den = coeff[0] * q, coeff[1] * p
    if den < 0:
        num, den = -num, -den
    g = math.gcd(num, den)
    return num // g, den // g


class _Nesting:
    """One nesting: the factors numbered once, so the work is on ints rather than sympy hashes.

    A term is (coefficient, {factor number: exponent}); a rational coefficient is kept as a
    pair of ints (p, q), any other as its sympy number. The sympy expression is built from
    the same factors and coefficients, in the same structure, as when everything was sympy.
    """

    def __init__(self, bases: list):
        self.bases = bases
        self.keys = [default_sort_key(b) for b in bases]

    def term(self, coeff, factors: dict) -> sympy.Expr:
        c = sympy.Rational(*coeff) if isinstance(coeff, tuple) else coeff
        bases = self.bases
        # Mul(c, x) is what c * x builds, without the operator's dispatch
        return sympy.Mul(c, sympy.Mul(*(bases[b] if e == 1 else bases[b] ** e for b, e in factors.items())))

    def nest(self, terms: list) -> sympy.Expr:
        if len(terms) == 1:
            return self.term(*terms[0])
        pulled = self.pull(terms)
        if pulled is not None:
            return pulled
        counts: dict = {}
        for _, factors in terms:
            for b, e in factors.items():
                if e > 0:
                    counts[b] = counts.get(b, 0) + 1
        top = max(counts.values(), default=0)
        if top < 2:
            return sympy.Add(*(self.term(c, f) for c, f in terms))
        keys = self.keys
        best = min((b for b, k in counts.items() if k == top), key=keys.__getitem__)
        inside, outside = [], []
        for c, f in terms:
            if f.get(best, 0) >= 1:
                g = dict(f)
                g[best] -= 1
                if not g[best]:
                    del g[best]
                inside.append((c, g))
            else:
                outside.append((c, f))
        grouped = sympy.Mul(self.bases[best], self.nest(inside))
        return sympy.Add(grouped, self.nest(outside)) if outside else grouped

    def pull(self, terms: list) -> sympy.Expr | None:
        """What every term shares -- factors, a minus sign, a rational factor -- taken out, or None."""
        common = {b: e for b, e in terms[0][1].items() if e > 0}
        for _, factors in terms[1:]:
            if not common:
                break
            common = {b: min(e, factors[b]) for b, e in common.items() if factors.get(b, 0) > 0}
        rationals = [_split_rational(c) for c, _ in terms]
        negative = all(p < 0 for p, _ in rationals)
        p, q = math.gcd(*(p for p, _ in rationals)), math.lcm(*(q for _, q in rationals))
        if not common and not negative and p == q:
            return None
        p = -p if negative else p
        inner = self.nest([(_divided(c, p, q), {b: e - common.get(b, 0) for b, e in f.items()
                                                 if e != common.get(b, 0)}) for c, f in terms])
        g = sympy.Rational(p, q)
        factors = sympy.Mul(*(self.bases[b] ** e for b, e in common.items()))
        if g == 1:
            return factors * inner
        if g == -1:
            return sympy.Mul(-1, factors * inner, evaluate=False)
        return sympy.Mul(g, factors, inner, evaluate=False) if factors != 1 else sympy.Mul(g, inner, evaluate=False)


def nest(terms: list[Term]) -> sympy.Expr:
    """``terms`` in nested form (see the module's description)."""
    index: dict = {}
    work = []
    for c, f in terms:
        c = sympy.sympify(c)
        if c != 0:
            factors = {index.setdefault(b, len(index)): int(e) for b, e in f.items() if e != 0}
            work.append(((int(c.p), int(c.q)) if c.is_Rational else c, factors))
    return _Nesting(list(index)).nest(work) if work else sympy.Integer(0)
