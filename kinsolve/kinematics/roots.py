r"""Closed forms of a factor of the rank measure in one joint: the joint's values over one turn.

Three forms, each given only where it is proven:

* $A\sin q + B\cos q$ ($A$, $B$ free of $q$, neither zero): $q = \operatorname{atan2}(-B, A)$ and
  $\operatorname{atan2}(B, -A)$, half a turn apart (:func:`harmonic_roots`);
* $A + B\cos q$ or $A + B\sin q$ ($A$, $B$ free of $q$, neither zero) -- **linear** in one cosine or
  sine (:class:`Linear`): $\cos q = r = -A/B$ gives $q = \pm\arccos r$, $\sin q = r$ gives
  $q = \arcsin r$ and $\pi - \arcsin r$ -- two values per turn where $|r| < 1$, one where $|r| = 1$,
  none where $|r| > 1$. With the lengths $r$ depends on given, this is decided exactly; with lengths
  left symbolic the values hold where $|r| \le 1$, and the result says so (``Linear.ratio``).
  Each value is substituted back and checked, symbolically and numerically at several lengths;
* what ``sympy.solveset`` finds (a finite set of numbers), otherwise.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

import sympy

from ..model.robot import Robot
from ..symbolic.constants import has_atoms

TURN = sympy.Interval.Lopen(-sympy.pi, sympy.pi)
TIE = 1e-12          # |r| within this of 1: the two values are one (a double root)
CHECKS = 5           # lengths at which each linear value is checked numerically


@dataclass(frozen=True)
class Linear:
    r"""A factor $A + B\cos q$ (``function`` ``cos``) or $A + B\sin q$ (``sin``): it vanishes where
    $\cos q$ (or $\sin q$) equals ``ratio`` $= -A/B$, so only where $|$``ratio``$| \le 1$."""

    joint: sympy.Symbol
    function: str
    ratio: sympy.Expr
    offset: sympy.Expr      # A
    scale: sympy.Expr       # B

    @property
    def trig(self) -> sympy.Expr:
        """$\\cos q$ or $\\sin q$."""
        return getattr(sympy, self.function)(self.joint)

    def smallest(self, values: dict) -> float:
        r"""$\min_q |A + B\cos q| = |A| - |B|$ with ``values`` (positive where there is no real zero)."""
        return float(abs(sympy.N(self.offset.xreplace(values))) - abs(sympy.N(self.scale.xreplace(values))))


@dataclass(frozen=True)
class ClosedForm:
    """A factor's zeros in its one joint over one turn: ``values`` (exact; empty when a linear factor
    has no real zero for the given lengths); ``linear`` when the factor is :class:`Linear`, and
    ``bounded`` when its values hold only where $|r| \\le 1$ (lengths in $r$ have no value)."""

    joint: sympy.Symbol
    values: tuple[sympy.Expr, ...]
    linear: Linear | None = None
    bounded: bool = False


def solve_factor(robot: Robot, factor, given: dict | None = None) -> ClosedForm | None:
    r"""The closed form of a factor that depends on one joint, else None (a condition stays).

    ``given`` holds the parameters the problem gives numbers for: they decide whether a linear
    factor has real zeros. ``solveset`` gets a time of its own from the caller (it can run for
    minutes, on sines of constant angles or on a quadratic in $c_q$ with surds).

    >>> from kinsolve.model.robot import DHRow
    >>> l1, l3 = sympy.symbols("l1 l3")
    >>> arm = Robot.from_rows("r", "modified", [DHRow("revolute", sympy.Symbol("theta1"), 0, 0, 0)])
    >>> t1, = arm.joint_variables
    >>> solve_factor(arm, l1 + l3*sympy.cos(t1)).values
    (acos(-l1/l3), -acos(-l1/l3))
    >>> solve_factor(arm, l1 + l3*sympy.cos(t1), {l1: 1, l3: sympy.Rational(1, 2)}).values
    ()
    """
    involved = [q for q in robot.joint_variables if factor.has(q)]
    if len(involved) != 1:
        return None
    q = involved[0]
    angle = robot.is_angle(q)
    roots = harmonic_roots(factor, q) if angle else None
    if roots:
        return ClosedForm(q, tuple(roots))
    linear = linear_form(factor, q) if angle else None
    if linear is not None:
        return linear_roots(linear, factor, given or {})
    if has_atoms(factor):
        return None
    try:
        found = sympy.solveset(factor, q, TURN if angle else sympy.S.Reals)
    except (NotImplementedError, ValueError, TypeError):
        return None
    if isinstance(found, sympy.FiniteSet) and found and all(v.is_number for v in found):
        return ClosedForm(q, tuple(sorted(found, key=lambda v: float(sympy.N(v)))))
    return None


def harmonic_roots(factor, q) -> list | None:
    r"""The two roots per turn of $A\sin q + B\cos q = 0$ ($A$, $B$ free of $q$, neither zero):
    $q = \operatorname{atan2}(-B, A)$ and $q = \operatorname{atan2}(B, -A)$, half a turn apart.

    >>> a3, d4, t3 = sympy.symbols("a3 d4 theta3")
    >>> harmonic_roots(a3*sympy.sin(t3) + d4*sympy.cos(t3), t3)
    [atan2(-d4, a3), atan2(d4, -a3)]
    """
    e = sympy.expand(sympy.expand_trig(factor))
    A, B = e.coeff(sympy.sin(q)), e.coeff(sympy.cos(q))
    if A == 0 or B == 0 or A.has(q) or B.has(q) or sympy.expand(e - A * sympy.sin(q) - B * sympy.cos(q)) != 0:
        return None
    return [sympy.atan2(-B, A), sympy.atan2(B, -A)]


def linear_form(factor, q) -> Linear | None:
    r"""The factor as $A + B\cos q$ or $A + B\sin q$ ($A$, $B$ free of $q$, neither zero), else None.

    >>> l1, l3, t3 = sympy.symbols("l1 l3 theta3")
    >>> linear_form(l1 + l3*sympy.cos(t3), t3).ratio
    -l1/l3
    >>> linear_form(l1 + l3*sympy.cos(t3)**2, t3) is None
    True
    """
    e = sympy.expand(sympy.expand_trig(factor))
    for function in ("cos", "sin"):
        trig = getattr(sympy, function)(q)
        B = e.coeff(trig)
        A = sympy.expand(e - B * trig)
        if B != 0 and A != 0 and not A.has(q) and not B.has(q):
            return Linear(q, function, sympy.cancel(-A / B), A, B)
    return None


def _values(linear: Linear) -> list[sympy.Expr]:
    """Both values per turn: ±arccos r, or arcsin r and π − arcsin r (numbers within (−π, π])."""
    r = linear.ratio
    if linear.function == "cos":
        values = [sympy.acos(r), -sympy.acos(r)]
    else:
        values = [sympy.asin(r), sympy.pi - sympy.asin(r)]
    return [v - 2 * sympy.pi if v.is_number and v > sympy.pi else v for v in values]


def linear_roots(linear: Linear, factor, given: dict) -> ClosedForm | None:
    """The values of a linear factor over one turn, each proven (None where a check fails)."""
    r = sympy.sympify(linear.ratio).xreplace(given)
    values = _values(linear)
    if r.free_symbols:                           # lengths without values: real where |r| <= 1
        bounded = True
    else:
        excess = float(abs(sympy.N(r, 30))) - 1
        if excess > TIE:
            return ClosedForm(linear.joint, (), linear)
        values, bounded = (values[:1] if excess > -TIE else values), False
    if not all(_proven(linear, factor, v, given) for v in values):
        return None
    return ClosedForm(linear.joint, tuple(values), linear, bounded)


def _proven(linear: Linear, factor, value, given: dict) -> bool:
    """The factor vanishes at ``value``: exactly (substituted back and simplified), and numerically
    with the given lengths or, for those without values, at seeded lengths in [0.5, 2] where the
    value is real."""
    if sympy.simplify(factor.xreplace({linear.joint: value})) != 0:
        return False
    free = sorted((factor.free_symbols | linear.ratio.free_symbols) - set(given) - {linear.joint},
                  key=lambda s: s.name)
    rng, checked = random.Random(0), 0
    for _ in range(20 * CHECKS):
        at = {**given, **{s: sympy.Float(rng.uniform(0.5, 2), 20) for s in free}}
        r = complex(sympy.N(linear.ratio.xreplace(at), 20))
        if abs(r.imag) > 1e-15 or abs(r.real) > 1:
            continue
        size = abs(complex(sympy.N(linear.offset.xreplace(at)))) + abs(complex(sympy.N(linear.scale.xreplace(at))))
        if abs(complex(sympy.N(factor.xreplace({**at, linear.joint: value.xreplace(at)}), 20))) > 1e-12 * size:
            return False
        checked += 1
        if checked == CHECKS or not free:
            return True
    return False
