"""The unit of every entry a presenter shows, where the robot or problem names its units (``units:``).

One place decides what a quantity is measured in (:class:`kinsolve.model.units.Units`): a force
in N, a moment in N·m, an angular velocity in rad/s, a linear velocity in m/s, a point in m; τ
and q̇ joint by joint (N·m or N, rad/s or m/s, by the joint's kind); a twist or a wanted Cartesian
velocity row by row.  Matrices whose entries mix kinds (a Jacobian, a transform, a determinant)
carry none.  The terminal, the reports and JSON write these strings; nothing is converted.
"""
from __future__ import annotations

from ..derivation import Quantity, Step
from ..model.robot import Joint

__all__ = ["entry_units", "joint_units", "symbol_unit", "unit_latex", "suffix"]

_VECTOR = {Quantity.F: "force", Quantity.F_Z: "force", Quantity.N: "moment", Quantity.N_Z: "moment",
           Quantity.OMEGA: "angular_velocity", Quantity.V: "velocity", Quantity.P: "length",
           Quantity.POINT: "length", Quantity.F_INERTIAL: "force", Quantity.N_INERTIAL: "moment",
           Quantity.WEIGHT: "force"}


def joint_units(robot, load: bool) -> tuple[str, ...]:
    """Per movable joint: its load's unit (``load``: N·m or N) or its rate's (rad/s or m/s)."""
    u = robot.units
    return tuple((u.moment if load else u.angular_velocity) if link.joint is Joint.REVOLUTE
                 else (u.force if load else u.velocity) for link in robot.joints)


def symbol_unit(robot, symbol) -> str | None:
    """The unit of a joint variable or a parameter of the robot: a length where it stands in a row's
    ``d`` or ``a``, rad in ``theta`` or ``alpha`` (None: no units named, or neither)."""
    units = getattr(robot, "units", None)
    if units is None:
        return None
    for row in robot.rows:
        if symbol in row.d.free_symbols or symbol in row.a.free_symbols:
            return units.length
        if symbol in row.theta.free_symbols or symbol in row.alpha.free_symbols:
            return units.angle
    return None


def _row_unit(units, row: str) -> str:
    return units.velocity if row.startswith("v") else units.angular_velocity


def entry_units(step: Step, robot) -> tuple[str, ...] | None:
    """The unit of each entry of ``step`` (row by row), or None: no units named, or entries of mixed kinds."""
    units = getattr(robot, "units", None)
    if units is None:
        return None
    size = len(step.expression)
    if step.quantity in _VECTOR:
        return (getattr(units, _VECTOR[step.quantity]),) * size
    if step.quantity in (Quantity.TAU, Quantity.GRAVITY_TORQUES, Quantity.JOINT_RATES):
        per_joint = joint_units(robot, step.quantity is not Quantity.JOINT_RATES)
        if isinstance(step.of, int) and size == 1:                      # τⱼ of one joint
            index = [link.index for link in robot.joints].index(step.of)
            return (per_joint[index],)
        return per_joint if len(per_joint) == size else None
    if step.quantity in (Quantity.TWIST, Quantity.TWIST_RATE) and len(step.components) == size:
        return tuple(_row_unit(units, r) for r in step.components)
    if step.quantity is Quantity.TWIST and size == 6:
        return (units.velocity,) * 3 + (units.angular_velocity,) * 3
    if step.quantity is Quantity.WRENCH and size == 6:
        return (units.force,) * 3 + (units.moment,) * 3
    return None


def suffix(unit: str | None) -> str:
    """`` N·m`` after a number, or nothing."""
    return f" {unit}" if unit else ""


def unit_latex(unit: str) -> str:
    r"""A unit in LaTeX, upright: ``\mathrm{N\,m}``, ``\mathrm{m/s}``.

    >>> unit_latex("N·m"), unit_latex("rad/s")
    ('\\mathrm{N\\,m}', '\\mathrm{rad/s}')
    """
    return r"\mathrm{" + unit.replace("·", r"\,") + "}"
