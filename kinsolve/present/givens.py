r"""What a report states before it solves: the problem in words, every given, and the notation it uses.

:func:`statement` says what the task asks; :func:`given_lines` lists every input the steps use
-- the DH table, the configuration, the parameters' values, the wrench, the tool frame
(${}^kP_{tool}$ and ${}^k_{tool}R$, written with the tool's frame number as the steps write
it), the joint rates, the wanted Cartesian velocity; :func:`notation_lines` defines the
symbols of a finished report that no step defines ($s_i$, $c_{ij}$, ${}^i_jR$, ${}^iP_j$, the
joint-axis frame of each $\tau_j$ ...), only those the report uses.  Every symbol is written by
the notation layer (:mod:`kinsolve.present.notation`, :mod:`kinsolve.present.labels`).

>>> notation_used(r"{}^{3}_{4}R\,{}^{4}f_{4} + s_{23}")
('rotation', 'sine')
"""
from __future__ import annotations

import re
import sympy

from ..symbolic.constants import ConstantAngle   # given under the DH table, in the legend
from ..derivation import Derivation, Quantity, Step
from ..model.problem import Problem
from ..model.inertia import GRAVITY_SYMBOL
from ..model.robot import Joint
from ..model.tasks import FORCE_METHOD_SYMBOLS
from ..tasks import TASKS
from .fitting import display
from .labels import in_frame, label, pair
from .notation import latex, length_text, value_latex
from .origin import report_origin_text
from .units import entry_units, joint_units, symbol_unit, unit_latex

def statement(problem: Problem) -> str:
    """The task in words (plain text): its task's own statement (:mod:`kinsolve.tasks`)."""
    task = TASKS.get(problem.task)
    return task.statement(problem) if task else f"Solve the task {problem.task}."


def description_paragraphs(problem, escape) -> list[str]:
    """A ``description:`` (of a problem, or of a sheet's :class:`~kinsolve.model.problem.Document`) as
    Markdown paragraphs, each escaped with ``escape``: plain text, a blank line starts a paragraph,
    the lines of one paragraph are joined.

    >>> description_paragraphs(Problem("t", "p", None, "fk", description="a *b*\\nc\\n\\nd"), lambda t: t)
    ['a *b* c', 'd']
    """
    paragraphs = re.split(r"\n[ \t]*\n", problem.description.strip())
    return [escape(" ".join(line.strip() for line in p.strip().splitlines())) for p in paragraphs if p.strip()]


# --- the givens -----------------------------------------------------------------------------------

def origin_line(problem: Problem, problem_link: str, escape) -> str:
    """Which robot definition the report used: ``Robot definition: tum_4r from the bundled library.``
    (a file's path relative to the report, as ``problem_link`` is)."""
    text = report_origin_text(problem.robot_origin, problem.path, problem_link)
    name = "" if problem.robot_origin.kind == "inline" else f"{problem.robot.name} "
    return f"Robot definition: {escape(name + text)}."


def _inline(tex: str) -> str:
    return "$" + tex.replace("|", r"\vert ") + "$"


def _column(m, robot=None) -> str:
    return latex(sympy.ImmutableMatrix(m), robot)


def _angle(robot, q, v, angle_latex) -> str:
    return angle_latex(v) if robot.is_angle(q) else latex(v, robot)


def given_steps(derivation: Derivation) -> tuple[Step, ...]:
    """The steps that only state an input (a wrench at its frame, the base's velocity): the Given
    section shows them, the steps do not repeat them."""
    return tuple(s for s in derivation.steps
                 if s.recursion is None and s.quantity in (Quantity.F, Quantity.N, Quantity.OMEGA, Quantity.V,
                                                           Quantity.OMEGA_DOT, Quantity.V_DOT, Quantity.GRAVITY))


def _given_what(derivation: Derivation, here: list, frame: int) -> str:
    """What a group of given steps at ``frame`` is, in words."""
    robot = derivation.robot
    if here[0].quantity is Quantity.GRAVITY:
        return "gravity, the acceleration of a falling body (each link's weight mᵢ·g⃗ at its centre of mass)"
    if here[0].quantity in (Quantity.OMEGA, Quantity.V, Quantity.OMEGA_DOT, Quantity.V_DOT):
        if here[0].quantity in (Quantity.OMEGA_DOT, Quantity.V_DOT) or any(
                s.quantity in (Quantity.OMEGA_DOT, Quantity.V_DOT) for s in here):
            return "the base at rest, given the acceleration opposite to gravity (its weight on every link)"
        return "the velocity of the base"
    if any(s.quantity in (Quantity.GRAVITY, Quantity.V_DOT) for s in derivation.steps):
        return "the wrench the end exerts on its environment" + (f" (frame {frame} is frame {robot.n})"
                                                                   if frame == robot.n + 1 else "")
    return "the wrench at the tool point" if frame == robot.n + 1 else f"the wrench at the origin of frame {frame}"


def _unit(unit: str | None) -> str:
    return rf"\,{unit_latex(unit)}" if unit else ""


def _with_unit(tex: str, unit: str | None) -> str:
    return tex + (rf"\;{unit_latex(unit)}" if unit else "")


def given_lines(problem: Problem, derivation: Derivation, angle_latex, escape) -> list[str]:
    """Bullet items (Markdown) of every input the steps use, in the lecture's notation -- numbers as the
    file writes them and, where it names its units, each with its unit."""
    robot, spec = derivation.robot, problem.spec
    joints = set(robot.joint_variables)
    items = []
    config = [f"{latex(q)} = {_angle(robot, q, v, angle_latex)}"
              + ("" if robot.is_angle(q) else _unit(symbol_unit(robot, q))) for q, v in derivation.values if q in joints]
    items.append("the configuration: " + ", ".join(_inline(c) for c in config) if config else
                 "the configuration: not given; the joint variables "
                 + ", ".join(_inline(latex(q)) for q in robot.joint_variables) + " stay symbolic")
    values = dict(derivation.values)
    known = [f"{latex(s)} = {value_latex(values[s])}{_unit(symbol_unit(robot, s))}" for s in robot.symbols
             if s in values]
    open_ = [_inline(latex(s)) for s in robot.symbols if s not in values]
    if known:
        items.append("the robot's parameters: " + ", ".join(_inline(c) for c in known))
    if open_:
        items.append("the robot's parameters " + ", ".join(open_) + ": symbolic")
    listed = joints | set(robot.symbols) | set(robot.joint_rates) | set(robot.joint_accelerations)      # the joint rates: their own line
    others = [f"{latex(s)} = {latex(v, robot)}" for s, v in derivation.values
              if s not in listed and not isinstance(s, ConstantAngle) and s != GRAVITY_SYMBOL]
    if others:
        items.append("values: " + ", ".join(_inline(c) for c in others))
    extra = [s for s in problem.symbols if s not in values and s.name not in FORCE_METHOD_SYMBOLS]
    if extra:
        items.append("symbols of the problem: " + ", ".join(_inline(latex(s)) for s in extra))
    steps = given_steps(derivation)
    for frame in dict.fromkeys(s.frame for s in steps):
        here = [s for s in steps if s.frame == frame]
        what = _given_what(derivation, here, frame) + f", in frame {frame}: "
        items.append(what + ", ".join(_inline(label(s).latex + " = " + _with_unit(
            _column(s.expression, robot), (entry_units(s, robot) or (None,))[0])) for s in here))
    items += _rates(problem, robot)
    items += _inertias(robot) + _gravity(derivation)
    items += _tool(spec, robot)
    if problem.changed:
        items.append("set on the command line in place of the problem file's values (`--set`): "
                     + ", ".join(_inline(f"{latex(q)} = {_angle(robot, q, v, angle_latex)}") for q, v in problem.changed))
    wanted = getattr(spec, "cartesian_velocity", None)
    if wanted is not None:
        rows = ", ".join(spec.rows) if spec.rows else "the rows of the Jacobian"
        ydot = _inline(r"\dot y = " + _column(wanted, robot))
        items.append(f"the wanted Cartesian velocity {ydot} (rows {escape(rows)}, in frame {spec.frame or 0})")
    torques = getattr(spec, "joint_torques", None)
    if torques is not None:
        tau = _inline(r"\tau = " + _with_unit(_column(torques, robot), None))
        items.append(f"the joint torques {tau} (for the forward dynamics)")
    return [f"- {item[0].upper()}{item[1:]}." for item in items]


def _rates(problem: Problem, robot) -> list[str]:
    spec = problem.spec
    if not TASKS[problem.task].lists_rates:
        return []
    lines = []
    for field, symbols, what in (("joint_velocities", robot.joint_rates, "rates"),
                                 ("joint_accelerations", robot.joint_accelerations, "accelerations")):
        if field == "joint_accelerations" and TASKS[problem.task].joint_order < 2:
            continue
        rates = dict(getattr(spec, field, ()) or ())
        if rates:
            units = joint_units(robot, load=False) if robot.units and field == "joint_velocities" \
                else (None,) * len(rates)
            lines.append(f"the joint {what}: " + ", ".join(_inline(f"{latex(r)} = {latex(v, robot)}{_unit(u)}")
                                                          for (r, v), u in zip(rates.items(), units)))
        else:
            lines.append(f"the joint {what} " + ", ".join(_inline(latex(r)) for r in symbols) + ": symbolic")
    return lines


def _gravity(derivation: Derivation) -> list[str]:
    """The number of g, where the derivation uses it."""
    values = dict(derivation.values)
    uses = any(GRAVITY_SYMBOL in s.expression.free_symbols for s in derivation.steps)
    if not uses or GRAVITY_SYMBOL not in values:
        return []
    return [f"the acceleration of gravity {_inline('g = ' + value_latex(values[GRAVITY_SYMBOL]))}"]


def _inertias(robot) -> list[str]:
    """Each loaded link's mass, centre of mass and tensor about it (frame i's axes)."""
    lines = []
    for link in robot.links:
        inertia = link.inertia
        if inertia is None or not inertia.loaded:
            continue
        i = link.index
        mass = inertia.mass
        parts = ["mass " + _inline(f"m_{{{i}}}" + ("" if isinstance(mass, sympy.Symbol) and mass.name == f"m{i}"
                                                   else f" = {latex(mass, robot)}")),
                 "centre of mass " + _inline(f"{{}}^{{{i}}}P_{{C_{{{i}}}}} = {_column(inertia.com, robot)}")]
        if any(x != 0 for x in inertia.inertia):
            parts.append("inertia " + _inline(f"{{}}^{{C_{{{i}}}}}I_{{{i}}} = {latex(inertia.inertia, robot)}"))
        lines.append(f"link {i}: " + ", ".join(parts))
    return lines


def _tool(spec, robot) -> list[str]:
    tool = getattr(spec, "tool", None)
    if tool is None:
        return []
    k, t = tool.frame, robot.n + 1
    P, R = in_frame("P", k, t), pair("R", k, t)
    rotation = "I" if tool.rotation == sympy.eye(3) else latex(tool.rotation)
    position = _with_unit(_column(tool.position, robot), robot.units.length if robot.units else None)
    return [f"the tool frame {{{t}}}, fixed to frame {k}: {_inline(P.latex + ' = ' + position)}, "
            f"{_inline(R.latex + ' = ' + rotation)}"]


# --- intermediate quantities ---------------------------------------------------------------------

INTERMEDIATES_HEADING = "Intermediate quantities"


def intermediate_lines(derivation: Derivation, number_latex) -> list[str]:
    r"""The intermediate quantities a solution uses (Markdown, under :data:`INTERMEDIATES_HEADING`):
    each $u_k = $ its definition in the joint variables, the constant angles and earlier $u$'s, in
    order, then their values at the configuration (``number_latex`` writes a float); none: no lines."""
    named, robot = derivation.intermediates, derivation.robot
    if not named:
        return []
    lines = ["", "The long parts of the expressions below are named, as in customized symbolic robot "
                 "models: each $u_k$ is defined from the joint variables, the constant angles and the "
                 "$u$'s before it, and stands for its definition exactly."]
    for u in named:
        lines += display(f"{latex(u.symbol)} = {latex(u.definition, robot)}")
    if any(u.value is not None for u in named):
        lines += ["At the configuration: " + ", ".join(_inline(f"{latex(u.symbol)} = {number_latex(u.value)}")
                                                       for u in named) + "."]
    return lines


# --- notation -------------------------------------------------------------------------------------

def _pattern(template: str) -> re.Pattern:
    """A regular expression matching a label built with placeholders ``@`` for its indices."""
    return re.compile(re.escape(template).replace("@", r"[^{}]+"))


def _kinds() -> dict[str, re.Pattern]:
    return {
        "rotation": _pattern(pair("R", "@", "@").latex),
        "transform": _pattern(pair("T", "@", "@").latex),
        "origin": _pattern(in_frame("P", "@", "@").latex),
        "offset": _pattern(in_frame("u", "@", "@").latex),
        "axis": re.compile(re.escape("{}^{") + r"[^{}]+\}\\hat z"),
        "sine": re.compile(r"(?<![A-Za-z\\])s_\{\d+\}"),
        "cosine": re.compile(r"(?<![A-Za-z\\])c_\{\d+\}"),
        "jacobian": re.compile(r"\{\}\^\{[^{}]+\}J(?!_[v\\])"),
        "dot": re.compile(r"\\dot\{\\theta\}|\\dot\{d\}"),
        "ddot": re.compile(r"\\ddot\{\\theta\}|\\ddot\{d\}"),
    }


def notation_used(tex: str) -> tuple[str, ...]:
    """The kinds of symbol (rotation, sine, ...) that the LaTeX ``tex`` uses."""
    return tuple(kind for kind, pattern in _kinds().items() if pattern.search(tex))


def _joint_axes(robot) -> str:
    """'τ₁ about z of frame 0, τ₂ about z of frame 1' in LaTeX: each joint's load and its axis frame."""
    parts = []
    for link in robot.joints:
        q = "n" if link.joint is Joint.REVOLUTE else "f"
        a = link.axis_frame
        tau = rf"\tau_{{{link.index}}}"
        parts.append(_inline(rf"{tau} = {{}}^{{{a}}}{q}_{{{a}}}\cdot{{}}^{{{a}}}\hat z_{{{a}}}"))
    return ", ".join(parts)


# the symbols of the dynamics: (a pattern of what the report's LaTeX holds, its definition); each
# written with its frame (^{i}F_{i}), so that the force method's wrench F_{1} ... N_{3} is not one
_IN_FRAME = r"\{\}\^\{[^{}]+\}"
DYNAMICS_NOTATION = (
    (re.escape(r"P_{C_"), r"{}^{i}P_{C_i}", "the centre of mass of link i, in frame {i}"),
    (re.escape(r"{}^{C_"), r"{}^{C_i}I_i", "the inertia tensor of link i about its centre of mass, in frame {i}'s axes"),
    (re.escape(r"\dot\omega"), r"{}^{i}\dot\omega_{i}", "the angular acceleration of link i, in frame {i}"),
    (re.escape(r"\dot v_{C_"), r"{}^{i}\dot v_{C_i}", "the acceleration of link i's centre of mass, in frame {i}"),
    (_IN_FRAME + r"F_\{", r"{}^{i}F_{i} = m_i\,{}^{i}\dot v_{C_i}", "the inertial force of link i"),
    (_IN_FRAME + r"N_\{", r"{}^{i}N_{i}", "the inertial moment of link i about its centre of mass"),
    (_IN_FRAME + r"W_\{", r"{}^{i}W_{i} = m_i\,{}^{i}g", "the weight of link i, at its centre of mass"),
    (r"\\tau(?![_A-Za-z])", r"\tau", "the joint torques (forces, at prismatic joints) as a column, joint by joint"),
    (re.escape(r"\tau_f"), r"\tau_f = B\dot q + T_c\operatorname{sign}\dot q", "the drives' friction"),
)


def _dynamics_notation(tex: str) -> list[str]:
    r"""The dynamics' symbols ``tex`` uses, defined.

    >>> [line.split(":")[-1] for line in _dynamics_notation(r"{}^{2}F_{2} + F_{1}")]
    [' the inertial force of link i']
    >>> _dynamics_notation(r"\begin{pmatrix}F_{1}\\N_{3}\end{pmatrix}")
    []
    """
    return [f"{_inline(symbol)}: {words}" for mark, symbol, words in DYNAMICS_NOTATION if re.search(mark, tex)]


def notation_lines(tex: str, derivation: Derivation) -> list[str]:
    """Bullet items defining the kinds of symbol ``tex`` (the report's LaTeX) uses, and nothing else."""
    robot, used = derivation.robot, set(notation_used(tex))
    i, j = "i", "j"
    items = []
    if used & {"sine", "cosine"}:
        items.append(", ".join(_inline(t) for t in (r"s_{i} = \sin\theta_i", r"c_{i} = \cos\theta_i",
                                                   r"s_{ij} = \sin(\theta_i + \theta_j)",
                                                   r"c_{ij} = \cos(\theta_i + \theta_j)"))
                     + " (and so on for more joints)")
    if "transform" in used:
        items.append(f"{_inline(pair('T', i, j).latex)}: the pose of frame {{j}} in frame {{i}} (a 4×4 "
                     "homogeneous transform); a DH row gives " + _inline(pair("T", "i-1", "i").latex))
    if "rotation" in used:
        items.append(f"{_inline(pair('R', i, j).latex)}: the rotation of frame {{j}} relative to frame {{i}} "
                     f"(the upper-left 3×3 block of {_inline(pair('T', i, j).latex)})")
    if "origin" in used:
        items.append(f"{_inline(in_frame('P', i, j).latex)}: the origin of frame {{j}} in frame {{i}} "
                     f"(the last column of {_inline(pair('T', i, j).latex)})")
    if "offset" in used:
        items.append(f"{_inline(in_frame('u', i, j).latex)}: the offset from the origin of frame {{i}} to that of "
                     "frame {j}, in frame {i}")
    if "axis" in used:
        items.append(_inline(r"{}^{i}\hat z_{i} = (0, 0, 1)^T") + ": the z axis of frame {i}, in frame {i}")
    if "\\tau" in tex:
        items.append("the load of joint j about (along, if prismatic) its axis, the z axis of its frame: "
                     + _joint_axes(robot))
    if "dot" in used:
        items.append(_inline(r"\dot\theta_i") + ", " + _inline(r"\dot d_i") + ": the rate of joint i (revolute, prismatic)")
    if "ddot" in used:
        items.append(_inline(r"\ddot\theta_i") + ", " + _inline(r"\ddot d_i")
                     + ": the acceleration of joint i (revolute, prismatic)")
    if "jacobian" in used:
        items.append(_inline(r"{}^{m}J") + ": the Jacobian of the end point in frame {m}, "
                     + _inline(r"\begin{pmatrix}{}^{m}v\\{}^{m}\omega\end{pmatrix} = {}^{m}J\,\dot q"))
    items += _dynamics_notation(tex)
    lost = [s for s in derivation.results if s.quantity is Quantity.LOST_DIRECTION]
    if lost:
        items.append(_inline(label(lost[0]).latex.replace(f"{{{lost[0].of}}}", "{k}", 1)
                             .replace(f"{{{lost[0].frame}}}", "{m}", 1))
                     + ": the direction in which the end point cannot move at singularity k, in frame {m}")
    wrench = next((s for s in derivation.steps if s.quantity is Quantity.WRENCH), None)
    if wrench is not None:
        items.append(f"{_inline(label(wrench).latex + ' = ' + _column(wrench.expression))}: "
                     "an arbitrary wrench at the end point (force, moment), for the force method")
    return [f"- {item[0].upper()}{item[1:]}." for item in items]

