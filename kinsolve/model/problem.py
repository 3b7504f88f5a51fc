"""A validated exercise problem: the robot, the task and its spec, the configuration and the answer key."""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy
from sympy import ImmutableMatrix

from .joints import JointSymbol
from .robot import Robot


@dataclass(frozen=True)
class Wrench:
    """A force and a moment at the origin of ``frame``, both expressed in that frame."""

    frame: int
    force: ImmutableMatrix
    moment: ImmutableMatrix


@dataclass(frozen=True)
class Tool:
    """A tool frame fixed to frame ``frame``: its origin ``position`` and ``rotation`` in that frame."""

    frame: int
    position: ImmutableMatrix
    rotation: ImmutableMatrix = field(default_factory=lambda: ImmutableMatrix.eye(3))

    @property
    def T(self) -> ImmutableMatrix:
        r"""${}^{k}T_{tool}$ as a 4x4 homogeneous matrix."""
        top = sympy.Matrix(self.rotation).row_join(sympy.Matrix(self.position))
        return ImmutableMatrix(top.col_join(sympy.Matrix([[0, 0, 0, 1]])))


@dataclass(frozen=True)
class Expected:
    """One answer-key item: the quantity's name and the expected value (exact expressions)."""

    name: str
    value: ImmutableMatrix
    field: str
    line: int | None = None


@dataclass(frozen=True)
class Tolerance:
    r"""How close two numbers must be: $|a - b| \le \max(relative\cdot\max(|a|, |b|), absolute)$.

    One default for answer keys and grading (``docs/grading.md``, *Checking*): three
    significant digits, and values below 10^-6 count as zero.
    """

    relative: float = 1e-3
    absolute: float = 1e-6


DEFAULT_TOLERANCE = Tolerance()


@dataclass(frozen=True)
class RobotOrigin:
    """Where a problem's robot was found: ``kind`` is ``inline`` (in the problem file), ``nearby`` (a
    robots.yaml in the problem's folder or above it), ``option`` (``--robots FILE``), ``environment``
    (``KINSOLVE_ROBOTS``) or ``bundled`` (the library that ships with kinsolve); ``file`` the file read."""

    kind: str = "inline"
    file: str = ""


@dataclass(frozen=True)
class Document:
    """The file a problem comes from, as a document: its title, its preface (``description:``) and its
    source.  A file of several parts (``tasks:``) is a sheet whose own title and preface are not any
    part's."""

    title: str = ""
    description: str = ""
    source: str = ""


@dataclass(frozen=True)
class Problem:
    """Everything a solver needs, validated; ``values`` substitutes configuration and parameters.

    ``spec`` is what the task asks (:mod:`kinsolve.model.tasks`: a ``StaticsSpec`` for
    ``statics`` ...); the task registry pairs ``task`` with its spec type.  A problem without
    one carries only the robot and the values (enough to draw random points for it); the loader
    and :func:`kinsolve.solvers.registry.make_problem` always give one.
    """

    title: str
    path: str
    robot: Robot
    task: str
    spec: object = None               # the task's spec (kinsolve.model.tasks)
    configuration: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    parameters: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    symbols: tuple[sympy.Symbol, ...] = ()
    expected: tuple[Expected, ...] = ()
    tolerance: Tolerance = Tolerance()
    source: str = ""
    description: str = ""             # the problem's statement beyond its task, plain text (description:)
    part: str = ""
    robot_origin: RobotOrigin = RobotOrigin()
    picture: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()   # joint values the pictures show (picture:)
    changed: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()   # values set in place of the file's (--set)
    document: Document = Document()   # the file's own title and preface (a sheet's, for its parts)
    own_title: bool = True            # the title is the part's own (not only the sheet's, shared)

    def __post_init__(self) -> None:
        # joint values keyed by plain symbols (``sympy.Symbol("theta1")`` in code) are the joints' own
        if not (self.configuration or self.picture):
            return
        named = {q.name: q for q in self.robot.joint_variables}
        for table in ("configuration", "picture"):
            pairs = getattr(self, table)
            adopted = tuple((q if isinstance(q, JointSymbol) else named.get(q.name, q), v) for q, v in pairs)
            if any(a is not q for (a, _), (q, _) in zip(adopted, pairs)):
                object.__setattr__(self, table, adopted)

    @property
    def values(self) -> dict[sympy.Symbol, sympy.Expr]:
        """Numeric values to substitute: the robot's constant angles and parameters, the problem's,
        the configuration."""
        values = self.robot.constant_values
        values.update(self.robot.parameters)
        values.update(self.parameters)
        values.update(self.configuration)
        return values

    @property
    def has_configuration(self) -> bool:
        return bool(self.configuration)

    @property
    def joint_order(self) -> int:
        """How far its task's expressions reach into the joints' symbols (the spec's ``joint_order``:
        0 the variables, 1 the rates too, 2 the accelerations too); 1 without a spec."""
        return self.spec.joint_order if self.spec is not None else 1
