r"""What each task is asked: one frozen dataclass per task (its *spec*), with the fields it reads.

A :class:`~kinsolve.model.problem.Problem` holds the robot, the configuration and the answer
key, and the spec of its task.  The task registry (:mod:`kinsolve.tasks`) ties each
spec type to its task's solver and result type; the loader reads a problem file's task fields
into the spec (a field without a default is required).  Each spec type says how far its task's
expressions reach into the joints' symbols, ``joint_order``: 0 the joint variables only (no
rates), 1 their rates too, 2 their accelerations too -- the names a problem file, an answer key
and a submission of the task may use (:class:`~kinsolve.model.joints.JointSymbol`).

>>> JacobianSpec().frame is None, [str(m) for m in JacobianSpec().methods]
(True, ['velocity', 'force', 'geometric'])
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import ClassVar

from sympy import ImmutableMatrix

from .formulas import Identifier
from .problem import Tool, Wrench

TASK_ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")   # the rows of a Jacobian and of a twist, in order
FORCE_METHOD_SYMBOLS = ("F1", "F2", "F3", "N1", "N2", "N3")   # the force method's wrench (F; N)
DEFAULT_THRESHOLD = 1e-2          # near-singular when sigma_min <= threshold * sigma_max


class Method(Identifier):
    """A way to the Jacobian: propagated velocities, propagated forces, or the forward kinematics."""

    VELOCITY = "velocity"
    FORCE = "force"
    GEOMETRIC = "geometric"


@dataclass(frozen=True)
class FkSpec:
    """Forward kinematics: nothing to choose."""

    joint_order: ClassVar[int] = 0


@dataclass(frozen=True)
class StaticsSpec:
    """Propagate ``wrench`` (at the origin of its frame) to the base; ``tool``: the wrench also at a tool point."""

    joint_order: ClassVar[int] = 0

    wrench: Wrench
    tool: Tool | None = None
    gravity: ImmutableMatrix | None = None    # with the links' masses: their weights too (gravity load)


@dataclass(frozen=True)
class VelocitySpec:
    r"""Propagate the joint rates outward; the end twist in ``frame`` (None: the end frame) and the base.

    ``joint_velocities`` gives rates numbers (rate symbol -> value); ``base_velocity`` is
    $({}^0\omega_0, {}^0v_0)$ of a moving base.
    """

    joint_order: ClassVar[int] = 1

    frame: int | None = None
    joint_velocities: tuple[tuple[object, object], ...] = ()
    base_velocity: tuple[ImmutableMatrix, ImmutableMatrix] | None = None
    tool: Tool | None = None


@dataclass(frozen=True)
class DynamicsSpec:
    r"""Inverse dynamics by Newton–Euler: the joint torques at the configuration, ``joint_velocities``
    and ``joint_accelerations`` (symbols where not given), under ``gravity`` (frame 0; None: $(0, 0, -g)$),
    with the end ``wrench`` (at the last frame; None: none)."""

    joint_order: ClassVar[int] = 2
    default_gravity: ClassVar[bool] = True     # no gravity given: (0, 0, -g) (statics: none)

    joint_velocities: tuple[tuple[object, object], ...] = ()
    joint_accelerations: tuple[tuple[object, object], ...] = ()
    gravity: ImmutableMatrix | None = None
    wrench: Wrench | None = None


@dataclass(frozen=True)
class EquationsOfMotionSpec:
    r"""$\tau = M(q)\ddot q + C(q, \dot q)\dot q + g(q)$ from the Newton–Euler torques, under ``gravity``
    (frame 0; None: $(0, 0, -g)$); the numbers at the configuration and ``joint_velocities``; with
    ``joint_torques`` (one per joint, numbers) the forward dynamics $\ddot q = M^{-1}(\tau - C\dot q - g - \tau_f)$."""

    joint_order: ClassVar[int] = 2
    default_gravity: ClassVar[bool] = True

    joint_velocities: tuple[tuple[object, object], ...] = ()
    gravity: ImmutableMatrix | None = None
    joint_torques: ImmutableMatrix | None = None


@dataclass(frozen=True)
class JacobianSpec:
    r"""${}^mJ$ with ``frame`` $m$ (None: the base) by ``method`` (None: all three, which must
    agree); ``rows`` and ``threshold`` are those of the ``--samples`` survey."""

    joint_order: ClassVar[int] = 1

    frame: int | None = None
    method: Method | None = None
    tool: Tool | None = None
    rows: tuple[str, ...] | None = None
    threshold: float = DEFAULT_THRESHOLD

    @property
    def methods(self) -> tuple[Method, ...]:
        return tuple(Method) if self.method is None else (self.method,)


@dataclass(frozen=True)
class SingularitySpec:
    """Singularities on ``rows`` (None: automatic) with lost directions in ``frame`` (None: the base)."""

    joint_order: ClassVar[int] = 1

    frame: int | None = None
    rows: tuple[str, ...] | None = None
    threshold: float = DEFAULT_THRESHOLD
    tool: Tool | None = None


@dataclass(frozen=True)
class InverseSpec:
    """Joint rates for ``cartesian_velocity`` on ``rows``; ``damping``: the damped least-squares
    $\\lambda$ (None: chosen)."""

    joint_order: ClassVar[int] = 1

    cartesian_velocity: ImmutableMatrix
    frame: int | None = None
    rows: tuple[str, ...] | None = None
    threshold: float = DEFAULT_THRESHOLD
    damping: float | None = None
    tool: Tool | None = None


def field_names(spec_type: type) -> tuple[str, ...]:
    """The fields of a spec type, in order.

    >>> field_names(StaticsSpec)
    ('wrench', 'tool', 'gravity')
    """
    return tuple(f.name for f in fields(spec_type))


def required_fields(spec_type: type) -> tuple[str, ...]:
    """The fields a problem of this task cannot do without (those without a default).

    >>> required_fields(InverseSpec), required_fields(VelocitySpec)
    (('cartesian_velocity',), ())
    """
    from dataclasses import MISSING
    return tuple(f.name for f in fields(spec_type) if f.default is MISSING and f.default_factory is MISSING)
