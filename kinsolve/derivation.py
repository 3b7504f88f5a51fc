"""What a solver returns: ordered, named steps and a result, ready for any renderer.

A :class:`Step` holds one quantity of a derivation: its machine name (``f_3``),
its label in the lecture's notation, the formula applied, the symbolic value
and, where the configuration is known, the numeric value computed from that
same expression -- so the symbolic and the numeric answer cannot disagree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Mapping

import sympy
from sympy import ImmutableMatrix

from .symbolic.constants import has_atoms, value_at


@dataclass(frozen=True)
class Formula:
    """A formula in two spellings: LaTeX for reports, Unicode text for the terminal."""

    latex: str
    text: str


@dataclass(frozen=True)
class Factored:
    """A matrix written as a scalar times a matrix, ``factor · matrix``, with both values."""

    factor: sympy.Expr
    matrix: ImmutableMatrix
    factor_value: float | None = None
    matrix_value: tuple[tuple[float | None, ...], ...] | None = None


@dataclass(frozen=True)
class Step:
    """One named quantity: ``expression`` is always a matrix (a column for a vector, 1x1 for a scalar)."""

    name: str
    label: Formula
    expression: ImmutableMatrix
    value: tuple[tuple[float | None, ...], ...] | None = None
    formula: Formula | None = None
    frame: int | None = None
    note: str = ""
    group: str = ""
    secondary: bool = False   # a result also shown among the steps (the terminal lists it once)
    components: tuple[str, ...] = ()   # names of a vector's entries, when not x, y, z
    same_as: str = ""         # a result that is another result under a second name: shown once
    factored: Factored | None = None   # the same matrix with a common factor in front, shown so

    @property
    def is_scalar(self) -> bool:
        return self.expression.shape == (1, 1)


@dataclass(frozen=True)
class Derivation:
    """The whole worked solution of one task on one robot."""

    task: str
    title: str
    robot: object  # kinsolve.model.robot.Robot (kept loose to avoid an import cycle)
    steps: tuple[Step, ...]
    result: tuple[Step, ...]
    values: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    notes: tuple[str, ...] = ()
    meta: tuple[tuple[str, object], ...] = field(default=())
    failures: tuple[str, ...] = ()   # findings that make the command fail (exit status 1)

    def quantity(self, name: str) -> Step | None:
        """A result quantity by name, else a step by name (the last one of that name)."""
        for item in self.result:
            if item.name == name:
                return item
        for item in reversed(self.steps):
            if item.name == name:
                return item
        return None

    def names(self) -> tuple[str, ...]:
        seen = dict.fromkeys([r.name for r in self.result] + [s.name for s in self.steps])
        return tuple(seen)


def as_matrix(value) -> ImmutableMatrix:
    """A scalar, vector or matrix as an ImmutableMatrix (scalars become 1x1)."""
    if isinstance(value, sympy.MatrixBase):
        return ImmutableMatrix(value)
    if isinstance(value, (list, tuple)):
        return ImmutableMatrix(value)
    return ImmutableMatrix([[sympy.sympify(value)]])


def evaluate(expression: ImmutableMatrix, values: Mapping[sympy.Symbol, sympy.Expr]
             ) -> tuple[tuple[float | None, ...], ...] | None:
    """Each entry at ``values`` as a float, ``None`` where symbols remain; ``None`` if nothing is numeric.

    >>> x = sympy.Symbol("x")
    >>> evaluate(ImmutableMatrix([x + 1, sympy.Symbol("y")]), {x: 2})
    ((3.0,), (None,))
    """
    rows = []
    any_number = False
    for i in range(expression.rows):
        row = []
        for j in range(expression.cols):
            entry = expression[i, j]
            if values and has_atoms(entry):       # large expressions of constant angles: fast, 40 digits
                number = value_at(entry, values)
            else:
                number = _to_float(entry.xreplace(dict(values)) if values else entry)
            any_number = any_number or number is not None
            row.append(number)
        rows.append(tuple(row))
    return tuple(rows) if any_number else None


def _to_float(entry: sympy.Expr) -> float | None:
    if entry.free_symbols or entry.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return None
    try:
        x = complex(sympy.N(entry, 17))
    except (TypeError, ValueError, ZeroDivisionError):
        return None
    if abs(x.imag) > 1e-12 * max(1.0, abs(x.real)) or not math.isfinite(x.real):
        return None
    return x.real + 0.0


def make_step(name: str, label: Formula, expression, values: Mapping | None, *,
              formula: Formula | None = None, frame: int | None = None, note: str = "",
              group: str = "", secondary: bool = False, components: tuple[str, ...] = (),
              same_as: str = "", factored: tuple | None = None) -> Step:
    """Build a step, computing its numeric value from ``expression`` at ``values``;
    ``factored`` is (c, N) with ``expression`` = c·N, the form to show it in."""
    matrix = as_matrix(expression)
    values = values or {}
    if factored is not None:
        factor, inner = factored
        value = evaluate(as_matrix(factor), values)
        factored = Factored(factor, ImmutableMatrix(inner), value[0][0] if value else None, evaluate(inner, values))
    return Step(name, label, matrix, evaluate(matrix, values), formula, frame, note, group,
                secondary, tuple(components), same_as, factored)


def flat(values: Iterable) -> list:
    """Rows of a column vector flattened to a list (matrices keep their rows)."""
    rows = [list(r) for r in values]
    if rows and all(len(r) == 1 for r in rows):
        return [r[0] for r in rows]
    return rows
