r"""Outward velocity propagation, link by link from the base.

With the convention resolved into each link's axis (seen from frame $i$) and
lever (from the axis to the origin of frame $i$), one recursion serves both
DH conventions, in frame $i$:

$$ {}^i\omega_i = {}^i_{i-1}R\,{}^{i-1}\omega_{i-1} + \dot\theta_i\,\hat a_i, \qquad
   {}^iv_i = {}^i_{i-1}R\,({}^{i-1}v_{i-1} + {}^{i-1}\omega_{i-1}\times{}^{i-1}P_i)
             + \dot\theta_i\,\hat a_i\times\ell_i + \dot d_i\,\hat a_i $$

which is Craig's form in the modified convention ($\hat a_i = \hat z$,
$\ell_i = 0$) and the lecture's
${}^{i+1}v_{i+1} = {}^{i+1}_iR({}^iv_i + {}^i\omega_{i+1}\times{}^iu_{i+1})$ in the
standard one; $\dot\theta_i$ is the joint's rate times its ``rate_scale`` $k$ (a field
$k\,q + c$). For standard DH the steps also show the lecture's quantities in frame $i-1$
before the rotation, ${}^{i-1}\omega_i$ and the bracket ${}^{i-1}v_i$
(:func:`lecture_intermediates`).
"""
from __future__ import annotations

import sympy  # noqa: F401 (used by the doctests)
from sympy import ImmutableMatrix

from ..derivation import Derivation, Formula, Step, make_step
from ..model.robot import Robot
from ..present.notation import SUBSCRIPT, SUPERSCRIPT, coefficient, frame_label
from ..model.problem import Problem, Tool
from ..symbolic.simplify import compact_matrix, group_matrix_on_sums

ZERO = ImmutableMatrix.zeros(3, 1)
Z = ImmutableMatrix([0, 0, 1])

# (omega, v) formulas per convention and joint type, for joint j = i+1 between frames i and j;
# each as (LaTeX, text), with @i and @j standing for the frame numbers and @k for the joint's
# rate scale (nothing when it is 1)
FORMULAS = {
    "standard": {
        "revolute": ((r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@j}", "^@jR_@i·^@iω_@j"),
                     (r"{}^{@j}_{@i}R\,{}^{@i}v_{@j}", "^@jR_@i·^@iv_@j")),
        "prismatic": ((r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@i}", "^@jR_@i·^@iω_@i"),
                      (r"{}^{@j}_{@i}R\,{}^{@i}v_{@j}", "^@jR_@i·^@iv_@j")),
        "fixed": ((r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@i}", "^@jR_@i·^@iω_@i"),
                  (r"{}^{@j}_{@i}R\,{}^{@i}v_{@j}", "^@jR_@i·^@iv_@j")),
    },
    "modified": {
        "revolute": ((r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@i} + @k\dot\theta_{@j}\,\hat z", "^@jR_@i·^@iω_@i + @kθ̇_@j·ẑ"),
                     (r"{}^{@j}_{@i}R\,({}^{@i}v_{@i} + {}^{@i}\omega_{@i}\times{}^{@i}P_{@j})",
                      "^@jR_@i·(^@iv_@i + ^@iω_@i × ^@iP_@j)")),
        "prismatic": ((r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@i}", "^@jR_@i·^@iω_@i"),
                      (r"{}^{@j}_{@i}R\,({}^{@i}v_{@i} + {}^{@i}\omega_{@i}\times{}^{@i}P_{@j}) + @k\dot d_{@j}\,\hat z",
                       "^@jR_@i·(^@iv_@i + ^@iω_@i × ^@iP_@j) + @kḋ_@j·ẑ")),
        "fixed": ((r"{}^{@j}_{@i}R\,{}^{@i}\omega_{@i}", "^@jR_@i·^@iω_@i"),
                  (r"{}^{@j}_{@i}R\,({}^{@i}v_{@i} + {}^{@i}\omega_{@i}\times{}^{@i}P_{@j})",
                   "^@jR_@i·(^@iv_@i + ^@iω_@i × ^@iP_@j)")),
    },
}
# standard DH: the lecture's quantities of link j in frame i, before the rotation into frame j
# (${}^i\omega_{i+1}$ for a revolute joint, and the bracket ${}^iv_{i+1}$), as (LaTeX, text)
INTERMEDIATES = {
    "revolute": {"omega": (r"{}^{@i}\omega_{@i} + @k\dot\theta_{@j}\,{}^{@i}\hat z_{@i}", "^@iω_@i + @kθ̇_@j·^@iẑ_@i"),
                 "v": (r"{}^{@i}v_{@i} + {}^{@i}\omega_{@j}\times{}^{@i}u_{@j}", "^@iv_@i + ^@iω_@j × ^@iu_@j")},
    "prismatic": {"v": (r"{}^{@i}v_{@i} + {}^{@i}\omega_{@j}\times{}^{@i}u_{@j} + @k\dot d_{@j}\,{}^{@i}\hat z_{@i}",
                        "^@iv_@i + ^@iω_@j × ^@iu_@j + @kḋ_@j·^@iẑ_@i")},
    "fixed": {"v": (r"{}^{@i}v_{@i} + {}^{@i}\omega_{@i}\times{}^{@i}u_{@j}", "^@iv_@i + ^@iω_@i × ^@iu_@j")},
}


def fill(template: tuple[str, str], i: int, j: int, k=1) -> Formula:
    """Put frame numbers (and the rate scale ``k``) into a (LaTeX, text) template; in the text,
    ^n and _n become scripts.

    >>> fill(("{}^{@j}_{@i}R", "^@jR_@i"), 1, 2)
    Formula(latex='{}^{2}_{1}R', text='²R₁')
    >>> fill((r"a + @k\\dot\\theta_{@j}", "a + @kθ̇_@j"), 1, 2, -2).text
    'a - 2·θ̇₂'
    """
    k_tex, k_txt = coefficient(k)
    latex = template[0].replace("@i", str(i)).replace("@j", str(j)).replace("@k", k_tex).replace("+ -", "- ")
    text = template[1].replace("@k", k_txt).replace("+ -", "- ")
    for mark, n in (("@i", i), ("@j", j)):
        text = text.replace("^" + mark, str(n).translate(SUPERSCRIPT))
        text = text.replace("_" + mark, str(n).translate(SUBSCRIPT))
    return Formula(latex, text)


def _equation(name: str, frame: int, body: int, template, i: int, j: int, k) -> Formula:
    """``label = template`` for the quantity ``name`` of ``body`` in ``frame``."""
    filled = fill(template, i, j, k)
    tex, txt = frame_label(name, frame, body)
    return Formula(f"{tex} = {filled.latex}", f"{txt} = {filled.text}")


def velocity_formulas(robot: Robot, index: int) -> tuple[Formula, Formula]:
    """The formulas that give the twist of frame ``index`` from frame ``index - 1``."""
    link = robot.link(index)
    omega, v = FORMULAS[robot.convention.name][link.joint]
    return tuple(_equation(name, index, index, template, index - 1, index, link.rate_scale)
                 for name, template in (("omega", omega), ("v", v)))


def propagate_velocity(robot: Robot, rates: dict, omega0=ZERO, v0=ZERO,
                       collect_on=()) -> dict[int, tuple[ImmutableMatrix, ImmutableMatrix]]:
    r"""{i: (${}^i\omega_i$, ${}^iv_i$)} for every frame 0..n, each in its own frame.

    ``rates`` maps each joint variable to its rate (a symbol such as ``dtheta1`` or a number).

    >>> from kinsolve.model.robot import DHRow, Robot
    >>> t1, a1 = sympy.symbols("theta1 a1")
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, a1, 0)])
    >>> w, v = propagate_velocity(arm, {t1: sympy.Symbol("dtheta1")})[1]
    >>> list(w), list(v)
    ([0, 0, dtheta1], [0, a1*dtheta1, 0])
    """
    twists = {0: (ImmutableMatrix(omega0), ImmutableMatrix(v0))}
    for link in robot.links:
        omega, v = twists[link.index - 1]
        Rt = link.R.T
        new_omega = Rt * omega
        new_v = Rt * (v + omega.cross(link.P))
        if link.joint == "revolute":
            rate = link.rate_scale * rates[link.q]
            new_omega = new_omega + rate * link.axis
            new_v = new_v + rate * link.axis.cross(link.lever)
        elif link.joint == "prismatic":
            new_v = new_v + link.rate_scale * rates[link.q] * link.axis
        twists[link.index] = (compact_matrix(new_omega, collect_on), compact_matrix(new_v, collect_on))
    return twists


def point_velocity(omega, v, position) -> ImmutableMatrix:
    r"""Velocity of a point fixed to a moving frame: $v_P = v + \omega\times P$ (all in that frame)."""
    return ImmutableMatrix(v) + ImmutableMatrix(omega).cross(ImmutableMatrix(position))


def tool_twist(robot: Robot, twists: dict, tool: Tool | None, collect_on=()):
    """(ω, v, frame label) of the end point: the tool point in the tool frame, else the last frame."""
    if tool is None:
        return (*twists[robot.n], robot.n)
    omega, v = twists[tool.frame]
    Rt = tool.rotation.T
    return (compact_matrix(Rt * omega, collect_on),
            compact_matrix(Rt * point_velocity(omega, v, tool.position), collect_on), robot.n + 1)


def rates_of(robot: Robot) -> dict:
    """{joint variable: rate symbol} — ``theta1 -> dtheta1``, ``d3 -> dd3``."""
    return dict(zip(robot.joint_variables, robot.joint_rates))


def lecture_intermediates(link, omega, v, rate, collect_on=()) -> dict[str, ImmutableMatrix]:
    r"""Standard DH, joint $j = i+1$, in frame $i$: ${}^i\omega_j = {}^i\omega_i + k\dot\theta_j\,\hat z$
    (revolute) and the bracket ${}^iv_j = {}^iv_i + {}^i\omega_j\times{}^iu_j$ ($+\,k\dot d_j\,\hat z$
    prismatic), from ``omega``, ``v`` $= {}^i\omega_i, {}^iv_i$ and the joint's ``rate`` symbol."""
    omega_j = omega + link.rate_scale * rate * Z if link.joint == "revolute" else omega
    v_j = v + omega_j.cross(link.P)
    if link.joint == "prismatic":
        v_j = v_j + link.rate_scale * rate * Z
    return {"omega": compact_matrix(omega_j, collect_on), "v": compact_matrix(v_j, collect_on)}


def velocity_steps(robot: Robot, twists: dict, values, group: str = "", shown=None) -> list[Step]:
    """The propagation as derivation steps, frame 1 to n; for standard DH each link's quantities
    in frame i before the rotation into frame i+1 come first, as in the lecture.

    ``shown`` (a function of a vector) gives the form each vector is shown in; by default as
    propagated, collected on each joint rate (the Jacobian's columns).
    """
    steps = []
    rates = rates_of(robot)
    shown = shown or (lambda vector: vector)
    for j in range(1, robot.n + 1):
        link, i = robot.link(j), j - 1
        standard = link.axis_frame == i      # the joint turns about z_i: the lecture's bracket form
        inner = lecture_intermediates(link, *twists[i], rates.get(link.q, 0), robot.joint_rates) if standard else {}
        templates = INTERMEDIATES[link.joint] if standard else {}
        for name, vec, formula in zip(("omega", "v"), twists[j], velocity_formulas(robot, j)):
            if name in templates:
                steps.append(make_step(f"{name}_{i}_{j}", Formula(*frame_label(name, i, j)), shown(inner[name]),
                                       values, formula=_equation(name, i, j, templates[name], i, j, link.rate_scale),
                                       frame=i, group=group))
            steps.append(make_step(f"{name}_{j}", Formula(*frame_label(name, j)), shown(vec), values,
                                   formula=formula, frame=j, group=group))
    return steps


def in_frame(robot: Robot, vector, source: int, target: int, tool: Tool | None = None) -> ImmutableMatrix:
    r"""A free vector expressed in frame ``source`` re-expressed in ``target``: ${}^tR_s\,{}^sx$.

    ``source`` may be n+1, the tool frame.  The vector is turned one link at a time (each
    product small, each result compact), not by the whole chain's rotation.
    """
    x = ImmutableMatrix(vector)
    if source == robot.n + 1:
        x, source = compact_matrix(tool.rotation * x, robot.joint_rates), tool.frame
    for link in reversed(robot.links[target:source]):      # towards the base
        x = compact_matrix(link.R * x, robot.joint_rates)
    for link in robot.links[source:target]:                # away from it
        x = compact_matrix(link.R.T * x, robot.joint_rates)
    return x


def solve_velocity(problem: Problem) -> Derivation:
    """Velocity propagation; the end-frame (or tool-point) twist in the requested frame and the base."""
    robot, values = problem.robot, problem.values
    rates = rates_of(robot)
    values = {**values, **dict(problem.joint_velocities)}
    omega0, v0 = problem.base_velocity or (ZERO, ZERO)
    twists = propagate_velocity(robot, rates, omega0, v0, robot.joint_rates)
    def shown(vector):        # the lecture's form: common rate sums kept, a2·(θ̇1 + θ̇2)
        return group_matrix_on_sums(vector, robot.joint_rates)

    given = Formula("given (the base)", "given (the base)")
    steps = [make_step(f"{name}_0", Formula(*frame_label(name, 0)), vec, values, frame=0, formula=given)
             for name, vec in (("omega", omega0), ("v", v0))]
    steps += velocity_steps(robot, twists, values, shown=shown)
    omega, v, end = tool_twist(robot, twists, problem.tool, robot.joint_rates)
    frame = problem.frame if problem.frame is not None else end
    result = []
    for name, vec in (("omega", omega), ("v", v)):
        for target, key in ((frame, name), (0, f"{name}_0")):
            expressed = in_frame(robot, vec, end, target, problem.tool) if target != end else vec
            tex, txt = frame_label(name, target, end)
            twice = key != name and target == frame      # frame 0 asked for: one quantity, two names
            result.append(make_step(key, Formula(tex, txt), shown(expressed), values, frame=target,
                                    same_as=name if twice else ""))
    return Derivation("velocity", problem.title, robot, tuple(steps), tuple(result),
                      tuple(values.items()), meta=(("frame", frame),))
