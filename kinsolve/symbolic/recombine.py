r"""Recombination: pairs of terms of a canonical form written as sines and cosines of angle sums.

$s_ac_b + c_as_b \to s_{ab}$, $c_ac_b - s_as_b \to c_{ab}$: a term and its partner -- the
same factors but for the sine and cosine of the two angles swapped, with an equal (or opposite)
coefficient -- become one term, repeatedly, sums of consecutive joints first
(:func:`recombined`).  The terms are taken in a canonical order (:meth:`~.ring.Ring.terms`), so
the result depends only on the function they denote.  Constant angles (atoms) are never
combined: $s_{\alpha_2}$ stays an abbreviation of its own.

>>> t2, t3 = sympy.symbols("theta2 theta3")
>>> s, c = sympy.sin, sympy.cos
>>> one = sympy.Integer(1)
>>> recombined([(one, {s(t2): 1, c(t3): 1}), (one, {c(t2): 1, s(t3): 1})])
[(1, {sin(theta2 + theta3): 1})]
"""
from __future__ import annotations

from typing import Iterable, Sequence

import sympy
from sympy import cos, sin

from .constants import holds_atom
from .ring import Term

__all__ = ["recombined", "angle_order", "add"]


def recombined(normal: list[Term]) -> list[Term]:
    """The terms of a canonical form with every pair that is a sine or cosine of an angle sum
    combined, until no pair is left; each factor map has its zero exponents left out."""
    if not any(isinstance(b, (sin, cos)) for _, f in normal for b in f):
        return normal
    order = angle_order(set().union(*(b.free_symbols for _, f in normal for b in f)))
    terms: dict = {}
    for coeff, factors in normal:
        add(terms, coeff, factors)
    ranks: dict = {}
    while combine_pass(terms, order, ranks):
        pass
    return list(terms.values())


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


def combine_pass(terms: dict, order, ranks: dict | None = None) -> bool:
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
            add(terms, pcoeff if isinstance(f, sin) and isinstance(g, sin) else coeff, other)
            changed = True
            break
    return changed


def add(terms: dict, coeff, factors: dict) -> None:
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


def angle_order(symbols: Iterable[sympy.Symbol]) -> list[sympy.Symbol]:
    def index(s):
        digits = "".join(ch for ch in s.name if ch.isdigit())
        return (int(digits) if digits else 0, s.name)
    return sorted(symbols, key=index)
