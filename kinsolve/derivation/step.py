r"""Steps and derivations: what was computed, from what, by which formula -- and its values.

A :class:`Step` records *what* it is -- its quantity, the frame it is expressed in and the
frame (pair) or joint it belongs to, the formula it applied (a
:class:`~kinsolve.model.formulas.Recursion`), the names of the steps it was computed from and
the constants the formula used -- and its symbolic value with, where the configuration is
known, the numeric value computed from that same expression, so the symbolic and the numeric
answer cannot disagree.  Labels, formulas and notes are worded by the notation layer
(:mod:`kinsolve.present.labels`); nothing here is text for a reader.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Mapping

import sympy
from sympy import ImmutableMatrix

from ..model.formulas import Recursion
from ..symbolic.constants import has_named_values
from ..symbolic.evaluation import Evaluation, value_at
from ..symbolic.intermediates import intermediates_in
from ..model.tasks import Method
from .ids import Note, Quantity

Operands = tuple[tuple[str, ImmutableMatrix], ...]
Numbers = tuple[tuple[float | None, ...], ...]


@dataclass(frozen=True)
class Factored:
    """A matrix written as a scalar times a matrix, ``factor · matrix``, with both values."""

    factor: sympy.Expr
    matrix: ImmutableMatrix
    factor_value: float | None = None
    matrix_value: Numbers | None = None


@dataclass(frozen=True)
class Product:
    """A scalar as ``coefficient`` times its ``factors`` (each with its multiplicity)."""

    coefficient: sympy.Expr
    factors: tuple[tuple[sympy.Expr, int], ...]

    @property
    def expression(self) -> sympy.Expr:
        """The product, unevaluated (the factors as found)."""
        if not self.factors:
            return self.coefficient
        return sympy.Mul(self.coefficient, *(f ** m for f, m in self.factors), evaluate=False)


@dataclass(frozen=True)
class Step:
    """One named quantity: ``expression`` is always a matrix (a column for a vector, 1x1 for a scalar).

    ``frame`` is the frame the quantity is expressed in (its superscript), ``of`` the frame,
    frame pair ``(i, j)`` or joint it belongs to (its subscript), ``chain`` the frames a
    product of transforms runs through.  ``recursion`` is the formula applied (None: given),
    ``inputs`` the steps it read, ``operands`` the constants it used: applying
    :data:`kinsolve.kinematics.recursions.RECURSIONS` ``[recursion]`` to the inputs' values and
    the operands gives the step again.
    """

    name: str
    quantity: Quantity
    expression: ImmutableMatrix
    value: Numbers | None = None
    frame: int | None = None
    of: int | tuple[int, int] | None = None
    recursion: Recursion | None = None
    inputs: tuple[str, ...] = ()
    operands: Operands = ()
    chain: tuple[int, ...] = ()
    method: Method | None = None          # the Jacobian method whose steps these are
    components: tuple[str, ...] = ()      # names of a vector's entries (joint numbers, rows), or a J's rows
    note: Note | None = None
    secondary: bool = False               # a result also shown among the steps (shown once)
    same_as: str = ""                     # a result that is another result under a second name
    factored: Factored | Product | None = None   # the same value as c·N, or as a product of factors

    @property
    def is_scalar(self) -> bool:
        return self.expression.shape == (1, 1)

    def operand(self, name: str) -> ImmutableMatrix:
        return dict(self.operands)[name]


@dataclass(frozen=True)
class Named:
    r"""An intermediate $u_k$ the derivation's expressions use: the symbol (its ``definition``
    in joint variables, atoms and earlier $u$'s) and its value at the configuration."""

    symbol: sympy.Symbol            # kinsolve.symbolic.intermediates.Intermediate
    value: float | None = None

    @property
    def definition(self) -> sympy.Expr:
        return self.symbol.definition


@dataclass(frozen=True)
class Derivation:
    """The whole worked solution of one task on one robot.

    ``result`` is the task's typed result (:mod:`kinsolve.derivation.results`); ``notes``
    and ``failures`` are coded (:class:`~kinsolve.derivation.ids.Note`); a failure makes
    the command fail (exit status 1).
    """

    task: str
    title: str
    robot: object  # kinsolve.model.robot.Robot (kept loose: a derivation only carries it)
    steps: tuple[Step, ...]
    result: object  # the task's result dataclass (kinsolve.derivation.results)
    values: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    notes: tuple[Note, ...] = ()
    failures: tuple[Note, ...] = ()
    intermediates: tuple[Named, ...] = ()     # every u_k the steps and results use, by number

    @property
    def results(self) -> tuple[Step, ...]:
        """The result's quantities, in order."""
        return self.result.steps() if self.result is not None else ()

    def quantity(self, name: str) -> Step | None:
        """A result quantity by name, else a step by name (the last one of that name)."""
        for item in self.results:
            if item.name == name:
                return item
        for item in reversed(self.steps):
            if item.name == name:
                return item
        return None

    def names(self) -> tuple[str, ...]:
        seen = dict.fromkeys([r.name for r in self.results] + [s.name for s in self.steps])
        return tuple(seen)

    def computed(self) -> tuple[Step, ...]:
        """Every quantity in the order it was computed: the steps, then the result's quantities."""
        return self.steps + self.results

    def __post_init__(self) -> None:
        clash = self.clashes()
        if clash:
            name, first, second = clash[0]
            raise ValueError(f"two quantities of one derivation are named {name!r}: {first.quantity.name} in frame "
                             f"{first.frame} and {second.quantity.name} in frame {second.frame}")
        for step, found in zip(self.computed(), self.sources()):
            unknown = [name for name, k in zip(step.inputs, found) if k is None]
            if unknown:
                raise ValueError(f"step {step.name!r} reads {', '.join(map(repr, unknown))}, which no step before "
                                 "it computes")
            if step.inputs and step.recursion is None:
                raise ValueError(f"step {step.name!r} reads {step.inputs} by no formula")

    def clashes(self) -> tuple[tuple[str, Step, Step], ...]:
        """Every name that two different quantities share, with both (none in a derivation that could be
        built: a name means one quantity).  A result that is a step again -- the same quantity in the
        same frame with the same value, such as ``det`` -- is one quantity with one name.

        >>> z, one = ImmutableMatrix([0]), ImmutableMatrix([1])
        >>> Derivation("t", "t", None, (Step("a", Quantity.F, z), Step("a", Quantity.F, z)), None).steps[0].name
        'a'
        >>> Derivation("t", "t", None, (Step("a", Quantity.F, z), Step("a", Quantity.F, one)), None)
        Traceback (most recent call last):
        ValueError: two quantities of one derivation are named 'a': F in frame None and F in frame None
        """
        first: dict[str, Step] = {}
        found = []
        for step in self.computed():
            seen = first.setdefault(step.name, step)
            if not same_quantity(seen, step):
                found.append((step.name, seen, step))
        return tuple(found)

    def sources(self) -> tuple[tuple[int | None, ...], ...]:
        """The step graph: for each quantity of :meth:`computed`, the positions there of its
        inputs -- each input the last quantity of its name computed before it (a derivation whose
        step reads a name nothing before it has cannot be built).

        >>> z, same = ImmutableMatrix([0]), Recursion.SAME
        >>> a, b = Step("a", Quantity.F, z), Step("b", Quantity.F, z, recursion=same, inputs=("a",))
        >>> Derivation("t", "t", None, (a, b, Step("a", Quantity.F, z, recursion=same, inputs=("b",))), None).sources()
        ((), (0,), (1,))
        >>> Derivation("t", "t", None, (a, Step("b", Quantity.F, z, recursion=same, inputs=("c",))), None)
        Traceback (most recent call last):
        ValueError: step 'b' reads 'c', which no step before it computes
        """
        last: dict[str, int] = {}
        found = []
        for k, step in enumerate(self.computed()):
            found.append(tuple(last.get(name) for name in step.inputs))
            last[step.name] = k
        return tuple(found)

    def position(self, name: str) -> int | None:
        """Where in :meth:`computed` the quantity :meth:`quantity` gives for ``name`` is."""
        found = self.quantity(name)
        return next((k for k, step in enumerate(self.computed()) if step is found), None)


def same_quantity(a: Step, b: Step) -> bool:
    """Whether two steps are one quantity: the same object, or the same quantity, frame, subject and value."""
    return a is b or (a.quantity, a.frame, a.of, a.expression) == (b.quantity, b.frame, b.of, b.expression)


def as_matrix(value) -> ImmutableMatrix:
    """A scalar, vector or matrix as an ImmutableMatrix (scalars become 1x1)."""
    if isinstance(value, sympy.MatrixBase):
        return ImmutableMatrix(value)
    if isinstance(value, (list, tuple)):
        return ImmutableMatrix(value)
    return ImmutableMatrix([[sympy.sympify(value)]])


def evaluate(expression: ImmutableMatrix, values: Mapping[sympy.Symbol, sympy.Expr]) -> Numbers | None:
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
            if values and has_named_values(entry):    # constant angles, u's (by their definitions): 40 digits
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


def make_step(name: str, quantity: Quantity, expression, values: Mapping | None, *,
              operands: Iterable[tuple[str, object]] = (), factored=None, **fields) -> Step:
    """Build a step, computing its numeric value from ``expression`` at ``values``.

    ``operands`` are (name, constant) pairs (each made a matrix); ``factored`` is (c, N) with
    ``expression`` = c·N, the form to show it in, or a :class:`Product`; the other keyword
    arguments are :class:`Step` fields.
    """
    matrix = as_matrix(expression)
    values = values or {}
    if isinstance(factored, tuple):
        factor, inner = factored
        value = evaluate(as_matrix(factor), values)
        factored = Factored(factor, ImmutableMatrix(inner), value[0][0] if value else None, evaluate(inner, values))
    return Step(name, quantity, matrix, evaluate(matrix, values),
                operands=tuple((k, as_matrix(v)) for k, v in operands), factored=factored, **fields)


def named_intermediates(derivation: Derivation) -> tuple[Named, ...]:
    """The intermediates a derivation's steps, results and operands use (through definitions
    too), each with its value at the derivation's configuration."""
    exprs = [e for step in derivation.computed() for e in step.expression]
    exprs += [e for step in derivation.computed() for _, M in step.operands for e in M]
    for step in derivation.computed():
        if isinstance(step.factored, Factored):
            exprs += [step.factored.factor, *step.factored.matrix]
    values = Evaluation(derivation.values)          # each u_k evaluated once, however many use it
    return tuple(Named(u, value_at(u, values) if values else None) for u in intermediates_in(exprs))


def flat(values: Iterable) -> list:
    """Rows of a column vector flattened to a list (matrices keep their rows)."""
    rows = [list(r) for r in values]
    if rows and all(len(r) == 1 for r in rows):
        return [r[0] for r in rows]
    return rows
