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

The same chain runs on numbers (:func:`inverse_dynamics`: the very recursion functions on numpy
arrays, a batch of states per call), which is the way to the equations of motion
$\tau = M\ddot q + C\dot q + g + \dots$: $M(q)e_k = \tau(q, 0, e_k)$ without gravity, $g(q) = \tau(q, 0, 0)$,
$C(q,\dot q)\dot q = \tau(q, \dot q, 0) - g(q)$ (friction off: a robot without drives), and symbolically the
coefficients of $\ddot q_k$ in :func:`newton_euler`'s τ.  :func:`gravity_load` is the statics' chain with
each link's weight.
"""
from __future__ import annotations

from dataclasses import dataclass

from sympy import ImmutableMatrix

from ..derivation import names
from ..derivation.ids import Quantity
from ..model.formulas import Recursion
from ..model.robot import Z, Joint, Link, Robot
from .applied import Applied, apply
from .batch import compile_matrix
from .recursions import RECURSIONS

_R = Recursion
ZERO = ImmutableMatrix.zeros(3, 1)
EYE = ImmutableMatrix.eye(3)
DEFAULT_NUMERIC_GRAVITY = [[0.0], [0.0], [-9.81]]


@dataclass(frozen=True)
class Term:
    """One recursion applied: ``name`` = RECURSIONS[applied.recursion](*inputs' values, **operands)."""

    name: str
    quantity: Quantity
    frame: int
    of: int
    applied: Applied
    inputs: tuple[str, ...]


def first_loaded(robot: Robot) -> int:
    """The first row whose link a joint moves: links before it stand on the base and load no joint."""
    return robot.joints[0].index


class _Chain:
    """The recursions applied so far, by name: symbolically (each one a :class:`Term`, compacted) or on
    numbers (``numeric``: numpy arrays with a leading batch dimension, the same functions, no records)."""

    def __init__(self, robot: Robot, collect_on=(), numeric: "_Numbers | None" = None, context=None):
        self.robot, self.numeric, self.context = robot, numeric, context     # context: the derivation's
        self.terms: list[Term] = []
        self.values: dict = {}
        self.collect_on = tuple(collect_on)

    def const(self, M):
        """A constant operand (a sympy matrix or nested list) as the chain computes with it."""
        return ImmutableMatrix(M) if self.numeric is None else self.numeric.array(M)

    def rotation(self, link: Link, inverse: bool = False):
        r"""${}^{i-1}_iR$ of ``link`` (its transpose ${}^i_{i-1}R$ with ``inverse``)."""
        if self.numeric is None:
            return link.R.T if inverse else link.R
        R = self.numeric.transforms[link.index][..., :3, :3]
        return R.swapaxes(-1, -2) if inverse else R

    def offset(self, link: Link):
        r"""${}^{i-1}P_i$ of ``link``."""
        return link.P if self.numeric is None else self.numeric.transforms[link.index][..., :3, 3:4]

    def joint(self, link: Link, order: int):
        r"""$k\dot q_j$ (``order`` 1) or $k\ddot q_j$ (2) of the link's joint, 1x1 (0 for a fixed row);
        order -1 and -2: the rate and acceleration themselves (no scale)."""
        if not link.movable:
            return self.const([[0]])
        k = 1 if order < 0 else link.rate_scale
        if self.numeric is None:
            return ImmutableMatrix([[k * link.q.derivative(abs(order))]])
        return float(k) * self.numeric.joint(link, abs(order))

    def add(self, name, quantity, frame, of, recursion, inputs, operands, *, simplify=True) -> None:
        args = tuple(self.values[x] for x in inputs)
        if self.numeric is not None:
            self.values[name] = RECURSIONS[recursion](*args, **operands)
            return
        applied = apply(recursion, args, operands, self.collect_on, simplify=simplify, context=self.context)
        self.terms.append(Term(name, quantity, frame, of, applied, tuple(inputs)))
        self.values[name] = applied.value


def _acceleration_operands(chain: _Chain, recursion: Recursion, link: Link) -> dict:
    R, P, z = chain.rotation(link, inverse=True), chain.offset(link), chain.const(Z)
    rate, accel = chain.joint(link, 1), chain.joint(link, 2)
    return {_R.ROTATE: lambda: {"R": R},
            _R.ANGULAR_ACCELERATION: lambda: {"rate": rate, "accel": accel, "axis": z},
            _R.ROTATE_ANGULAR_ACCELERATION: lambda: {"R": R, "rate": rate, "accel": accel, "axis": z},
            _R.ROTATE_RATE: lambda: {"R": R, "rate": rate, "axis": z},
            _R.LEVER_ACCELERATION: lambda: {"u": P},
            _R.LEVER_ACCELERATION_SLIDE: lambda: {"u": P, "rate": rate, "accel": accel, "axis": z},
            _R.ROTATE_LEVER_ACCELERATION: lambda: {"R": R, "P": P},
            _R.ROTATE_LEVER_ACCELERATION_SLIDE: lambda: {"R": R, "P": P, "rate": rate, "accel": accel, "axis": z},
            _R.ANGULAR_RATE: lambda: {"rate": rate, "axis": z}}[recursion]()


def _outward_link(chain: _Chain, link: Link) -> None:
    """ω, ω̇ and v̇ of link j = ``link.index`` from those of link i = j - 1."""
    robot = chain.robot
    j, i = link.index, link.index - 1
    w_i, dw_i, dv_i = names.twist("omega", i), names.twist("domega", i), names.twist("dv", i)
    # ω, as the velocity task propagates it
    steps = robot.convention.outward[link.joint]
    w_in = w_i
    if steps.omega_before is not None:
        chain.add(names.before("omega", i, j), Quantity.OMEGA, i, j, steps.omega_before, (w_i,),
                  _acceleration_operands(chain, steps.omega_before, link))
        w_in = names.before("omega", i, j)
    chain.add(names.twist("omega", j), Quantity.OMEGA, j, j, steps.omega, (w_in,), _acceleration_operands(chain, steps.omega, link))
    # ω̇
    acc = robot.convention.accelerations[link.joint]
    dw_in = dw_i
    if acc.omega_before is not None:                        # standard, revolute: in frame i first
        chain.add(names.before("domega", i, j), Quantity.OMEGA_DOT, i, j, acc.omega_before, (dw_i, w_i),
                  _acceleration_operands(chain, acc.omega_before, link))
        dw_in = names.before("domega", i, j)
    inputs = (dw_i, w_i) if acc.omega is _R.ROTATE_ANGULAR_ACCELERATION else (dw_in,)
    chain.add(names.twist("domega", j), Quantity.OMEGA_DOT, j, j, acc.omega, inputs, _acceleration_operands(chain, acc.omega, link))
    # v̇
    if acc.v_before is not None:                            # standard: in frame i first, then turned
        pair = (dv_i, dw_in, w_in) if acc.v_before is _R.LEVER_ACCELERATION else (dv_i, dw_i, w_i)
        chain.add(names.before("dv", i, j), Quantity.V_DOT, i, j, acc.v_before, pair,
                  _acceleration_operands(chain, acc.v_before, link))
        chain.add(names.twist("dv", j), Quantity.V_DOT, j, j, acc.v, (names.before("dv", i, j),), {"R": chain.rotation(link, inverse=True)})
        return
    inputs = (dv_i, dw_i, w_i) + ((names.twist("omega", j),) if acc.v is _R.ROTATE_LEVER_ACCELERATION_SLIDE else ())
    chain.add(names.twist("dv", j), Quantity.V_DOT, j, j, acc.v, inputs, _acceleration_operands(chain, acc.v, link))


def _link_load(chain: _Chain, link: Link) -> None:
    """${}^j\\dot v_{C_j}$, ${}^jF_j$ and ${}^jN_j$ of a link with mass or inertia."""
    j, inertia = link.index, link.inertia
    chain.add(names.com_acceleration(j), Quantity.VC_DOT, j, j, _R.COM_ACCELERATION, (names.twist("dv", j), names.twist("domega", j), names.twist("omega", j)),
              {"P": chain.const(inertia.com)})
    chain.add(names.inertial_force(j), Quantity.F_INERTIAL, j, j, _R.INERTIAL_FORCE, (names.com_acceleration(j),), {"m": chain.const([[inertia.mass]])})
    chain.add(names.inertial_moment(j), Quantity.N_INERTIAL, j, j, _R.INERTIAL_MOMENT, (names.twist("domega", j), names.twist("omega", j)),
              {"I": chain.const(inertia.inertia)})


def _inward_modified(chain: _Chain, start: int, weights: bool = False) -> None:
    """${}^if_i$, ${}^in_i$ for i = n … ``start`` (Craig 6.51–6.52; the end wrench is frame n+1's); with
    ``weights`` each link's weight $W_i$ in place of its inertial force and moment (statics)."""
    robot = chain.robot
    for i in range(robot.n, start - 1, -1):
        link = robot.link(i)
        if i == robot.n:
            R, P = chain.const(EYE), chain.const(ZERO)
        else:
            R, P = chain.rotation(robot.link(i + 1)), chain.offset(robot.link(i + 1))
        f_next, n_next = names.force(i + 1), names.moment(i + 1)
        if link.loaded and weights:
            chain.add(names.force(i), Quantity.F, i, i, _R.WEIGHT_FORCE_P, (f_next, names.weight(i)), {"R": R})
            chain.add(names.moment(i), Quantity.N, i, i, _R.WEIGHT_MOMENT_P, (n_next, f_next, names.weight(i)),
                      {"R": R, "P": P, "C": chain.const(link.inertia.com)})
        elif link.loaded:
            chain.add(names.force(i), Quantity.F, i, i, _R.FORCE_BALANCE_P, (f_next, names.inertial_force(i)), {"R": R})
            chain.add(names.moment(i), Quantity.N, i, i, _R.MOMENT_BALANCE_P, (n_next, f_next, names.inertial_force(i), names.inertial_moment(i)),
                      {"R": R, "P": P, "C": chain.const(link.inertia.com)})
        else:
            chain.add(names.force(i), Quantity.F, i, i, _R.ROTATE, (f_next,), {"R": R})
            chain.add(names.moment(i), Quantity.N, i, i, _R.MOMENT_P, (n_next, names.force(i)), {"R": R, "P": P})


def _inward_standard(chain: _Chain, start: int, weights: bool = False) -> None:
    """${}^if_i$, ${}^in_i$ for i = n-1 … ``start`` - 1, each with link i+1's load (its weight, ``weights``)."""
    robot = chain.robot
    for i in range(robot.n - 1, start - 2, -1):
        j, link = i + 1, robot.link(i + 1)
        R, u = chain.rotation(link), chain.offset(link)
        if link.loaded and weights:
            chain.add(names.force(i), Quantity.F, i, i, _R.WEIGHT_FORCE_U, (names.force(j), names.weight(j)), {"R": R})
            chain.add(names.moment(i), Quantity.N, i, i, _R.WEIGHT_MOMENT_U, (names.moment(j), names.weight(j), names.force(i)),
                      {"R": R, "u": u, "C": chain.const(link.inertia.com)})
        elif link.loaded:
            chain.add(names.force(i), Quantity.F, i, i, _R.FORCE_BALANCE_U, (names.force(j), names.inertial_force(j)), {"R": R})
            chain.add(names.moment(i), Quantity.N, i, i, _R.MOMENT_BALANCE_U, (names.moment(j), names.inertial_force(j), names.inertial_moment(j), names.force(i)),
                      {"R": R, "u": u, "C": chain.const(link.inertia.com)})
        else:
            chain.add(names.force(i), Quantity.F, i, i, _R.ROTATE, (names.force(j),), {"R": R})
            chain.add(names.moment(i), Quantity.N, i, i, _R.MOMENT_U, (names.moment(j), names.force(i)), {"R": R, "P": u})


def end_frame(robot: Robot) -> int:
    """The frame the end wrench is named in: n+1 (modified, Craig's) or n (standard)."""
    return robot.n + 1 if robot.convention.force_balance is _R.FORCE_BALANCE_P else robot.n


def gravity_load(robot: Robot, gravity, wrench=(ZERO, ZERO), collect_on=(), context=None
                 ) -> tuple[dict, list[Term]]:
    r"""(the given values, the terms) of statics under gravity: gravity turned into every frame,
    ${}^ig = {}^i_{i-1}R\,{}^{i-1}g$, each loaded link's weight ${}^iW_i = m_i\,{}^ig$ at its centre of
    mass, the wrenches inward from the end ``wrench`` with the weights, and every joint's torque
    (RTB's ``gravload`` with a wrench: $\tau = g(q) + J^T\mathcal F$); compacted within the
    derivation's solve ``context`` (None: a plain one).

    >>> import sympy
    >>> from kinsolve.model.robot import DHRow
    >>> from kinsolve.model.inertia import LinkInertia
    >>> t1, m, l, g = sympy.symbols("theta1 m l g")
    >>> arm = Robot.from_rows("pendulum", "modified", [DHRow("revolute", t1, 0, 0, 0)],
    ...                       inertias=[LinkInertia(m, [l, 0, 0])])
    >>> given, terms = gravity_load(arm, sympy.Matrix([0, -g, 0]))
    >>> terms[-1].applied.value[0]
    g*l*m*cos(theta1)
    """
    chain = _Chain(robot, collect_on, context=context)
    e = end_frame(robot)
    given = {names.gravity(0): chain.const(gravity), names.force(e): chain.const(wrench[0]), names.moment(e): chain.const(wrench[1])}
    chain.values.update(given)
    start = first_loaded(robot)
    for link in robot.links:
        j = link.index
        chain.add(names.gravity(j), Quantity.GRAVITY, j, j, _R.ROTATE, (names.gravity(j - 1),), {"R": chain.rotation(link, inverse=True)})
        if j >= start and link.loaded:
            chain.add(names.weight(j), Quantity.WEIGHT, j, j, _R.WEIGHT, (names.gravity(j),), {"m": chain.const([[link.inertia.mass]])})
    (_inward_modified if e == robot.n + 1 else _inward_standard)(chain, start, weights=True)
    for link in robot.joints:
        _joint_torque(chain, link, drive=False)
    return given, chain.terms


def _joint_torque(chain: _Chain, link: Link, drive: bool = True) -> None:
    """τⱼ from the load about (along) the joint's axis; with ``drive``, its motor and friction too."""
    a, j = link.axis_frame, link.index
    source = (names.load(link.joint is Joint.REVOLUTE, a),)
    inertia, k = link.inertia, chain.const([[link.rate_scale]])
    if drive and inertia is not None and inertia.has_drive:
        operands = {"k": k, "armature": chain.const([[inertia.armature]]), "rate": chain.joint(link, -1),
                    "accel": chain.joint(link, -2), "viscous": chain.const([[inertia.viscous]]),
                    "coulomb": chain.const([[c] for c in inertia.coulomb])}
        chain.add(names.torque(j), Quantity.TAU, j, j, _R.JOINT_DRIVE, source, operands, simplify=False)   # sign q̇
        return
    recursion = _R.JOINT_TORQUE if link.joint is Joint.REVOLUTE else _R.JOINT_FORCE
    chain.add(names.torque(j), Quantity.TAU, j, j, recursion, source, {"k": k}, simplify=False)


def _run(chain: _Chain, gravity, wrench) -> dict:
    """Every recursion of the Newton–Euler equations, in order, on ``chain``; the given values."""
    robot = chain.robot
    e = end_frame(robot)
    zero = chain.const(ZERO)
    given = {"omega_0_0": zero, "domega_0_0": zero, "dv_0_0": -chain.const(gravity),
             names.force(e): chain.const(wrench[0]), names.moment(e): chain.const(wrench[1])}
    chain.values.update(given)
    start = first_loaded(robot)
    for link in robot.links:
        _outward_link(chain, link)
        if link.index >= start and link.loaded:
            _link_load(chain, link)
    (_inward_modified if e == robot.n + 1 else _inward_standard)(chain, start)
    for link in robot.joints:
        _joint_torque(chain, link)
    return given


def newton_euler(robot: Robot, gravity, wrench=(ZERO, ZERO), collect_on=(), context=None
                 ) -> tuple[dict[str, ImmutableMatrix], list[Term]]:
    r"""(the given values by name, the terms applied): ω, ω̇, v̇ outward from a base at rest that
    accelerates at $-\vec g$ (``gravity``, 3x1 in frame 0), each loaded link's $\dot v_C$, $F$, $N$, the
    wrenches inward from the end ``wrench`` (f, n at the last frame, in its axes: what the robot
    exerts), and every joint's torque ``tau_j`` -- in the joints' symbols: their variables, rates
    (``dtheta1``) and accelerations (``ddtheta1``); compacted within the derivation's solve ``context``.

    >>> import sympy
    >>> from kinsolve.model.robot import DHRow
    >>> from kinsolve.model.inertia import LinkInertia
    >>> t1, m, l, g = sympy.symbols("theta1 m l g")
    >>> arm = Robot.from_rows("pendulum", "modified", [DHRow("revolute", t1, 0, 0, 0)],
    ...                       inertias=[LinkInertia(m, [l, 0, 0])])
    >>> given, terms = newton_euler(arm, sympy.Matrix([0, -g, 0]))
    >>> sympy.factor(terms[-1].applied.value[0])        # τ = m l² θ̈ + m g l cos θ
    l*m*(ddtheta1*l + g*cos(theta1))
    """
    chain = _Chain(robot, collect_on, context=context)
    given = _run(chain, gravity, wrench)
    return given, chain.terms


class _Numbers:
    """The numbers the numeric chain computes with: every link's transform at each point, and the joints'
    rates and accelerations (N points; arrays of shape (N, ...))."""

    def __init__(self, robot: Robot, q, qd, qdd, values):
        import numpy as np
        self.np, self.values = np, {**robot.constant_values, **dict(values or {})}
        q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
        self.size = q.shape[0]
        columns = {link.index: k for k, link in enumerate(robot.joints)}
        self.columns, self.rates = columns, {1: qd, 2: qdd}
        self.transforms = {}
        for link in robot.links:
            if link.movable:
                f = compile_matrix(link.T, (link.q,), self.values)
                self.transforms[link.index] = f(q[:, columns[link.index]:columns[link.index] + 1])
            else:
                self.transforms[link.index] = self.array(link.T)

    def array(self, M):
        """A constant (sympy matrix or nested list) at the values, as floats."""
        M = ImmutableMatrix(M).xreplace(self.values)
        if M.free_symbols:
            raise ValueError("symbols without values: " + ", ".join(sorted(s.name for s in M.free_symbols)))
        return self.np.array(M.tolist(), dtype=float)

    def joint(self, link: Link, order: int):
        return self.rates[order][:, self.columns[link.index]][:, None, None]


def inverse_dynamics(robot: Robot, q, qd, qdd, gravity=None, wrench=None, values=None):
    r"""τ (N, joints) at N points at once: the same recursions as :func:`newton_euler`, on numpy arrays.

    ``q``, ``qd``, ``qdd``: (N, joints) or (joints,); ``gravity`` 3 entries in frame 0 (default
    $(0, 0, -9.81)$); ``wrench`` (f, n) at the last frame; ``values``: the robot's symbols' values.
    The mass matrix follows from unit accelerations at rest without gravity
    ($M e_k = 	au(q, 0, e_k)$), the gravity torques from the arm at rest.

    >>> import sympy
    >>> from kinsolve.model.robot import DHRow
    >>> from kinsolve.model.inertia import LinkInertia
    >>> arm = Robot.from_rows("pendulum", "modified", [DHRow("revolute", sympy.Symbol("theta1"), 0, 0, 0)],
    ...                       inertias=[LinkInertia(2, [sympy.Rational(1, 2), 0, 0])])
    >>> inverse_dynamics(arm, [0.0], [0.0], [1.0], gravity=[0, -10, 0]).round(12).tolist()   # m l² + m g l
    [[10.5]]
    """
    numbers = _Numbers(robot, q, qd, qdd, values)
    np = numbers.np
    chain = _Chain(robot, numeric=numbers)
    gravity = DEFAULT_NUMERIC_GRAVITY if gravity is None else [[float(x)] for x in np.ravel(gravity)]
    wrench = (ZERO, ZERO) if wrench is None else tuple([[float(x)] for x in np.ravel(w)] for w in wrench)
    _run(chain, gravity, wrench)
    torques = [np.broadcast_to(chain.values[names.torque(link.index)], (numbers.size, 1, 1)) for link in robot.joints]
    return np.concatenate(torques, axis=-2)[..., 0]


def friction_torques(robot: Robot, qd, values=None):
    r"""$\tau_f = B\dot q + T_c\operatorname{sign}\dot q$ per joint (n x 1) at the joint rates ``qd`` (n,)
    (``values``: numbers for the symbols of $B$ and $T_c$):
    the drives' friction, which the equations of motion keep apart from $C$ and $g$ (Coulomb's
    $T_c^+$ when $\dot q > 0$, $T_c^-$ when $\dot q < 0$, 0 at rest).

    >>> import sympy
    >>> from kinsolve.model.robot import DHRow
    >>> from kinsolve.model.inertia import LinkInertia
    >>> arm = Robot.from_rows("slide", "modified", [DHRow("prismatic", 0, sympy.Symbol("d1"), 0, 0)],
    ...                       inertias=[LinkInertia(1, [0, 0, 0], viscous=2, coulomb=(0.5, -0.25))])
    >>> friction_torques(arm, [-3.0]).tolist()          # 2·(−3) + T_c⁻
    [[-6.25]]
    """
    import numpy as np
    values = dict(values or {})
    number = lambda x: float(ImmutableMatrix([[x]]).xreplace(values)[0, 0])   # noqa: E731
    out = np.zeros((len(robot.joints), 1))
    for k, link in enumerate(robot.joints):
        inertia, rate = link.inertia, float(qd[k])
        if inertia is None or not inertia.has_drive:
            continue
        plus, minus = (number(c) for c in inertia.coulomb)
        out[k, 0] = number(inertia.viscous) * rate + (plus if rate > 0 else minus if rate < 0 else 0.0)
    return out
