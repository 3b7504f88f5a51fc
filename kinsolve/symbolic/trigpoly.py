r"""The expanded normal form of a trigonometric polynomial, computed on coefficient dictionaries.

The same normal form as ``expand_trig`` + ``expand`` + replacing $c_i^2$ by
$1 - s_i^2$ (see :mod:`kinsolve.symbolic.simplify`), but without building sympy
expressions for the intermediate terms: a polynomial is a dictionary
{exponent tuple: rational coefficient} over the expression's generators --
symbols, $\sin\theta_i$, $\cos\theta_i$ and square roots of integers -- and only
the result becomes a sympy expression again.  That is several times faster than
sympy's ``expand`` on propagated kinematics, and the result is the identical
expression.

Reductions applied after every product: $c_i^2 \to 1 - s_i^2$ and
$(\sqrt n)^2 \to n$.  Angles must be integer combinations of symbols (as DH
joint angles are); anything else raises :class:`Unsupported` and the caller
falls back to sympy.

>>> t1, t2 = sympy.symbols("theta1 theta2")
>>> trig_expand(sympy.cos(t1 + t2) * sympy.cos(t1))
-sin(theta1)**2*cos(theta2) - sin(theta1)*sin(theta2)*cos(theta1) + cos(theta2)
>>> trig_expand(sympy.sqrt(2) * sympy.sqrt(2) * sympy.sin(2*t1))
4*sin(theta1)*cos(theta1)
"""
from __future__ import annotations

from operator import add

import sympy
from sympy import cos, sin
from sympy.core.sorting import default_sort_key
from sympy.polys.domains import QQ

Poly = dict  # {exponents (one per generator): coefficient in QQ}, zero coefficients dropped
MAX_MULTIPLE = 12   # sin(k*theta) for |k| up to this, by k - 1 angle sums; larger k goes to sympy


class Unsupported(Exception):
    """An expression outside the polynomial class this module handles."""


def _sum(a: Poly, b: Poly, sign: int = 1) -> Poly:
    out = dict(a)
    for m, c in b.items():
        out[m] = out.get(m, QQ.zero) + (c if sign > 0 else -c)
    return {m: c for m, c in out.items() if c}


def _product(a: Poly, b: Poly) -> Poly:
    out: Poly = {}
    for ma, ca in a.items():
        for mb, cb in b.items():
            m = tuple(map(add, ma, mb))
            out[m] = out.get(m, QQ.zero) + ca * cb
    return {m: c for m, c in out.items() if c}


class _Generators:
    """The generators of one expression and the reduction rules between them."""

    def __init__(self, expr: sympy.Expr, known: dict | None = None):
        self.atoms: list[sympy.Expr] = []
        self.index: dict[sympy.Expr, int] = {}
        self.known = known or {}        # {expression: its terms}, from earlier expansions
        self._collect(expr)
        self.atoms.sort(key=default_sort_key)          # a canonical order, whatever the route to expr
        self.index = {a: i for i, a in enumerate(self.atoms)}
        self.zero = (0,) * len(self.atoms)
        # (generator, its sine's generator or None, the value of its square or None)
        self.rules = [(i, self.index[sin(a.args[0])], None) if isinstance(a, cos) else (i, None, QQ(int(a.base)))
                      for a, i in self.index.items() if isinstance(a, cos) or a.is_Pow]
        self._angles: dict = {}

    def _add_atom(self, atom) -> None:
        if atom not in self.index:
            self.index[atom] = len(self.atoms)
            self.atoms.append(atom)

    def _collect(self, e) -> None:
        if e.is_Rational:
            return
        if e in self.known and not e.is_number:
            coeffs, bases = set(), set()
            for coeff, factors in self.known[e]:
                coeffs.add(coeff)
                bases.update(factors)
            for coeff in coeffs:
                for f in sympy.Mul.make_args(coeff):     # a rational times square roots
                    if not f.is_Rational:
                        self._add_atom(f)
            for b in bases:                    # generators: a symbol, or a sine or cosine of one
                if b.is_Symbol:
                    self._add_atom(b)
                else:
                    self._add_atom(sin(b.args[0]))
                    self._add_atom(cos(b.args[0]))
            return
        if e.is_Symbol:
            self._add_atom(e)
        elif isinstance(e, (sin, cos)):
            for term in sympy.Add.make_args(e.args[0]):
                k, s = term.as_coeff_Mul()
                if not (s.is_Symbol and k.is_Integer and abs(k) <= MAX_MULTIPLE):
                    raise Unsupported(e)
                self._add_atom(sin(s))
                self._add_atom(cos(s))
        elif e.is_Pow and e.exp.is_Integer and e.exp > 0:
            self._collect(e.base)
        elif e.is_Pow and e.base.is_Integer and e.base > 0 and e.exp == sympy.S.Half:
            self._add_atom(e)
        elif e.is_Add or e.is_Mul:
            for arg in e.args:
                self._collect(arg)
        else:
            raise Unsupported(e)

    def unit(self, atom) -> Poly:
        m = list(self.zero)
        m[self.index[atom]] = 1
        return {tuple(m): QQ.one}

    def reduce(self, P: Poly) -> Poly:
        r"""Apply $c^2 \to 1 - s^2$ and $(\sqrt n)^2 \to n$ until no monomial has such a square."""
        todo, out = list(P.items()), {}
        while todo:
            m, c = todo.pop()
            rule = next((r for r in self.rules if m[r[0]] >= 2), None) if max(m, default=0) >= 2 else None
            if rule is None:
                out[m] = out.get(m, QQ.zero) + c
                continue
            i, j, square = rule
            rest = list(m)
            rest[i] -= 2
            if square is not None:
                todo.append((tuple(rest), c * square))
            else:
                todo.append((tuple(rest), c))
                rest[j] += 2
                todo.append((tuple(rest), -c))
        return {m: c for m, c in out.items() if c}

    def sin_cos(self, angle) -> tuple[Poly, Poly]:
        r"""($\sin$, $\cos$) of an integer combination of symbols, by the angle-sum formulas."""
        if angle in self._angles:
            return self._angles[angle]
        terms = sympy.Add.make_args(angle)
        if len(terms) > 1:
            a, b = self.sin_cos(terms[0]), self.sin_cos(sympy.Add(*terms[1:]))
        else:
            k, s = terms[0].as_coeff_Mul()
            if k < 0:
                S, C = self.sin_cos(-terms[0])
                self._angles[angle] = ({m: -c for m, c in S.items()}, C)
                return self._angles[angle]
            if k == 1:
                self._angles[angle] = (self.unit(sin(s)), self.unit(cos(s)))
                return self._angles[angle]
            a, b = self.sin_cos((k - 1) * s), self.sin_cos(s)
        (sa, ca), (sb, cb) = a, b
        result = (self.reduce(_sum(_product(sa, cb), _product(ca, sb))),
                  self.reduce(_sum(_product(ca, cb), _product(sa, sb), -1)))
        self._angles[angle] = result
        return result

    def build(self, e) -> Poly:
        if e.is_Rational:
            return {self.zero: QQ(int(e.p), int(e.q))} if e else {}
        if e in self.index:
            return self.unit(e)
        if e in self.known and not e.is_number:
            return self._from_terms(self.known[e])
        if isinstance(e, (sin, cos)):
            return self.sin_cos(e.args[0])[0 if isinstance(e, sin) else 1]
        if e.is_Add:
            out: Poly = {}
            for arg in e.args:
                out = _sum(out, self.build(arg))
            return out
        if e.is_Pow:
            return self.power(self.build(e.base), int(e.exp))
        out = {self.zero: QQ.one}
        for arg in e.args:
            out = self.reduce(_product(out, self.build(arg)))
        return out

    def _from_terms(self, terms) -> Poly:
        """A polynomial from its terms (coefficient, {generator: exponent}), as :meth:`terms` gives them."""
        out: Poly = {}
        coefficients: dict = {}            # a coefficient's polynomial, built once
        for coeff, factors in terms:
            m = list(self.zero)
            for b, k in factors.items():
                m[self.index[b]] += k
            if coeff not in coefficients:
                coefficients[coeff] = self.build(coeff)
            for cm, c in coefficients[coeff].items():
                key = tuple(map(add, m, cm))
                out[key] = out.get(key, QQ.zero) + c
        return {m: c for m, c in out.items() if c}

    def power(self, P: Poly, k: int) -> Poly:
        """P**k by repeated squaring, reduced after every product."""
        out, square = {self.zero: QQ.one}, P
        while k:
            if k & 1:
                out = self.reduce(_product(out, square))
            k >>= 1
            if k:
                square = self.reduce(_product(square, square))
        return out

    def terms(self, P: Poly) -> list[tuple[sympy.Expr, dict]]:
        """P as (numeric coefficient, {factor: exponent}) pairs; square roots join the coefficient."""
        out = []
        for m, c in sorted(P.items(), reverse=True):
            coeff, factors = QQ.to_sympy(c), {}
            for g, k in zip(self.atoms, m):
                if k and g.is_Pow:
                    coeff *= g
                elif k:
                    factors[g] = k
            out.append((coeff, factors))
        return out


def trig_terms(expr: sympy.Expr, known: dict | None = None) -> list[tuple[sympy.Expr, dict]]:
    """The terms of :func:`trig_expand` as (numeric coefficient, {factor: exponent}) pairs.

    ``known`` maps subexpressions already expanded (earlier results) to their terms, which
    are then taken as they are instead of being expanded again.

    >>> x = sympy.Symbol("x")
    >>> trig_terms(sympy.sqrt(2) * sympy.cos(x) ** 2)
    [(-sqrt(2), {sin(x): 2}), (sqrt(2), {})]
    """
    gens = _Generators(expr, known)
    return gens.terms(gens.build(expr))


def trig_expand(expr: sympy.Expr) -> sympy.Expr:
    """``expr`` expanded in single-angle sines and cosines, reduced modulo $s_i^2+c_i^2-1$.

    Raises :class:`Unsupported` for expressions outside polynomials in symbols,
    sines and cosines of integer combinations of symbols, and square roots of integers.
    """
    return sympy.Add(*(c * sympy.Mul(*(b ** k for b, k in f.items())) for c, f in trig_terms(expr)))
