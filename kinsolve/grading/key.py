"""The answer key of a sheet: every problem solved once, every expected value ready to compare.

:func:`prepare` runs each problem's solver once per grading run (not once per
student) and turns every item's expected quantity into :class:`Values` at the
key's random points (:mod:`kinsolve.checking.points`, seeded from the sheet's title and
the problem id, so a run is reproducible and every student is checked at the same
points) and at the configuration.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import sympy

from ..derivation import Derivation, Step
from ..errors import GradingError
from ..present.labels import label
from ..present.notation import text
from ..solvers.registry import solve
from ..solvers.timelimit import within
from ..checking.numeric import Unsupported, Values, step_values
from ..checking.points import Points, problem_points, variables
from .followthrough import StepGraph, step_graph
from .sets import SetReference, is_set_key, set_reference
from .sheet import Sheet, SheetItem, SheetProblem, sheet_error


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

    @property
    def label(self) -> str:
        """How feedback and the summary name the item: its title, else the quantity's label (³n₃)."""
        return self.item.title or label(self.step).text


@dataclass(frozen=True)
class ProblemKey:
    problem: SheetProblem
    names: Mapping[str, sympy.Symbol]        # what a student's formula may name
    joint_angles: Mapping[int, sympy.Symbol]  # for the abbreviations s2, c23, ...
    joint_variables: tuple[sympy.Symbol, ...]
    points: Points                            # every symbol's values at the random points, the configuration
    references: Mapping[str, "Reference | SetReference"]   # item name -> reference
    graph: StepGraph                          # what follow-through recomputes, and from what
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


def _reference(item: SheetItem, step: Step, order: int, points: Points, robot) -> Reference:
    try:
        values = step_values(step, points)
    except Unsupported as exc:
        raise GradingError(f"the expected {item.key!r} cannot be evaluated: {exc}") from None
    symbolic = np.array([[bool(step.expression[i, j].free_symbols) for j in range(step.expression.cols)]
                         for i in range(step.expression.rows)])
    expected = tuple(text(step.expression[i, j], robot) for i in range(step.expression.rows)
                     for j in range(step.expression.cols))
    return Reference(item, step, values, symbolic, entry_names(step), expected, order)


def _problem_key(sheet: Sheet, sp: SheetProblem) -> ProblemKey:
    problem = sp.problem
    derivation = solve(problem)
    # the symbols of the derivation's own (the force method's wrench) are drawn after the problem's
    own = set().union(*(step.expression.free_symbols for step in derivation.computed()))
    points = problem_points(problem, f"{sheet.title}/{sp.id}", extra=own, values=dict(derivation.values))
    symbols = variables(problem)
    joints = problem.robot.joint_variables
    references: dict[str, Reference | SetReference] = {}
    for item in sp.items:
        if is_set_key(item.key):
            try:
                references[item.name] = set_reference(item, problem, derivation, f"{sheet.title}/{sp.id}/{item.name}",
                                                      points.config)
            except ValueError as exc:
                raise sheet_error(sheet, str(exc), item.field, item.line) from None
            continue
        step = derivation.quantity(item.key)
        if step is None:
            raise sheet_error(sheet, f"unknown result or step {item.key!r} for a {problem.task} problem; "
                              f"it gives: {', '.join(derivation.names())}", item.field, item.line)
        ref = _reference(item, step, derivation.position(item.key), points, problem.robot)
        if item.accept == "number" and (ref.values.config is None or not np.all(np.isfinite(ref.values.config))):
            raise sheet_error(sheet, f"accept: number needs a value at the configuration, and {item.key!r} "
                              "has none (give the problem a configuration, or accept formulas)",
                              item.field, item.line)
        references[item.name] = ref
    steps = [item for item in sp.items if not is_set_key(item.key)]
    graph = step_graph(derivation, [item.key for item in steps],
                       [item.key for item in steps if item.follow_through], points)
    names = {s.name: s for s in (*symbols, *points.env, *(c.symbol for c in problem.robot.constants))}
    return ProblemKey(sp, names, problem.robot.angles, joints, points, references,
                      graph)


def prepare(sheet: Sheet, seconds: float | None = None) -> AnswerKey:
    """Solve every problem of the sheet once and build its answer key, each problem within
    ``seconds`` (None or 0: no limit; an overrun is a TimeLimitError naming the problem file)."""
    return AnswerKey(sheet, tuple(within(seconds, sp.problem.path, _problem_key, sheet, sp)
                                  for sp in sheet.problems))
