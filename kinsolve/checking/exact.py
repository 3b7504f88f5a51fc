r"""The exact test of two formulas, under a time budget.

:func:`compare` decides whether an answer equals the expected formula by the exact zero
test of :mod:`kinsolve.symbolic.simplify` (the canonical trigonometric form of the
difference); where they are not equal it tells a rounded coefficient (``8.4853*c4`` for
$6\sqrt2\,c_4$) from a different formula.  It can be slow on a large or hostile formula, so
it runs under a :class:`Budget`: so many seconds for each check and so many in all, under a
real-time timer (:mod:`kinsolve.symbolic.deadline`).

>>> t = sympy.Symbol("theta1")
>>> compare(sympy.sin(2*t), 2*sympy.sin(t)*sympy.cos(t), Tolerance()).value
'equal'
"""
from __future__ import annotations

import time
from enum import Enum

import sympy

from ..model.problem import Tolerance
from ..symbolic import deadline
from ..symbolic.constants import atom_values, free_variables
from ..symbolic.intermediates import Intermediate
from ..symbolic.normal import is_zero, trig_normal
from .verdicts import close

__all__ = ["Exact", "Form", "Budget", "PER_CHECK", "TOTAL", "MAX_POWER", "compare", "decidable", "forms", "exact"]

PER_CHECK = 0.5   # seconds one exact check may take
TOTAL = 3.0       # seconds the exact checks of one submission (or of one problem's answer key) may take
MAX_POWER = 12    # a whole power above this is within the exact test's reach, but slow to expand


class Exact(str, Enum):
    """What the exact test found."""

    EQUAL = "equal"
    ROUNDED = "rounded"      # not equal, but every coefficient of the canonical form within tolerance
    DIFFERS = "differs"      # not equal (a proof, see :func:`decidable`)
    REVIEW = "review"        # not equal, and no coefficients to compare (a symbolic denominator)
    UNKNOWN = "unknown"      # the zero test is not complete for these forms: "not zero" proves nothing
    TIMEOUT = "timeout"      # out of time (or no timer could be set, or sympy failed on it)


class _OutOfTime(Exception):
    pass


class Budget:
    """Time for exact checks: ``per_check`` seconds each, ``total`` for one submission or one
    problem's answer key.

    A check runs under a real-time interval timer (``SIGALRM``, :mod:`kinsolve.symbolic.deadline`)
    and is interrupted when it overruns; where no such timer can be set (not the main thread,
    no ``setitimer``, another deadline already running) exact checks are skipped and the
    numbers decide.  A check that does not return even then is the process pool's to kill.
    """

    def __init__(self, per_check: float = PER_CHECK, total: float = TOTAL, enabled: bool = True) -> None:
        self.per_check, self.left, self.enabled = per_check, total, enabled

    def run(self, function, *args):
        """``function(*args)``, or None when disabled, out of budget, or interrupted (nested
        inside the caller's own deadline, which, when it passes first, wins)."""
        if not self.enabled or self.left <= 0 or not deadline.available():
            return None
        start = time.perf_counter()
        try:
            with deadline.deadline(min(self.per_check, self.left), _OutOfTime):
                return function(*args)
        except _OutOfTime:
            return None
        finally:
            self.left -= time.perf_counter() - start


def _coefficients(expr: sympy.Expr) -> dict | None:
    """An expanded sum as {symbolic monomial: (numeric coefficient, as written)} (None: a
    coefficient is not a number).

    The sine and cosine of a constant angle (an atom, :mod:`kinsolve.symbolic.constants`) are
    numbers here, at their values: ``0.872965*s1`` is ``s1*cos(alpha1)`` with a rounded coefficient.
    """
    out: dict = {}
    values = atom_values(expr)
    for term in sympy.Add.make_args(expr):
        numeric, symbolic = [], []
        for factor in sympy.Mul.make_args(term):
            (symbolic if free_variables(factor) else numeric).append(factor)
        written = sympy.Mul(*numeric).xreplace(values)
        try:
            value = complex(written)
        except (TypeError, ValueError, OverflowError):
            return None
        monomial = sympy.Mul(*symbolic)
        before = out.get(monomial, (0, sympy.S.Zero))
        out[monomial] = (before[0] + value, before[1] + written)
    return out


def _rounded(mine: tuple | None, theirs: tuple | None, tol: Tolerance) -> bool:
    """Whether an answer's coefficient is the expected one rounded: close in value, and a number
    as a rounding writes it -- not the sine or cosine of a constant angle other than the expected
    one's (``cos(-29.19 deg)`` for $c_{\alpha_1}$ at $-29.195°$ is another angle, not a rounding)."""
    mine, theirs = mine or (0, sympy.S.Zero), theirs or (0, sympy.S.Zero)
    if not close(mine[0], theirs[0], tol):
        return False
    return mine[1] == theirs[1] or not mine[1].has(sympy.sin, sympy.cos)


def _has_denominator(expr: sympy.Expr) -> bool:
    return any(p.exp.is_negative and p.base.free_symbols for p in expr.atoms(sympy.Pow))


def _angle(arg: sympy.Expr) -> bool:
    """An integer combination of symbols plus a rational multiple of pi (not sin(1): sympy would not
    see that sin(2) = 2 sin(1) cos(1))."""
    for term in sympy.Add.make_args(arg):
        coeff, rest = term.as_coeff_Mul()
        if not (coeff.is_Rational and (rest.is_Symbol and coeff.is_Integer or rest is sympy.pi)):
            return False
    return True


class Form(str, Enum):
    """A form the exact test cannot settle: where a formula holds one, "not zero" proves nothing
    (or, for a high power, the test may run out of time). An answer that agrees at the random points,
    that the exact test did not settle, and that holds a form the expected formula does not hold
    is left for a person (:func:`kinsolve.checking.entries.settle`)."""

    ATAN2 = "atan2"
    INVERSE = "inverse"          # asin, acos, atan (acot, asec, acsc)
    ANGLE = "angle"              # a sine, cosine or tangent of anything but a whole combination of the
    #                              symbols plus a rational multiple of pi: a half angle, sin(1)
    TANGENT = "tangent"          # tan (cot, sec, csc)
    EXP_LOG = "exp_log"          # exp, log, e
    ABS = "abs"
    ROOT = "root"                # a power that is not a whole number, but the square root of a rational
    HIGH_POWER = "high_power"    # a whole power above MAX_POWER (or below -MAX_POWER)
    IMAGINARY = "imaginary"      # i, the square root of -1
    OTHER = "other"              # any other node (a float, a function the parser does not build)


_TANGENTS = (sympy.tan, sympy.cot, sympy.sec, sympy.csc)
_INVERSES = (sympy.asin, sympy.acos, sympy.atan, sympy.acot, sympy.asec, sympy.acsc)


def _forms_of(node: sympy.Basic):
    """The forms of one node of an expression (not of its arguments)."""
    if isinstance(node, (sympy.sin, sympy.cos) + _TANGENTS):
        if not _angle(node.args[0]):
            yield Form.ANGLE
        if isinstance(node, _TANGENTS):
            yield Form.TANGENT
    elif isinstance(node, sympy.atan2):
        yield Form.ATAN2
    elif isinstance(node, _INVERSES):
        yield Form.INVERSE
    elif isinstance(node, (sympy.exp, sympy.log)) or node is sympy.E:
        yield Form.EXP_LOG
    elif isinstance(node, sympy.Abs):
        yield Form.ABS
    elif node is sympy.I:
        yield Form.IMAGINARY
    elif node.is_Pow:
        if node.exp.is_Integer:
            if abs(node.exp) > MAX_POWER:
                yield Form.HIGH_POWER
        elif not (node.base.is_Rational and node.exp == sympy.S.Half):
            yield Form.ROOT
    elif not (node.is_Add or node.is_Mul or node.is_Symbol or node.is_Rational or node is sympy.pi):
        yield Form.OTHER


def forms(expr: sympy.Expr) -> frozenset[Form]:
    """Every :class:`Form` an expression holds (an intermediate $u_k$ counts as a symbol here).

    >>> t = sympy.Symbol("theta2")
    >>> sorted(f.value for f in forms(sympy.atan2(sympy.sin(t), sympy.cos(t)) + sympy.sin(t / 2) + t**13))
    ['angle', 'atan2', 'high_power']
    >>> forms(sympy.sin(2*t)**2 + sympy.sqrt(2) * sympy.cos(t + sympy.pi/3))
    frozenset()
    """
    return frozenset(f for node in sympy.preorder_traversal(expr) for f in _forms_of(node))


def decidable(expr: sympy.Expr) -> bool:
    r"""Whether the exact zero test is complete for ``expr``: a rational function of symbols and of
    sines and cosines of integer combinations of them, with rational numbers, $\pi$ and square
    roots of rationals. Then "not zero" is a proof; elsewhere (half angles, ``atan2``, ``sqrt``
    of a symbol, nested radicals, an intermediate $u_k$ of a generic arm, whose definition the
    canonical form does not look into) it may only mean "not recognised".

    These are the expressions without a :class:`Form` other than a high power.

    >>> t = sympy.Symbol("theta2")
    >>> decidable(sympy.sin(2*t) + sympy.sqrt(2)), decidable(sympy.sin(t/2)), decidable(sympy.sqrt(t))
    (True, False, False)
    """
    if any(isinstance(node, Intermediate) for node in sympy.preorder_traversal(expr)):
        return False                            # a name for a long formula: "not zero" proves nothing
    return forms(expr) <= {Form.HIGH_POWER}


def compare(answer: sympy.Expr, expected: sympy.Expr, tol: Tolerance) -> Exact:
    """The exact check of a formula against the expected one (slow: run it under a time limit)."""
    if is_zero(answer - expected):
        return Exact.EQUAL
    if not (decidable(answer) and decidable(expected)):
        return Exact.UNKNOWN
    if _has_denominator(answer) or _has_denominator(expected):
        return Exact.REVIEW
    mine, theirs = _coefficients(trig_normal(answer)), _coefficients(trig_normal(expected))
    if mine is None or theirs is None:
        return Exact.REVIEW
    within = all(_rounded(mine.get(m), theirs.get(m), tol) for m in mine.keys() | theirs.keys())
    return Exact.ROUNDED if within else Exact.DIFFERS


_DONE: dict = {}   # (answer, expected, tolerance) -> compare(): a pure function's results, per process


def exact(answer: sympy.Expr, expected: sympy.Expr, tol: Tolerance, budget: Budget) -> Exact:
    """:func:`compare` within the budget; each pair is checked once per process (a formula many
    students write is confirmed once), an interrupted check is tried again next time."""
    key = (answer, expected, tol)
    if key not in _DONE:
        try:
            result = budget.run(compare, answer, expected, tol)
        except Exception:                 # sympy failed on it: as if out of time (the feedback says so)
            return Exact.TIMEOUT
        if result is None:
            return Exact.TIMEOUT
        if len(_DONE) > 5_000:
            _DONE.clear()
        _DONE[key] = result
    return _DONE[key]
