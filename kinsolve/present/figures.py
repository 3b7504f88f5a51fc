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
                 f"and the x/y/z axes of every frame (red/green/blue), labelled with the frame number; {view}."]
    return " ".join(sentences + list(geo.assumptions))


def arm_picture(derivation: Derivation) -> Picture:
    """The arm picture of a derivation, ready to draw."""
    geo = arm_scene(derivation)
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


def _axis_length(geo: ArmScene) -> float:
    origins = np.array([f.origin for f in geo.frames])
    extent = float(np.ptp(origins, axis=0).max()) if len(origins) > 1 else 0.0
    return 0.22 * extent if extent > 1e-9 else 0.5


def draw_arm(geo: ArmScene):
    """A matplotlib Figure of the arm: 3D view for spatial arms, top view for planar ones."""
    figure = _figure()
    (_draw_top if geo.planar else _draw_3d)(figure, geo, _axis_length(geo))
    figure.suptitle(f"{geo.robot} at {geo.configuration}", fontsize=11)
    return figure


def _joint_style(kind: Joint) -> dict:
    return dict(marker="o" if kind is Joint.REVOLUTE else "s", markersize=11, markerfacecolor="none",
                markeredgecolor="0.15", markeredgewidth=1.5, linestyle="none", zorder=3)


def _draw_3d(figure, geo: ArmScene, length: float) -> None:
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


def _draw_top(figure, geo: ArmScene, length: float) -> None:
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


def pictures(derivation: Derivation) -> tuple[Picture, ...]:
    """Every picture of a derivation: the arm, then what its task's hook adds."""
    hook = PICTURE_HOOKS.get(derivation.task)
    return (arm_picture(derivation), *(hook(derivation) if hook else ()))
