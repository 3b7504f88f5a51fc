r"""The lecture's forms on top of the compact form: rate sums, and a common factor in front.

- **Rate sums** (:func:`group_on_sums`): a velocity collected on each joint rate is regrouped
  on the sums of rates its terms share, as the lecture writes
  ${}^2v_{2y} = a_1c_2\dot\theta_1 + a_2(\dot\theta_1 + \dot\theta_2)$, whenever that is no
  longer.
- **A common factor** (:func:`common_factor`): the denominator the entries of a matrix share and
  the symbolic factors of all their numerators pulled out in front --
  $J^{-1} = \frac{1}{a_1a_2s_2}\begin{pmatrix}\dots\end{pmatrix}$.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Sequence

import sympy

from .constants import has_atoms
from .normal import split as split_term
from .simplify import compact_matrix, pull_common_factor

if TYPE_CHECKING:
    from .context import SolveContext

__all__ = ["group_on_sums", "group_matrix_on_sums", "common_factor"]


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
        coeff, factors = split_term(term)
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
    return sympy.Add(*rest, *(pull_common_factor(sympy.Add(*monomials))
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


def common_factor(M, context: SolveContext | None = None) -> tuple[sympy.Expr, sympy.ImmutableMatrix] | None:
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
            factors = split_term(n)[1]
            shared = factors if shared is None else {b: min(e, factors[b]) for b, e in shared.items()
                                                     if b in factors and e.is_Integer and factors[b].is_Integer}
    common = sympy.Mul(*(b ** e for b, e in shared.items() if e > 0 and b.free_symbols))
    factor = common / denominator
    if factor == 1 or not factor.free_symbols:
        return None
    inner = sympy.Matrix(M.rows, M.cols, [n / common for n in numerators])
    return factor, compact_matrix(inner, (), context)
