"""One recursion applied symbolically: its identifier, the constants it used and the simplified value.

The propagations of this package return these records, so that a solver can write each one
as a step (its inputs are the steps of the previous frame) without knowing the formula.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping

from sympy import ImmutableMatrix

from ..model.formulas import Recursion
from ..symbolic.context import SolveContext
from ..symbolic.simplify import compact_formula
from .recursions import RECURSIONS


@dataclass(frozen=True)
class Applied:
    """``value`` = ``RECURSIONS[recursion](*inputs, **operands)``, simplified (compacted)."""

    recursion: Recursion
    operands: tuple[tuple[str, ImmutableMatrix], ...]
    value: ImmutableMatrix


def apply(recursion: Recursion, inputs: Iterable, operands: Mapping, collect_on=(), *,
          simplify: bool = True, context: SolveContext | None = None) -> Applied:
    """Apply a recursion to symbolic inputs; the result compacted (collected on ``collect_on``,
    within the derivation's ``context``) unless ``simplify`` is off (an intermediate nobody is shown)."""
    operands = {k: ImmutableMatrix(v) for k, v in operands.items()}
    if simplify:
        value = compact_formula(RECURSIONS[recursion], tuple(inputs), operands, collect_on, context)
    else:
        value = ImmutableMatrix(RECURSIONS[recursion](*inputs, **operands))
    return Applied(recursion, tuple(operands.items()), value)
