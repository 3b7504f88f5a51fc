r"""Inverse dynamics by the recursive Newton–Euler equations: outward accelerations, inward loads.

The recursions are :mod:`kinsolve.kinematics.newton_euler`'s, named by the robot's convention
(:attr:`~kinsolve.model.robot.Convention.accelerations`, ``force_balance``, ``moment_balance``).
Gravity enters by the usual trick: the base is given the acceleration ${}^0\dot v_0 = -\vec g$, so
every link's inertial force carries its weight.  Each recursion applied is a :class:`Term`:
the name of the quantity it gives, its quantity and frames, the recursion with its operands and
value, and the names of the terms it read -- the solver makes each one a step.

Names: ``omega_j``, ``omega_i_j`` (link $j$'s in frame $i$, standard DH), ``domega_j``,
``domega_i_j``, ``dv_j``, ``dv_i_j``, ``dvc_j``, ``F_j``, ``N_j``, ``f_i``, ``n_i``, ``tau_j``;
the base's ``omega_0_0``, ``domega_0_0``, ``dv_0_0``.  The end wrench is ``f_{n+1}``, ``n_{n+1}``
in the modified convention (Craig's ${}^{n+1}f_{n+1}$, frame $n+1$ at frame $n$) and ``f_n``, ``n_n``
in the standard one (the statics' wrench at frame $n$).
"""
from __future__ import annotations

from dataclasses import dataclass

from sympy import ImmutableMatrix

from ..derivation.ids import Quantity
from ..model.formulas import Recursion
from ..model.robot import Z, Joint, Link, Robot
from .applied import Applied, apply
from .velocity import operands as velocity_operands

_R = Recursion
ZERO = ImmutableMatrix.zeros(3, 1)
EYE = ImmutableMatrix.eye(3)


@dataclass(frozen=True)
class Term:
    """One recursion applied: ``name`` = RECURSIONS[applied.recursion](*inputs' values, **operands)."""

    name: str
    quantity: Quantity
    frame: int
    of: int
    applied: Applied
    inputs: tuple[str, ...]


def base_name(name: str, frame: int) -> str:
    """``omega_2``; the base's ``omega_0_0`` (as the velocity task names it)."""
    return f"{name}_0_0" if frame == 0 else f"{name}_{frame}"


def first_loaded(robot: Robot) -> int:
    """The first row whose link a joint moves: links before it stand on the base and load no joint."""
    return robot.joints[0].index


def _acceleration_operands(recursion: Recursion, link: Link, rate, accel) -> dict:
    R, P, k_rate, k_accel = link.R.T, link.P, [[rate]], [[accel]]
    return {_R.ROTATE: {"R": R},
            _R.ANGULAR_ACCELERATION: {"rate": k_rate, "accel": k_accel, "axis": Z},
            _R.ROTATE_ANGULAR_ACCELERATION: {"R": R, "rate": k_rate, "accel": k_accel, "axis": Z},
            _R.LEVER_ACCELERATION: {"u": P},
            _R.LEVER_ACCELERATION_SLIDE: {"u": P, "rate": k_rate, "accel": k_accel, "axis": Z},
            _R.ROTATE_LEVER_ACCELERATION: {"R": R, "P": P},
            _R.ROTATE_LEVER_ACCELERATION_SLIDE: {"R": R, "P": P, "rate": k_rate, "accel": k_accel,
                                                 "axis": Z}}[recursion]


class _Chain:
    """The terms applied so far and their values, by name."""

    def __init__(self, collect_on):
        self.terms: list[Term] = []
        self.values: dict[str, ImmutableMatrix] = {}
        self.collect_on = tuple(collect_on)

    def add(self, name, quantity, frame, of, recursion, inputs, operands, *, simplify=True) -> None:
        applied = apply(recursion, tuple(self.values[x] for x in inputs), operands, self.collect_on,
                        simplify=simplify)
        self.terms.append(Term(name, quantity, frame, of, applied, tuple(inputs)))
        self.values[name] = applied.value


def _outward_link(chain: _Chain, robot: Robot, link: Link, rates: dict, accels: dict) -> None:
    """ω, ω̇ and v̇ of link j = ``link.index`` from those of link i = j - 1."""
    j, i = link.index, link.index - 1
    rate = link.rate_scale * rates[link.q] if link.movable else 0
    accel = link.rate_scale * accels[link.q] if link.movable else 0
    w_i, dw_i, dv_i = base_name("omega", i), base_name("domega", i), base_name("dv", i)
    # ω, as the velocity task propagates it
    steps = robot.convention.outward[link.joint]
    w_in = w_i
    if steps.omega_before is not None:
        chain.add(f"omega_{i}_{j}", Quantity.OMEGA, i, j, steps.omega_before, (w_i,),
                  velocity_operands(steps.omega_before, link, rate))
        w_in = f"omega_{i}_{j}"
    chain.add(f"omega_{j}", Quantity.OMEGA, j, j, steps.omega, (w_in,), velocity_operands(steps.omega, link, rate))
    # ω̇
    acc = robot.convention.accelerations[link.joint]
    dw_in = dw_i
    if acc.omega_before is not None:                        # standard, revolute: in frame i first
        chain.add(f"domega_{i}_{j}", Quantity.OMEGA_DOT, i, j, acc.omega_before, (dw_i, w_i),
                  _acceleration_operands(acc.omega_before, link, rate, accel))
        dw_in = f"domega_{i}_{j}"
    inputs = (dw_i, w_i) if acc.omega is _R.ROTATE_ANGULAR_ACCELERATION else (dw_in,)
    chain.add(f"domega_{j}", Quantity.OMEGA_DOT, j, j, acc.omega, inputs,
              _acceleration_operands(acc.omega, link, rate, accel))
    # v̇
    if acc.v_before is not None:                            # standard: in frame i first, then turned
        pair = (dv_i, dw_in, w_in) if acc.v_before is _R.LEVER_ACCELERATION else (dv_i, dw_i, w_i)
        chain.add(f"dv_{i}_{j}", Quantity.V_DOT, i, j, acc.v_before, pair,
                  _acceleration_operands(acc.v_before, link, rate, accel))
        chain.add(f"dv_{j}", Quantity.V_DOT, j, j, acc.v, (f"dv_{i}_{j}",), {"R": link.R.T})
        return
    inputs = (dv_i, dw_i, w_i) + ((f"omega_{j}",) if acc.v is _R.ROTATE_LEVER_ACCELERATION_SLIDE else ())
    chain.add(f"dv_{j}", Quantity.V_DOT, j, j, acc.v, inputs, _acceleration_operands(acc.v, link, rate, accel))


def _link_load(chain: _Chain, link: Link) -> None:
    """${}^j\\dot v_{C_j}$, ${}^jF_j$ and ${}^jN_j$ of a link with mass or inertia."""
    j, inertia = link.index, link.inertia
    chain.add(f"dvc_{j}", Quantity.VC_DOT, j, j, _R.COM_ACCELERATION, (f"dv_{j}", f"domega_{j}", f"omega_{j}"),
              {"P": inertia.com})
    chain.add(f"F_{j}", Quantity.F_INERTIAL, j, j, _R.INERTIAL_FORCE, (f"dvc_{j}",), {"m": [[inertia.mass]]})
    chain.add(f"N_{j}", Quantity.N_INERTIAL, j, j, _R.INERTIAL_MOMENT, (f"domega_{j}", f"omega_{j}"),
              {"I": inertia.inertia})


def _inward_modified(chain: _Chain, robot: Robot, start: int) -> None:
    """${}^if_i$, ${}^in_i$ for i = n … ``start`` (Craig 6.51–6.52; the end wrench is frame n+1's)."""
    for i in range(robot.n, start - 1, -1):
        link = robot.link(i)
        R, P = (EYE, ZERO) if i == robot.n else (robot.link(i + 1).R, robot.link(i + 1).P)
        f_next, n_next = f"f_{i + 1}", f"n_{i + 1}"
        if link.loaded:
            chain.add(f"f_{i}", Quantity.F, i, i, _R.FORCE_BALANCE_P, (f_next, f"F_{i}"), {"R": R})
            chain.add(f"n_{i}", Quantity.N, i, i, _R.MOMENT_BALANCE_P, (n_next, f_next, f"F_{i}", f"N_{i}"),
                      {"R": R, "P": P, "C": link.inertia.com})
        else:
            chain.add(f"f_{i}", Quantity.F, i, i, _R.ROTATE, (f_next,), {"R": R})
            chain.add(f"n_{i}", Quantity.N, i, i, _R.MOMENT_P, (n_next, f"f_{i}"), {"R": R, "P": P})


def _inward_standard(chain: _Chain, robot: Robot, start: int) -> None:
    """${}^if_i$, ${}^in_i$ for i = n-1 … ``start`` - 1, each with link i+1's load."""
    for i in range(robot.n - 1, start - 2, -1):
        j, link = i + 1, robot.link(i + 1)
        R, u = link.R, link.P
        if link.loaded:
            chain.add(f"f_{i}", Quantity.F, i, i, _R.FORCE_BALANCE_U, (f"f_{j}", f"F_{j}"), {"R": R})
            chain.add(f"n_{i}", Quantity.N, i, i, _R.MOMENT_BALANCE_U, (f"n_{j}", f"F_{j}", f"N_{j}", f"f_{i}"),
                      {"R": R, "u": u, "C": link.inertia.com})
        else:
            chain.add(f"f_{i}", Quantity.F, i, i, _R.ROTATE, (f"f_{j}",), {"R": R})
            chain.add(f"n_{i}", Quantity.N, i, i, _R.MOMENT_U, (f"n_{j}", f"f_{i}"), {"R": R, "P": u})


def end_frame(robot: Robot) -> int:
    """The frame the end wrench is named in: n+1 (modified, Craig's) or n (standard)."""
    return robot.n + 1 if robot.convention.force_balance is _R.FORCE_BALANCE_P else robot.n


def _joint_torque(chain: _Chain, link: Link, rates: dict, accels: dict) -> None:
    a, j = link.axis_frame, link.index
    source = (f"n_{a}",) if link.joint is Joint.REVOLUTE else (f"f_{a}",)
    inertia = link.inertia
    if inertia is not None and inertia.has_drive:
        operands = {"k": [[link.rate_scale]], "armature": [[inertia.armature]], "rate": [[rates[link.q]]],
                    "accel": [[accels[link.q]]], "viscous": [[inertia.viscous]], "coulomb": list(inertia.coulomb)}
        chain.add(f"tau_{j}", Quantity.TAU, j, j, _R.JOINT_DRIVE, source, operands)
        return
    recursion = _R.JOINT_TORQUE if link.joint is Joint.REVOLUTE else _R.JOINT_FORCE
    chain.add(f"tau_{j}", Quantity.TAU, j, j, recursion, source, {"k": [[link.rate_scale]]}, simplify=False)


def newton_euler(robot: Robot, rates: dict, accels: dict, gravity, wrench=(ZERO, ZERO), collect_on=()
                 ) -> tuple[dict[str, ImmutableMatrix], list[Term]]:
    r"""(the given values by name, the terms applied): ω, ω̇, v̇ outward from a base at rest that
    accelerates at $-\vec g$ (``gravity``, 3x1 in frame 0), each loaded link's $\dot v_C$, $F$, $N$, the
    wrenches inward from the end ``wrench`` (f, n at the last frame, in its axes: what the robot
    exerts), and every joint's torque ``tau_j``.

    ``rates``, ``accels``: each joint variable -> its rate, its acceleration (symbols or numbers).

    >>> import sympy
    >>> from kinsolve.model.robot import DHRow
    >>> from kinsolve.model.inertia import LinkInertia
    >>> t1, m, l, g = sympy.symbols("theta1 m l g")
    >>> arm = Robot.from_rows("pendulum", "modified", [DHRow("revolute", t1, 0, 0, 0)],
    ...                       inertias=[LinkInertia(m, [l, 0, 0])])
    >>> q, = arm.joint_variables
    >>> given, terms = newton_euler(arm, {q: arm.joint_rates[0]}, {q: arm.joint_accelerations[0]},
    ...                             sympy.Matrix([0, -g, 0]))
    >>> sympy.factor(terms[-1].applied.value[0])        # τ = m l² θ̈ + m g l cos θ
    l*m*(ddtheta1*l + g*cos(theta1))
    """
    chain = _Chain(collect_on)
    given = {"omega_0_0": ZERO, "domega_0_0": ZERO, "dv_0_0": ImmutableMatrix(-ImmutableMatrix(gravity))}
    e = end_frame(robot)
    given.update({f"f_{e}": ImmutableMatrix(wrench[0]), f"n_{e}": ImmutableMatrix(wrench[1])})
    chain.values.update(given)
    start = first_loaded(robot)
    for link in robot.links:
        _outward_link(chain, robot, link, rates, accels)
        if link.index >= start and link.loaded:
            _link_load(chain, link)
    if e == robot.n + 1:
        _inward_modified(chain, robot, start)
    else:
        _inward_standard(chain, robot, start)
    for link in robot.joints:
        _joint_torque(chain, link, rates, accels)
    return given, chain.terms
