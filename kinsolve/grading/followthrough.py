r"""Follow-through credit from the step graph: a step recomputed from the student's own values.

Every step of a derivation names the formula it applied (``recursion``), the steps it read
(``inputs``) and the constants the formula used (``operands``), so applying
``RECURSIONS[step.recursion]`` (:mod:`kinsolve.kinematics.recursions`, the very functions the
solver called) to its inputs' values gives the step again.  Follow-through re-applies that
function to the *student's* values of the inputs, with numbers: at the key's random points
and at the configuration.

The student's value of a step (:class:`OwnSteps`) is their answer where they gave one that
could be read, and the expected value of a step the sheet asks for where they did not.  A
step the sheet does not ask for is recomputed from the student's values of its own inputs (so
³ω₃ follows from ²ω₂ through the intermediate ²ω₃, and τ from the moments through each τⱼ),
and is the expected one where none of those is theirs.  A step that follows from none of the
student's values earns no follow-through.

:func:`step_graph` builds, once per answer key, the part of the graph that the follow-through
items read: each step's operands at the points and the configuration, and its expected
values.  A step whose recursion, fed the expected inputs, does not reproduce the expected
step at the points (within 10⁻⁹) is left out, and so is one whose constants cannot be
evaluated: the student's value there is then the expected one, never a guess.

A formula with no form on numbers -- a derivative: ${}^0J_v = \partial p/\partial q$, the columns
of J from the twist or from the torques -- is re-applied to the student's *formulas*: their answers
where they wrote formulas, the expected steps elsewhere, and the steps between recomputed on the
formulas by the same functions; the result is then evaluated like any answer.  Where an input is
only numbers, nothing follows.  A lost direction is known up to its scale and graded as a set: it is
not re-applied to a student's values.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Mapping

import numpy as np

import sympy

from ..derivation import Derivation, Recursion
from ..derivation.step import Operands
from ..kinematics.recursions import RECURSIONS, SYMBOLIC_ONLY
from ..model.problem import DEFAULT_TOLERANCE, Tolerance
from ..checking.entries import Entry
from ..checking.numeric import Unsupported, Values, agree, matrix_values, step_values
from ..checking.points import Points
from ..checking.verdicts import close_value

__all__ = ["Node", "StepGraph", "step_graph", "reapply", "OwnSteps", "vanishes", "follows"]

EXACT_ENOUGH = Tolerance(relative=1e-9, absolute=1e-9)   # a recursion reproduces its step
NOT_REAPPLIED = frozenset({Recursion.LOST_DIRECTION})     # a direction: any multiple is as right
ON_FORMULAS = SYMBOLIC_ONLY - NOT_REAPPLIED                # derivatives: re-applied to formulas
FAILED = (ValueError, TypeError, ArithmeticError, NotImplementedError, AttributeError, IndexError)


@dataclass(frozen=True)
class Node:
    """A step that can be recomputed: ``RECURSIONS[recursion]`` applied to the values of the
    steps at ``inputs`` (positions in :meth:`~kinsolve.derivation.Derivation.computed`) and to
    the step's constants, giving a ``shape`` matrix.  The constants are kept as the recursions
    read them: ``batch`` at the points, (N, rows, cols), ``config`` at the configuration, and
    ``formulas`` as the step holds them (to re-apply the formula to formulas)."""

    recursion: Recursion
    inputs: tuple[int, ...]
    batch: Mapping[str, np.ndarray | None]
    config: Mapping[str, np.ndarray | None]
    shape: tuple[int, int]
    formulas: Operands = ()

    @classmethod
    def of(cls, recursion: Recursion, inputs: tuple[int, ...], operands: Mapping[str, Values], shape,
           formulas: Operands = ()) -> "Node":
        batch = {k: None if v.points is None else v.points.transpose(2, 0, 1) for k, v in operands.items()}
        return cls(recursion, inputs, batch, {k: v.config for k, v in operands.items()}, tuple(shape), formulas)

    @property
    def on_formulas(self) -> bool:
        """Whether the formula has no form on numbers (it is re-applied to formulas)."""
        return self.recursion in ON_FORMULAS

    def apply_to_formulas(self, inputs: Iterable[sympy.ImmutableMatrix]) -> sympy.ImmutableMatrix | None:
        """The node's step from formulas of its inputs (None where the formula does not apply to them)."""
        try:
            out = sympy.ImmutableMatrix(RECURSIONS[self.recursion](*inputs, **dict(self.formulas)))
        except FAILED:
            return None
        return out if out.shape == self.shape else None


@dataclass(frozen=True)
class StepGraph:
    """What follow-through reads of a derivation: the steps that can be recomputed, the expected
    values (and formulas) of every step they read, where each item's key is (item key -> position),
    and the points to evaluate a formula at."""

    nodes: Mapping[int, Node]
    expected: Mapping[int, Values]
    positions: Mapping[str, int]
    formulas: Mapping[int, sympy.ImmutableMatrix] = None
    points: Points | None = None

    def evaluated(self, formula: sympy.ImmutableMatrix) -> Values | None:
        """A formula's values at the points and the configuration (None where it cannot be evaluated)."""
        try:
            return matrix_values(formula, self.points.env, self.points.config, self.points.size)
        except (Unsupported, *FAILED):
            return None


def _call(function: Callable, inputs: list, operands: Mapping, shape) -> np.ndarray | None:
    """One recursion on numbers, at the points (arrays (N, rows, cols)) or at the configuration."""
    if any(x is None for x in inputs) or any(v is None for v in operands.values()):
        return None
    try:
        out = np.asarray(function(*inputs, **operands), dtype=complex)
    except (ValueError, TypeError, ArithmeticError):
        return None
    return out if out.shape[-2:] == shape else None


def reapply(node: Node, inputs: Iterable[Values]) -> Values:
    """The node's step from ``inputs`` (the values of its input steps, in order), at the points
    and at the configuration (None where an input or a constant has no value there)."""
    inputs = list(inputs)
    function = RECURSIONS[node.recursion]
    with np.errstate(all="ignore"):
        points = _call(function, [None if v.points is None else v.points.transpose(2, 0, 1) for v in inputs],
                       node.batch, node.shape)
        config = _call(function, [v.config for v in inputs], node.config, node.shape)
    if points is not None and points.ndim != 3:
        points = None
    return Values(None if points is None else points.transpose(1, 2, 0), config if config is None or
                  config.ndim == 2 else None)


def _reproduces(out: Values | None, want: Values) -> bool:
    if out is None or out.points is None or want.points is None or out.points.shape != want.points.shape:
        return False
    rows, cols = want.points.shape[:2]
    return all(agree(out.points[i, j], want.points[i, j], EXACT_ENOUGH) for i in range(rows) for j in range(cols))


def _ancestry(sources: tuple[tuple[int | None, ...], ...], start: Iterable[int]) -> list[int]:
    """The positions ``start`` and every step they were computed from, in order."""
    seen, todo = set(), list(start)
    while todo:
        k = todo.pop()
        if k not in seen:
            seen.add(k)
            todo.extend(i for i in sources[k] if i is not None)
    return sorted(seen)


def step_graph(derivation: Derivation, keys: Iterable[str], follow: Iterable[str], points: Points) -> StepGraph:
    """The step graph that recomputes the quantities named ``follow`` (the keys of the items with
    follow-through) with the key's random points and configuration, every node checked to
    reproduce its expected step; and where each of ``keys`` (every item's key) is."""
    computed, sources = derivation.computed(), derivation.sources()
    positions = {key: derivation.position(key) for key in dict.fromkeys(keys)}
    positions = {key: k for key, k in positions.items() if k is not None}
    expected: dict[int, Values] = {}
    nodes: dict[int, Node] = {}
    for k in _ancestry(sources, [positions[key] for key in follow if key in positions]):
        step = computed[k]
        try:
            expected[k] = step_values(step, points)
            operands = {name: matrix_values(value, points.env, points.config, points.size)
                        for name, value in step.operands}
        except Unsupported:
            continue
        inputs = sources[k]
        if step.recursion is None or step.recursion in NOT_REAPPLIED or any(i not in expected for i in inputs):
            continue
        node = Node.of(step.recursion, inputs, operands, step.expression.shape, step.operands)
        if _reproduces(_expected_again(node, [computed[i].expression for i in inputs],
                                       [expected[i] for i in inputs], points), expected[k]):
            nodes[k] = node
    formulas = {k: computed[k].expression for k in expected}
    return StepGraph(nodes, expected, positions, formulas, points)


def _expected_again(node: Node, formulas: list, values: list, points: Points) -> Values | None:
    """The node's step from the expected steps it reads: on their formulas for a derivative, else on
    their values."""
    if not node.on_formulas:
        return reapply(node, values)
    out = node.apply_to_formulas(formulas)
    if out is None:
        return None
    try:
        return matrix_values(out, points.env, points.config, points.size)
    except (Unsupported, *FAILED):
        return None


def _zero(values: np.ndarray | complex | None, tol: Tolerance) -> bool | None:
    """Whether finite values are all zero within the absolute tolerance (None: no finite value)."""
    if values is None:
        return None
    values = np.atleast_1d(np.asarray(values, dtype=complex))
    finite = values[np.isfinite(values)]
    return bool(np.all(np.abs(finite) <= tol.absolute)) if finite.size else None


def vanishes(values: Values, tol: Tolerance) -> bool:
    """Whether a quantity is zero in every entry -- at the random points where it is known there,
    else at the configuration -- within the absolute tolerance."""
    found = _zero(values.points if values.points is not None else values.config, tol)
    return bool(found)


def follows(given: Entry, target: tuple, key: tuple, symbolic: bool, accept: str, tol: Tolerance) -> bool:
    """Whether one entry of an answer follows from the student's own earlier values: it agrees with
    ``target`` (points, configuration value), the entry recomputed from them -- as a function at the
    random points when both are known there (every input was a formula), else at the configuration
    (an input, or the answer, was a number; a formula is evaluated there).  Never where the form is
    not the one asked for (a number for ``accept: formula`` where the key's entry is a formula), and
    never where the recomputed entry vanishes while the key's ``key`` (points, configuration value)
    does not: a step recomputed from zeros is zero, which says nothing of the student's work."""
    points, config = target
    if accept == "formula" and symbolic and not given.is_formula:
        return False
    at_points = accept != "number" and given.is_formula and points is not None and given.points is not None
    recomputed, expected = (points, key[0]) if at_points else (config, key[1] if key[1] is not None else key[0])
    if _zero(recomputed, tol) and _zero(expected, tol) is False:
        return False
    if at_points:
        return bool(agree(given.points, points, tol))
    return close_value(given.config, config, tol)


class OwnSteps:
    """A student's values of a problem's steps: their answer where they gave one; the expected
    value of a step the sheet asks for that they did not give (or that could not be read); any
    other step recomputed from their values of its inputs, or expected when none is theirs.

    ``answered`` maps positions to the student's values (``tolerances``: the tolerance of the item
    each was answered for; ``formulas``: the student's answer as formulas, where every entry was a
    formula or a constant).  Each value comes with the positions of the student's own answers it was
    computed from (empty: it is the expected one).  Nothing follows from a value of the student's that
    is zero in every entry where the expected one is not (:meth:`recomputed`).
    """

    def __init__(self, graph: StepGraph, answered: Mapping[int, Values],
                 tolerances: Mapping[int, Tolerance] | None = None,
                 formulas: Mapping[int, sympy.ImmutableMatrix] | None = None) -> None:
        self.graph, self.answered, self.tolerances = graph, answered, tolerances or {}
        self.formulas = formulas or {}
        self._asked = set(graph.positions.values())
        self._memo: dict[int, tuple[Values, tuple[int, ...]]] = {}
        self._formula_memo: dict[int, tuple[sympy.ImmutableMatrix | None, tuple[int, ...]]] = {}

    def value(self, k: int) -> tuple[Values, tuple[int, ...]]:
        """The student's value of the step at ``k`` and the answers it comes from."""
        if k in self.answered:
            return self.answered[k], (k,)
        if k in self._asked:                 # asked for, but not given (or not readable)
            return self.graph.expected[k], ()
        if k not in self._memo:
            found = self.recomputed(k)
            self._memo[k] = found if found is not None else (self.graph.expected[k], ())
        return self._memo[k]

    def recomputed(self, k: int) -> tuple[Values, tuple[int, ...]] | None:
        """The step at ``k`` recomputed by its own recursion from the student's values of its
        inputs, and the answers those come from; None when none of them is the student's (or the
        step cannot be recomputed)."""
        node = self.graph.nodes.get(k)
        if node is None:
            return None
        inputs = [self.value(i) for i in node.inputs]
        used = tuple(dict.fromkeys(p for _, own in inputs for p in own))
        if not used or any(own and self._degenerate(i, v) for i, (v, own) in zip(node.inputs, inputs)):
            return None
        if not node.on_formulas:
            return reapply(node, [v for v, _ in inputs]), used
        formula, used = self._formula_again(k)      # from the inputs' formulas, never the answer itself
        values = self.graph.evaluated(formula) if formula is not None and used else None
        return (values, used) if values is not None else None

    def formula(self, k: int) -> tuple[sympy.ImmutableMatrix | None, tuple[int, ...]]:
        """The student's value of the step at ``k`` as a formula, and the answers it comes from: their
        answer (None where they gave numbers), the expected step where it is not theirs, or the step
        recomputed on the formulas of its inputs."""
        if k in self.answered:
            return self.formulas.get(k), (k,)
        if k in self._asked:
            return self.graph.formulas[k], ()
        if k not in self._formula_memo:
            self._formula_memo[k] = self._formula_again(k)
        return self._formula_memo[k]

    def _formula_again(self, k: int) -> tuple[sympy.ImmutableMatrix | None, tuple[int, ...]]:
        node = self.graph.nodes.get(k)
        if node is None:
            return self.graph.formulas[k], ()
        inputs = [self.formula(i) for i in node.inputs]
        used = tuple(dict.fromkeys(p for _, own in inputs for p in own))
        if not used:
            return self.graph.formulas[k], ()
        if any(f is None for f, _ in inputs):
            return None, used
        return node.apply_to_formulas([f for f, _ in inputs]), used

    def _degenerate(self, k: int, values: Values) -> bool:
        """A student's value of step ``k`` that is zero in every entry where the expected one is not:
        nothing follows from it (a step recomputed from zeros is zeros, or the constants alone)."""
        tol = self.tolerances.get(k, DEFAULT_TOLERANCE)
        return vanishes(values, tol) and not vanishes(self.graph.expected[k], tol)
