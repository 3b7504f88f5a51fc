r"""A recursion's formula evaluated on polynomials rather than on sympy expressions.

On an arm with constant-angle atoms every quantity is a short polynomial in sines and
cosines, atoms, lengths, rates and intermediates $u_k$ (:mod:`.intermediates`).  Building the
formula's raw sympy products only to expand them again into the canonical form costs more
than the rest of the derivation, so here the same formula runs on :class:`P` values --
exact polynomials over one :class:`Ring` per derivation, reduced modulo $c^2 = 1 - s^2$ and
$(\sqrt p)^2 = p$ after every product -- and only the compacted result becomes sympy again.
The formulas are the ones of :mod:`kinsolve.kinematics.recursions`, called with numpy object
arrays of :class:`P` (their numpy path), so there is one source of each formula.

>>> x, t = sympy.symbols("x theta1")
>>> ring = Ring()
>>> a, b = ring.lift(sympy.cos(t) * x), ring.lift(sympy.cos(t) + sympy.sqrt(2))
>>> ring.expression(a * b)
-x*sin(theta1)**2 + sqrt(2)*x*cos(theta1) + x
"""
from __future__ import annotations

import sympy
from sympy import cos, sin
from sympy.core.sorting import default_sort_key
from sympy.polys.domains import QQ

__all__ = ["Ring", "P", "Unsupported"]

MAX_MULTIPLE = 12


class Unsupported(Exception):
    """An expression outside the polynomials this module handles (the caller uses sympy)."""


class P:
    """An exact polynomial of a :class:`Ring`: {monomial: rational}, a monomial being a sorted
    tuple of (generator number, exponent) pairs."""

    __slots__ = ("ring", "terms")

    def __init__(self, ring: "Ring", terms: dict):
        self.ring = ring
        self.terms = terms

    def _other(self, o) -> "P":
        if isinstance(o, P):
            return o
        if isinstance(o, (int, float)) and o == 0:
            return P(self.ring, {})
        if isinstance(o, int):
            return P(self.ring, {(): QQ(o)})
        raise Unsupported(o)

    def __add__(self, o) -> "P":
        o = self._other(o)
        if not o.terms:
            return self
        out = dict(self.terms)
        for m, c in o.terms.items():
            s = out.get(m)
            if s is None:
                out[m] = c
            else:
                s += c
                if s:
                    out[m] = s
                else:
                    del out[m]
        return P(self.ring, out)

    __radd__ = __add__

    def __neg__(self) -> "P":
        return P(self.ring, {m: -c for m, c in self.terms.items()})

    def __sub__(self, o) -> "P":
        return self + (-self._other(o))

    def __rsub__(self, o) -> "P":
        return self._other(o) + (-self)

    def __mul__(self, o) -> "P":
        o = self._other(o)
        if not self.terms or not o.terms:
            return P(self.ring, {})
        out: dict = {}
        reduce = self.ring.reduce_into
        for ma, ca in self.terms.items():
            for mb, cb in o.terms.items():
                reduce(out, _times(ma, mb), ca * cb)
        return P(self.ring, {m: c for m, c in out.items() if c})

    __rmul__ = __mul__


def _times(a: tuple, b: tuple) -> tuple:
    if not a:
        return b
    if not b:
        return a
    d = dict(a)
    for i, e in b:
        d[i] = d.get(i, 0) + e
    return tuple(sorted(d.items()))


class Ring:
    """The generators of one derivation -- symbols, $\\sin$ and $\\cos$ of symbols, square roots
    of primes -- numbered as they are met, with the reductions between them."""

    def __init__(self):
        self.gens: list = []
        self.index: dict = {}
        self.sine: dict = {}        # cos generator -> its sine's generator
        self.square: dict = {}      # sqrt(p) generator -> p
        self.angles: dict = {}
        self.cache: dict = {}       # sympy expression -> P

    # --- generators and reductions ---------------------------------------------------------
    def gen(self, base) -> int:
        i = self.index.get(base)
        if i is None:
            i = self.index[base] = len(self.gens)
            self.gens.append(base)
            if isinstance(base, cos):
                self.sine[i] = self.gen(sin(base.args[0]))
            elif base.is_Pow:
                self.square[i] = QQ(int(base.base))
        return i

    def unit(self, base) -> P:
        return P(self, {((self.gen(base), 1),): QQ.one})

    def reduce_into(self, out: dict, m: tuple, c) -> None:
        """out[m] += c, with $c_i^2 \\to 1 - s_i^2$ and $(\\sqrt p)^2 \\to p$ applied to m."""
        for k, (i, e) in enumerate(m):
            if e >= 2 and (i in self.sine or i in self.square):
                rest = dict(m)
                rest[i] = e - 2
                if not rest[i]:
                    del rest[i]
                if i in self.square:
                    self.reduce_into(out, tuple(sorted(rest.items())), c * self.square[i])
                else:
                    self.reduce_into(out, tuple(sorted(rest.items())), c)
                    j = self.sine[i]
                    rest[j] = rest.get(j, 0) + 2
                    self.reduce_into(out, tuple(sorted(rest.items())), -c)
                return
        out[m] = out.get(m, QQ.zero) + c

    # --- from sympy --------------------------------------------------------------------------
    def lift(self, e) -> P:
        """The polynomial of a sympy expression (:class:`Unsupported` outside the class)."""
        e = sympy.sympify(e)
        hit = self.cache.get(e)
        if hit is not None:
            return hit
        out = self._lift(e)
        self.cache[e] = out
        return out

    def _lift(self, e) -> P:
        if e.is_Rational:
            return P(self, {(): QQ(int(e.p), int(e.q))} if e else {})
        if e.is_Symbol:
            return self.unit(e)
        if isinstance(e, (sin, cos)):
            return self.sin_cos(e.args[0])[0 if isinstance(e, sin) else 1]
        if e.is_Add:
            out = P(self, {})
            for a in e.args:
                out = out + self.lift(a)
            return out
        if e.is_Mul:
            out = P(self, {(): QQ.one})
            for a in e.args:
                out = out * self.lift(a)
            return out
        if e.is_Pow and e.exp.is_Integer and e.exp > 0:
            out, base = P(self, {(): QQ.one}), self.lift(e.base)
            for _ in range(int(e.exp)):
                out = out * base
            return out
        if e.is_Pow and e.exp == sympy.S.Half and e.base.is_Integer and e.base > 0:
            out = P(self, {(): QQ.one})
            for p, k in sympy.factorint(int(e.base)).items():
                if k // 2:
                    out = out * P(self, {(): QQ(p ** (k // 2))})
                if k % 2:
                    out = out * self.unit(sympy.sqrt(p))
            return out
        raise Unsupported(e)

    def sin_cos(self, angle) -> tuple[P, P]:
        """($\\sin$, $\\cos$) of an integer combination of symbols, by the angle-sum formulas."""
        if angle in self.angles:
            return self.angles[angle]
        terms = sympy.Add.make_args(angle)
        if len(terms) > 1:
            a, b = self.sin_cos(terms[0]), self.sin_cos(sympy.Add(*terms[1:]))
        else:
            k, s = terms[0].as_coeff_Mul()
            if not (s.is_Symbol and k.is_Integer and abs(k) <= MAX_MULTIPLE):
                raise Unsupported(angle)
            if k < 0:
                S, C = self.sin_cos(-terms[0])
                self.angles[angle] = (-S, C)
                return self.angles[angle]
            if k == 1:
                self.angles[angle] = (self.unit(sin(s)), self.unit(cos(s)))
                return self.angles[angle]
            a, b = self.sin_cos((k - 1) * s), self.sin_cos(s)
        (sa, ca), (sb, cb) = a, b
        self.angles[angle] = (sa * cb + ca * sb, ca * cb - sa * sb)
        return self.angles[angle]

    def array(self, M):
        """A sympy matrix as a numpy object array of polynomials."""
        import numpy as np               # only here: the command line imports numpy when it needs it
        M = sympy.Matrix(M)
        out = np.empty(M.shape, dtype=object)
        for r in range(M.rows):
            for c in range(M.cols):
                out[r, c] = self.lift(M[r, c])
        return out

    # --- derivatives -------------------------------------------------------------------------
    def derivative(self, p: P, s, through) -> P:
        r"""$\partial p/\partial s$ for a symbol ``s``; ``through(u)`` gives the polynomial of
        $\partial u/\partial s$ for an intermediate generator $u$ (the chain rule)."""
        out: dict = {}
        for m, c in p.terms.items():
            for k, (i, e) in enumerate(m):
                d = self._d_gen(i, s, through)
                if not d.terms:
                    continue
                rest = dict(m)
                rest[i] = e - 1
                if not rest[i]:
                    del rest[i]
                rest_m = tuple(sorted(rest.items()))
                for dm, dc in d.terms.items():
                    self.reduce_into(out, _times(rest_m, dm), c * e * dc)
        return P(self, {m: c for m, c in out.items() if c})

    def _d_gen(self, i: int, s, through) -> P:
        g = self.gens[i]
        if g == s:
            return P(self, {(): QQ.one})
        if isinstance(g, sin) and g.args[0] == s:
            return self.unit(cos(s))
        if isinstance(g, cos) and g.args[0] == s:
            return -self.unit(sin(s))
        if g.is_Symbol and s in g.free_symbols and g != s:
            return through(g)            # an intermediate depending on s
        if isinstance(g, (sin, cos)) and s in g.args[0].free_symbols:
            raise Unsupported(g)         # not a generator's angle (cannot happen for lifted angles)
        return P(self, {})

    # --- back to sympy -------------------------------------------------------------------------
    def terms(self, p: P) -> list[tuple[sympy.Expr, dict]]:
        """p as (numeric coefficient, {factor: exponent}) pairs, square roots in the coefficient,
        in an order that depends on the generators only (not on when they were numbered)."""
        used = sorted({i for m in p.terms for i, _ in m}, key=lambda i: default_sort_key(self.gens[i]))
        place = {i: k for k, i in enumerate(used)}
        dense = []
        for m, c in p.terms.items():
            row = [0] * len(used)
            for i, e in m:
                row[place[i]] = e
            dense.append((tuple(row), m, c))
        out = []
        for _, m, c in sorted(dense, key=lambda x: x[0], reverse=True):
            coeff, factors = QQ.to_sympy(c), {}
            for i, e in m:
                g = self.gens[i]
                if i in self.square:
                    coeff *= g ** e
                else:
                    factors[g] = e
            out.append((coeff, factors))
        return out

    def expression(self, p: P) -> sympy.Expr:
        """p written out (expanded)."""
        return sympy.Add(*(c * sympy.Mul(*(b ** k for b, k in f.items())) for c, f in self.terms(p)))
