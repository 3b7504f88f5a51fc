r"""A singular set as an answer: the values of its joint, or its condition (``docs/grading.md``, *Singular sets*).

A singular set is where one factor $f$ of the rank measure vanishes. It is known here by
:class:`SetTarget`: where $f$ depends on one joint $q$ and has a closed form, the values of $q$
over one turn (:class:`~.entries.Target` each, at the set's points and at the configuration); and
$f$ itself at random points, in pairs that share the lengths and differ in the joints.

* **Values** (:func:`check_values`): each given value is compared with the set's values by the
  rules of :func:`~.entries.check_entry`, an angle modulo $2\pi$ (the whole turn that brings it
  nearest, the same at every point); the order is free. Every value of the set is an entry, right
  where a given value matches it; a given value that matches none is one more entry, wrong.
* **A condition** (:func:`check_condition`): an expression $g$ (an equation ``a = b`` is
  $a - b$) that must not vanish identically, must vanish at every point of the set (both values
  of the joint, or points found on a condition without a closed form), and must be proportional
  to $f$: $g/f$ the same at the two points of each pair (a function of the lengths only), so that
  $2f$, $f/l_3$ and $\cos\theta_3 = -l_1/l_3$ are right and $f\cdot s_3$ or $f^2$ are not.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import sympy

from ..model.problem import Tolerance
from .entries import Entry, Target, check_entry
from .exact import Budget
from .verdicts import Reason, Verdict, Why

__all__ = ["SetTarget", "check_values", "check_condition"]
TURN = 2 * math.pi


@dataclass(frozen=True)
class SetTarget:
    """What a singular-set answer is compared with: ``values`` of the set's ``joint`` (empty where the
    set has no closed form in one joint), whether the joint is ``revolute`` (values count modulo
    2π), and the condition ``factor`` at the ``off`` points: the first half and the second half of
    them pair up (the same lengths, other joints)."""

    joint: sympy.Symbol | None
    revolute: bool
    values: tuple[Target, ...]
    factor: sympy.Expr
    off: np.ndarray


def _turned(a: Entry, t: Target) -> Entry:
    """``a`` shifted by the whole turns that bring it nearest ``t`` -- the same number of turns at
    every point and at the configuration, else unchanged."""
    differences = []
    if a.points is not None and t.points is not None:
        finite = np.isfinite(a.points) & np.isfinite(t.points)
        differences += list((a.points[finite] - t.points[finite]).real)
    if a.config is not None and t.config is not None:
        differences.append((a.config - t.config).real)
    turns = {round(d / TURN) for d in differences}
    if len(turns) != 1 or turns == {0}:
        return a
    k = turns.pop()
    shift = TURN * k
    return Entry(a.expr - 2 * k * sympy.pi, a.is_formula, None if a.points is None else a.points - shift,
                 None if a.config is None else a.config - shift)


def _compared(a: Entry, t: Target, revolute: bool, accept: str, tol: Tolerance, budget: Budget) -> Verdict:
    return check_entry(_turned(a, t) if revolute else a, t, accept, tol, budget)


def check_values(given: Sequence[Entry], target: SetTarget, accept: str, tol: Tolerance,
                 budget: Budget) -> list[Verdict]:
    """One verdict per value of the set (in the set's order), then one per given value that matches
    none (wrong). Each given value is matched with the first value of the set, not yet matched,
    that it equals; an undecided comparison leaves that value for a person."""
    verdicts: list[Verdict | None] = [None] * len(target.values)
    extra = []
    for a in given:
        best = None
        for k, t in enumerate(target.values):
            if verdicts[k] is not None and verdicts[k].ok:
                continue
            verdict = _compared(a, t, target.revolute, accept, tol, budget)
            if verdict.ok:
                verdicts[k] = verdict
                break
            if verdict.ok is None and verdicts[k] is None:
                best = (k, verdict)
        else:
            if best is not None:
                verdicts[best[0]] = best[1]
            else:
                extra.append(Verdict(False, Reason.DIFFERS, Why.EXTRA_VALUE))
    return [v or Verdict(False, Reason.DIFFERS, Why.MISSING_VALUE) for v in verdicts] + extra


def check_condition(on: np.ndarray | None, off: np.ndarray | None, target: SetTarget, tol: Tolerance) -> Verdict:
    """The verdict on a condition ``g`` known by its values at the set's points (``on``) and at the
    ``off`` points (see the module docstring)."""
    if on is None or off is None or not (np.all(np.isfinite(on)) and np.all(np.isfinite(off))):
        return Verdict(None, Reason.UNDECIDED, Why.CONDITION_NOT_EVALUABLE)
    scale = math.sqrt(float(np.mean(np.abs(off) ** 2)))
    if scale <= tol.absolute:
        return Verdict(False, Reason.DIFFERS, Why.VANISHES_IDENTICALLY)
    if np.any(np.abs(on) > max(tol.relative * scale, tol.absolute)):
        return Verdict(False, Reason.DIFFERS, Why.NOT_ON_WHOLE_SET)
    half = len(off) // 2
    size = np.abs(target.off)
    usable = np.minimum(size[:half], size[half:2 * half]) > 1e-6 * math.sqrt(float(np.mean(size ** 2)))
    with np.errstate(all="ignore"):
        ratio = off / target.off
    first, second = ratio[:half][usable], ratio[half:2 * half][usable]
    if len(first) < 3:
        return Verdict(None, Reason.UNDECIDED, Why.TOO_FEW_POINTS)
    if np.any(np.abs(first - second) > tol.relative * np.maximum(np.abs(first), np.abs(second))):
        return Verdict(False, Reason.DIFFERS, Why.NOT_PROPORTIONAL)
    return Verdict(True, Reason.ON_SET)
