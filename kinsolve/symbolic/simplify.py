r"""The lecture's compact form: the one simplification of every derived expression.

sympy's ``simplify``/``trigsimp`` are slow on propagated expressions and pick forms nobody
writes by hand (``sin(theta2 - theta4)`` pieces).  Here an expression is brought into its
canonical form (:mod:`.normal`, on the derivation's :mod:`.ring`) and then written the way a
lecture writes it: pairs of terms recombined into sines and cosines of angle sums
(:mod:`.recombine`), equal trigonometric monomials grouped and common factors pulled out; a sum
that holds constant-angle atoms is nested (:mod:`.nesting`), and on an arm that names its long
parts (:mod:`.intermediates`) each long part becomes a $u_k$.

Within a derivation -- its :class:`~kinsolve.symbolic.context.SolveContext` passed as
``context`` -- each compaction runs within the derivation's time budget, its result is
remembered, and the polynomial of the result is kept in the ring so that the next product does
not expand it again; on an arm with atoms the recursions' formulas run on the ring itself
(:func:`compact_formula`).

>>> t1, t2, t3, l1, l2, l3 = sympy.symbols("theta1 theta2 theta3 l1 l2 l3")
>>> c, s = sympy.cos, sympy.sin
>>> compact(s(t2)*c(t3) + c(t2)*s(t3))
sin(theta2 + theta3)
>>> compact(-l1 - l2*c(t2) - l3*(c(t2)*c(t3) - s(t2)*s(t3)))
-(l1 + l2*cos(theta2) + l3*cos(theta2 + theta3))
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Iterable, Sequence

import sympy
from sympy import cos, sin

from .constants import holds_atom
from .evaluation import terms_constant
from .intermediates import Intermediate, Table, name_part
from .nesting import collected, nest
from .normal import has_cos_square, has_symbolic_denominator, split as split_term, trig_normal_sympy
from .recombine import recombined
from .ring import P, Ring, Unsupported
from .sizes import count_ops

if TYPE_CHECKING:
    from .context import SolveContext

__all__ = ["compact", "compact_matrix", "compact_formula", "compact_product", "compact_value", "compact_det",
           "pull_common_factor"]


def compact(expr, collect_on: Iterable[sympy.Symbol] = (), context: SolveContext | None = None) -> sympy.Expr:
    r"""The lecture's compact form: angle sums recombined, like terms grouped, factors pulled out.

    ``collect_on`` names symbols (joint rates, wrench components) to collect the result on, as
    in $\dot\theta_1(\dots) + \dot\theta_2(\dots)$.  Within a derivation (``context``) it takes
    at most the budget's time -- else the expression is kept as derived -- and results are
    remembered for the derivation's length: it meets the same entries again (the same transform
    in several methods, a result compacted twice), and an immutable expression always compacts
    to the same form.
    """
    key = (sympy.sympify(expr), tuple(collect_on))
    if context is None:
        return _compact(*key, None)
    budget = context.budget
    if key in budget.memo:
        return budget.memo[key]
    done, result = budget.run(_compact, *key, context)
    if done:
        budget.memo[key] = budget.memo[(result, key[1])] = result
    return result


def _decimals(expr) -> sympy.Expr:
    """Each float of ``expr`` as the exact decimal of its printed digits (sympy's ``nsimplify`` takes
    0.99999994836 for 1 and 0.42056… for a product of powers of primes).

    >>> _decimals(sympy.cos(sympy.Float(0.000321362884746268)))
    999999948362949/1000000000000000
    """
    return expr.xreplace({f: sympy.Rational(str(f)) for f in expr.atoms(sympy.Float)})


def _compact(expr, collect_on, context) -> sympy.Expr:
    if expr.is_number:     # a float as the exact decimal it prints as: never a "simpler" number near it
        return sympy.radsimp(_decimals(expr)) if expr.has(sympy.Float) else sympy.radsimp(expr)
    if not expr.has(sympy.Add) and not has_cos_square(expr):
        return expr                      # a single product of atoms: nothing to combine
    ring = context.ring if context is not None else Ring()
    if not has_symbolic_denominator(expr, ring):
        return _compact_polynomial(expr, collect_on, context, ring)
    numerator, denominator = sympy.fraction(sympy.together(expr))
    if denominator.has(sin, cos):
        return (_compact_polynomial(numerator, collect_on, context, ring)
                / _compact_polynomial(denominator, (), context, ring))
    return _compact_polynomial(numerator, collect_on, context, ring) / denominator


def _compact_polynomial(expr, collect_on, context, ring: Ring) -> sympy.Expr:
    """The compact form of a polynomial expression: from its polynomial on the ring, else from
    sympy's expansion (outside the ring's class)."""
    try:
        p = ring.lift(expr)
    except Unsupported:
        normal = [split_term(term) for term in sympy.Add.make_args(trig_normal_sympy(expr))]
        return _compact_terms(normal, collect_on, context, [])
    return compact_value(p, collect_on, context)


def compact_value(p: P, collect_on: Iterable[sympy.Symbol] = (), context: SolveContext | None = None) -> sympy.Expr:
    """The compact form of a polynomial of the ring.  The result -- and each part of a nested
    sum, such as a rate's coefficient -- is kept in the ring as that polynomial, so that the next
    product does not expand it again: where nothing is named, which is when the result is the
    polynomial itself rather than equal to it in value only (with intermediates a part that
    vanishes may be left out, a long one is written as a new $u_k$)."""
    if not p.terms:
        return sympy.S.Zero
    ring = p.ring
    normal = ring.terms(p)
    if len(normal) == 1 and not normal[0][1]:
        return normal[0][0]
    parts: list = []
    result = _compact_terms(normal, tuple(collect_on), context, parts)
    if not _holds_intermediate(normal) and not any(isinstance(part, Intermediate) for part, _ in parts):
        ring.cache[result] = p
        for part, terms in parts:
            if terms is not None and not part.is_number and part not in ring.cache:
                ring.cache[part] = ring.from_terms(terms)
    return result


def _compact_terms(normal: list, collect_on, context, parts: list) -> sympy.Expr:
    """The compact form of the canonical terms ``normal``; ``parts`` receives each part as
    written (collected on a symbol, or the whole) with its terms where they are known."""
    table = context.table if context is not None else None
    normal = recombined(normal)
    if any(holds_atom(b) for _, f in normal for b in f):
        return _nested(normal, collect_on, table, parts)
    result = sympy.Add(*(c * sympy.Mul(*(b ** e for b, e in f.items())) for c, f in normal))
    collect_on = [s for s in collect_on if result.has(s)]
    named = context is not None and context.polynomial   # an arm with atoms: long parts are named
    if collect_on:
        by_symbol = on_symbols(result, collect_on)
        written = [(_shown(pull_common_factor(v), named, len(sympy.Add.make_args(v)), table), k)
                   for k, v in by_symbol.items()]
        parts.extend((w, None) for w, _ in written)
        return sympy.Add(*(w * k for w, k in written))
    written = _shown(pull_common_factor(result), named, len(normal), table)
    parts.append((written, None))
    return written


def on_symbols(expr, symbols) -> dict:
    """``sympy.collect(expr, symbols, evaluate=False)``: {symbol: its coefficient, 1: the rest}, in
    collect's order (the symbols as the sum's terms first hold them, the rest last) -- read off the
    terms directly where each holds at most one of the symbols, as a plain factor (a propagation's
    terms, linear in the rates or the wrench), else by sympy.

    >>> x, y, a, b = sympy.symbols("x y a b")
    >>> on_symbols(a*x + 2*b*x + 3*y + a, [x, y])
    {y: 3, x: a + 2*b, 1: a}
    """
    groups: dict = {}
    for term in sympy.Add.make_args(expr):
        factors = sympy.Mul.make_args(term)
        hits = [f for f in factors if f in symbols]
        if len(hits) > 1 or any(not f.is_Number and f not in symbols and f.has(*symbols) for f in factors):
            return sympy.collect(expr, symbols, evaluate=False)
        key = hits[0] if hits else sympy.S.One
        rest = list(factors)
        if hits:
            rest.remove(hits[0])
        groups.setdefault(key, []).append(sympy.Mul(*rest))
    ones = groups.pop(sympy.S.One, None)
    if ones is not None:
        groups[sympy.S.One] = ones
    return {k: sympy.Add(*v) for k, v in groups.items()}


def _nested(normal: list, collect_on, table: Table | None, parts: list) -> sympy.Expr:
    """Terms that hold atoms, collected on ``collect_on`` and each part nested (:mod:`.nesting`):
    a part that is a number in disguise written as the number (left out when zero), a long one
    named in ``table``."""
    out = []
    for key, group in collected(normal, collect_on).items():
        number = _hidden_constant(group, table)
        if number is not None:
            out.append(number * key)
            continue
        written = name_part(nest(group), len(group), table)
        parts.append((written, group))
        out.append(written * key)
    return sympy.Add(*out)


def _shown(part: sympy.Expr, named: bool, terms: int, table: Table | None) -> sympy.Expr:
    """A part of a result as written: named when long on an arm with atoms (its products with
    the atoms' expressions would otherwise be written out), else as it is."""
    return name_part(part, terms, table) if named else part


def _hidden_constant(terms: list, table: Table | None):
    """The number the terms of a part that holds intermediates equal (0, 1, ...), or None: the
    names hide a cancellation the canonical form cannot see (decided at the derivation's
    seeded points, :func:`~kinsolve.symbolic.evaluation.terms_constant`)."""
    return terms_constant(terms, table=table) if _holds_intermediate(terms) else None


def _holds_intermediate(terms: list) -> bool:
    """True when a factor of the (coefficient, {factor: exponent}) terms is an intermediate."""
    return any(isinstance(b, Intermediate) for _, f in terms for b in f)


def compact_matrix(M, collect_on: Iterable[sympy.Symbol] = (), context: SolveContext | None = None
                   ) -> sympy.ImmutableMatrix:
    """:func:`compact` applied to every entry of a matrix."""
    collect_on = tuple(collect_on)
    return sympy.ImmutableMatrix(sympy.Matrix(M).applyfunc(lambda e: compact(e, collect_on, context)))


def compact_formula(formula, inputs: Sequence, operands: dict, collect_on: Iterable[sympy.Symbol] = (),
                    context: SolveContext | None = None) -> sympy.ImmutableMatrix:
    """``compact_matrix(formula(*inputs, **operands))``; in a derivation whose recursions run on
    the ring (an arm with constant-angle atoms) the formula runs on its polynomials -- through the
    formula's numpy path, on object arrays -- rather than on sympy expressions, and only the
    compacted result is built in sympy."""
    collect_on = tuple(collect_on)
    if context is None or not context.polynomial:
        return compact_matrix(formula(*inputs, **operands), collect_on, context)
    ring = context.ring
    try:
        value = formula(*(ring.array(x) for x in inputs), **{k: ring.array(v) for k, v in operands.items()})
    except Unsupported:
        return compact_matrix(formula(*inputs, **operands), collect_on, context)
    return sympy.ImmutableMatrix([[compact_value(e, collect_on, context) for e in row] for row in value])


def compact_product(A, B, collect_on: Iterable[sympy.Symbol] = (), context: SolveContext | None = None
                    ) -> sympy.ImmutableMatrix:
    """``compact_matrix(A * B)``, by :func:`compact_formula`."""
    return compact_formula(_matmul, (A, B), {}, collect_on, context)


def _matmul(A, B):
    return A @ B


def pull_common_factor(expr: sympy.Expr) -> sympy.Expr:
    """Factor out what all terms share -- symbols, or a minus sign -- but not a bare number.

    >>> l1, l2, c = sympy.symbols("l1 l2 c")
    >>> pull_common_factor(-l1*c - l2*c**2)
    -c*(c*l2 + l1)
    """
    terms = sympy.Add.make_args(expr)
    if len(terms) < 2:
        return expr
    split = [split_term(t) for t in terms]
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
    >>> _group_by_joint_trig([split_term(t) for t in terms], sympy.Add(*terms))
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
    grouped = pull_common_factor(sympy.Add(*inside)) * b + sympy.Add(*outside)
    if count_ops(grouped) >= count_ops(expr):
        return expr
    return grouped


def compact_det(M, context: SolveContext | None = None) -> sympy.Expr:
    r"""$\det M$ in compact form, keeping the products that the matrix's zeros give.

    A block-triangular matrix gives the product of its diagonal blocks' determinants,
    a row or column with one non-zero entry gives that entry times its minor
    (Laplace); only where neither applies are terms summed. So a wrist-partitioned
    arm's $\det J$ comes out as a product of its singularity factors.  ``context``: the
    derivation's (:func:`compact`).

    >>> t2, t3, a, b = sympy.symbols("theta2 theta3 a b")
    >>> compact_det(sympy.Matrix([[a*sympy.cos(t2), 0], [1, b*sympy.sin(t3)]]))
    a*b*sin(theta3)*cos(theta2)
    """
    M = sympy.Matrix(M)
    n = M.rows
    if n == 1:
        return compact(M[0, 0], (), context)
    for k in range(1, n):
        if all(x == 0 for x in M[:k, k:]) or all(x == 0 for x in M[k:, :k]):
            return compact_det(M[:k, :k], context) * compact_det(M[k:, k:], context)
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
        return (-1) ** (i + j) * compact(M[i, j], (), context) * compact_det(minor, context)
    return compact(M.det(method="berkowitz"), (), context)
