r"""Pictures for reports, drawn from scenes with matplotlib: the arm, and the maps some tasks add.

A scene (:mod:`kinsolve.present.scene`) holds the numbers -- the DH stick figure, the prismatic
joints' boxes, the axis and task arrows as drawn, the view; here they are only drawn, on a bare
``Figure`` on the Agg canvas (matplotlib imported lazily, no pyplot state), and the labels are
placed by :mod:`kinsolve.present.placement`.  :func:`plotted_stick`, :func:`plotted_origins` and
:func:`singular_curves` read back what was drawn, so that a test can hold a picture against the
forward kinematics.

A task names the kinds of extra picture it has (:attr:`kinsolve.tasks.Task.pictures`); each kind
is a function in ``PICTURE_KINDS`` of the derivation returning pictures.  The one here,
``singularity-map``, maps $|\det J|$ over two varying joints and marks the singular curves
$\det J = 0$.
"""
from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..derivation import Derivation
from ..model.robot import Joint
from ..tasks import TASKS
from .placement import Label, place_labels
from .scene import ArmScene, SingularityMap, arm_scene, singularity_map

FIGSIZE = (6.4, 5.2)          # inches; with DPI fixed, every PNG has the same pixel size
DPI = 100
AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")   # x red, y green, z blue
LINK_COLOR = "0.62"


@dataclass(frozen=True)
class Picture:
    """A picture for a report: a file stem, alt text, caption and how to draw it."""

    name: str
    alt: str
    caption: str
    draw: Callable[[], object]                 # -> matplotlib Figure


STEPS = {"standard": "$d_i$ along $z_{i-1}$, then $a_i$ along $x_i$",
         "modified": "$a_{i-1}$ along $x_{i-1}$, then $d_i$ along $z_i$"}


def arm_caption(geo: ArmScene) -> str:
    """The caption: what is shown, the view, the configuration, and every assumption."""
    view = "top view (the arm is planar; z axes point out of the page ⊙ or into it ⊗)" if geo.planar \
        else "3D view"
    sentences = [f"The arm {geo.robot} at {geo.configuration_math}: each link as its DH row's two steps "
                 f"({STEPS[geo.convention]}), a dot where they bend; joints (○ revolute, □ prismatic: a box "
                 "around its axis, on the link before it); the x/y/z axes of every frame (red/green/blue), "
                 "labelled with the frame number (frames that share an axis share its label, $x_{0,1}$); "
                 f"{view}."]
    kinds = {"force": "the applied force (orange)", "moment": "the applied moment (purple)",
             "velocity": "the end point's velocity (black)"}
    shown = [kinds[w] for w in kinds if any(a.what == w for a in geo.arrows)]
    if shown:
        sentences.append(f"Arrows: {', '.join(shown)}, at the origin of their frame, labelled with their value "
                         "in the frame of their symbol; their lengths are scaled to the picture (each kind on "
                         "its own), their directions are exact.")
    return " ".join(sentences + list(geo.assumptions))


def arm_picture(derivation: Derivation, picture: tuple = (), answers: bool = True) -> Picture:
    """The arm picture of a derivation, ready to draw (``picture``: the joint values the problem
    file asks its pictures to show; without ``answers``, only the givens' arrows)."""
    geo = arm_scene(derivation, picture, answers)
    return Picture("arm", f"The arm {geo.robot} at {geo.configuration}", arm_caption(geo),
                   lambda: draw_arm(geo))


# --- drawing ------------------------------------------------------------------------------------

def _figure():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(figsize=FIGSIZE, dpi=DPI)
    FigureCanvasAgg(figure)
    return figure


ARROW_COLORS = {"force": "#ff7f0e", "moment": "#9467bd", "velocity": "black"}
SLEEVE_PATH = (0, 1, 3, 2, 0, 4, 5, 7, 6, 4, 5, 1, 3, 7, 6, 2)    # every edge of a box's corners (Sleeve)
SLEEVE_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))


def draw_arm(geo: ArmScene):
    """A matplotlib Figure of the arm: 3D view for spatial arms, top view for planar ones; the
    labels placed last, in screen space, where they overlap no other label and no drawn mark."""
    figure = _figure()
    ax, labels = (_draw_top if geo.planar else _draw_3d)(figure, geo)
    figure.suptitle(f"{geo.robot} at {geo.configuration_math}", fontsize=11)
    place_labels(figure, ax, labels, [f.origin for f in geo.frames])
    return figure


def _joint_style(kind: Joint) -> dict:
    return dict(marker="o" if kind is Joint.REVOLUTE else "s", markersize=11, markerfacecolor="none",
                markeredgecolor="0.15", markeredgewidth=1.5, linestyle="none", zorder=3, gid="joint")


ELBOW_STYLE = dict(marker="o", markersize=4.5, color="0.3", linestyle="none", zorder=3, gid="elbow")


def _arrow_labels(geo: ArmScene) -> list[tuple[np.ndarray, np.ndarray, str, str]]:
    """(tail, drawn vector, colour, label with its value) of each task arrow."""
    return [(np.array(a.origin), np.array(a.drawn), ARROW_COLORS[a.what], f"${a.label} = {a.value}$")
            for a in geo.arrows]


def _draw_3d(figure, geo: ArmScene):
    ax = figure.add_subplot(projection="3d")
    ax.view_init(*geo.view)
    ax.set_proj_type("ortho")
    stick = np.array(geo.stick)
    ax.plot(*stick.T, color=LINK_COLOR, linewidth=4, gid="links")
    for e in geo.elbows:
        ax.plot(*([c] for c in e), **ELBOW_STYLE)
    for frame, kind in geo.joints:
        if kind is Joint.REVOLUTE:
            ax.plot(*([c] for c in geo.frames[frame].origin), **_joint_style(kind))
    for sleeve in geo.sleeves:
        _draw_sleeve(ax, np.array(sleeve.corners))
    points, labels = [stick], []
    for mark in geo.axes:
        o, k, numbers = np.array(mark.origin), mark.axis, mark.frames
        d = mark.length * np.array(mark.direction)
        ax.quiver(*o, *d, color=AXIS_COLORS[k], linewidth=1.6, arrow_length_ratio=0.18)
        labels.append(Label(f"${'xyz'[k]}_{{{numbers}}}$", AXIS_COLORS[k], o, o + d))
        points.append([o + 1.2 * d])
    for o, v, color, text in _arrow_labels(geo):
        ax.quiver(*o, *v, color=color, linewidth=2.2, arrow_length_ratio=0.15, gid="task-arrow")
        labels.append(Label(text, color, o, o + v))
        points.append([o + v])
    _equal_box(ax, np.vstack(points))
    _ticks(ax, (ax.xaxis, ax.yaxis, ax.zaxis), bins=5)
    for setter, name in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
        setter(f"${name}_0$")
    return ax, labels


def _draw_sleeve(ax, corners: np.ndarray) -> None:
    """A prismatic joint's box: light faces, dark edges."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    ax.add_collection3d(Poly3DCollection([corners[list(f)] for f in SLEEVE_FACES], facecolor="0.85",
                                         edgecolor="none", alpha=0.6))
    ax.plot(*corners[list(SLEEVE_PATH)].T, color="0.15", linewidth=1.3, gid="sleeve", zorder=3)


def _ticks(ax, axes, bins: int, steps=(1, 2, 5, 10)) -> None:
    """At most ``bins`` + 1 round ticks per axis, in small type, without an offset: labels that do not collide."""
    from matplotlib.ticker import MaxNLocator, ScalarFormatter
    for axis in axes:
        axis.set_major_locator(MaxNLocator(nbins=bins, steps=list(steps)))
        axis.set_major_formatter(ScalarFormatter(useOffset=False))
    ax.tick_params(labelsize=8)


def _equal_box(ax, points: np.ndarray) -> None:
    """Equal scales on x, y, z: a cube around every drawn point."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre, half = (low + high) / 2, max(float((high - low).max()) / 2, 1e-3) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def _draw_top(figure, geo: ArmScene):
    ax = figure.add_subplot()
    stick = np.array(geo.stick)
    ax.plot(stick[:, 0], stick[:, 1], color=LINK_COLOR, linewidth=4, gid="links", zorder=1)
    for e in geo.elbows:
        ax.plot([e[0]], [e[1]], **ELBOW_STYLE)
    for frame, kind in geo.joints:          # a prismatic joint's box seen along its axis (z): a square
        o = geo.frames[frame].origin
        ax.plot([o[0]], [o[1]], **_joint_style(kind))
    points, labels = [stick[:, :2]], []
    for mark in geo.axes:
        o, k, numbers = np.array(mark.origin), mark.axis, mark.frames
        if k == 2:                  # z along ±z0: a circle with a dot (out of the page) or a cross (into it)
            out = mark.direction[2] > 0
            ax.plot([o[0]], [o[1]], marker="o", markersize=7, markerfacecolor="white",
                    markeredgecolor=AXIS_COLORS[2], linestyle="none", zorder=5, gid="z-mark")
            ax.plot([o[0]], [o[1]], marker="." if out else "x", markersize=5 if out else 4,
                    color=AXIS_COLORS[2], linestyle="none", zorder=6)
            labels.append(Label(f"$z_{{{numbers}}}$", AXIS_COLORS[2], o, o))
            continue
        d = mark.length * np.array(mark.direction)
        ax.annotate("", xy=(o + d)[:2], xytext=o[:2], zorder=4,
                    arrowprops=dict(arrowstyle="-|>", color=AXIS_COLORS[k], linewidth=1.6, shrinkA=0, shrinkB=0))
        labels.append(Label(f"${'xyz'[k]}_{{{numbers}}}$", AXIS_COLORS[k], o, o + d))
        points.append([(o + 1.3 * d)[:2]])
    for o, v, color, text in _arrow_labels(geo):
        if np.linalg.norm(v[:2]) < 1e-9 * max(1.0, float(np.linalg.norm(v))):     # along z: ⊙ / ⊗ at the point
            labels.append(Label(text + (" ⊙" if v[2] > 0 else " ⊗"), color, o, o))
            continue
        ax.annotate("", xy=(o + v)[:2], xytext=o[:2], zorder=4, gid="task-arrow",
                    arrowprops=dict(arrowstyle="-|>", color=color, linewidth=2.2, shrinkA=0, shrinkB=0))
        labels.append(Label(text, color, o, o + v))
        points.append([(o + 1.2 * v)[:2]])
    ax.update_datalim(np.vstack(points))
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.12)
    ax.autoscale_view()
    _ticks(ax, (ax.xaxis, ax.yaxis), bins=6, steps=(1, 2, 2.5, 5, 10))
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("$x_0$")
    ax.set_ylabel("$y_0$")
    return ax, labels


def plotted_stick(figure) -> np.ndarray:
    """The stick figure as drawn, o_0, e_1, o_1, …, e_n, o_n (read back from the link line); z is NaN in
    a top view."""
    for ax in figure.axes:
        for line in ax.get_lines():
            if line.get_gid() == "links":
                if hasattr(line, "get_data_3d"):
                    return np.array(line.get_data_3d(), dtype=float).T
                xy = np.asarray(line.get_xydata(), dtype=float)
                return np.column_stack([xy, np.full(len(xy), np.nan)])
    raise ValueError("no arm in this figure")


def plotted_origins(figure) -> np.ndarray:
    """The frame origins 0..n as drawn: every other point of the stick figure."""
    return plotted_stick(figure)[0::2]


def png_bytes(picture: Picture) -> bytes:
    """Draw a picture and encode it as PNG, reproducibly: default style, fixed size, no dates."""
    return _encode(picture, "png", {"Software": None})


def svg_bytes(picture: Picture) -> bytes:
    """Draw a picture and encode it as SVG, reproducibly: text as paths (no fonts needed to show it),
    fixed ids (``svg.hashsalt``), no date or creator."""
    return _encode(picture, "svg", {"Date": None, "Creator": None})


def _encode(picture: Picture, fmt: str, metadata: dict) -> bytes:
    import matplotlib.style
    with matplotlib.style.context("default"), matplotlib.rc_context({"svg.hashsalt": picture.name + picture.caption,
                                                                     "svg.fonttype": "path"}):
        figure = picture.draw()
        buffer = io.BytesIO()
        figure.savefig(buffer, format=fmt, dpi=DPI, metadata=metadata)
    return buffer.getvalue()


# --- picture kind: singularity map ----------------------------------------------------------------

def draw_singularity_map(m: SingularityMap):
    """|measure| as a colour map, the singular curves in red, the problem's configuration as a star."""
    figure = _figure()
    ax = figure.add_subplot()
    X, Y = np.meshgrid(*m.grid)
    mesh = ax.pcolormesh(X, Y, np.abs(m.values), cmap="viridis", shading="auto", rasterized=True)   # an image in SVG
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
    """The picture kind ``singularity-map``: the map, when exactly two joints vary."""
    m = singularity_map(derivation)
    if m is None:
        return ()
    what = f"|{m.label_text}|"
    caption = (f"{what} over ${m.joints[0]}$ and ${m.joints[1]}$; the red curves are the singular "
               f"configurations ({m.label_text} " + ("= 0)." if m.signed else "≈ 0)."))
    if m.at is not None:
        caption += " The star marks the problem's configuration."
    caption += "".join(" " + n for n in m.assumptions)
    return (Picture("singularity-map", f"{what} over two joints", caption, lambda: draw_singularity_map(m)),)


# the kinds of extra picture a task may have (its :attr:`kinsolve.tasks.Task.pictures`), each a
# function of the derivation giving its pictures (none where it does not apply)
PICTURE_KINDS: dict[str, Callable[[Derivation], tuple[Picture, ...]]] = {
    "singularity-map": singularity_pictures,
}


def pictures(derivation: Derivation, picture: tuple = (), answers: bool = True) -> tuple[Picture, ...]:
    """Every picture of a derivation: the arm, then what its task's hook adds -- without ``answers``
    (a student's sheet) the arm with the givens' arrows alone: no result drawn, no hook's picture of
    results."""
    task = TASKS.get(derivation.task)
    kinds = task.pictures if task and answers else ()
    return (arm_picture(derivation, picture, answers), *(p for kind in kinds for p in PICTURE_KINDS[kind](derivation)))
