r"""Pictures for reports, drawn from scenes with matplotlib: the arm, and the maps some tasks add.

A scene (:mod:`kinsolve.present.scene`) holds the numbers; here they are only drawn, on a bare
``Figure`` on the Agg canvas (matplotlib imported lazily, no pyplot state).
:func:`plotted_origins` and :func:`singular_curves` read back what was drawn, so that a test
can hold a picture against the forward kinematics.

Tasks may add pictures through ``PICTURE_HOOKS`` (task -> function of the derivation returning
pictures).  The one registered here, for ``singularity``, maps $|\det J|$ over two varying
joints and marks the singular curves $\det J = 0$.
"""
from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..derivation import Derivation
from ..model.robot import Joint
from .scene import ArmScene, FrameMark, SingularityMap, arm_scene, singularity_map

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


def arm_caption(geo: ArmScene) -> str:
    """The caption: what is shown, the view, the configuration, and every assumption."""
    view = "top view (the arm is planar; z axes point out of the page ⊙ or into it ⊗)" if geo.planar \
        else "3D view"
    sentences = [f"The arm {geo.robot} at {geo.configuration}: links, joints (○ revolute, □ prismatic) "
                 f"and the x/y/z axes of every frame (red/green/blue), labelled with the frame number "
                 f"(frames that share an axis share its label, x_{{0,1}}); {view}."]
    kinds = {"force": "the applied force (orange)", "moment": "the applied moment (purple)",
             "velocity": "the end point's velocity (black)"}
    shown = [kinds[w] for w in kinds if any(a.what == w for a in geo.arrows)]
    if shown:
        sentences.append(f"Arrows: {', '.join(shown)}, at the origin of their frame; their lengths are "
                         "scaled to the picture (each kind on its own), their directions are exact.")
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


def _axis_marks(frames: tuple[FrameMark, ...], axes=(0, 1, 2)) -> list[tuple[np.ndarray, int, np.ndarray, str]]:
    """One arrow per axis direction at each origin: (origin, axis 0/1/2, direction, frame numbers
    ``"0,1"``) -- frames that share an origin and an axis share its arrow and its label."""
    marks: list[tuple[np.ndarray, int, np.ndarray, list[int]]] = []
    for f in frames:
        for k in axes:
            o, d = np.array(f.origin), np.array(f.axes[k])
            same = next((m for m in marks if m[1] == k and np.allclose(m[0], o, atol=1e-9)
                         and np.allclose(m[2], d, atol=1e-9)), None)
            if same is not None:
                same[3].append(f.index)
            else:
                marks.append((o, k, d, [f.index]))
    return [(o, k, d, ",".join(map(str, numbers))) for o, k, d, numbers in marks]


def _axis_length(geo: ArmScene) -> float:
    origins = np.array([f.origin for f in geo.frames])
    extent = float(np.ptp(origins, axis=0).max()) if len(origins) > 1 else 0.0
    return 0.22 * extent if extent > 1e-9 else 0.5


ARROW_COLORS = {"force": "#ff7f0e", "moment": "#9467bd", "velocity": "black"}
LABEL_GID = "frame-label"


@dataclass(frozen=True)
class _Label:
    """A label to place: its text and colour, and the arrow it names (tail and head, 3D)."""

    text: str
    color: str
    tail: np.ndarray
    head: np.ndarray


def draw_arm(geo: ArmScene):
    """A matplotlib Figure of the arm: 3D view for spatial arms, top view for planar ones; the
    labels placed last, in screen space, where they overlap no other label."""
    figure = _figure()
    length = _axis_length(geo)
    ax, labels = (_draw_top if geo.planar else _draw_3d)(figure, geo, length)
    figure.suptitle(f"{geo.robot} at {geo.configuration}", fontsize=11)
    place_labels(figure, ax, labels)
    return figure


def _joint_style(kind: Joint) -> dict:
    return dict(marker="o" if kind is Joint.REVOLUTE else "s", markersize=11, markerfacecolor="none",
                markeredgecolor="0.15", markeredgewidth=1.5, linestyle="none", zorder=3)


def _arrow_vectors(geo: ArmScene, length: float) -> list[tuple[np.ndarray, np.ndarray, str, str]]:
    """(tail, vector, colour, label) of each task arrow, scaled per kind: the longest 1.6 axis lengths."""
    out = []
    for what in ARROW_COLORS:
        mine = [a for a in geo.arrows if a.what == what]
        biggest = max((float(np.linalg.norm(a.vector)) for a in mine), default=0.0)
        for a in mine:
            v = np.array(a.vector) * (1.6 * length / biggest)
            out.append((np.array(a.origin), v, ARROW_COLORS[what], f"${a.label}$"))
    return out


def _draw_3d(figure, geo: ArmScene, length: float):
    ax = figure.add_subplot(projection="3d")
    ax.view_init(elev=24, azim=-56)
    origins = np.array([f.origin for f in geo.frames])
    ax.plot(*origins.T, color=LINK_COLOR, linewidth=4, gid="links")
    for frame, kind in geo.joints:
        ax.plot(*([c] for c in geo.frames[frame].origin), **_joint_style(kind))
    points, labels = [origins], []
    for o, k, axis, numbers in _axis_marks(geo.frames):
        d = length * axis
        ax.quiver(*o, *d, color=AXIS_COLORS[k], linewidth=1.6, arrow_length_ratio=0.18)
        labels.append(_Label(f"${'xyz'[k]}_{{{numbers}}}$", AXIS_COLORS[k], o, o + d))
        points.append([o + 1.2 * d])
    for o, v, color, text in _arrow_vectors(geo, length):
        ax.quiver(*o, *v, color=color, linewidth=2.2, arrow_length_ratio=0.15, gid="task-arrow")
        labels.append(_Label(text, color, o, o + v))
        points.append([o + v])
    _equal_box(ax, np.vstack(points))
    for setter, name in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
        setter(f"${name}_0$")
    return ax, labels


def _equal_box(ax, points: np.ndarray) -> None:
    """Equal scales on x, y, z: a cube around every drawn point."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre, half = (low + high) / 2, max(float((high - low).max()) / 2, 1e-3) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def _draw_top(figure, geo: ArmScene, length: float):
    ax = figure.add_subplot()
    origins = np.array([f.origin for f in geo.frames])
    ax.plot(origins[:, 0], origins[:, 1], color=LINK_COLOR, linewidth=4, gid="links", zorder=1)
    for frame, kind in geo.joints:
        o = geo.frames[frame].origin
        ax.plot([o[0]], [o[1]], **_joint_style(kind))
    points, labels = [origins[:, :2]], []
    for o, k, axis, numbers in _axis_marks(geo.frames):
        if k == 2:                  # z along ±z0: a circle with a dot (out of the page) or a cross (into it)
            out = axis[2] > 0
            ax.plot([o[0]], [o[1]], marker="o", markersize=7, markerfacecolor="white",
                    markeredgecolor=AXIS_COLORS[2], linestyle="none", zorder=5)
            ax.plot([o[0]], [o[1]], marker="." if out else "x", markersize=5 if out else 4,
                    color=AXIS_COLORS[2], linestyle="none", zorder=6)
            labels.append(_Label(f"$z_{{{numbers}}}$", AXIS_COLORS[2], o, o))
            continue
        d = length * axis
        ax.annotate("", xy=(o + d)[:2], xytext=o[:2], zorder=4,
                    arrowprops=dict(arrowstyle="-|>", color=AXIS_COLORS[k], linewidth=1.6, shrinkA=0, shrinkB=0))
        labels.append(_Label(f"${'xyz'[k]}_{{{numbers}}}$", AXIS_COLORS[k], o, o + d))
        points.append([(o + 1.3 * d)[:2]])
    for o, v, color, text in _arrow_vectors(geo, length):
        if np.linalg.norm(v[:2]) < 1e-9 * max(1.0, float(np.linalg.norm(v))):     # along z: ⊙ / ⊗ at the point
            text = text + (" ⊙" if v[2] > 0 else " ⊗")
            labels.append(_Label(text, color, o, o))
            continue
        ax.annotate("", xy=(o + v)[:2], xytext=o[:2], zorder=4, gid="task-arrow",
                    arrowprops=dict(arrowstyle="-|>", color=color, linewidth=2.2, shrinkA=0, shrinkB=0))
        labels.append(_Label(text, color, o, o + v))
        points.append([(o + 1.2 * v)[:2]])
    ax.update_datalim(np.vstack(points))
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.12)
    ax.autoscale_view()
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("$x_0$")
    ax.set_ylabel("$y_0$")
    return ax, labels


# --- labels ----------------------------------------------------------------------------------------

def _screen(ax, point: np.ndarray) -> np.ndarray:
    """A point of the scene in display pixels, in a 2D or a 3D axes."""
    if hasattr(ax, "get_proj"):
        from mpl_toolkits.mplot3d import proj3d
        x, y, _ = proj3d.proj_transform(*point, ax.get_proj())
        return ax.transData.transform((x, y))
    return ax.transData.transform(point[:2])


def _candidates(tail: np.ndarray, head: np.ndarray, size: np.ndarray) -> list[np.ndarray]:
    """Centres to try for a label of ``size`` naming the arrow tail -> head (pixels): beyond the
    head along the arrow, farther and farther, then beside it, then beside the shaft."""
    d = head - tail
    n = float(np.linalg.norm(d))
    d = d / n if n > 1.0 else np.array([-0.7071, -0.7071])
    normal = np.array([-d[1], d[0]])
    half = 0.5 * (abs(d[0]) * size[0] + abs(d[1]) * size[1])
    side = 0.5 * (abs(normal[0]) * size[0] + abs(normal[1]) * size[1]) + 3
    out = [head + d * (half + r) for r in (4, 12, 22, 34, 48)]
    out += [head + d * (half + 2) + s * normal * side for s in (1, -1)]
    out += [tail + f * (head - tail) + s * normal * side for f in (0.6, 0.35, 0.8) for s in (1, -1)]
    out += [head + d * (half + 4) + s * normal * (side + k * size[1]) for k in (1, 2, 3) for s in (1, -1)]
    return out


def _overlap(a: np.ndarray, b: np.ndarray) -> float:
    """The overlap area of two boxes (x0, y0, x1, y1)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return max(w, 0.0) * max(h, 0.0)


def place_labels(figure, ax, labels: list[_Label]) -> None:
    """Put each label at the first of its candidate places whose box (with a margin) overlaps no
    label placed before it -- or, if every place does, where it overlaps least.  Positions are
    figure fractions, so PNG and SVG show the same layout."""
    figure.draw_without_rendering()
    renderer = figure.canvas.get_renderer()
    placed: list[np.ndarray] = []
    to_figure = figure.transFigure.inverted()
    for item in labels:
        text = figure.text(0, 0, item.text, color=item.color, fontsize=10, ha="center", va="center",
                           gid=LABEL_GID, transform=figure.transFigure)
        box = text.get_window_extent(renderer)
        size = np.array([box.width, box.height]) + 2.0
        tail, head = _screen(ax, item.tail), _screen(ax, item.head)
        best, best_cost = None, None
        for centre in _candidates(tail, head, size):
            bbox = np.r_[centre - size / 2, centre + size / 2]
            cost = sum(_overlap(bbox, other) for other in placed)
            if best_cost is None or cost < best_cost:
                best, best_cost = (centre, bbox), cost
            if cost == 0:
                break
        centre, bbox = best
        text.set_position(to_figure.transform(centre))
        placed.append(bbox)


def label_boxes(figure, renderer) -> list:
    """The display boxes of the placed labels, as ``renderer`` draws them (PNG: Agg, SVG: the SVG renderer)."""
    return [t.get_window_extent(renderer) for t in figure.texts if t.get_gid() == LABEL_GID]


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


# --- task hook: singularity map -------------------------------------------------------------------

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
    """The hook for ``singularity`` derivations: the map, when exactly two joints vary."""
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


PICTURE_HOOKS: dict[str, Callable[[Derivation], tuple[Picture, ...]]] = {
    "singularity": singularity_pictures,
}


def pictures(derivation: Derivation, picture: tuple = (), answers: bool = True) -> tuple[Picture, ...]:
    """Every picture of a derivation: the arm, then what its task's hook adds -- without ``answers``
    (a student's sheet) the arm with the givens' arrows alone: no result drawn, no hook's picture of
    results."""
    hook = PICTURE_HOOKS.get(derivation.task) if answers else None
    return (arm_picture(derivation, picture, answers), *(hook(derivation) if hook else ()))
