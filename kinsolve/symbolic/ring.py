r"""The one polynomial ring: exact trigonometric polynomials, reduced as they are built.

Every quantity of a kinematic derivation is a polynomial in sines and cosines of the joint
angles (and of constant-angle atoms), symbols (lengths, rates, intermediates $u_k$) and square
roots of integers.  A :class:`Ring` numbers those generators as it meets them -- a symbol,
$\sin x$ and $\cos x$ of a symbol, $\sqrt p$ of a prime -- and a :class:`P` is an exact
polynomial over them, {monomial: rational}, reduced modulo $c^2 = 1 - s^2$ and
$(\sqrt p)^2 = p$ after every product.  The polynomials $s_i^2 + c_i^2 - 1$ of distinct angles
form a Groebner basis, so the reduced polynomial is canonical: two expressions are equal exactly
when their polynomials are, and :meth:`Ring.terms` lists a polynomial's terms in an order that
depends on the generators only.  This is the normal form of :mod:`.normal` and the arithmetic
the recursions run on (:func:`kinsolve.symbolic.simplify.compact_formula`): numpy object arrays
of :class:`P` go through the formulas' numpy path.

Angles must be integer combinations of symbols (as DH joint angles are), multiples at most
:data:`MAX_MULTIPLE`; anything else -- $\theta/2$, $\theta + \pi/5$, floats, other functions --
raises :class:`~kinsolve.errors.Unsupported` and the caller uses sympy instead.

>>> x, t = sympy.symbols("x theta1")
>>> ring = Ring()
>>> a, b = ring.lift(sympy.cos(t) * x), ring.lift(sympy.cos(t) + sympy.sqrt(2))
>>> ring.expression(a * b)
-x*sin(theta1)**2 + sqrt(2)*x*cos(theta1) + x
>>> ring.expression(ring.lift(sympy.sqrt(2) * sympy.sqrt(3) * sympy.sin(2*t)))
2*sqrt(6)*sin(theta1)*cos(theta1)
"""
from __future__ import annotations

import sympy
from sympy import cos, sin
from sympy.core.sorting import default_sort_key
from sympy.polys.domains import QQ

from ..errors import Unsupported

__all__ = ["Ring", "P", "Term", "Unsupported", "MAX_MULTIPLE"]

MAX_MULTIPLE = 12   # sin(k*theta) for |k| up to this, by k - 1 angle sums; larger k is left to sympy
Term = tuple        # (numeric coefficient, {factor: exponent}): a term of a polynomial written out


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
                reduce(out, times(ma, mb), ca * cb)
        return P(self.ring, {m: c for m, c in out.items() if c})

    __rmul__ = __mul__


def times(a: tuple, b: tuple) -> tuple:
    """The product of two monomials."""
    if not a:
        return b
    if not b:
        return a
    d = dict(a)
    for i, e in b:
        d[i] = d.get(i, 0) + e
    return tuple(sorted(d.items()))


def without(m: tuple, i: int, k: int = 1) -> tuple:
    """The monomial ``m`` with the exponent of generator ``i`` lowered by ``k``."""
    d = dict(m)
    d[i] -= k
    if not d[i]:
        del d[i]
    return tuple(sorted(d.items()))


class Ring:
    """The generators of one derivation -- symbols, $\\sin$ and $\\cos$ of symbols, square roots
    of primes -- numbered as they are met, with the reductions between them, and the polynomial
    of every expression lifted so far (``cache``)."""

    def __init__(self):
        self.gens: list = []
        self.index: dict = {}
        self.keys: dict = {}        # generator number -> its default_sort_key, for the canonical order
        self.sine: dict = {}        # cos generator -> its sine's generator
        self.square: dict = {}      # sqrt(p) generator -> p
        self.angles: dict = {}      # angle -> (its sine, its cosine)
        self.cache: dict = {}       # sympy expression -> P (exact: an expression is immutable)

    # --- generators and reductions ---------------------------------------------------------
    def gen(self, base) -> int:
        """The number of a generator, numbering it when it is new.

        A derivation's simplifications run under a deadline that may interrupt them anywhere, and
        the ring outlives them: a generator becomes reachable (``index``) only once its number,
        sort key and reduction rule are all in place, so an interrupted numbering leaves nothing
        half done.
        """
        i = self.index.get(base)
        if i is not None:
            return i
        sine = self.gen(sin(base.args[0])) if isinstance(base, cos) else None
        i = len(self.gens)
        self.sine.pop(i, None)               # what an interrupted numbering of i may have left
        self.square.pop(i, None)
        self.keys[i] = default_sort_key(base)
        if sine is not None:
            self.sine[i] = sine
        elif base.is_Pow:
            self.square[i] = QQ(int(base.base))
        self.gens.append(base)
        self.index[base] = i
        return i

    def unit(self, base) -> P:
        return P(self, {((self.gen(base), 1),): QQ.one})

    def reduce_into(self, out: dict, m: tuple, c) -> None:
        """out[m] += c, with $c_i^2 \\to 1 - s_i^2$ and $(\\sqrt p)^2 \\to p$ applied to m."""
        for i, e in m:
            if e >= 2 and (i in self.sine or i in self.square):
                rest = without(m, i, 2)
                if i in self.square:
                    self.reduce_into(out, rest, c * self.square[i])
                else:
                    self.reduce_into(out, rest, c)
                    self.reduce_into(out, times(rest, ((self.sine[i], 2),)), -c)
                return
        out[m] = out.get(m, QQ.zero) + c

    # --- from sympy --------------------------------------------------------------------------
    def lift(self, e) -> P:
        """The polynomial of a sympy expression (:class:`~kinsolve.errors.Unsupported` outside the class)."""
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
            return self.power(self.lift(e.base), int(e.exp))
        if e.is_Pow and e.exp == sympy.S.Half and e.base.is_Integer and e.base > 0:
            out = P(self, {(): QQ.one})
            for p, k in sympy.factorint(int(e.base)).items():
                if k // 2:
                    out = out * P(self, {(): QQ(p ** (k // 2))})
                if k % 2:
                    out = out * self.unit(sympy.sqrt(p))
            return out
        raise Unsupported(e)

    def power(self, p: P, k: int) -> P:
        """p**k by repeated squaring, reduced after every product."""
        out, square = P(self, {(): QQ.one}), p
        while k:
            if k & 1:
                out = out * square
            k >>= 1
            if k:
                square = square * square
        return out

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

    def from_terms(self, terms) -> P:
        """The polynomial of terms (coefficient, {factor: exponent}): as :meth:`terms` gives them, or
        recombined (a factor may be the sine of an angle sum, lifted as such)."""
        out = P(self, {})
        for coeff, factors in terms:
            term = self.lift(coeff)
            for b, k in factors.items():
                term = term * self.power(self.lift(b), int(k))
            out = out + term
        return out

    def array(self, M):
        """A sympy matrix as a numpy object array of polynomials."""
        import numpy as np               # only here: the command line imports numpy when it needs it
        M = sympy.Matrix(M)
        out = np.empty(M.shape, dtype=object)
        for r in range(M.rows):
            for c in range(M.cols):
                out[r, c] = self.lift(M[r, c])
        return out

    # --- back to sympy -------------------------------------------------------------------------
    def generators(self, p: P) -> list:
        """The generators ``p`` uses (square roots among them)."""
        return [self.gens[i] for i in sorted({i for m in p.terms for i, _ in m})]

    def terms(self, p: P) -> list[Term]:
        """p as (numeric coefficient, {factor: exponent}) pairs, square roots in the coefficient,
        in an order that depends on the generators only (not on when they were numbered): by the
        exponents of the generators in their canonical order, the highest first; each term's
        factors in that order too."""
        used = sorted({i for m in p.terms for i, _ in m}, key=self.keys.__getitem__)
        place = {i: k for k, i in enumerate(used)}
        dense = []
        for m, c in p.terms.items():
            row = [0] * len(used)
            for i, e in m:
                row[place[i]] = e
            dense.append((tuple(row), c))
        dense.sort(key=lambda x: x[0], reverse=True)
        gens = [(self.gens[i], i in self.square) for i in used]
        out = []
        for row, c in dense:
            coeff, factors = QQ.to_sympy(c), {}
            for (g, root), e in zip(gens, row):
                if not e:
                    continue
                if root:
                    coeff *= g ** e
                else:
                    factors[g] = e
            out.append((coeff, factors))
        return out

    def expression(self, p: P) -> sympy.Expr:
        """p written out (expanded)."""
        return sympy.Add(*(c * sympy.Mul(*(b ** k for b, k in f.items())) for c, f in self.terms(p)))
