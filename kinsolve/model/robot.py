r"""The robot model: a DH table resolved once into per-link transforms and joint axes.

A robot is built from its table rows and a convention.  At construction every
row becomes a :class:`Link` carrying ${}^{i-1}T_i$ and the joint axis in a
convention-free form, so the algorithms never ask which convention they run on:

* ``axis_frame`` -- the frame whose $z$ axis is the joint's axis
  ($i$ in the modified convention, $i-1$ in the standard one);
* ``axis`` -- that axis expressed in frame $i$;
* ``rate_scale`` -- $k$ of the joint field $\theta_i = k\,q_i + c$ (or $d_i = k\,q_i + c$):
  the joint turns (or slides) at $k\dot q_i$, and its torque is $k$ times the moment
  (or force) about its axis.  Anything not affine in $q_i$ is refused
  (:class:`JointFieldError`).

What kind a joint is, is its :class:`Joint` -- never read off a symbol's name.  The robot
creates each movable joint's symbols (:class:`~kinsolve.model.joints.JointSymbol`): its variable,
rate and acceleration (``joint_variables``, ``joint_rates``, ``joint_accelerations``); a plain
symbol written in a row for its joint variable (``sympy.Symbol("theta1")`` in code) is adopted
as that joint's.  Each convention names the formulas it propagates with (:class:`Convention`,
``recursions``).

>>> import sympy
>>> t1, t2, a1, a2 = sympy.symbols("theta1 theta2 a1 a2")
>>> arm = Robot.from_rows("planar_2r", "standard", [
...     DHRow("revolute", t1, 0, a1, 0), DHRow("revolute", t2, 0, a2, 0)])
>>> arm.joint_variables
(theta1, theta2)
>>> [link.axis_frame for link in arm.links]
[0, 1]
>>> arm.transform(0, 2)[0, 3]
a1*cos(theta1) + a2*cos(theta1 + theta2)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import sympy
from sympy import ImmutableMatrix

from ..errors import KinsolveError
from ..symbolic.constants import Constant, atomize_rows
from ..symbolic.simplify import compact_matrix, compact_product
from .formulas import Recursion
from .inertia import LinkInertia
from .joints import JOINT_TYPES, Joint, JointSymbol, is_angle_name, joint_variable  # noqa: F401 (re-exported)


Z = ImmutableMatrix([0, 0, 1])


def rot_x(angle) -> ImmutableMatrix:
    r"""Homogeneous rotation about $x$: $R_x(\alpha)$ (4x4)."""
    c, s = sympy.cos(angle), sympy.sin(angle)
    return ImmutableMatrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_z(angle) -> ImmutableMatrix:
    r"""Homogeneous rotation about $z$: $R_z(\theta)$ (4x4)."""
    c, s = sympy.cos(angle), sympy.sin(angle)
    return ImmutableMatrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def trans(x=0, y=0, z=0) -> ImmutableMatrix:
    """Homogeneous translation by (x, y, z) (4x4)."""
    return ImmutableMatrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def standard_transform(theta, d, a, alpha) -> ImmutableMatrix:
    r"""${}^{i-1}T_i = R_z(\theta_i)\,T_z(d_i)\,T_x(a_i)\,R_x(\alpha_i)$ (distal DH).

    >>> standard_transform(0, 0, 2, 0)[0, 3]
    2
    """
    return rot_z(theta) * trans(z=d) * trans(x=a) * rot_x(alpha)


def modified_transform(theta, d, a, alpha) -> ImmutableMatrix:
    r"""${}^{i-1}T_i = R_x(\alpha_{i-1})\,T_x(a_{i-1})\,R_z(\theta_i)\,T_z(d_i)$ (proximal DH, Craig).

    The row holds $\alpha_{i-1}$ and $a_{i-1}$, as printed on the sheet.

    >>> modified_transform(0, 3, 0, sympy.pi/2)[1, 3]   # d along the rotated z: -d along y
    -3
    """
    return rot_x(alpha) * trans(x=a) * rot_z(theta) * trans(z=d)


@dataclass(frozen=True)
class Outward:
    r"""The recursions that carry the twist over one link, for one kind of joint.

    In the standard convention the lecture first writes link $i+1$'s quantities in frame $i$
    (``omega_before``, ``v_before``; none for $\omega$ when the joint does not turn) and then
    turns them into frame $i+1$ (``omega``, ``v``: ``ROTATE``); in the modified convention one
    recursion goes straight into frame $i+1$.
    """

    omega_before: Recursion | None
    v_before: Recursion | None
    omega: Recursion
    v: Recursion


@dataclass(frozen=True)
class Convention:
    """How one DH convention turns a row into a transform, where its joint axes lie, and which
    recursions it propagates with.

    ``axis_offset`` is 0 when joint i turns about $z_i$ (modified) and 1 when it
    turns about $z_{i-1}$ (standard).
    """

    name: str
    title: str
    link_transform: Callable[..., ImmutableMatrix]
    axis_offset: int
    columns: tuple[str, ...]               # the row's fields in printed order
    transform: Recursion                   # the formula of a row's transform
    moment: Recursion                      # the inward moment recursion (offset u or P)
    outward: Mapping[Joint, Outward]       # the outward velocity recursions, per kind of joint
    accelerations: Mapping[Joint, Outward] = None   # the outward ω̇, v̇ of the Newton–Euler recursion
    force_balance: Recursion | None = None          # the inward f with a link's inertial force
    moment_balance: Recursion | None = None         # the inward n with its inertial force and moment


_R = Recursion
CONVENTIONS: Mapping[str, Convention] = {
    "standard": Convention(
        "standard", "standard (distal) DH", standard_transform, 1, ("theta", "d", "a", "alpha"),
        _R.LINK_TRANSFORM_STANDARD, _R.MOMENT_U,
        {Joint.REVOLUTE: Outward(_R.ANGULAR_RATE, _R.LEVER_U, _R.ROTATE, _R.ROTATE),
         Joint.PRISMATIC: Outward(None, _R.LEVER_U_SLIDE, _R.ROTATE, _R.ROTATE),
         Joint.FIXED: Outward(None, _R.LEVER_U, _R.ROTATE, _R.ROTATE)},
        {Joint.REVOLUTE: Outward(_R.ANGULAR_ACCELERATION, _R.LEVER_ACCELERATION, _R.ROTATE, _R.ROTATE),
         Joint.PRISMATIC: Outward(None, _R.LEVER_ACCELERATION_SLIDE, _R.ROTATE, _R.ROTATE),
         Joint.FIXED: Outward(None, _R.LEVER_ACCELERATION, _R.ROTATE, _R.ROTATE)},
        _R.FORCE_BALANCE_U, _R.MOMENT_BALANCE_U),
    "modified": Convention(
        "modified", "modified (proximal, Craig) DH", modified_transform, 0, ("alpha", "a", "d", "theta"),
        _R.LINK_TRANSFORM_MODIFIED, _R.MOMENT_P,
        {Joint.REVOLUTE: Outward(None, None, _R.ROTATE_RATE, _R.ROTATE_LEVER),
         Joint.PRISMATIC: Outward(None, None, _R.ROTATE, _R.ROTATE_LEVER_SLIDE),
         Joint.FIXED: Outward(None, None, _R.ROTATE, _R.ROTATE_LEVER)},
        {Joint.REVOLUTE: Outward(None, None, _R.ROTATE_ANGULAR_ACCELERATION, _R.ROTATE_LEVER_ACCELERATION),
         Joint.PRISMATIC: Outward(None, None, _R.ROTATE, _R.ROTATE_LEVER_ACCELERATION_SLIDE),
         Joint.FIXED: Outward(None, None, _R.ROTATE, _R.ROTATE_LEVER_ACCELERATION)},
        _R.FORCE_BALANCE_P, _R.MOMENT_BALANCE_P),
}


@dataclass(frozen=True)
class DHRow:
    """One table row as printed, whatever the convention (angles in radians)."""

    joint: Joint
    theta: sympy.Expr
    d: sympy.Expr
    a: sympy.Expr
    alpha: sympy.Expr

    def __post_init__(self) -> None:
        if self.joint not in JOINT_TYPES:
            raise ValueError(f"joint type {self.joint!r} is not one of {JOINT_TYPES}")
        object.__setattr__(self, "joint", Joint(self.joint))
        for name in ("theta", "d", "a", "alpha"):
            object.__setattr__(self, name, sympy.sympify(getattr(self, name)))


@dataclass(frozen=True)
class Link:
    r"""Frame ``index`` relative to frame ``index - 1``: ${}^{i-1}T_i$ and joint ``index``."""

    index: int
    joint: Joint
    q: JointSymbol | None
    T: ImmutableMatrix
    axis_frame: int
    axis: ImmutableMatrix
    rate_scale: sympy.Expr = sympy.Integer(1)
    inertia: LinkInertia | None = None     # the link's mass, centre of mass, tensor; its joint's drive

    @property
    def loaded(self) -> bool:
        """Whether the link has mass or inertia (its weight and inertial force and moment)."""
        return self.inertia is not None and self.inertia.loaded

    @property
    def R(self) -> ImmutableMatrix:
        r"""${}^{i-1}_{\;i}R$, the rotation part of ``T``."""
        return self.T[:3, :3]

    @property
    def P(self) -> ImmutableMatrix:
        r"""${}^{i-1}P_i$, the origin of frame i in frame i-1."""
        return self.T[:3, 3]

    @property
    def movable(self) -> bool:
        return self.joint is not Joint.FIXED

    @property
    def revolute(self) -> bool:
        return self.joint is Joint.REVOLUTE


class JointFieldError(KinsolveError, ValueError):
    r"""A DH row whose joint variable is not $k\,q + c$ in its own field, or stands elsewhere: bad
    input (exit status 2 at the command line, with this message).

    ``field`` names the row's field at fault (theta, d, a, alpha).
    """

    def __init__(self, what: str, field: str = ""):
        super().__init__(what)
        self.what = what
        self.field = field


def rate_scale(expr: sympy.Expr, q: sympy.Symbol) -> sympy.Expr:
    r"""$k$ of a joint field $k\,q + c$: a number, not zero, free of $q$.

    >>> t2 = sympy.Symbol("theta2")
    >>> rate_scale(-t2 + sympy.pi / 2, t2), rate_scale(2 * t2, t2)
    (-1, 2)
    >>> rate_scale(t2 ** 2, t2)
    Traceback (most recent call last):
    ...
    kinsolve.model.robot.JointFieldError: theta2**2 is not of the form k*theta2 + c
    """
    k = sympy.diff(expr, q)
    if k.has(q):
        raise JointFieldError(f"{sympy.sstr(expr)} is not of the form k*{q} + c")
    if k.free_symbols:
        raise JointFieldError(f"the coefficient k of {q} is {sympy.sstr(k)}; it must be a number")
    if k == 0:
        raise JointFieldError(f"it does not depend on {q}")
    return k


def _check_fields(row: DHRow, q: JointSymbol | None, others: frozenset) -> sympy.Expr:
    """The row's rate scale, after checking that only its own field holds its own variable."""
    own = row.joint.field
    for name in ("theta", "d", "a", "alpha"):
        value = getattr(row, name)
        foreign = sorted(s.name for s in value.free_symbols & others)
        if foreign:
            raise JointFieldError(f"{', '.join(foreign)} is another row's joint variable", name)
        if q is not None and name != own and value.has(q):
            raise JointFieldError(f"the joint variable {q} belongs in the {own} field", name)
    if q is None:
        return sympy.Integer(1)
    try:
        return rate_scale(getattr(row, own), q)
    except JointFieldError as exc:
        raise JointFieldError(exc.what, own) from None


def _adopt(rows: tuple[DHRow, ...]) -> tuple[DHRow, ...]:
    """The rows with every plain symbol named like a row's joint variable (``sympy.Symbol("theta1")``
    written in code) replaced by that joint's symbol: the robot's variables are its joint symbols."""
    own = {q.name: q for i, row in enumerate(rows, start=1) for q in [joint_variable(i, row.joint)] if q is not None}
    adopted = []
    for row in rows:
        values = {name: getattr(row, name) for name in ("theta", "d", "a", "alpha")}
        plain = {s: own[s.name] for v in values.values() for s in v.free_symbols
                 if s.name in own and not isinstance(s, JointSymbol)}
        adopted.append(DHRow(row.joint, **{k: v.xreplace(plain) for k, v in values.items()}) if plain else row)
    return tuple(adopted)


def _resolve(index: int, row: DHRow, convention: Convention, k: sympy.Expr,
             inertia: LinkInertia | None = None) -> Link:
    T = ImmutableMatrix(compact_matrix(convention.link_transform(row.theta, row.d, row.a, row.alpha)))
    R = T[:3, :3]
    axis = Z if convention.axis_offset == 0 else ImmutableMatrix(compact_matrix(R.T * Z))
    return Link(index, row.joint, joint_variable(index, row.joint), T, index - convention.axis_offset, axis, k,
                inertia)


@dataclass(frozen=True)
class Robot:
    """A serial manipulator: its DH table, convention and the links resolved from them."""

    name: str
    title: str
    convention: Convention
    rows: tuple[DHRow, ...]
    links: tuple[Link, ...]
    parameters: tuple[tuple[sympy.Symbol, sympy.Expr], ...] = ()
    source: str = ""
    symbols: tuple[sympy.Symbol, ...] = field(default=())
    constants: tuple[Constant, ...] = ()   # the atoms standing for generic constant angles
    decimals: bool = False                 # its numbers (or its problem's) are written as decimals: so are results'
    units: object = None                   # kinsolve.model.units.Units its numbers are in (None: not said)

    @classmethod
    def from_rows(cls, name: str, convention: str, rows: Sequence[DHRow], *, title: str = "",
                  parameters: Mapping[sympy.Symbol, sympy.Expr] | None = None,
                  source: str = "", atoms: bool = True, decimals: bool = False, units=None,
                  inertias: Sequence[LinkInertia | None] | None = None) -> "Robot":
        """``atoms=False`` keeps generic constant angles as numbers (see :mod:`kinsolve.symbolic.constants`);
        ``decimals``: the table's numbers are written as decimals (results show theirs so); ``inertias``:
        each row's :class:`~kinsolve.model.inertia.LinkInertia` (or None), for the dynamics."""
        conv = CONVENTIONS[convention]
        rows = _adopt(tuple(rows))
        variables = {q for i, row in enumerate(rows, start=1)
                     for q in [joint_variable(i, row.joint)] if q is not None}
        scales = []
        for i, row in enumerate(rows, start=1):
            q = joint_variable(i, row.joint)
            try:
                scales.append(_check_fields(row, q, frozenset(variables - {q})))
            except JointFieldError as exc:
                raise JointFieldError(f"row {i}, field {exc.field}: {exc.what}", exc.field) from None
        free = set().union(*(r.theta.free_symbols | r.d.free_symbols | r.a.free_symbols
                             | r.alpha.free_symbols for r in rows)) - variables
        resolved, constants = atomize_rows(rows, convention, {s.name for s in free}) if atoms else (rows, ())
        inertias = tuple(inertias) if inertias is not None else (None,) * len(rows)
        if len(inertias) != len(rows):
            raise ValueError(f"{len(inertias)} inertias for {len(rows)} rows")
        free |= set().union(*(i.free_symbols for i in inertias if i is not None)) - variables
        links = tuple(_resolve(i, row, conv, k, inertia)
                      for i, (row, k, inertia) in enumerate(zip(resolved, scales, inertias), start=1))
        return cls(name, title or name, conv, rows, links,
                   tuple(sorted((parameters or {}).items(), key=lambda kv: kv[0].name)),
                   source, tuple(sorted(free, key=lambda s: s.name)), constants, decimals, units)

    @property
    def n(self) -> int:
        """Number of frames after the base (one per table row, fixed rows included)."""
        return len(self.links)

    @property
    def has_inertia(self) -> bool:
        """Whether any link has inertial parameters (its dynamics can be derived)."""
        return any(link.inertia is not None for link in self.links)

    @property
    def joints(self) -> tuple[Link, ...]:
        """The movable links, in order: one Jacobian column and one torque each."""
        return tuple(link for link in self.links if link.movable)

    def joint_symbols(self, order: int) -> tuple[JointSymbol, ...]:
        """Every joint's symbol of derivative ``order``, in joint order: the variables (0), rates (1)
        or accelerations (2)."""
        return tuple(link.q.derivative(order) for link in self.joints)

    @property
    def joint_variables(self) -> tuple[JointSymbol, ...]:
        return self.joint_symbols(0)

    @property
    def joint_rates(self) -> tuple[JointSymbol, ...]:
        return self.joint_symbols(1)

    @property
    def joint_accelerations(self) -> tuple[JointSymbol, ...]:
        return self.joint_symbols(2)

    @property
    def angles(self) -> dict[int, sympy.Symbol]:
        """{joint number: angle} of the revolute joints: what ``s23``, ``c4`` abbreviate."""
        return {link.index: link.q for link in self.joints if link.revolute}

    def is_angle(self, symbol: sympy.Symbol) -> bool:
        """Whether ``symbol`` is the angle of one of the robot's revolute joints."""
        return any(link.q == symbol for link in self.joints if link.revolute)

    @property
    def parameter_values(self) -> dict[sympy.Symbol, sympy.Expr]:
        return dict(self.parameters)

    @property
    def constant_values(self) -> dict[sympy.Symbol, sympy.Expr]:
        """{atom: exact angle} of the constant angles (substitute them to get numbers)."""
        return {c.symbol: c.value for c in self.constants}

    def link(self, i: int) -> Link:
        r"""The link whose transform is ${}^{i-1}T_i$ (1-based)."""
        return self.links[i - 1]

    def transform(self, i: int, j: int, context=None) -> ImmutableMatrix:
        r"""${}^{i}T_{j}$, frame j expressed in frame i, for any frames 0..n (compacted, within the
        derivation's ``context``, a :class:`~kinsolve.symbolic.context.SolveContext`).

        >>> t1 = sympy.Symbol("theta1")
        >>> arm = Robot.from_rows("r", "modified", [DHRow("revolute", t1, 0, 0, 0)])
        >>> (arm.transform(1, 0) * arm.transform(0, 1)).applyfunc(sympy.simplify) == sympy.eye(4)
        True
        """
        if not (0 <= i <= self.n and 0 <= j <= self.n):
            raise IndexError(f"frames are 0..{self.n}")
        if i > j:
            return invert_transform(self.transform(j, i, context), context)
        T = ImmutableMatrix.eye(4)
        for link in self.links[i:j]:
            T = compact_product(T, link.T, context=context)
        return T

    def frames(self, context=None) -> tuple[ImmutableMatrix, ...]:
        r"""$({}^0T_0, {}^0T_1, \dots, {}^0T_n)$, each from the previous one, compacted at every step."""
        frames = [ImmutableMatrix.eye(4)]
        for link in self.links:
            frames.append(compact_product(frames[-1], link.T, context=context))
        return tuple(frames)

    def rotation(self, i: int, j: int, context=None) -> ImmutableMatrix:
        r"""${}^{i}_{j}R$, the rotation part of ${}^iT_j$ (the product of the links' rotations only)."""
        if i > j:
            return ImmutableMatrix(self.rotation(j, i, context).T)
        R = ImmutableMatrix.eye(3)
        for link in self.links[i:j]:
            R = compact_product(R, link.R, context=context)
        return R


def invert_transform(T, context=None) -> ImmutableMatrix:
    r"""${}^{j}T_{i} = ({}^{i}T_{j})^{-1} = \begin{pmatrix}R^T & -R^TP\\0&1\end{pmatrix}$.

    >>> invert_transform(trans(1, 2, 3))[:3, 3].T
    Matrix([[-1, -2, -3]])
    """
    R, P = T[:3, :3], T[:3, 3]
    Rt = R.T
    top = Rt.row_join(-Rt * P)
    return ImmutableMatrix(compact_matrix(top.col_join(sympy.Matrix([[0, 0, 0, 1]])), context=context))
