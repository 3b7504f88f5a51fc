"""How the terminal lays out a table of steps so that every entry stays readable at any width.

A step table has three columns: the name (a step's label, then its entries' names), the
symbolic value and the numeric value at the configuration.  Rich fits a table to the console
by narrowing the columns that may wrap, so a column of wide numbers that may not wrap would
squeeze the symbolic one to nothing.  Here the widths are decided first, from the console's
width, and each matrix is written in the first of three forms that fits:

* **rows beside rows** -- ``[ c1,  -s1,  0 ]`` with ``[ 0.866,  -0.5,  0 ]`` beside it, when
  every matrix's symbolic and numeric rows fit side by side;
* **rows, the numbers below** -- the symbolic rows, then the numeric rows as a block under
  them (``value``), when the rows fit the symbolic column but the numbers do not fit beside;
* **entry by entry** -- ``[3,1]`` (row 3, column 1, counted from 1), the entry and its number
  on one line each, when a row does not fit.

Vectors and scalars are written entry by entry always; a long formula wraps inside the
symbolic column, which is never narrower than :data:`MIN_SYMBOLIC` characters.  Numbers never
wrap and are never cut.  A label longer than :data:`LABEL_WIDTH` is written at the head of the
symbolic column instead of widening the name column.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from rich.cells import cell_len

from ..derivation import Factored, Step
from .notation import number, text
from .units import entry_units, suffix

MIN_SYMBOLIC = 20      # the narrowest the symbolic column may get (the tests check it at 60 columns)
LABEL_WIDTH = 14       # a longer label goes to the head of the symbolic column
BESIDE, BELOW, ENTRIES = "beside", "below", "entries"


@dataclass(frozen=True)
class Line:
    """One line of a step table: the name cell, the symbolic cell and the numeric cell."""

    name: str
    symbolic: str
    numeric: str = ""
    head: bool = False        # the step's head line (its name in bold)
    formula: bool = False     # the symbolic cell is the formula applied (in italics)


def overhead(columns: int) -> int:
    """Characters a rich table without outer edges adds to its columns' contents: one space each
    side of every cell and a rule between columns."""
    return 3 * columns - 1


@dataclass(frozen=True)
class Cells:
    """A step's entries printed once: symbolic text and numbers (None: no numbers), row by row;
    ``factor`` the (text, number) of c in c · N (then the entries are N's)."""

    symbolic: tuple[tuple[str, ...], ...]
    numeric: tuple[tuple[str, ...], ...] | None
    factor: tuple[str, str] | None = None

    @property
    def is_matrix(self) -> bool:
        return len(self.symbolic[0]) > 1

    def rows(self) -> tuple[list[str], list[str]]:
        """The symbolic and the numeric rows, as written when rows fit."""
        return [_row_text(r) for r in self.symbolic], [_row_text(r) for r in self.numeric or ()]


def cells(step: Step, robot) -> Cells:
    """The texts of a step's entries (each printed once: printing is the slow part of a table)."""
    e, value, factor = step.expression, step.value, None
    if isinstance(step.factored, Factored):      # c · N: the factor on a line of its own, then N
        f = step.factored
        e, value = f.matrix, f.matrix_value
        factor = (text(f.factor, robot) + " ·", number(f.factor_value) if step.value else "")
    symbolic = tuple(tuple(text(e[i, j], robot) for j in range(e.cols)) for i in range(e.rows))
    units = entry_units(step, robot) if factor is None else None
    numeric = tuple(tuple(number(v) + (suffix(units[i * e.cols + j]) if units and v is not None else "")
                          for j, v in enumerate(row)) for i, row in enumerate(value)) if value else None
    return Cells(symbolic, numeric, factor)


def _row_text(cells: Sequence[str]) -> str:
    return "[ " + ",  ".join(cells) + " ]"


def entry_lines(c: Cells, names: Sequence[str]) -> list[Line]:
    """A vector or scalar, one line per entry (``names``: the entries' names; none for a scalar)."""
    numbers = [row[0] for row in c.numeric] if c.numeric else [""] * len(c.symbolic)
    if len(c.symbolic) == 1 and not names:
        return [Line("", c.symbolic[0][0], numbers[0])]
    return [Line(f"  {name}", row[0], n) for name, row, n in zip(names, c.symbolic, numbers)]


def matrix_lines(c: Cells, form: str) -> list[Line]:
    """A matrix in one of the three forms (see the module docstring)."""
    lines = [Line("", *c.factor)] if c.factor else []
    if form == ENTRIES:
        return lines + [Line(f"  [{i + 1},{j + 1}]", x, c.numeric[i][j] if c.numeric else "")
                        for i, row in enumerate(c.symbolic) for j, x in enumerate(row)]
    symbolic, numeric = c.rows()
    if form == BESIDE:
        return lines + [Line(f"  row {i + 1}", s, numeric[i] if numeric else "") for i, s in enumerate(symbolic)]
    lines += [Line(f"  row {i + 1}", s) for i, s in enumerate(symbolic)]
    return lines + [Line("  value" if i == 0 else "", n) for i, n in enumerate(numeric)]


@dataclass(frozen=True)
class Widths:
    """The decided widths: the name, symbolic and numeric columns (numeric 0: no such column)."""

    name: int
    symbolic: int
    numeric: int
    form: str                 # the form of matrices that fit: BESIDE or BELOW


def _widest(cells) -> int:
    return max((cell_len(c) for c in cells), default=0)


def decide(all_cells: Sequence[Cells], width: int, numeric: bool, names: Sequence[str]) -> Widths:
    """The column widths for steps of these cells in a table ``width`` characters wide;
    ``names``: every step's label and its vectors' entry names."""
    matrices = [c for c in all_cells if c.is_matrix]
    names = [n for n in names if cell_len(n) <= LABEL_WIDTH]
    scalars = [n for c in all_cells for row in c.numeric or () for n in row]
    scalars += [c.factor[1] for c in all_cells if c.factor]
    for c in matrices:
        names += [f"  [{len(c.symbolic)},{len(c.symbolic[0])}]", f"  row {len(c.symbolic)}", "  value"]
    name = _widest(names)
    columns = 3 if numeric else 2
    rows = [c.rows() for c in matrices]
    if numeric and matrices:
        wide = max(_widest(scalars), max(_widest(n) for _, n in rows))
        beside = width - name - wide - overhead(columns)
        if beside >= MIN_SYMBOLIC and all(_widest(sym) <= beside for sym, _ in rows):
            return Widths(name, beside, wide, BESIDE)
    digits = _widest(scalars) if numeric else 0
    symbolic = max(width - name - digits - overhead(columns), MIN_SYMBOLIC)
    return Widths(name, symbolic, digits, BELOW if numeric else BESIDE)


def form_of(c: Cells, widths: Widths) -> str:
    """The form a matrix takes in a table of these widths."""
    symbolic, numeric = c.rows()
    if widths.form == BESIDE and _widest(symbolic) <= widths.symbolic:
        return BESIDE
    if _widest(symbolic) <= widths.symbolic and _widest(numeric) <= widths.symbolic:
        return BELOW if numeric else BESIDE
    return ENTRIES
