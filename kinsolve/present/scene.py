r"""Figure data computed from the model: what a picture shows, as numbers and words -- nothing drawn.

:func:`arm_scene` gives the origin and axes of every frame in the base frame,

$$ {}^0T_i = {}^0T_1\,{}^1T_2 \cdots {}^{i-1}T_i , $$

the robot's own link transforms at the derivation's values
(:func:`kinsolve.kinematics.poses.frame_poses`), the DH stick figure read off them (each row's d
along z and a along x, bending at an elbow point), a box around each prismatic joint's axis, the
task's arrows scaled to the picture and labelled with their values, and a 3D view in which they
show; :func:`singularity_map` evaluates the rank measure of a singularity derivation over a grid
of two joints.  :mod:`kinsolve.present.figures` draws these scenes with matplotlib and computes
nothing.

Values the problem leaves open are filled in and named in the caption: joint
variables without a value are drawn at a configuration that is not singular (30° each, unless
that is singular; a problem file may choose one with ``picture: {configuration: …}``) and robot
parameters without a value (symbolic lengths) as ``DEFAULT_PARAMETER`` = 1.

>>> import sympy
>>> from kinsolve.derivation import Derivation
>>> from kinsolve.model.robot import DHRow, Robot
>>> t1, t2 = sympy.symbols("theta1 theta2")
>>> arm = Robot.from_rows("r2", "standard", [DHRow("revolute", t1, 0, 1, 0), DHRow("revolute", t2, 0, 1, 0)])
>>> t1, t2 = arm.joint_variables          # the robot's own: values are keyed by its joint symbols
>>> scene = arm_scene(Derivation("fk", "t", arm, (), None, ((t1, sympy.pi / 2), (t2, 0))))
>>> [tuple(round(c, 9) + 0.0 for c in f.origin) for f in scene.frames]
[(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 2.0, 0.0)]
>>> scene.planar, len(scene.stick), scene.elbows
(True, 5, ())
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import sympy

from ..derivation import Derivation, Quantity, Recursion
from ..derivation.results import SingularityResult
from ..kinematics.poses import frame_poses, regular_configuration
from ..model.robot import Joint
from ..symbolic.constants import free_variables
from ..symbolic.evaluation import value_at
from ..tasks import TASKS
from .labels import label
from .notation import angle_text, latex, number, text

DEFAULT_PARAMETER = 1
PRISMATIC_RANGE = (-2.0, 2.0)   # the range a prismatic joint is mapped over
MAP_RESOLUTION = 181            # grid points per joint (2° steps for a revolute joint)
# sizes as fractions of the arm's extent (the largest side of the box around its stick figure)
AXIS_LENGTH = 0.22              # a frame's axis arrows, unless another frame's origin lies on one
SLEEVE_LENGTH, SLEEVE_WIDTH = 0.16, 0.06       # the box of a prismatic joint
ARROW_LONGEST, ARROW_SHORTEST = 0.5, 0.25      # the longest arrow of each kind; any other at least
ARROW_SHOWN = 0.6               # the least part of an arrow's length the 3D view shows, where a view can
VIEW_ELEVATION = 24             # degrees
VIEW_AZIMUTHS = (-56, -30, -80, -10, -105, 30, 60, 120, 150, -150)   # degrees, tried in order
# the axis of frame i-1 a row's transform moves along first: d_i along z_{i-1} (standard,
# R_z T_z T_x R_x), a_{i-1} along x_{i-1} (modified, R_x T_x R_z T_z)
FIRST_TRANSLATION = {"standard": 2, "modified": 0}
Vector = tuple[float, float, float]


@dataclass(frozen=True)
class FrameMark:
    """One frame as drawn: its number, origin and unit axes x, y, z, all in the base frame."""

    index: int
    origin: Vector
    axes: tuple[Vector, Vector, Vector]


@dataclass(frozen=True)
class AxisMark:
    """One axis arrow as drawn: frames that share an origin and an axis share it and its label."""

    origin: Vector
    axis: int                                  # 0, 1, 2: x, y, z
    direction: Vector                          # unit, base frame
    frames: str                                # the frame numbers it labels: "0,1"
    length: float


@dataclass(frozen=True)
class Sleeve:
    """A prismatic joint as drawn: a box around its axis, centred where its slide starts (on the link
    before it), its 8 corners centre ± half its length along the axis ± half its width along the x and
    the y axis of the joint's axis frame (corner k: bit 2 the axis, bit 1 x, bit 0 y)."""

    joint: int
    centre: Vector
    axis: Vector
    corners: tuple[Vector, ...]


@dataclass(frozen=True)
class Arrow:
    """A vector drawn at a point (base frame): an applied force or moment, the end point's velocity."""

    origin: Vector
    vector: Vector                             # in the base frame, in its own units
    label: str                                 # LaTeX of its symbol
    what: str                                  # "force", "moment", "velocity" or "gravity"
    value: str = ""                            # its components in its own frame, rounded: "(0, 6, 0)"
    drawn: Vector = (0.0, 0.0, 0.0)            # the arrow as drawn: along ``vector``, scaled to the picture


@dataclass(frozen=True)
class ArmScene:
    """Everything the arm picture shows, as plain numbers and text."""

    robot: str
    frames: tuple[FrameMark, ...]              # frames 0..n
    joints: tuple[tuple[int, Joint], ...]      # (axis frame, joint kind) per movable joint
    planar: bool
    configuration: str                         # e.g. "θ₁ = 0, θ₂ = 90°"
    assumptions: tuple[str, ...] = ()          # sentences naming the values the picture filled in
    arrows: tuple[Arrow, ...] = ()
    stick: tuple[Vector, ...] = ()             # o_0, e_1, o_1, …, e_n, o_n: origins and elbow points
    sleeves: tuple[Sleeve, ...] = ()
    extent: float = 1.0                        # the largest side of the box around the stick figure
    view: tuple[float, float] = (VIEW_ELEVATION, VIEW_AZIMUTHS[0])   # elevation, azimuth of a 3D view
    configuration_math: str = ""               # the configuration, its joint variables in LaTeX
    axes: tuple[AxisMark, ...] = ()
    convention: str = "standard"               # the DH convention's name: how a row's steps go
    centres: tuple[Vector, ...] = ()           # the centres of mass of the links with mass (dynamics, gravity)

    @property
    def elbows(self) -> tuple[Vector, ...]:
        """The elbow points where the stick figure bends: each e_i apart from o_{i-1} and from o_i."""
        apart = 1e-9 * self.extent
        return tuple(e for o, e, p in zip(self.stick[0::2], self.stick[1::2], self.stick[2::2])
                     if min(np.linalg.norm(np.subtract(e, o)), np.linalg.norm(np.subtract(e, p))) > apart)


# --- the arm -----------------------------------------------------------------------------------------

def _math(symbol) -> str:
    """A symbol as inline LaTeX, for a caption: ``$d_{3}$``."""
    return f"${latex(symbol)}$"


def drawing_values(derivation: Derivation, picture: tuple = ()) -> tuple[dict, tuple[str, ...]]:
    r"""The derivation's values, completed for drawing, and sentences naming what was filled in.

    ``picture``: the joint values a problem file asks its pictures to show (``picture:
    {configuration: …}``), used for the joints the derivation leaves open.  Joints still open are
    drawn at a configuration that is not singular (:func:`kinsolve.kinematics.poses.regular_configuration`:
    30° each, if that is not singular), parameters without a value as ``DEFAULT_PARAMETER``.

    >>> t1, l1 = sympy.symbols("theta1 l1")
    >>> from kinsolve.model.robot import DHRow, Robot
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, l1, 0)])
    >>> drawing_values(Derivation("fk", "t", arm, (), None))[1]
    ('No configuration given: drawn at $\\theta_{1}$ = 30°, a configuration that is not singular.', 'Parameters without a value, drawn as 1: $l_{1}$.')
    """
    robot = derivation.robot
    values = {s: sympy.sympify(v) for s, v in derivation.values}
    notes = []
    open_parameters = [s for s in robot.symbols if s not in values]
    if open_parameters:
        notes.append(f"Parameters without a value, drawn as {DEFAULT_PARAMETER}: "
                     + ", ".join(_math(s) for s in open_parameters) + ".")
    values.update({s: sympy.Integer(DEFAULT_PARAMETER) for s in open_parameters})
    asked = {q: sympy.sympify(v) for q, v in picture if q not in values}
    values.update(asked)
    open_joints = [q for q in robot.joint_variables if q not in values]
    if open_joints:
        chosen, regular = regular_configuration(robot, values)
        values.update(chosen)
        shown = ", ".join(f"{_math(q)} = {_joint_text(robot, q, chosen[q])}" for q in open_joints)
        where = "a configuration that is not singular" if regular else "a singular configuration (no other was found)"
        notes.insert(0, (f"No configuration given: drawn at {shown}, {where}."
                         if len(open_joints) == len(robot.joint_variables) and not asked
                         else f"Joints without a value, drawn at {shown}, {where}."))
    elif asked and len(asked) == len(robot.joint_variables):
        notes.insert(0, "Drawn at the configuration the problem file gives for its pictures.")
    return values, tuple(notes)


def _joint_text(robot, q, value) -> str:
    return angle_text(value) if robot.is_angle(q) else number(float(value))


def _vec(v) -> Vector:
    return tuple(float(x) + 0.0 for x in v)


def _mark(index: int, T: np.ndarray) -> FrameMark:
    return FrameMark(index, _vec(T[:3, 3]), (_vec(T[:3, 0]), _vec(T[:3, 1]), _vec(T[:3, 2])))


def _is_planar(frames: tuple[FrameMark, ...], scale: float) -> bool:
    """All z axes along the base z and all origins in one plane z = const."""
    z0 = frames[0].origin[2]
    return all(abs(abs(f.axes[2][2]) - 1) < 1e-9 and abs(f.origin[2] - z0) < 1e-9 * scale for f in frames)


def configuration_text(derivation: Derivation, values: dict, name=text) -> str:
    """The joint values drawn, as text: ``θ₁ = 0, θ₂ = 90°`` (``name``: how a joint variable is written)."""
    return ", ".join(f"{name(q)} = {_joint_text(derivation.robot, q, values[q])}"
                     for q in derivation.robot.joint_variables)


def arm_scene(derivation: Derivation, picture: tuple = (), answers: bool = True) -> ArmScene:
    """Frames 0..n of the derivation's robot at the derivation's values (open ones filled in), its DH
    stick figure and prismatic joints' boxes, and the arrows of its task: the applied wrench at its
    frame, the end point's velocity (a result: not without ``answers``)."""
    robot = derivation.robot
    values, notes = drawing_values(derivation, picture)
    frames = tuple(_mark(i, P) for i, P in enumerate(frame_poses(robot, values)))
    scale = max(1.0, *(float(np.abs(f.origin).max()) for f in frames))
    stick = stick_figure(robot, frames)
    extent = _extent(stick)
    arrows, filled = _arrows(derivation, frames, values, answers)
    arrows = _scaled(arrows, extent)
    if answers and Quantity.V in _answer_arrows(derivation) and not any(a.what == "velocity" for a in arrows) and any(
            s.quantity is Quantity.V and isinstance(s.of, int) and s.of >= len(frames) for s in derivation.results):
        notes += ("The velocity of the tool point is not drawn (the drawing shows frames 0 to n).",)
    if filled:
        notes += (f"Symbols of the arrows without a value, drawn as {DEFAULT_PARAMETER}: "
                  + ", ".join(_math(s) for s in filled) + ".",)
    sleeves = _sleeves(robot, frames, stick, extent)
    centres = _centres(derivation, frames, values)
    return ArmScene(robot.name, frames, tuple((link.axis_frame, link.joint) for link in robot.joints),
                    _is_planar(frames, scale), configuration_text(derivation, values), notes, arrows,
                    stick, sleeves, extent, _view([a.drawn for a in arrows] + [s.axis for s in sleeves]),
                    configuration_text(derivation, values, _math), axis_marks(frames, extent),
                    robot.convention.name, centres)


def _loads(derivation: Derivation) -> bool:
    """Whether the derivation weighs the links: dynamics, or statics under gravity."""
    return any(s.quantity in (Quantity.GRAVITY, Quantity.V_DOT) and s.recursion is None for s in derivation.steps)


def _centres(derivation: Derivation, frames, values: dict) -> tuple[Vector, ...]:
    """The centre of mass of each link with mass, in the base frame (${}^0P_i + {}^0_iR\\,{}^iP_{C_i}$); symbols
    without a value taken as 1, as for the arrows."""
    if not _loads(derivation):
        return ()
    out = []
    for link in derivation.robot.links:
        if not link.loaded or link.index >= len(frames):
            continue
        com = link.inertia.com
        open_ = {s for e in com for s in free_variables(e)} - set(values)
        at = {**values, **{s: sympy.Integer(DEFAULT_PARAMETER) for s in open_}}
        entries = [value_at(e, at) for e in com]
        if any(v is None for v in entries):
            continue
        frame = frames[link.index]
        out.append(_vec(np.array(frame.origin) + np.array(_in_base(frame, entries))))
    return tuple(out)


def axis_marks(frames: tuple[FrameMark, ...], extent: float) -> tuple[AxisMark, ...]:
    """One arrow per axis direction at each origin, ``AXIS_LENGTH`` of the extent long -- shorter where
    another frame's origin lies on it (0.7 of the way there), so that it and its label end before that
    origin; frames that share an origin and an axis share the arrow."""
    marks: list[tuple[np.ndarray, int, np.ndarray, list[int]]] = []
    for f in frames:
        for k in range(3):
            o, d = np.array(f.origin), np.array(f.axes[k])
            same = next((m for m in marks if m[1] == k and np.allclose(m[0], o, atol=1e-9)
                         and np.allclose(m[2], d, atol=1e-9)), None)
            if same is not None:
                same[3].append(f.index)
            else:
                marks.append((o, k, d, [f.index]))
    return tuple(AxisMark(_vec(o), k, _vec(d), ",".join(map(str, numbers)), _axis_length(o, d, frames, extent))
                 for o, k, d, numbers in marks)


def _axis_length(o: np.ndarray, d: np.ndarray, frames, extent: float) -> float:
    """The length of the axis arrow at ``o`` along ``d`` (see :func:`axis_marks`)."""
    length = AXIS_LENGTH * extent
    for f in frames:
        t = float(d @ (np.array(f.origin) - o))
        off = float(np.linalg.norm(np.array(f.origin) - o - t * d))
        if 1e-9 * extent < t < 1.3 * length and off < 0.03 * extent:
            length = min(length, 0.7 * t)
    return length


# --- the stick figure and the prismatic joints' boxes --------------------------------------------------

def stick_figure(robot, frames: tuple[FrameMark, ...]) -> tuple[Vector, ...]:
    r"""$o_0, e_1, o_1, \dots, e_n, o_n$: each row's two translations one after the other.

    A row moves first along an axis of frame $i-1$ (``FIRST_TRANSLATION``: $d_i\,\hat z_{i-1}$ in the
    standard convention, $a_{i-1}\,\hat x_{i-1}$ in the modified one), then along an axis of frame $i$
    that is perpendicular to it ($a_i\,\hat x_i$, $d_i\,\hat z_i$): the elbow point $e_i$ is $o_i$
    projected onto the first line, read off the frames the link transforms put.
    """
    k = FIRST_TRANSLATION[robot.convention.name]
    points = [frames[0].origin]
    for before, after in zip(frames, frames[1:]):
        o, axis = np.array(before.origin), np.array(before.axes[k])
        points += [_vec(o + float(axis @ (np.array(after.origin) - o)) * axis), after.origin]
    return tuple(points)


def _extent(stick) -> float:
    """The largest side of the box around the stick figure (2 for an arm drawn as a point)."""
    extent = float(np.ptp(np.array(stick), axis=0).max())
    return extent if extent > 1e-9 else 2.0


def _sleeves(robot, frames, stick, extent: float) -> tuple[Sleeve, ...]:
    """A box along each prismatic joint's axis, centred where the row's d segment starts, on the link
    before the joint: $o_{i-1}$ in the standard convention (d comes first), $e_i$ in the modified one."""
    first = FIRST_TRANSLATION[robot.convention.name] == 2
    half = np.array([SLEEVE_LENGTH, SLEEVE_WIDTH, SLEEVE_WIDTH]) * extent / 2
    sleeves = []
    for link in robot.joints:
        if link.joint is not Joint.PRISMATIC:
            continue
        centre = np.array(stick[2 * link.index - (2 if first else 1)])
        x, y, z = (np.array(a) for a in frames[link.axis_frame].axes)
        corners = tuple(_vec(centre + s * half[0] * z + t * half[1] * x + u * half[2] * y)
                        for s in (-1, 1) for t in (-1, 1) for u in (-1, 1))
        sleeves.append(Sleeve(link.index, _vec(centre), _vec(z), corners))
    return tuple(sleeves)


# --- the arrows --------------------------------------------------------------------------------------

def _in_base(frame: FrameMark, vector) -> Vector:
    r"""A vector given in ``frame``, in the base frame: ${}^0_kR\,v$ from the frame's axes."""
    axes = np.array(frame.axes).T
    return _vec(axes @ np.asarray(vector, dtype=float).reshape(3))


# what an arrow of a step's quantity shows: a force or a moment at its frame, a velocity at its point
ARROW_KINDS = {Quantity.F: "force", Quantity.N: "moment", Quantity.V: "velocity"}


def _answer_arrows(derivation: Derivation) -> tuple[Quantity, ...]:
    """The result quantities the derivation's task draws on the arm (:attr:`kinsolve.tasks.Task.arrows`)."""
    task = TASKS.get(derivation.task)
    return task.arrows if task else ()


def _arrows(derivation: Derivation, frames, values: dict, answers: bool = True) -> tuple[tuple[Arrow, ...], tuple]:
    """The given force and moment (steps without a formula) at their frame's origin, and (with
    ``answers``) the first result of each quantity the task draws (a velocity task: the end
    point's linear velocity, at that point); symbols left open are taken as 1."""
    picked = [(s, ARROW_KINDS[s.quantity]) for s in derivation.steps
              if s.recursion is None and s.quantity in (Quantity.F, Quantity.N) and s.frame is not None]
    picked += [(s, "gravity") for s in derivation.steps       # gravity, or the base's acceleration −g⃗
               if s.recursion is None and s.quantity in (Quantity.GRAVITY, Quantity.V_DOT)]
    for quantity in _answer_arrows(derivation) if answers else ():
        ends = [s for s in derivation.results if s.quantity is quantity]
        picked += [(ends[0], ARROW_KINDS[quantity])] if ends else []
    arrows, filled = [], set()
    for step, what in picked:
        if (step.of if what == "velocity" else step.frame) >= len(frames):
            continue            # a tool frame: the drawing has frames 0..n only (arm_scene says so)
        # the intermediates and atoms are evaluated through their definitions and values, not filled
        open_ = {s for e in step.expression for s in free_variables(e)} - set(values)
        filled |= open_
        at_values = {**values, **{s: sympy.Integer(DEFAULT_PARAMETER) for s in open_}}
        entries = [value_at(e, at_values) for e in step.expression]
        if any(v is None for v in entries):
            continue
        vector = np.array(entries, dtype=float).reshape(3)
        if not np.any(np.abs(vector) > 1e-12):
            continue
        at = frames[step.of if what == "velocity" else step.frame]
        symbol = label(step).latex
        if step.quantity is Quantity.V_DOT:       # the trick's −g⃗: drawn as gravity itself
            vector, symbol = -vector, r"\vec g"
        arrows.append(Arrow(at.origin, _in_base(frames[step.frame], vector), symbol, what, vector_text(vector)))
    return tuple(arrows), tuple(sorted(filled, key=lambda s: s.name))


def vector_text(entries) -> str:
    """A vector's components to three significant digits of the largest, for an arrow's label.

    >>> vector_text([0, 6, 0]), vector_text([-0.22841, 0.000808095, 0.05]), vector_text([61, 0, 8.26])
    ('(0, 6, 0)', '(-0.228, 0.001, 0.05)', '(61, 0, 8.3)')
    """
    biggest = max(abs(float(x)) for x in entries)
    places = max(0, 2 - int(np.floor(np.log10(biggest)))) if biggest > 0 else 0
    return "(" + ", ".join(number(round(float(x), places)) for x in entries) + ")"


def _scaled(arrows: tuple[Arrow, ...], extent: float) -> tuple[Arrow, ...]:
    """Each arrow drawn along its vector: the longest of its kind ``ARROW_LONGEST`` of the arm's
    extent long, the others in proportion but at least ``ARROW_SHORTEST`` of it."""
    out = []
    for a in arrows:
        biggest = max(float(np.linalg.norm(b.vector)) for b in arrows if b.what == a.what)
        size = float(np.linalg.norm(a.vector))
        length = extent * max(ARROW_LONGEST * size / biggest, ARROW_SHORTEST)
        out.append(replace(a, drawn=_vec(np.array(a.vector) * (length / size))))
    return tuple(out)


def _view(directions) -> tuple[float, float]:
    r"""The 3D view (elevation, azimuth): the first of ``VIEW_AZIMUTHS`` in which each of the
    ``directions`` (the arrows', the prismatic joints' axes) shows at least ``ARROW_SHOWN`` of its
    length, else the one in which the least visible of them shows most.  The eye
    looks along $(\cos e\cos a, \cos e\sin a, \sin e)$; an arrow at an angle $\gamma$ to it shows
    $\sin\gamma$ of its length."""
    units = [np.array(d) / np.linalg.norm(d) for d in directions]

    def shown(azimuth: float) -> float:
        e, a = np.radians(VIEW_ELEVATION), np.radians(azimuth)
        eye = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        return min((float(np.sqrt(max(0.0, 1 - (u @ eye) ** 2))) for u in units), default=1.0)

    best = next((a for a in VIEW_AZIMUTHS if shown(a) >= ARROW_SHOWN), None)
    return VIEW_ELEVATION, best if best is not None else max(VIEW_AZIMUTHS, key=shown)


# --- the singularity map -------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class SingularityMap:
    r"""The rank measure ($\det J$, or $\det(J^TJ)$, $\det(JJ^T)$) on a grid of two joints."""

    signed: bool                       # det J changes sign at a singularity; the others touch 0
    label: str                         # its LaTeX label
    label_text: str                    # its label in text
    joints: tuple[str, str]            # LaTeX of the two joint variables
    units: tuple[str, str]             # "deg" for a revolute joint, "" for a prismatic one
    grid: tuple[np.ndarray, np.ndarray]
    values: np.ndarray                 # the measure, signed when it is det J
    at: tuple[float, float] | None     # the problem's configuration in display units, if given
    assumptions: tuple[str, ...] = ()


def _map_joints(derivation: Derivation, expression) -> list:
    """The robot's joints if it has two, else those the measure depends on."""
    joints = derivation.robot.joint_variables
    return list(joints) if len(joints) == 2 else [q for q in joints if q in expression.free_symbols]


def singularity_map(derivation: Derivation, resolution: int = MAP_RESOLUTION) -> SingularityMap | None:
    r"""The measure over two varying joints (see :func:`_map_joints`), on a grid.

    The other symbols take the derivation's values; what is missing is filled in as
    for the arm picture (joints 0, parameters 1).  ``None`` unless exactly two joints vary.
    """
    if not isinstance(derivation.result, SingularityResult):
        return None
    step = derivation.result.det
    if step is None:                   # the measure was too large to derive (see the notes)
        return None
    expression = step.expression[0, 0]
    joints = _map_joints(derivation, expression)
    if len(joints) != 2:
        return None
    values, notes = drawing_values(derivation)
    given = dict(derivation.values)
    subs = {s: v for s, v in values.items() if s not in joints}
    others = sorted(expression.free_symbols - set(joints) - set(subs), key=lambda s: s.name)
    subs.update({s: sympy.Integer(DEFAULT_PARAMETER) for s in others})
    if others:
        notes += (f"Other symbols, drawn as {DEFAULT_PARAMETER}: " + ", ".join(_math(s) for s in others) + ".",)
    revolute = [derivation.robot.is_angle(q) for q in joints]
    # one step beyond ±180° so that singular curves on the border (θ = ±180°) are found too
    pitch = 2 * np.pi / (resolution - 1)
    axes = [np.linspace(-np.pi - pitch, np.pi + pitch, resolution + 2) if r
            else np.linspace(*PRISMATIC_RANGE, resolution) for r in revolute]
    X, Y = np.meshgrid(*axes)
    from ..symbolic.intermediates import lambdify      # u_k computed from their definitions
    f = lambdify(joints, expression, "numpy", fixed=subs)
    Z = np.broadcast_to(np.asarray(f(X, Y), dtype=float), X.shape).copy()
    shown = [np.degrees(a) if r else a for a, r in zip(axes, revolute)]
    at = None
    if all(q in given for q in joints):
        at = tuple(float(np.degrees(float(given[q])) if r else float(given[q])) for q, r in zip(joints, revolute))
    return SingularityMap(step.recursion is Recursion.DET, label(step).latex, label(step).text,
                          tuple(latex(q) for q in joints),
                          tuple("deg" if r else "" for r in revolute), tuple(shown), Z, at,
                          tuple(n for n in notes if "configuration" not in n))
