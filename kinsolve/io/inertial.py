"""A DH row's inertial fields -> :class:`~kinsolve.model.inertia.LinkInertia`, validated.

The fields (all optional; docs/formats.md): ``mass``, ``com`` (3 entries, frame i's
coordinates), ``inertia`` (a 3x3 symmetric matrix or ``{xx, yy, zz, xy, yz, xz}``: the tensor
about the centre of mass in frame i's axes, its own entries, so ``xy`` = −∫xy dm), and on a
joint's row ``motor_inertia``, ``gear_ratio``, ``friction: {viscous, coulomb}`` (``coulomb`` one
value, or ``[Tc+, Tc-]`` for the two directions).  Every entry is an exact expression or a
symbol, parsed by the whitelist parser; a symbol becomes a parameter of the robot (``m1``,
``I1zz``).  A physically impossible tensor is not refused here: the derivations say so.
"""
from __future__ import annotations

import sympy
from sympy import ImmutableMatrix

from .expressions import RESERVED_NAMES
from .fields import expression, identifiers_of
from ..model.inertia import TENSOR_ENTRIES, LinkInertia, tensor
from ..model.joints import is_angle_name
from .yamlsource import Node
from ..symbolic.normal import is_zero

INERTIAL_FIELDS = ("mass", "com", "inertia", "motor_inertia", "gear_ratio", "friction")
DRIVE_FIELDS = ("motor_inertia", "gear_ratio", "friction")


class _Names:
    """Parses a row's inertial entries: a new identifier becomes a robot parameter, a joint's name is refused."""

    def __init__(self, parameter_names: dict, joints: frozenset, index: int):
        self.parameters, self.joints, self.index = parameter_names, joints, index

    def __call__(self, node: Node) -> sympy.Expr:
        for ident in identifiers_of(node):
            if ident in self.parameters or ident in RESERVED_NAMES:
                continue
            if ident in self.joints or is_angle_name(ident):
                raise node.error(f"{ident!r} is a joint's name: a link's inertial parameters are constants "
                                 f"(numbers or parameter symbols such as m{self.index}, I{self.index}zz)")
            self.parameters[ident] = sympy.Symbol(ident)
        return expression(node, self.parameters)


def _non_negative(node: Node, value: sympy.Expr, what: str) -> sympy.Expr:
    if value.is_number and value < 0:
        raise node.error(f"{what} must not be negative, got {sympy.sstr(value)}")
    return value


def _vector(node: Node, read: _Names) -> ImmutableMatrix:
    items = node.items(3, what="the centre of mass [x, y, z] (in the row's frame), a list")
    return ImmutableMatrix([read(child) for child in items])


def _tensor(node: Node, read: _Names) -> ImmutableMatrix:
    """A 3x3 symmetric matrix, or the mapping of its six entries (xx, yy, zz required)."""
    if isinstance(node.value, dict):
        fields = node.mapping(required=("xx", "yy", "zz"), optional=TENSOR_ENTRIES,
                              what="the inertia tensor {xx, yy, zz, xy, yz, xz} about the centre of mass")
        values = {k: read(v) for k, v in fields.items()}
        for k in ("xx", "yy", "zz"):
            _non_negative(fields[k], values[k], f"the moment of inertia {k}")
        return tensor(**values)
    rows = node.items(3, what="the inertia tensor: a 3x3 matrix [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]] "
                              "or a mapping {xx, yy, zz, xy, yz, xz}")
    matrix = ImmutableMatrix([[read(c) for c in r.items(3, what="a row of the 3x3 inertia tensor")] for r in rows])
    for i, j in ((0, 1), (1, 2), (0, 2)):
        if not is_zero(matrix[i, j] - matrix[j, i]):
            raise node.error(f"the inertia tensor must be symmetric: entry ({i + 1}, {j + 1}) is "
                             f"{sympy.sstr(matrix[i, j])} but ({j + 1}, {i + 1}) is {sympy.sstr(matrix[j, i])}")
    for i in range(3):
        _non_negative(rows[i], matrix[i, i], f"the moment of inertia on the diagonal (row {i + 1})")
    return matrix


def _coulomb(node: Node, read: _Names) -> tuple[sympy.Expr, sympy.Expr]:
    if isinstance(node.value, list):
        plus, minus = (read(c) for c in node.items(2, what="the Coulomb friction [Tc+, Tc-] of the two directions"))
        return plus, minus
    value = _non_negative(node, read(node), "the Coulomb friction (one value for both directions)")
    return value, -value


def link_inertia(fields: dict, index: int, movable: bool, parameter_names: dict,
                 joints: frozenset) -> LinkInertia | None:
    """The row's :class:`LinkInertia` from its fields (``fields``: key -> node of the row's mapping),
    or None when it gives none; ``joints``: every joint symbol's name, which no entry may use."""
    given = {k: fields[k] for k in INERTIAL_FIELDS if k in fields}
    if not given:
        return None
    read = _Names(parameter_names, joints, index)
    for key in DRIVE_FIELDS:
        if key in given and not movable:
            raise given[key].error(f"row {index} is fixed: it has no joint, so no {key.replace('_', ' ')}; "
                                   "give it on a revolute or prismatic row")
    values: dict = {}
    if "mass" in given:
        values["mass"] = _non_negative(given["mass"], read(given["mass"]), "the mass")
    else:
        values["mass"] = sympy.Integer(0)
    if "com" in given:
        values["com"] = _vector(given["com"], read)
    if "inertia" in given:
        values["inertia"] = _tensor(given["inertia"], read)
    if "motor_inertia" in given:
        values["motor_inertia"] = _non_negative(given["motor_inertia"], read(given["motor_inertia"]),
                                                "the motor inertia")
    if "gear_ratio" in given:
        ratio = read(given["gear_ratio"])
        if ratio == 0:
            raise given["gear_ratio"].error("the gear ratio must not be 0 (motor turns per joint turn; 1 for none)")
        values["gear_ratio"] = ratio
    if "friction" in given:
        friction = given["friction"].mapping(optional=("viscous", "coulomb"),
                                             what="the joint's friction {viscous, coulomb}")
        if "viscous" in friction:
            values["viscous"] = _non_negative(friction["viscous"], read(friction["viscous"]), "the viscous friction")
        if "coulomb" in friction:
            values["coulomb"] = _coulomb(friction["coulomb"], read)
    return LinkInertia(**values)
