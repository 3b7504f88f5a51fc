r"""Figure data computed from the model: what a picture shows, as numbers and words -- nothing drawn.

:func:`arm_scene` gives the origin and axes of every frame in the base frame,

$$ {}^0T_i = {}^0T_1\,{}^1T_2 \cdots {}^{i-1}T_i , $$

the robot's own link transforms at the derivation's values
(:func:`kinsolve.kinematics.poses.frame_poses`); :func:`singularity_map` evaluates the rank
measure of a singularity derivation over a grid of two joints.  :mod:`kinsolve.present.figures`
draws these scenes with matplotlib and computes nothing.

Values the problem leaves open are filled in and named in the caption: joint
variables without a value are drawn at a configuration that is not singular (30° each, unless
that is singular; a problem file may choose one with ``picture: {configuration: …}``) and robot
parameters without a value (symbolic lengths) as ``DEFAULT_PARAMETER`` = 1.

>>> import sympy
>>> from kinsolve.derivation import Derivation
>>> from kinsolve.model.robot import DHRow, Robot
>>> t1, t2 = sympy.symbols("theta1 theta2")
>>> arm = Robot.from_rows("r2", "standard", [DHRow("revolute", t1, 0, 1, 0), DHRow("revolute", t2, 0, 1, 0)])
>>> scene = arm_scene(Derivation("fk", "t", arm, (), None, ((t1, sympy.pi / 2), (t2, 0))))
>>> [tuple(round(c, 9) + 0.0 for c in f.origin) for f in scene.frames]
[(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 2.0, 0.0)]
>>> scene.planar
True
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy

from ..derivation import Derivation, Quantity, Recursion
from ..derivation.results import SingularityResult
from ..kinematics.poses import frame_poses, regular_configuration
from ..model.robot import Joint
from ..symbolic.constants import free_variables, value_at
from .labels import label
from .notation import angle_text, latex, number, text

DEFAULT_PARAMETER = 1
PRISMATIC_RANGE = (-2.0, 2.0)   # the range a prismatic joint is mapped over
MAP_RESOLUTION = 181            # grid points per joint (2° steps for a revolute joint)
Vector = tuple[float, float, float]


@dataclass(frozen=True)
class FrameMark:
    """One frame as drawn: its number, origin and unit axes x, y, z, all in the base frame."""

    index: int
    origin: Vector
    axes: tuple[Vector, Vector, Vector]


@dataclass(frozen=True)
class Arrow:
    """A vector drawn at a point (base frame): an applied force or moment, the end point's velocity."""

    origin: Vector
    vector: Vector                             # in the base frame, in its own units
    label: str                                 # LaTeX of its symbol
    what: str                                  # "force", "moment" or "velocity"


@dataclass(frozen=True)
class ArmScene:
    """Everything the arm picture shows, as plain numbers and text."""

    robot: str
    frames: tuple[FrameMark, ...]              # frames 0..n
    joints: tuple[tuple[int, Joint], ...]      # (axis frame, joint kind) per movable joint
    planar: bool
    configuration: str                         # e.g. "θ1 = 0, θ2 = 90°"
    assumptions: tuple[str, ...] = ()          # sentences naming the values the picture filled in
    arrows: tuple[Arrow, ...] = ()


# --- the arm -----------------------------------------------------------------------------------------

def drawing_values(derivation: Derivation, picture: tuple = ()) -> tuple[dict, tuple[str, ...]]:
    """The derivation's values, completed for drawing, and sentences naming what was filled in.

    ``picture``: the joint values a problem file asks its pictures to show (``picture:
    {configuration: …}``), used for the joints the derivation leaves open.  Joints still open are
    drawn at a configuration that is not singular (:func:`kinsolve.kinematics.poses.regular_configuration`:
    30° each, if that is not singular), parameters without a value as ``DEFAULT_PARAMETER``.

    >>> t1, l1 = sympy.symbols("theta1 l1")
    >>> from kinsolve.model.robot import DHRow, Robot
    >>> arm = Robot.from_rows("r", "standard", [DHRow("revolute", t1, 0, l1, 0)])
    >>> drawing_values(Derivation("fk", "t", arm, (), None))[1]
    ('No configuration given: drawn at θ₁ = 30°, a configuration that is not singular.', 'Parameters without a value, drawn as 1: l1.')
    """
    robot = derivation.robot
    values = {s: sympy.sympify(v) for s, v in derivation.values}
    notes = []
    open_parameters = [s for s in robot.symbols if s not in values]
    if open_parameters:
        notes.append(f"Parameters without a value, drawn as {DEFAULT_PARAMETER}: "
                     + ", ".join(text(s) for s in open_parameters) + ".")
    values.update({s: sympy.Integer(DEFAULT_PARAMETER) for s in open_parameters})
    asked = {q: sympy.sympify(v) for q, v in picture if q not in values}
    values.update(asked)
    open_joints = [q for q in robot.joint_variables if q not in values]
    if open_joints:
        chosen, regular = regular_configuration(robot, values)
        values.update(chosen)
        shown = ", ".join(f"{text(q)} = {_joint_text(robot, q, chosen[q])}" for q in open_joints)
        where = "a configuration that is not singular" if regular else "a singular configuration (no other was found)"
        notes.insert(0, (f"No configuration given: drawn at {shown}, {where}."
                         if len(open_joints) == len(robot.joint_variables) and not asked
                         else f"Joints without a value, drawn at {shown}, {where}."))
    elif asked and len(asked) == len(robot.joint_variables):
        notes.insert(0, "Drawn at the configuration the problem file gives for its pictures.")
    return values, tuple(notes)


def _joint_text(robot, q, value) -> str:
    return angle_text(value) if robot.is_angle(q) else number(float(value))


def _mark(index: int, T: np.ndarray) -> FrameMark:
    def vec(v) -> Vector:
        return tuple(float(x) + 0.0 for x in v)
    return FrameMark(index, vec(T[:3, 3]), (vec(T[:3, 0]), vec(T[:3, 1]), vec(T[:3, 2])))


def _is_planar(frames: tuple[FrameMark, ...], scale: float) -> bool:
    """All z axes along the base z and all origins in one plane z = const."""
    z0 = frames[0].origin[2]
    return all(abs(abs(f.axes[2][2]) - 1) < 1e-9 and abs(f.origin[2] - z0) < 1e-9 * scale for f in frames)


def configuration_text(derivation: Derivation, values: dict) -> str:
    """The joint values drawn, as text: ``θ1 = 0, θ2 = 90°``."""
    return ", ".join(f"{text(q)} = {_joint_text(derivation.robot, q, values[q])}"
                     for q in derivation.robot.joint_variables)


def arm_scene(derivation: Derivation, picture: tuple = (), answers: bool = True) -> ArmScene:
    """Frames 0..n of the derivation's robot at the derivation's values (open ones filled in), and
    the arrows of its task: the applied wrench at its frame, the end point's velocity (a result: not
    without ``answers``)."""
    robot = derivation.robot
    values, notes = drawing_values(derivation, picture)
    frames = tuple(_mark(i, P) for i, P in enumerate(frame_poses(robot, values)))
    scale = max(1.0, *(float(np.abs(f.origin).max()) for f in frames))
    arrows, filled = _arrows(derivation, frames, values, answers)
    if answers and derivation.task == "velocity" and not any(a.what == "velocity" for a in arrows) and any(
            s.quantity is Quantity.V and isinstance(s.of, int) and s.of >= len(frames) for s in derivation.results):
        notes += ("The velocity of the tool point is not drawn (the drawing shows frames 0 to n).",)
    if filled:
        notes += (f"Symbols of the arrows without a value, drawn as {DEFAULT_PARAMETER}: "
                  + ", ".join(text(s) for s in filled) + ".",)
    return ArmScene(robot.name, frames, tuple((link.axis_frame, link.joint) for link in robot.joints),
                    _is_planar(frames, scale), configuration_text(derivation, values), notes, arrows)


def _in_base(frame: FrameMark, vector) -> Vector:
    r"""A vector given in ``frame``, in the base frame: ${}^0_kR\,v$ from the frame's axes."""
    axes = np.array(frame.axes).T
    return tuple(float(x) + 0.0 for x in axes @ np.asarray(vector, dtype=float).reshape(3))


def _arrows(derivation: Derivation, frames, values: dict, answers: bool = True) -> tuple[tuple[Arrow, ...], tuple]:
    """The given force and moment (steps without a formula) at their frame's origin, and for a
    velocity derivation (with ``answers``) the end point's linear velocity; symbols left open are taken as 1."""
    picked = [(s, "force" if s.quantity is Quantity.F else "moment") for s in derivation.steps
              if s.recursion is None and s.quantity in (Quantity.F, Quantity.N) and s.frame is not None]
    if answers and derivation.task == "velocity":
        ends = [s for s in derivation.results if s.quantity is Quantity.V]
        picked += [(ends[0], "velocity")] if ends else []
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
        arrows.append(Arrow(at.origin, _in_base(frames[step.frame], vector), label(step).latex, what))
    return tuple(arrows), tuple(sorted(filled, key=lambda s: s.name))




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
        notes += (f"Other symbols, drawn as {DEFAULT_PARAMETER}: " + ", ".join(text(s) for s in others) + ".",)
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
