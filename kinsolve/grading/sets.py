r"""Sheet items that grade a singular set: ``singularity_<k>_at`` (``docs/grading.md``, *Singular sets*).

The item asks where singular set *k* of a singularity problem holds -- the whole set of its
condition, so the sets that share a factor (θ₃ = ±arccos(−l₁/l₃), sets 3 and 4) are one question,
asked under either number. A student answers with the values of the set's joint,
``{theta3: [acos(-l1/l3), -acos(-l1/l3)]}``, or with the condition, ``l1 + l3*cos(theta3)`` (or an
equation). :func:`set_reference` prepares it once per sheet: the set's values and points on it,
found here (seeded lengths in the key's ranges where the values are real; for a condition without
a closed form, points found on it numerically) and pairs of random points; :func:`grade_set` reads
an answer and checks it by the rules of :mod:`kinsolve.checking.sets`. Follow-through does not apply.
"""
from __future__ import annotations

import random
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
import sympy

from ..checking.entries import Target
from ..checking.exact import Budget
from ..checking.numeric import entry, evaluate
from ..checking.points import ANGLES, LENGTHS, OTHERS, POINTS, Points, variables
from ..checking.sets import SetTarget, check_condition, check_values
from ..checking.verdicts import Verdict, weakest
from ..derivation import Derivation
from ..derivation.results import SingularityResult
from ..errors import ExpressionError
from ..io.expressions import parse_expression
from ..kinematics.zeros import point_on
from ..model.problem import Problem
from ..present.labels import closed_form_text
from ..present.notation import text
from .results import Status, coded
from .sheet import SheetItem

SET_KEY = re.compile(r"singularity_([0-9]+)_at")
TRIES = 200          # lengths drawn per point before a closed form is given up as never real


@dataclass(frozen=True)
class SetReference:
    """What a ``singularity_<k>_at`` item is checked against: the set's :class:`SetTarget`, its points
    (``on``, and the pairs of random points ``off``), how feedback writes it, and the set's place in
    the derivation."""

    item: SheetItem
    number: int
    target: SetTarget
    on: Points
    off: Points
    expected: str
    order: int

    @property
    def label(self) -> str:
        return self.item.title or f"singular set {self.number}"


def is_set_key(key: str) -> bool:
    return SET_KEY.fullmatch(key) is not None


def set_reference(item: SheetItem, problem: Problem, derivation: Derivation, seed: str, config) -> SetReference:
    """The reference of a set item (a ValueError naming what is wrong: not a singularity problem, no such set)."""
    result = derivation.result
    k = int(SET_KEY.fullmatch(item.key)[1])
    if not isinstance(result, SingularityResult):
        raise ValueError(f"{item.key!r} asks for a singular set, and a {problem.task} problem has none")
    if not 1 <= k <= len(result.singularities):
        raise ValueError(f"{item.key!r}: the problem has {len(result.singularities)} singular sets")
    chosen = result.singularities[k - 1]
    members = [s for s in result.singularities if s.factor == chosen.factor]
    joints = {q for s in members for q, _ in s.fixed}
    joint = joints.pop() if len(joints) == 1 and all(len(s.fixed) == 1 for s in members) else None
    values = [s.fixed[0][1] for s in members] if joint is not None else []
    robot, rng = problem.robot, random.Random(seed)
    on = _on_points(problem, chosen.factor, joint, values, rng)
    off = _off_points(problem, rng)
    targets = tuple(Target(evaluate(v, on.env, on.size), _at_config(v, config), bool(v.free_symbols), v)
                    for v in values)
    factor_off = evaluate(chosen.factor, off.env, off.size)
    condition = f"{text(chosen.factor, robot)} = 0"
    expected = f"{closed_form_text(joint, values, robot)} ({condition})" if values else condition
    return SetReference(item, k, SetTarget(joint, bool(joint is not None and robot.is_angle(joint)), targets,
                                           chosen.factor, factor_off),
                        Points(on.env, config, on.size), off, expected, derivation.position(f"singularity_{k}") or 0)


def _at_config(value, config) -> complex | None:
    if config is None or not sympy.sympify(value).free_symbols <= set(config):
        return None
    number = complex(evaluate(value, config, 1)[0])
    return number if np.isfinite(number) else None


def _draw(problem: Problem, rng: random.Random) -> dict:
    """One random point of every symbol, in the key's ranges (a turn for the angles, a link's size for the lengths)."""
    robot = problem.robot
    ranges = {**{q: ANGLES for q in robot.joint_variables if robot.is_angle(q)}, **{s: LENGTHS for s in robot.symbols}}
    return {s: rng.uniform(*ranges.get(s, OTHERS)) for s in variables(problem)}


def _on_points(problem: Problem, factor, joint, values, rng: random.Random) -> Points:
    """Points of the set: for each of :data:`POINTS` draws of the lengths where every value is real,
    one point per value; without values, points found on the condition along a joint."""
    robot, points = problem.robot, []
    constants = robot.constant_values
    for _ in range(TRIES * POINTS):
        if len(points) >= POINTS * max(1, len(values)):
            break
        drawn = _draw(problem, rng)
        lengths = {s: drawn[s] for s in robot.symbols}
        if values:
            at = [complex(sympy.N(v.xreplace({**constants, **lengths}))) for v in values]
            if all(abs(a.imag) < 1e-12 for a in at):
                points += [{**drawn, joint: a.real} for a in at]
            continue
        x = point_on(robot, factor, {}, {**constants, **lengths}, rng)
        if x is not None:
            points.append({**drawn, **dict(zip(robot.joint_variables, x))})
    if not points:
        raise ValueError("no point of the singular set was found to check answers at")
    return Points({s: np.array([p[s] for p in points], dtype=complex) for s in points[0]}, None, len(points))


def _off_points(problem: Problem, rng: random.Random) -> Points:
    """:data:`POINTS` pairs of random points: the second of each pair has the first's lengths, other joints."""
    first = [_draw(problem, rng) for _ in range(POINTS)]
    joints = set(problem.robot.joint_variables)
    second = [{**p, **{q: v for q, v in _draw(problem, rng).items() if q in joints}} for p in first]
    both = first + second
    return Points({s: np.array([p[s] for p in both], dtype=complex) for s in both[0]}, None, len(both))


class _Unread(Exception):
    def __init__(self, detail: str, code: str) -> None:
        super().__init__(detail)
        self.detail, self.code = detail, code


def _parsed(pk, value) -> sympy.Expr:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise _Unread(f"an entry is {type(value).__name__}: expected a number or a formula in text", "type")
    try:
        return parse_expression(value, pk.names, joint_angles=pk.joint_angles)
    except ExpressionError as exc:
        raise _Unread(exc.what, exc.reason) from None


def _condition(pk, raw) -> sympy.Expr:
    """A condition as written: an expression, or an equation ``a = b`` read as ``a - b``."""
    if isinstance(raw, str) and raw.count("=") == 1:
        left, right = raw.split("=")
        return _parsed(pk, left) - _parsed(pk, right)
    return _parsed(pk, raw)


def _verdicts(pk, ref: SetReference, raw: Any, budget: Budget) -> tuple[list[Verdict], tuple[str, ...]]:
    """The verdicts on an answer and the names of its entries (else :class:`_Unread`)."""
    target, joint = ref.target, ref.target.joint
    if isinstance(raw, dict):
        if joint is None:
            raise _Unread("this singular set has no closed form in one joint: give its condition", "shape")
        if list(raw) != [joint.name]:
            raise _Unread(f"give the values of {joint.name} ({{{joint.name}: [...]}}) or the condition", "shape")
        given = raw[joint.name] if isinstance(raw[joint.name], list) else [raw[joint.name]]
        entries = [entry(_parsed(pk, v), ref.on) for v in given]
        verdicts = check_values(entries, target, ref.item.accept, ref.item.tolerance, budget)
        names = tuple(f"value {i}" for i in range(1, len(target.values) + 1))
        return verdicts, names + tuple(f"extra value {i}" for i in range(1, len(verdicts) - len(names) + 1))
    if isinstance(raw, list):
        raise _Unread("a list: give the values as {joint: [...]}, or the condition" if joint is not None
                      else "a list: give the set's condition", "shape")
    expr = _condition(pk, raw)
    on, off = evaluate(expr, ref.on.env, ref.on.size), evaluate(expr, ref.off.env, ref.off.size)
    return [check_condition(on, off, target, ref.item.tolerance)], ("",)


def grade_set(pk, ref: SetReference, raw: Any, given: str, budget: Budget) -> dict:
    """The ItemResult fields of an answer to a set item (points, status, detail, code, reasons, and
    for the summary's common wrong answers the answer ``given`` as one entry, grouped by its text)."""
    try:
        verdicts, names = _verdicts(pk, ref, raw, budget)
    except _Unread as exc:
        return dict(points=Fraction(0), status=Status.INVALID, message=exc.detail, code=exc.code)
    right = sum(1 for v in verdicts if v.ok)
    item = ref.item
    score = item.points * Fraction(right, len(verdicts)) if item.partial else \
        (item.points if right == len(verdicts) else Fraction(0))
    status = Status.REVIEW if any(v.ok is None for v in verdicts) else Status.CORRECT if right == len(verdicts) \
        else Status.PARTIAL if score > 0 else Status.WRONG
    return dict(points=score, status=status, entries=coded(names, verdicts),
                code=weakest(v.reason for v in verdicts).value,
                wrong=((given, False, None, None),) if status in (Status.PARTIAL, Status.WRONG) else ())


__all__ = ["SetReference", "is_set_key", "set_reference", "grade_set"]
