"""The size of an expression as ``sympy.count_ops`` counts it, without its cost.

``count_ops`` builds a symbolic sum of operation names and calls ``fraction`` on every
product, which on the large expressions of a generic arm costs more than the
simplification it is asked to judge.  :func:`count_ops` here follows the same rules
on the expression tree directly (products, quotients, negations and subtractions
counted alike), remembering shared subtrees, and returns the same integer for the
expressions kinsolve builds: sums, products, integer and rational powers, numbers
and functions (a test compares the two on random expressions).

>>> import sympy
>>> x, y = sympy.symbols("x y")
>>> [count_ops(e) for e in (77*x/125, -x*y/3, sympy.sqrt(2)*x, x - y, -x - y, 1/(2*x))]
[2, 3, 3, 1, 2, 2]
>>> count_ops(sympy.Mul(sympy.Rational(3, 7), 1 / x, x + y)), sympy.count_ops((3*x + 3*y) / (7*x))
(5, 5)
"""
from __future__ import annotations

import sympy

__all__ = ["count_ops"]


def count_ops(expr) -> int:
    """``sympy.count_ops(expr)`` (non-visual) for sums, products, powers, numbers and functions."""
    return _Counter().count(sympy.sympify(expr))


def _negative(e) -> bool:
    """sympy's ``_coeff_isneg``: a negative number, or a product led by one."""
    if e.is_Mul:
        e = e.args[0]
    if e.is_Rational:
        return e.p < 0
    return e.is_Number and bool(e.is_extended_negative)


class _Counter:
    def __init__(self):
        self.memo: dict = {}

    def count(self, e) -> int:
        if e in self.memo:
            return self.memo[e]
        if e.is_Rational:
            n = (e.p < 0) + (e.q != 1) if e is not sympy.S.One else 0
        elif e.is_Add:
            n = self._add(e)
        elif e.is_Mul:
            if _negative(e):
                coeff, factors = -e.args[0], list(e.args[1:])
                n = 1 + self._mul(coeff, factors)
            else:
                n = self._mul(*_coefficient(e))
        elif e.is_Pow and e.exp is sympy.S.NegativeOne:
            n = 1 + self.count(e.base)
        elif e.is_Pow or e.is_Function:
            n = 1 + sum(self.count(a) for a in e.args)
        else:
            n = sum(self.count(a) for a in e.args) if e.args else 0
        self.memo[e] = n
        return n

    def _add(self, e) -> int:
        n, negs = len(e.args) - 1, 0
        for term in e.args:
            if _negative(term):
                negs += 1
                n += self._negated(term)
            else:
                n += self.count(term)
        return n + (negs == len(e.args))

    def _negated(self, term) -> int:
        """The count of ``-term`` for a negative number or a product led by one."""
        if term.is_Number:
            return self.count(-term)
        return self._mul(-term.args[0], list(term.args[1:]))

    def _mul(self, coeff, factors: list) -> int:
        """A product ``coeff * factors`` with a non-negative number ``coeff`` (1 when absent)."""
        if coeff == 1 and len(factors) == 1:
            return self.count(factors[0])
        p, q, numerator, denominator = 1, 1, [], []
        if coeff.is_Rational:
            p, q = int(coeff.p), int(coeff.q)
        elif coeff != 1:
            numerator.append(coeff)
        for f in factors:
            if f.is_Pow and f.exp.is_Rational and f.exp.is_negative:
                denominator.append(f.base if f.exp == -1 else f.base ** -f.exp)
            else:
                numerator.append(f)
        if not denominator and q == 1:          # no quotient: MUL between the arguments
            args = ([sympy.Integer(p)] if p != 1 else []) + numerator
            return len(args) - 1 + sum(self.count(a) for a in args)
        d_count = self._product_count(q, denominator)
        if not numerator:                       # an integer over something: DIV, the denominator
            return 1 + (d_count if denominator else 0)
        return 1 + (d_count if denominator else 0) + self._product_count(p, numerator)

    def _product_count(self, k: int, factors: list) -> int:
        """The count of ``k * factors`` built as ``fraction`` builds a numerator or denominator:
        evaluated, so that a number times one sum is distributed over its terms."""
        if k != 1 and len(factors) == 1 and factors[0].is_Add:
            return self.count(sympy.Mul(sympy.Integer(k), factors[0]))
        args = ([sympy.Integer(k)] if k != 1 else []) + factors
        if len(args) == 1:
            return self.count(args[0])
        return len(args) - 1 + sum(self.count(a) for a in args)


def _coefficient(e):
    head = e.args[0]
    if head.is_Number:
        return head, list(e.args[1:])
    return sympy.S.One, list(e.args)
