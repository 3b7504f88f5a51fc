"""The seeded random points formulas are compared at: which symbol gets which values.

One scheme for the answer key and for grading.  Joint angles (the variables of revolute
joints) are drawn from (-π, π), a whole turn; the robot's parameters (lengths, offsets)
from (0.5, 2), positive and of the size of a link, so that no length is near zero where
terms would vanish and a wrong formula could look right; every other symbol (joint rates and
accelerations, wrench components, prismatic joint variables, the problem's own symbols) from
(-2, 2), as WeBWorK does.  What a joint's symbol is -- its joint's type, its derivative order --
is read off the symbol (:class:`~kinsolve.model.joints.JointSymbol`), never off its name; a plain
symbol named like one of the robot's joint symbols is refused, since it would be drawn apart
from the joint's own.  The points are seeded from a text (grading: the sheet's title and the
problem id; the answer key: the problem's title and part), so a re-run gives the same
verdicts and every student is checked at the same points.  A constant angle of the DH table
(an atom such as ``alpha2``, :mod:`kinsolve.symbolic.constants`) is never drawn: it keeps its
value at every point; nor is an intermediate $u_k$ of a derived quantity: it is its definition's
value at each point.

>>> import sympy
>>> x = sympy.Symbol("x")
>>> p = sample([x], {}, "seed")
>>> p.size, bool(((-2 <= p.env[x].real) & (p.env[x].real <= 2)).all())
(10, True)
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Iterable, Mapping

import numpy as np
import sympy

from ..model.joints import ORDERS, Joint, JointSymbol
from ..model.problem import Problem
from ..symbolic.constants import ConstantAngle
from ..symbolic.intermediates import Intermediate

__all__ = ["POINTS", "ANGLES", "LENGTHS", "OTHERS", "Points", "sample", "problem_points", "variables"]

POINTS = 10                   # random points per problem
ANGLES = (-math.pi, math.pi)  # joint angles
LENGTHS = (0.5, 2.0)          # the robot's parameters
OTHERS = (-2.0, 2.0)          # every other symbol


@dataclass(frozen=True)
class Points:
    """Every symbol's values at the random points, and at the configuration (None: there is none)."""

    env: Mapping[sympy.Symbol, np.ndarray]
    config: Mapping[sympy.Symbol, np.ndarray] | None
    size: int = POINTS


def sample(symbols: Iterable[sympy.Symbol], ranges: Mapping[sympy.Symbol, tuple[float, float]], seed: str,
           config: Mapping[sympy.Symbol, np.ndarray] | None = None, size: int = POINTS) -> Points:
    """``size`` points: each symbol in turn drawn from its range (default ``OTHERS``), seeded by ``seed``."""
    rng = random.Random(seed)
    env = {}
    for s in symbols:
        low, high = ranges.get(s, OTHERS)
        env[s] = np.array([rng.uniform(low, high) for _ in range(size)], dtype=complex)
    return Points(env, config, size)


def variables(problem: Problem) -> tuple[sympy.Symbol, ...]:
    """The symbols a problem's quantities depend on, in the order they are drawn (the joint
    accelerations, for a task that has them, last: the others keep their values)."""
    robot = problem.robot
    accelerations = robot.joint_accelerations if problem.joint_order >= 2 else ()
    return tuple(dict.fromkeys((*robot.joint_variables, *robot.joint_rates, *robot.symbols, *problem.symbols,
                                *accelerations)))


def _range(symbol: sympy.Symbol, parameters: frozenset) -> tuple[float, float]:
    """Where a symbol's values are drawn: a revolute joint's variable a whole turn, a parameter a
    link's length, anything else (-2, 2)."""
    if isinstance(symbol, JointSymbol):
        return ANGLES if symbol.order == 0 and symbol.joint_type is Joint.REVOLUTE else OTHERS
    return LENGTHS if symbol in parameters else OTHERS


def _refuse_plain_joint_names(symbols, robot) -> None:
    """A plain ``sympy.Symbol("theta1")`` beside the robot's joint variable would be drawn as another
    symbol: a formula in it would differ from the same formula in the robot's symbols."""
    family = {q.name for order in ORDERS for q in robot.joint_symbols(order)}
    plain = sorted(s.name for s in symbols if s.name in family and not isinstance(s, JointSymbol))
    if plain:
        raise ValueError(f"{', '.join(plain)}: plain symbols named like the robot's joint symbols; build "
                         "expressions with the robot's own (joint_variables, joint_rates, joint_accelerations)")


def problem_points(problem: Problem, seed: str, extra: Iterable[sympy.Symbol] = (),
                   values: Mapping[sympy.Symbol, sympy.Expr] | None = None) -> Points:
    """The random points of a problem (and of ``extra`` symbols, drawn after the problem's own); at the
    configuration every given value of the derivation, ``values`` -- the configuration, the parameters
    and the task's own givens such as the joint rates (default: the problem's ``values``)."""
    robot = problem.robot
    own = variables(problem)
    # constant angles stay at their values; an intermediate u_k is its definition's value
    extra = {s for s in extra if not isinstance(s, (ConstantAngle, Intermediate))}
    symbols = own + tuple(sorted(extra - set(own), key=lambda s: s.name))
    _refuse_plain_joint_names(symbols, robot)
    parameters = frozenset(robot.symbols)
    ranges = {s: _range(s, parameters) for s in symbols}
    config = None
    if problem.has_configuration:
        given = problem.values if values is None else values
        config = {s: np.array([complex(sympy.N(v, 17))]) for s, v in given.items()}
    return sample(symbols, ranges, seed, config)
