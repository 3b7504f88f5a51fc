r"""A link's inertial parameters, and its joint's motor and friction: the data of the dynamics.

Each DH row *i* describes the link that frame *i* is fixed to (it moves with joint *i* in both
conventions; a fixed row's link is rigidly part of the link before it).  Its
:class:`LinkInertia` holds, as exact expressions or symbols:

* ``mass`` $m_i$;
* ``com`` ${}^iP_{C_i}$, the centre of mass in frame *i*'s coordinates (3x1);
* ``inertia`` ${}^{C_i}I_i$, the tensor about the centre of mass in frame *i*'s axes (3x3,
  symmetric): its own entries, so the off-diagonal ones are the *negated* products of inertia,
  $I_{xy} = -\int x\,y\,dm$;
* ``motor_inertia`` $I_m$ and ``gear_ratio`` $G$ (the motor's rotor seen by the joint as $G^2I_m$),
  ``viscous`` $B$ and ``coulomb`` $(T_c^+, T_c^-)$, on the joint's side of the gear (a joint's row only).

Gravity is not a link's: it is the problem's (:data:`GRAVITY_SYMBOL`, :data:`DEFAULT_GRAVITY`).

>>> m, l = sympy.symbols("m1 l1")
>>> link = LinkInertia(m, sympy.ImmutableMatrix([l, 0, 0]), sympy.ImmutableMatrix.zeros(3, 3))
>>> link.loaded, link.armature, link.has_drive
(True, 0, False)
>>> consistency(tensor(0, sympy.Rational(35, 100), 0))     # the published PUMA 560 link 1
('triangle', (0.0, 0.0, 0.35))
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy
from sympy import ImmutableMatrix

GRAVITY_SYMBOL = sympy.Symbol("g")                              # the magnitude g of the default gravity
GRAVITY_VALUE = sympy.Rational(981, 100)                         # its number where the problem gives none
DEFAULT_GRAVITY = ImmutableMatrix([0, 0, -GRAVITY_SYMBOL])      # the acceleration of gravity in frame 0
TENSOR_ENTRIES = ("xx", "yy", "zz", "xy", "yz", "xz")
ZERO3 = ImmutableMatrix.zeros(3, 1)


def tensor(xx=0, yy=0, zz=0, xy=0, yz=0, xz=0) -> ImmutableMatrix:
    r"""The symmetric tensor of its six entries (the off-diagonal ones are its own: $-\int xy\,dm$ …).

    >>> tensor(1, 2, 3, xy=-4)[0, 1], tensor(1, 2, 3, xy=-4)[1, 0]
    (-4, -4)
    """
    return ImmutableMatrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


@dataclass(frozen=True)
class LinkInertia:
    """The inertial parameters of one row's link and the drive of its joint (see the module)."""

    mass: sympy.Expr
    com: ImmutableMatrix = ZERO3
    inertia: ImmutableMatrix = ImmutableMatrix.zeros(3, 3)
    motor_inertia: sympy.Expr = sympy.Integer(0)
    gear_ratio: sympy.Expr = sympy.Integer(1)
    viscous: sympy.Expr = sympy.Integer(0)
    coulomb: tuple[sympy.Expr, sympy.Expr] = (sympy.Integer(0), sympy.Integer(0))   # (Tc⁺, Tc⁻)

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", sympy.sympify(self.mass))
        object.__setattr__(self, "com", ImmutableMatrix(self.com))
        object.__setattr__(self, "inertia", ImmutableMatrix(self.inertia))
        for name in ("motor_inertia", "gear_ratio", "viscous"):
            object.__setattr__(self, name, sympy.sympify(getattr(self, name)))
        object.__setattr__(self, "coulomb", tuple(sympy.sympify(c) for c in self.coulomb))

    @property
    def loaded(self) -> bool:
        """Whether the link has mass or inertia (a link with neither adds no force or moment)."""
        return self.mass != 0 or any(x != 0 for x in self.inertia)

    @property
    def armature(self) -> sympy.Expr:
        r"""$G^2I_m$: the motor's inertia seen by the joint."""
        return self.gear_ratio ** 2 * self.motor_inertia

    @property
    def has_drive(self) -> bool:
        """Whether the joint's torque has motor or friction terms."""
        return self.armature != 0 or self.viscous != 0 or any(c != 0 for c in self.coulomb)

    @property
    def free_symbols(self) -> set:
        parts = (self.mass, self.com, self.inertia, self.motor_inertia, self.gear_ratio, self.viscous, *self.coulomb)
        return set().union(*(sympy.sympify(p).free_symbols for p in parts))


def principal_moments(I) -> tuple[float, ...] | None:
    """The eigenvalues of a constant tensor, ascending (None when it has symbols)."""
    M = sympy.Matrix(I)
    if M.free_symbols:
        return None
    import numpy as np
    return tuple(float(x) for x in np.linalg.eigvalsh(np.array(M, dtype=float)))


CONSISTENCY_TOLERANCE = 1e-12


def consistency(I) -> tuple[str, tuple[float, ...]] | None:
    r"""Why a constant inertia tensor is not physically possible, with its principal moments, or None.

    A body's tensor about its centre of mass is positive semidefinite (``not_psd``) and its
    principal moments satisfy the triangle inequality $I_1 + I_2 \ge I_3$ (``triangle``: the
    moments of a set of point masses, $\int(y^2+z^2)\,dm$ …, always do).  A tensor with symbols is
    not judged.

    >>> consistency(tensor(1, 1, 1)) is None, consistency(tensor(-1, 1, 1))[0]
    (True, 'not_psd')
    """
    moments = principal_moments(I)
    if moments is None:
        return None
    scale = max(max(abs(x) for x in moments), 1e-300)
    tol = CONSISTENCY_TOLERANCE * scale
    rounded = tuple(round(x, 12) for x in moments)
    if moments[0] < -tol:
        return "not_psd", rounded
    a, b, c = moments
    if a + b < c - tol:
        return "triangle", rounded
    return None
