"""The answer key of a sheet: every problem solved once, every expected value ready to compare.

:func:`prepare` runs each problem's solver once per grading run (not once per
student) and turns every item's expected quantity into :class:`Values` at the
key's random points and at the configuration.  The points are seeded from the
sheet's title and the problem id, so a run is reproducible and every student is
checked at the same points.  Joint angles are drawn from (-π, π), the robot's
parameters (lengths) from (0.5, 2), every other symbol (rates, wrench components,
prismatic joint variables) from (-2, 2).
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import sympy

from ..derivation import Derivation, Step
from ..errors import GradingError
from ..notation import text
from ..tasks import solve
from .followthrough import Relation, consistent, statics_relations
from .numeric import Unsupported, Values, matrix_values
from .sheet import Sheet, SheetItem, SheetProblem, sheet_error

POINTS = 10   # random points per problem


@dataclass(frozen=True)
class Reference:
    """What one item is checked against."""

    item: SheetItem
    step: Step                 # the derivation's quantity (label, expression, value)
    values: Values
    symbolic: np.ndarray       # bool (rows, cols): the entry depends on the variables
    entries: tuple[str, ...]   # entry names: x, y, z / joint numbers / row-column
    expected_text: tuple[str, ...]
    order: int                 # position in the derivation (for "the first wrong step")

    @property
    def shape(self) -> tuple[int, int]:
        return self.step.expression.shape


@dataclass(frozen=True)
class ProblemKey:
    problem: SheetProblem
    names: Mapping[str, sympy.Symbol]        # what a student's formula may name
    joint_angles: Mapping[int, sympy.Symbol]  # for the abbreviations s2, c23, ...
    joint_variables: tuple[sympy.Symbol, ...]
    env: Mapping[sympy.Symbol, np.ndarray]   # symbol -> its values at the random points
    env_config: Mapping[sympy.Symbol, np.ndarray] | None
    references: Mapping[str, Reference]       # item name -> reference
    relations: Mapping[str, tuple[Relation, ...]]  # derivation name -> follow-through relations
    expected: Mapping[str, Values]            # derivation name -> values, for what relations read
    parsed: dict = field(default_factory=dict, compare=False, repr=False)  # answer text -> entry, a memo

    def __getstate__(self) -> dict:
        """Pickled for worker processes without the memo (each process fills its own)."""
        return {**self.__dict__, "parsed": {}}


@dataclass(frozen=True)
class AnswerKey:
    sheet: Sheet
    problems: tuple[ProblemKey, ...]

    def problem(self, pid: str) -> ProblemKey | None:
        return next((p for p in self.problems if p.problem.id == pid), None)


def entry_names(step: Step) -> tuple[str, ...]:
    """Names of a quantity's entries: x, y, z; τ's joint numbers; 'row i, column j' for a matrix."""
    rows, cols = step.expression.shape
    components = tuple(getattr(step, "components", ()) or ())
    if (rows, cols) == (1, 1):
        return ("",)
    if cols == 1 and len(components) == rows:
        return components
    if cols == 1:
        return ("x", "y", "z") if rows == 3 else tuple(str(i + 1) for i in range(rows))
    return tuple(f"row {i + 1}, column {j + 1}" for i in range(rows) for j in range(cols))


def _environment(sp: SheetProblem, title: str) -> tuple[dict, dict | None, list]:
    problem = sp.problem
    robot = problem.robot
    symbols = list(dict.fromkeys((*robot.joint_variables, *robot.joint_rates, *robot.symbols, *problem.symbols)))
    rng = random.Random(f"{title}/{sp.id}")
    env = {}
    for s in symbols:
        low, high = (-np.pi, np.pi) if s.name.startswith("theta") else \
            (0.5, 2.0) if s in robot.symbols else (-2.0, 2.0)
        env[s] = np.array([rng.uniform(low, high) for _ in range(POINTS)], dtype=complex)
    env_config = None
    if problem.has_configuration:
        env_config = {s: np.array([complex(sympy.N(v, 17))]) for s, v in problem.values.items()}
    return env, env_config, symbols


def _reference(item: SheetItem, step: Step, order: int, env, env_config, joints) -> Reference:
    try:
        values = matrix_values(step.expression, env, env_config, POINTS)
    except Unsupported as exc:
        raise GradingError(f"the expected {item.key!r} cannot be evaluated: {exc}") from None
    if step.value is not None and values.config is not None:   # the solver's own numbers, exactly rounded
        for i, row in enumerate(step.value):
            for j, v in enumerate(row):
                if v is not None:
                    values.config[i, j] = v
    symbolic = np.array([[bool(step.expression[i, j].free_symbols) for j in range(step.expression.cols)]
                         for i in range(step.expression.rows)])
    expected = tuple(text(step.expression[i, j], joints) for i in range(step.expression.rows)
                     for j in range(step.expression.cols))
    return Reference(item, step, values, symbolic, entry_names(step), expected, order)


def _order(derivation: Derivation, key: str) -> int:
    steps = [s.name for s in derivation.steps]
    if key in steps:
        return steps.index(key)
    return len(steps) + [r.name for r in derivation.result].index(key)


def _problem_key(sheet: Sheet, sp: SheetProblem) -> ProblemKey:
    problem = sp.problem
    derivation = solve(problem)
    env, env_config, symbols = _environment(sp, sheet.title)
    joints = problem.robot.joint_variables
    references = {}
    for item in sp.items:
        step = derivation.quantity(item.key)
        if step is None:
            raise sheet_error(sheet, f"unknown result or step {item.key!r} for a {problem.task} problem; "
                              f"it gives: {', '.join(derivation.names())}", item.field, item.line)
        ref = _reference(item, step, _order(derivation, item.key), env, env_config, joints)
        if item.accept == "number" and (ref.values.config is None or not np.all(np.isfinite(ref.values.config))):
            raise sheet_error(sheet, f"accept: number needs a value at the configuration, and {item.key!r} "
                              "has none (give the problem a configuration, or accept formulas)",
                              item.field, item.line)
        references[item.name] = ref
    wanted = {item.key for item in sp.items if item.follow_through}
    chosen = {name: found for name, found in
              statics_relations(problem, derivation, env, env_config, POINTS).items() if name in wanted}
    needed = {n for found in chosen.values() for r in found for n in (r.output, *r.inputs)}
    expected = {n: matrix_values(derivation.quantity(n).expression, env, env_config, POINTS) for n in needed}
    relations = {name: tuple(r for r in found if consistent(r, expected)) for name, found in chosen.items()}
    joint_angles = {int(q.name[5:]): q for q in joints if q.name.startswith("theta")}
    names = {s.name: s for s in (*symbols, *(c.symbol for c in problem.robot.constants))}
    return ProblemKey(sp, names, joint_angles, joints, env, env_config,
                      references, relations, expected)


def prepare(sheet: Sheet) -> AnswerKey:
    """Solve every problem of the sheet once and build its answer key."""
    return AnswerKey(sheet, tuple(_problem_key(sheet, sp) for sp in sheet.problems))
