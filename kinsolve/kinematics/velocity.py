r"""Outward velocity propagation, link by link from the base, with each convention's recursions.

For joint $j = i+1$ between frames $i$ and $j$ (``rate`` $= k\dot q_j$, the joint's rate times
its ``rate_scale``, a field $k\,q + c$):

* standard DH (the lecture): link $j$'s quantities in frame $i$ first,
  ${}^i\omega_j = {}^i\omega_i + k\dot\theta_j\,{}^i\hat z_i$ and
  ${}^iv_j = {}^iv_i + {}^i\omega_j\times{}^iu_j$ ($+\,k\dot d_j\,{}^i\hat z_i$ prismatic), then
  turned into frame $j$: ${}^j\omega_j = {}^j_iR\,{}^i\omega_j$, ${}^jv_j = {}^j_iR\,{}^iv_j$;
* modified DH (Craig): ${}^j\omega_j = {}^j_iR\,{}^i\omega_i + k\dot\theta_j\,\hat z$,
  ${}^jv_j = {}^j_iR\,({}^iv_i + {}^i\omega_i\times{}^iP_j) + k\dot d_j\,\hat z$.

The convention names the recursions (:attr:`~kinsolve.model.robot.Convention.outward`); this
module only supplies each one's constants and chains them.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy  # noqa: F401 (used by the doctests)
from sympy import ImmutableMatrix

from ..model.formulas import Recursion
from ..model.problem import Tool
from ..model.robot import Z, Link, Robot
from ..symbolic.context import SolveContext
from ..symbolic.simplify import compact_matrix, compact_product
from .applied import Applied, apply

ZERO = ImmutableMatrix.zeros(3, 1)


@dataclass(frozen=True)
class OutwardLink:
    """The recursions applied over one link: in frame i first (standard DH), then into frame j."""

    link: Link
    omega_before: Applied | None
    v_before: Applied | None
    omega: Applied
    v: Applied


def rates_of(robot: Robot) -> dict:
    """{joint variable: rate symbol} — ``theta1 -> dtheta1``, ``d3 -> dd3``."""
    return dict(zip(robot.joint_variables, robot.joint_rates))


def operands(recursion: Recursion, link: Link, rate) -> dict:
    """The constants of an outward recursion over ``link``: the rotation ${}^j_iR$, the offset
    ${}^iP_j$ (the lecture's ${}^iu_j$), the rate $k\\dot q_j$ and the axis $\\hat z$."""
    R, P, scaled = link.R.T, link.P, [[rate]]
    return {Recursion.ROTATE: {"R": R},
            Recursion.ANGULAR_RATE: {"rate": scaled, "axis": Z},
            Recursion.LEVER_U: {"u": P},
            Recursion.LEVER_U_SLIDE: {"u": P, "rate": scaled, "axis": Z},
            Recursion.ROTATE_RATE: {"R": R, "rate": scaled, "axis": Z},
            Recursion.ROTATE_LEVER: {"R": R, "P": P},
            Recursion.ROTATE_LEVER_SLIDE: {"R": R, "P": P, "rate": scaled, "axis": Z}}[recursion]


def outward_link(robot: Robot, link: Link, omega, v, rate, collect_on=(), *, shown: bool = True,
                 context: SolveContext | None = None) -> OutwardLink:
    """The twist of frame ``link.index`` from ${}^i\\omega_i$, ${}^iv_i$ (``omega``, ``v``) and the
    joint's ``rate`` (its rate symbol or number; anything for a fixed row). Quantities in frame i
    are simplified only when ``shown``; ``context``: the derivation's."""
    steps = robot.convention.outward[link.joint]
    rate = link.rate_scale * rate if link.movable else 0
    omega_before = v_before = None
    omega_in = omega
    if steps.omega_before is not None:
        omega_before = apply(steps.omega_before, (omega,), operands(steps.omega_before, link, rate), collect_on,
                             simplify=shown, context=context)
        omega_in = omega_before.value
    v_in = v
    if steps.v_before is not None:
        v_before = apply(steps.v_before, (v, omega_in), operands(steps.v_before, link, rate), collect_on,
                         simplify=shown, context=context)
        v_in = v_before.value
    new_omega = apply(steps.omega, (omega_in,), operands(steps.omega, link, rate), collect_on, context=context)
    v_inputs = (v_in,) if steps.v_before is not None else (v, omega)
    new_v = apply(steps.v, v_inputs, operands(steps.v, link, rate), collect_on, context=context)
    return OutwardLink(link, omega_before, v_before, new_omega, new_v)


def outward(robot: Robot, rates: dict, omega0=ZERO, v0=ZERO, collect_on=(), *,
            shown: bool = True, context: SolveContext | None = None) -> dict[int, OutwardLink]:
    r"""{j: the recursions over link j} for every link, from the base twist (``omega0``, ``v0``):
    ``links[j].omega.value``, ``links[j].v.value`` are ${}^j\omega_j$, ${}^jv_j$ (3x1, in frame j).

    ``rates`` maps each joint variable (the robot's own) to its rate (a symbol such as ``dtheta1`` or a
    number); a joint without one is an error, never a joint at rest.

    >>> from kinsolve.model.robot import DHRow
    >>> t1, a1 = sympy.symbols("theta1 a1")
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, a1, 0)])
    >>> link = outward(arm, rates_of(arm))[1]
    >>> list(link.omega.value), list(link.v.value), str(link.v_before.recursion)
    ([0, 0, dtheta1], [0, a1*dtheta1, 0], 'lever_u')
    """
    links: dict[int, OutwardLink] = {}
    omega, v = ImmutableMatrix(omega0), ImmutableMatrix(v0)
    for link in robot.links:
        rate = rates[link.q] if link.movable else 0
        links[link.index] = outward_link(robot, link, omega, v, rate, collect_on, shown=shown, context=context)
        omega, v = links[link.index].omega.value, links[link.index].v.value
    return links


def end_frame(robot: Robot, tool: Tool | None) -> int:
    """The end point's frame: the tool frame n+1 when there is a tool, else frame n."""
    return robot.n + 1 if tool is not None else robot.n


def turned(robot: Robot, x, source: int, target: int, collect_on=(), context: SolveContext | None = None
           ) -> ImmutableMatrix:
    r"""${}^t_sR\,x$: a free vector (or the columns of a matrix) of frame ``source`` expressed in
    frame ``target``, turned one link at a time -- each product small and compacted.  On a
    long arm with constant-angle atoms the entries are short intermediates
    (:mod:`kinsolve.symbolic.intermediates`), and one product by the chain's rotation costs less.
    Shapes: (3, k) -> (3, k).

    >>> from kinsolve.model.robot import DHRow
    >>> t1 = sympy.Symbol("theta1")
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, 1, 0)])
    >>> list(turned(arm, sympy.Matrix([1, 0, 0]), 1, 0))
    [cos(theta1), sin(theta1), 0]
    """
    x = ImmutableMatrix(x)
    if robot.constants and context is not None and context.names:   # entries are short intermediates:
        return compact_product(robot.rotation(target, source, context), x, collect_on, context)   # one product
    for link in reversed(robot.links[target:source]):      # towards the base
        x = compact_matrix(link.R * x, collect_on, context)
    for link in robot.links[source:target]:                # away from it
        x = compact_matrix(link.R.T * x, collect_on, context)
    return x


def end_twist(robot: Robot, twists: dict, frame: int, tool: Tool | None, collect_on=(),
              context: SolveContext | None = None) -> Applied:
    r"""$({}^mv;\ {}^m\omega)$ of the end point (the tool point, else the origin of frame n) in
    ``frame`` $m$, from the twist of the frame it is fixed to; the value is turned link by link
    (:func:`turned`), the record names the chain's rotation ${}^m_kR$."""
    k = tool.frame if tool else robot.n
    omega, v = twists[k]
    P = tool.position if tool else ZERO
    operands = {"R": robot.rotation(frame, k, context), "P": P}
    if frame == k:
        return apply(Recursion.END_TWIST, (v, omega), operands, collect_on, context=context)
    point = compact_matrix(ImmutableMatrix(v) + ImmutableMatrix(omega).cross(ImmutableMatrix(P)), collect_on, context)
    value = ImmutableMatrix(turned(robot, point, k, frame, collect_on, context).col_join(
        turned(robot, omega, k, frame, collect_on, context)))
    return Applied(Recursion.END_TWIST, tuple((n, ImmutableMatrix(m)) for n, m in operands.items()), value)


def end_quantities(robot: Robot, twists: dict, target: int, tool: Tool | None, collect_on=(),
                   context: SolveContext | None = None) -> tuple[Applied, Applied, int]:
    r"""(${}^t\omega$, ${}^tv$, the frame read) of the end point in ``target`` $t$ (which may be the
    end frame itself): a result that is the end frame's own twist is ``SAME``."""
    k = tool.frame if tool else robot.n
    omega, v = twists[k]
    if tool is None and target == robot.n:
        return (apply(Recursion.SAME, (omega,), {}, simplify=False),
                apply(Recursion.SAME, (v,), {}, simplify=False), k)
    if target == end_frame(robot, tool):
        R = tool.rotation.T
        w = apply(Recursion.ROTATE, (omega,), {"R": R}, collect_on, context=context)
        return w, apply(Recursion.END_VELOCITY, (v, omega), {"R": R, "P": tool.position}, collect_on,
                        context=context), k
    R = ImmutableMatrix(robot.rotation(target, k, context))   # the record; the values are turned link by link

    def record(recursion, x, **extra) -> Applied:
        operands = (("R", R), *((n, ImmutableMatrix(m)) for n, m in extra.items()))
        return Applied(recursion, operands, turned(robot, x, k, target, collect_on, context))
    w = record(Recursion.ROTATE, omega)
    if tool is None:
        return w, record(Recursion.ROTATE, v), k
    point = ImmutableMatrix(v) + ImmutableMatrix(omega).cross(tool.position)
    return w, record(Recursion.END_VELOCITY, point, P=tool.position), k
