r"""The result of each task, typed: one frozen dataclass per task.

A result's quantities are :class:`~kinsolve.derivation.step.Step` fields (or tuples of
them, or None where the task did not ask for them); its other fields are plain data (frame
numbers, row names, numbers, :class:`Singularity` records).  :meth:`Result.steps` lists the
quantities in order -- what ``--json`` writes under ``result`` first, before the data fields.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import sympy

from ..model.formulas import Identifier
from ..model.tasks import Method
from .step import Product, Step


class Result:
    """What every typed result offers."""

    def steps(self) -> tuple[Step, ...]:
        """Its quantities, in field order (tuples of steps unpacked, absent ones left out)."""
        out: list[Step] = []
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, Step):
                out.append(value)
            elif isinstance(value, tuple) and value and all(isinstance(v, Step) for v in value):
                out.extend(value)
        return tuple(out)


@dataclass(frozen=True)
class FkResult(Result):
    T: Step             # ⁰Tₙ
    position: Step      # ⁰Pₙ


@dataclass(frozen=True)
class StaticsResult(Result):
    tau: Step                            # one torque (or force) per movable joint
    tool_force: Step | None = None       # the wrench at the tool point, in the tool frame
    tool_moment: Step | None = None
    tool_force_z: Step | None = None
    tool_moment_z: Step | None = None


@dataclass(frozen=True)
class DynamicsResult(Result):
    tau: Step                            # one torque (or force) per movable joint: inverse dynamics
    gravity: tuple = ()                  # the acceleration of gravity in frame 0, as used (exact entries)


@dataclass(frozen=True)
class EquationsOfMotionResult(Result):
    M: Step                              # the mass matrix M(q)
    C: Step                              # the Christoffel C(q, q̇): Ṁ − 2C skew-symmetric
    g: Step                              # the gravity torques g(q)
    ddq: Step | None = None              # forward dynamics q̈ at the given torques (numbers)
    gravity: tuple = ()                  # the acceleration of gravity in frame 0, as used (exact entries)


@dataclass(frozen=True)
class VelocityResult(Result):
    omega: Step         # the end point's twist in ``frame``
    omega_0: Step       # and in the base
    v: Step
    v_0: Step
    frame: int


@dataclass(frozen=True)
class JacobianResult(Result):
    J: Step
    by_method: tuple[Step, ...]          # J_velocity, J_force, J_geometric (with several methods)
    frame: int
    methods: tuple[Method, ...]
    methods_agree: bool | None = None    # None with one method


@dataclass(frozen=True)
class Conditioning:
    """Numbers that tell how close a numeric Jacobian is to losing rank."""

    rank: int
    sigma_min: float
    sigma_max: float
    condition_number: float | None     # None when singular (infinite)
    manipulability: float              # Yoshikawa: sqrt(det(J J^T)), or sqrt(det(J^T J)) for tall J
    det_value: float | None            # square J only
    near_singular: bool
    sigma_min_direction: tuple[float, ...] = ()   # the unit row-space direction of sigma_min: lost when singular


class SingularKind(Identifier):
    BOUNDARY = "boundary"     # a fold of the workspace: the arm stretched or folded
    INTERIOR = "interior"     # singular inside the workspace
    UNKNOWN = "unknown"       # no configuration found on the set to classify


@dataclass(frozen=True)
class Singularity:
    r"""One singular set: where ``factor`` of the rank measure vanishes -- at ``fixed``
    (joint, value) when it has a closed form -- its kind, the shape of a boundary one
    (``stretched``, ``folded`` or ``""``), the lost direction (in the result's frame) and
    whether $\sigma_{min} < 10^{-9}$ was confirmed there.

    ``at`` is the configuration (every joint, exact or a computed float) the numbers of the lost
    direction belong to: the problem's own, completed with the set's joint value, or else the point
    of the set the analysis used (``chosen``) -- with ``drawn`` the lengths it drew for them where the
    problem gives none; empty where there are no numbers. ``real_where`` ($r$): a closed form
    $\cos q = r$ or $\sin q = r$ of lengths without values, real only where $|r| \le 1$."""

    factor: sympy.Expr
    fixed: tuple[tuple[sympy.Symbol, sympy.Expr], ...]
    kind: SingularKind
    shape: str
    lost_direction: tuple[sympy.Expr, ...]
    verified: bool
    at: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    chosen: bool = False
    drawn: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    real_where: sympy.Expr | None = None


@dataclass(frozen=True)
class Unreal:
    r"""Why a factor $A + B\cos q$ (or $\sin q$) has no real zero: it needs ``trig`` $= r$ =
    ``ratio``, which is ``value`` with the given lengths, $|r| > 1$."""

    trig: sympy.Expr
    ratio: sympy.Expr
    value: float


@dataclass(frozen=True)
class NoZero:
    r"""A factor of the rank measure that no configuration makes zero: over every turn of its
    joints $|f| \ge$ ``lower_bound`` (proved from a grid and a bound of its slope,
    :mod:`kinsolve.kinematics.zeros`, or exactly: ``unreal``), and $|f|$ = ``smallest`` somewhere."""

    factor: sympy.Expr
    lower_bound: float
    smallest: float
    unreal: Unreal | None = None


@dataclass(frozen=True)
class SingularityResult(Result):
    det: Step | None                       # the rank measure (None: too large to derive, see the notes)
    lost_directions: tuple[Step, ...]      # singularity_1, ...: one per singular set
    frame: int                             # the frame of the lost directions
    measure_frame: int                     # the frame the rank measure was computed in
    rows: tuple[str, ...]
    factors: Product | None                # None with det
    singularities: tuple[Singularity, ...]
    conditioning: Conditioning | None = None   # at the configuration, when it is numeric
    never_zero: tuple[NoZero, ...] = ()        # factors of the measure without a real zero: no singular set


class InverseMethod(Identifier):
    INVERSE = "inverse"
    LEAST_SQUARES = "least squares"
    MINIMUM_NORM = "minimum norm"
    DAMPED = "damped least squares"


@dataclass(frozen=True)
class InverseResult(Result):
    joint_rates: Step
    frame: int
    rows: tuple[str, ...]
    method: InverseMethod
    residual: float | None
