r"""Pictures for reports: the arm in its configuration, and maps some tasks add, as PNG.

Content and drawing are kept apart.  :func:`arm_geometry` reads a derivation and
returns numbers only: the origin and axes of every frame in the base frame,

$$ {}^0T_i = {}^0T_1\,{}^1T_2 \cdots {}^{i-1}T_i , $$

the robot's own link transforms evaluated at the derivation's ``values``.
:func:`draw_arm` draws those numbers with matplotlib (imported lazily; a bare
``Figure`` on the Agg canvas, no pyplot state) and :func:`plotted_origins`
reads the frame origins back from the drawn artists, so a test can hold the
picture against the forward kinematics.

Values the problem leaves open are filled in and named in the caption: joint
variables without a value are drawn at 0 (the zero configuration) and robot
parameters without a value (symbolic lengths) as ``DEFAULT_PARAMETER`` = 1.

Tasks may add pictures through ``PICTURE_HOOKS`` (task -> function of the
derivation returning pictures).  The one registered here, for ``singularity``,
maps $|\det J|$ over two varying joints from a scalar result named ``det``
(or ``manipulability``) and marks the singular curves $\det J = 0$.

>>> import sympy
>>> from kinsolve.derivation import Derivation
>>> from kinsolve.model.robot import DHRow, Robot
>>> t1, t2 = sympy.symbols("theta1 theta2")
>>> arm = Robot.from_rows("r2", "standard", [DHRow("revolute", t1, 0, 1, 0), DHRow("revolute", t2, 0, 1, 0)])
>>> geo = arm_geometry(Derivation("fk", "t", arm, (), (), ((t1, sympy.pi / 2), (t2, 0))))
>>> [tuple(round(c, 9) + 0.0 for c in f.origin) for f in geo.frames]
[(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 2.0, 0.0)]
>>> geo.planar
True
"""
from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy

from ..derivation import Derivation
from .notation import angle_text, latex, number, text

DEFAULT_PARAMETER = 1
FIGSIZE = (6.4, 5.2)          # inches; with DPI fixed, every PNG has the same pixel size
DPI = 100
AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")   # x red, y green, z blue
LINK_COLOR = "0.62"
SINGULARITY_MEASURES = ("det", "manipulability")
Vector = tuple[float, float, float]


@dataclass(frozen=True)
class FrameMark:
    """One frame as drawn: its number, origin and unit axes x, y, z, all in the base frame."""

    index: int
    origin: Vector
    axes: tuple[Vector, Vector, Vector]


@dataclass(frozen=True)
class ArmGeometry:
    """Everything the arm picture shows, as plain numbers and text."""

    robot: str
    frames: tuple[FrameMark, ...]              # frames 0..n
    joints: tuple[tuple[int, str], ...]        # (axis frame, joint type) per movable joint
    planar: bool
    configuration: str                         # e.g. "θ1 = 0, θ2 = 90°"
    assumptions: tuple[str, ...] = ()          # sentences naming the values the picture filled in


@dataclass(frozen=True)
class Picture:
    """A picture for a report: a file stem, alt text, caption and how to draw it."""

    name: str
    alt: str
    caption: str
    draw: Callable[[], object]                 # -> matplotlib Figure


# --- content: numbers from the derivation ---------------------------------------------------

def drawing_values(derivation: Derivation) -> tuple[dict, tuple[str, ...]]:
    """The derivation's values, completed for drawing, and sentences naming what was filled in.

    >>> t1, l1 = sympy.symbols("theta1 l1")
    >>> from kinsolve.model.robot import DHRow, Robot
    >>> arm = Robot.from_rows("r", "modified", [DHRow("revolute", t1, 0, l1, 0)])
    >>> drawing_values(Derivation("fk", "t", arm, (), ()))[1]
    ('No configuration given: drawn at the zero configuration.', 'Parameters without a value, drawn as 1: l1.')
    """
    robot = derivation.robot
    values = {s: sympy.sympify(v) for s, v in derivation.values}
    notes = []
    open_joints = [q for q in robot.joint_variables if q not in values]
    if open_joints:
        notes.append("No configuration given: drawn at the zero configuration."
                     if len(open_joints) == len(robot.joint_variables)
                     else "Joints without a value, drawn at 0: " + ", ".join(text(q) for q in open_joints) + ".")
    open_parameters = [s for s in robot.symbols if s not in values]
    if open_parameters:
        notes.append(f"Parameters without a value, drawn as {DEFAULT_PARAMETER}: "
                     + ", ".join(text(s) for s in open_parameters) + ".")
    values.update({q: sympy.Integer(0) for q in open_joints})
    values.update({s: sympy.Integer(DEFAULT_PARAMETER) for s in open_parameters})
    return values, tuple(notes)


def _numeric(matrix, values) -> np.ndarray:
    return np.array(sympy.Matrix(matrix).xreplace(values).evalf(), dtype=float)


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
    parts = []
    for q in derivation.robot.joint_variables:
        value = values[q]
        parts.append(f"{text(q)} = " + (angle_text(value) if q.name.startswith("theta") else number(float(value))))
    return ", ".join(parts)


def arm_geometry(derivation: Derivation) -> ArmGeometry:
    """Frames 0..n of the derivation's robot at the derivation's values."""
    robot = derivation.robot
    values, notes = drawing_values(derivation)
    T = np.eye(4)
    poses = [T]
    for link in robot.links:
        T = T @ _numeric(link.T, values)
        poses.append(T)
    frames = tuple(_mark(i, P) for i, P in enumerate(poses))
    scale = max(1.0, *(float(np.abs(f.origin).max()) for f in frames))
    return ArmGeometry(robot.name, frames, tuple((link.axis_frame, link.joint) for link in robot.joints),
                       _is_planar(frames, scale), configuration_text(derivation, values), notes)


def arm_caption(geo: ArmGeometry) -> str:
    """The caption: what is shown, the view, the configuration, and every assumption."""
    view = "top view (the arm is planar; z axes point out of the page ⊙ or into it ⊗)" if geo.planar \
        else "3D view"
    sentences = [f"The arm {geo.robot} at {geo.configuration}: links, joints (○ revolute, □ prismatic) "
                 f"and the x/y/z axes of every frame (red/green/blue), labelled with the frame number; {view}."]
    return " ".join(sentences + list(geo.assumptions))


def arm_picture(derivation: Derivation) -> Picture:
    """The arm picture of a derivation, ready to draw."""
    geo = arm_geometry(derivation)
    return Picture("arm", f"The arm {geo.robot} at {geo.configuration}", arm_caption(geo),
                   lambda: draw_arm(geo))


# --- drawing ------------------------------------------------------------------------------------

def _figure():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(figsize=FIGSIZE, dpi=DPI)
    FigureCanvasAgg(figure)
    return figure


def _groups(frames: tuple[FrameMark, ...]) -> list[tuple[str, FrameMark]]:
    """Frames that coincide (same origin and axes) share one set of arrows, labelled ``0,1``."""
    groups: list[tuple[list[int], FrameMark]] = []
    for f in frames:
        for numbers, first in groups:
            if np.allclose(first.origin, f.origin, atol=1e-9) and np.allclose(first.axes, f.axes, atol=1e-9):
                numbers.append(f.index)
                break
        else:
            groups.append(([f.index], f))
    return [(",".join(map(str, numbers)), f) for numbers, f in groups]


def _axis_length(geo: ArmGeometry) -> float:
    origins = np.array([f.origin for f in geo.frames])
    extent = float(np.ptp(origins, axis=0).max()) if len(origins) > 1 else 0.0
    return 0.22 * extent if extent > 1e-9 else 0.5


def draw_arm(geo: ArmGeometry):
    """A matplotlib Figure of the arm: 3D view for spatial arms, top view for planar ones."""
    figure = _figure()
    (_draw_top if geo.planar else _draw_3d)(figure, geo, _axis_length(geo))
    figure.suptitle(f"{geo.robot} at {geo.configuration}", fontsize=11)
    return figure


def _joint_style(kind: str) -> dict:
    return dict(marker="o" if kind == "revolute" else "s", markersize=11, markerfacecolor="none",
                markeredgecolor="0.15", markeredgewidth=1.5, linestyle="none", zorder=3)


def _draw_3d(figure, geo: ArmGeometry, length: float) -> None:
    ax = figure.add_subplot(projection="3d")
    ax.view_init(elev=24, azim=-56)
    origins = np.array([f.origin for f in geo.frames])
    ax.plot(*origins.T, color=LINK_COLOR, linewidth=4, gid="links")
    for frame, kind in geo.joints:
        ax.plot(*([c] for c in geo.frames[frame].origin), **_joint_style(kind))
    points = [origins]
    for label, f in _groups(geo.frames):
        o = np.array(f.origin)
        for k, (axis, color, name) in enumerate(zip(f.axes, AXIS_COLORS, "xyz")):
            d = length * np.array(axis)
            ax.quiver(*o, *d, color=color, linewidth=1.6, arrow_length_ratio=0.18)
            at = _label_position(o, f.axes, k, length)
            ax.text(*at, f"${name}_{{{label}}}$", color=color, fontsize=10, ha="center", va="center")
            points.append([at])
    _equal_box(ax, np.vstack(points))
    for setter, name in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
        setter(f"${name}_0$")


def _label_position(origin: np.ndarray, axes, k: int, length: float) -> np.ndarray:
    """Beside the tip of axis k, moved off the next axis's line so that labels clear the links."""
    return origin + length * (1.1 * np.array(axes[k]) - 0.18 * np.array(axes[(k + 1) % 3]))


def _equal_box(ax, points: np.ndarray) -> None:
    """Equal scales on x, y, z: a cube around every drawn point."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre, half = (low + high) / 2, max(float((high - low).max()) / 2, 1e-3) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def _draw_top(figure, geo: ArmGeometry, length: float) -> None:
    ax = figure.add_subplot()
    origins = np.array([f.origin for f in geo.frames])
    ax.plot(origins[:, 0], origins[:, 1], color=LINK_COLOR, linewidth=4, gid="links", zorder=1)
    for frame, kind in geo.joints:
        o = geo.frames[frame].origin
        ax.plot([o[0]], [o[1]], **_joint_style(kind))
    points = [origins[:, :2]]
    for label, f in _groups(geo.frames):
        o = np.array(f.origin[:2])
        for k, (axis, color, name) in enumerate(zip(f.axes[:2], AXIS_COLORS, "xy")):
            d = length * np.array(axis[:2])
            ax.annotate("", xy=o + d, xytext=o, zorder=4,
                        arrowprops=dict(arrowstyle="-|>", color=color, linewidth=1.6, shrinkA=0, shrinkB=0))
            at = _label_position(np.array(f.origin), f.axes, k, length)[:2]
            ax.text(*at, f"${name}_{{{label}}}$", color=color, fontsize=10, ha="center", va="center")
            points.append([o + d, at])
        out = f.axes[2][2] > 0
        ax.plot([o[0]], [o[1]], marker="o", markersize=7, markerfacecolor="white",
                markeredgecolor=AXIS_COLORS[2], linestyle="none", zorder=5)
        ax.plot([o[0]], [o[1]], marker="." if out else "x", markersize=5 if out else 4,
                color=AXIS_COLORS[2], linestyle="none", zorder=6)
        ax.annotate(f"$z_{{{label}}}$", xy=o, xytext=(-9, -11), textcoords="offset points",
                    color=AXIS_COLORS[2], fontsize=10, ha="right", va="top")
    ax.update_datalim(np.vstack(points))
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.12)
    ax.autoscale_view()
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("$x_0$")
    ax.set_ylabel("$y_0$")


def plotted_origins(figure) -> np.ndarray:
    """The frame origins 0..n as drawn (read back from the link line); z is NaN in a top view."""
    for ax in figure.axes:
        for line in ax.get_lines():
            if line.get_gid() == "links":
                if hasattr(line, "get_data_3d"):
                    return np.array(line.get_data_3d(), dtype=float).T
                xy = np.asarray(line.get_xydata(), dtype=float)
                return np.column_stack([xy, np.full(len(xy), np.nan)])
    raise ValueError("no arm in this figure")


def png_bytes(picture: Picture) -> bytes:
    """Draw a picture and encode it as PNG, reproducibly: default style, fixed size, no dates."""
    import matplotlib.style
    with matplotlib.style.context("default"):
        figure = picture.draw()
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=DPI, metadata={"Software": None})
    return buffer.getvalue()


# --- task hook: singularity map -------------------------------------------------------------------

PRISMATIC_RANGE = (-2.0, 2.0)   # the range a prismatic joint is mapped over
MAP_RESOLUTION = 181            # grid points per joint (2° steps for a revolute joint)


@dataclass(frozen=True, eq=False)
class SingularityMap:
    r"""A scalar singularity measure ($\det J$ or the manipulability) on a grid of two joints."""

    measure: str                       # the result's name: det or manipulability
    label: str                         # its LaTeX label
    joints: tuple[str, str]            # LaTeX of the two joint variables
    units: tuple[str, str]             # "deg" for a revolute joint, "" for a prismatic one
    grid: tuple[np.ndarray, np.ndarray]
    values: np.ndarray                 # the measure, signed when it is det J
    at: tuple[float, float] | None     # the problem's configuration in display units, if given
    assumptions: tuple[str, ...] = ()

    @property
    def signed(self) -> bool:
        return self.measure != "manipulability"


def _measure(derivation: Derivation):
    for name in SINGULARITY_MEASURES:
        step = derivation.quantity(name)
        if step is not None and step.is_scalar:
            return step
    return None


def _map_joints(derivation: Derivation, expression) -> list:
    """``meta`` ``map_joints`` if given, else the robot's joints if it has two, else those the measure depends on."""
    chosen = dict(derivation.meta).get("map_joints")
    joints = derivation.robot.joint_variables
    if chosen:
        return [q for q in joints if q.name in chosen]
    return list(joints) if len(joints) == 2 else [q for q in joints if q in expression.free_symbols]


def singularity_map(derivation: Derivation, resolution: int = MAP_RESOLUTION) -> SingularityMap | None:
    r"""The measure over two varying joints (see :func:`_map_joints`), on a grid.

    The other symbols take the derivation's values; what is missing is filled in as
    for the arm picture (joints 0, parameters 1).  ``None`` unless exactly two joints vary.
    """
    step = _measure(derivation)
    if step is None:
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
    revolute = [q.name.startswith("theta") for q in joints]
    # one step beyond ±180° so that singular curves on the border (θ = ±180°) are found too
    pitch = 2 * np.pi / (resolution - 1)
    axes = [np.linspace(-np.pi - pitch, np.pi + pitch, resolution + 2) if r
            else np.linspace(*PRISMATIC_RANGE, resolution) for r in revolute]
    X, Y = np.meshgrid(*axes)
    f = sympy.lambdify(joints, expression.xreplace(subs), "numpy")
    Z = np.broadcast_to(np.asarray(f(X, Y), dtype=float), X.shape).copy()
    shown = [np.degrees(a) if r else a for a, r in zip(axes, revolute)]
    at = None
    if all(q in given for q in joints):
        at = tuple(float(np.degrees(float(given[q])) if r else float(given[q])) for q, r in zip(joints, revolute))
    return SingularityMap(step.name, step.label.latex, tuple(latex(q) for q in joints),
                          tuple("deg" if r else "" for r in revolute), tuple(shown), Z, at,
                          tuple(n for n in notes if "configuration" not in n))


def draw_singularity_map(m: SingularityMap):
    """|measure| as a colour map, the singular curves in red, the problem's configuration as a star."""
    figure = _figure()
    ax = figure.add_subplot()
    X, Y = np.meshgrid(*m.grid)
    mesh = ax.pcolormesh(X, Y, np.abs(m.values), cmap="viridis", shading="auto")
    figure.colorbar(mesh, ax=ax, label=f"$|{m.label}|$")
    level = 0.0 if m.signed else 1e-3 * float(np.abs(m.values).max())
    curves = ax.contour(X, Y, m.values, levels=[level], colors="red", linewidths=2)
    curves.set_gid("singular")
    if m.at is not None:
        ax.plot(*m.at, marker="*", markersize=16, markerfacecolor="white", markeredgecolor="black",
                linestyle="none")
    for setter, name, unit in zip((ax.set_xlabel, ax.set_ylabel), m.joints, m.units):
        setter(f"${name}$" + (f" ({unit})" if unit else ""))
    for ticks, limits, unit in zip((ax.set_xticks, ax.set_yticks), (ax.set_xlim, ax.set_ylim), m.units):
        if unit == "deg":
            ticks(range(-180, 181, 90))
            limits(-180, 180)
    figure.suptitle(f"$|{m.label}|$ over ${m.joints[0]}$ and ${m.joints[1]}$", fontsize=11)
    return figure


def singular_curves(figure) -> np.ndarray:
    """Points of the drawn singular curves (display units), read back from the contour lines."""
    for ax in figure.axes:
        for artist in ax.collections:
            if artist.get_gid() == "singular":
                paths = artist.get_paths()
                return np.vstack([p.vertices for p in paths if len(p.vertices)]) if paths else np.zeros((0, 2))
    raise ValueError("no singular curves in this figure")


def singularity_pictures(derivation: Derivation) -> tuple[Picture, ...]:
    """The hook for ``singularity`` derivations: the map, when exactly two joints vary."""
    m = singularity_map(derivation)
    if m is None:
        return ()
    what = "|det J|" if m.signed else "the manipulability"
    caption = (f"{what[0].upper() + what[1:]} over ${m.joints[0]}$ and ${m.joints[1]}$; the red curves are the "
               f"singular configurations" + (" (det J = 0)." if m.signed else " (manipulability ≈ 0)."))
    if m.at is not None:
        caption += " The star marks the problem's configuration."
    caption += "".join(" " + n for n in m.assumptions)
    return (Picture("singularity-map", f"{what} over two joints", caption, lambda: draw_singularity_map(m)),)


PICTURE_HOOKS: dict[str, Callable[[Derivation], tuple[Picture, ...]]] = {
    "singularity": singularity_pictures,
}


def pictures(derivation: Derivation) -> tuple[Picture, ...]:
    """Every picture of a derivation: the arm, then what its task's hook adds."""
    hook = PICTURE_HOOKS.get(derivation.task)
    return (arm_picture(derivation), *(hook(derivation) if hook else ()))
