"""Labels placed last, in screen space: each near the arrow it names, on no other label and no drawn mark.

A label is tried on its arrow's line beyond the head, farther and farther, then beside the head,
beside the shaft, and on rings around the head; it goes to the first place whose box lies inside
the figure (a top view: inside its axes), overlaps no label placed before it (nor the title, an
axis title or a tick label) and no mark drawn with one of the ``OBSTACLE_GIDS`` (joints, elbow
points, prismatic joints' boxes, a top view's ⊙/⊗), and is nearer to its own arrow than to any
other frame's origin -- so that it is read as its frame's, not a neighbour's.  Where no place is
all that, the one that overlaps least (then: that is its own) is taken.  Positions are figure
fractions, so the PNG and the SVG show the same layout.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LABEL_GID = "frame-label"
OBSTACLE_GIDS = ("joint", "elbow", "sleeve", "z-mark")     # drawn marks no label may cover
RINGS = (10, 24, 40, 60, 84)                     # pixels beyond the head's box, for crowded places
RING_DIRECTIONS = 16


@dataclass(frozen=True)
class Label:
    """A label to place: its text and colour, and the arrow it names (tail and head, in data coordinates)."""

    text: str
    color: str
    tail: np.ndarray
    head: np.ndarray


def screen(ax, point: np.ndarray) -> np.ndarray:
    """A point of the scene in display pixels, in a 2D or a 3D axes."""
    if hasattr(ax, "get_proj"):
        from mpl_toolkits.mplot3d import proj3d
        x, y, _ = proj3d.proj_transform(*point, ax.get_proj())
        return ax.transData.transform((x, y))
    return ax.transData.transform(point[:2])


def candidates(tail: np.ndarray, head: np.ndarray, size: np.ndarray) -> list[np.ndarray]:
    """Centres to try for a label of ``size`` naming the arrow tail -> head (pixels): on the arrow's
    line beyond the head, the box clearing it by more and more, then beside it, beside the shaft,
    then on rings around the head, each ring starting along the arrow."""
    d = head - tail
    n = float(np.linalg.norm(d))
    d = d / n if n > 1.0 else np.array([-0.7071, -0.7071])
    normal = np.array([-d[1], d[0]])

    def reach(u):                       # half the box's extent along u
        return 0.5 * (abs(u[0]) * size[0] + abs(u[1]) * size[1])

    def beyond(r):                      # along the arrow until the box clears the head by r pixels
        return min((size[k] / 2 + r) / abs(d[k]) for k in (0, 1) if abs(d[k]) > 1e-9)

    half, side = reach(d), reach(normal) + 3
    out = [head + d * beyond(r) for r in (4, 12, 22, 34, 48)]
    out += [head + d * (half + 2) + s * normal * side for s in (1, -1)]
    out += [tail + f * (head - tail) + s * normal * side for f in (0.6, 0.35, 0.8) for s in (1, -1)]
    out += [head + d * (half + 4) + s * normal * (side + k * size[1]) for k in (1, 2, 3) for s in (1, -1)]
    for r in RINGS:
        for k in range(RING_DIRECTIONS):
            a = 2 * np.pi * k / RING_DIRECTIONS
            u = np.cos(a) * d + np.sin(a) * normal
            out.append(head + u * (reach(u) + r))
    return out


def _overlap(a: np.ndarray, b: np.ndarray) -> float:
    """The overlap area of two boxes (x0, y0, x1, y1)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return max(w, 0.0) * max(h, 0.0)


def _to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """The distance from p to the segment a-b."""
    ab = b - a
    t = 0.0 if float(ab @ ab) < 1e-12 else min(1.0, max(0.0, float((p - a) @ ab / (ab @ ab))))
    return float(np.linalg.norm(p - (a + t * ab)))


def owned(centre: np.ndarray, tail: np.ndarray, head: np.ndarray, others) -> bool:
    """Whether a label at ``centre`` is nearer to its arrow tail -> head than to each of the ``others``
    (the other frames' origins): read as that arrow's."""
    own = _to_segment(centre, tail, head)
    return all(np.linalg.norm(centre - p) > own for p in others)


def _box(extent) -> np.ndarray:
    return np.array([extent.x0, extent.y0, extent.x1, extent.y1])


def obstacle_boxes(figure, renderer, margin: float = 2.0) -> list[np.ndarray]:
    """The display boxes of the drawn marks no label may cover, with a margin."""
    return [_box(line.get_window_extent(renderer)) + np.array([-margin, -margin, margin, margin])
            for ax in figure.axes for line in ax.get_lines() if line.get_gid() in OBSTACLE_GIDS]


def _axis_texts(figure, renderer) -> list[np.ndarray]:
    """The display boxes of the axes' titles and tick labels (of the ticks in view)."""
    boxes = []
    for ax in figure.axes:
        for axis in (getattr(ax, name, None) for name in ("xaxis", "yaxis", "zaxis")):
            if axis is None:
                continue
            low, high = sorted(axis.get_view_interval())
            texts = [axis.label] + [t.label1 for t in axis.get_major_ticks()
                                    if low <= t.get_loc() <= high and t.label1.get_visible()]
            boxes += [_box(t.get_window_extent(renderer)) for t in texts if t.get_text()]
    return boxes


def place_labels(figure, ax, labels: list[Label], origins=()) -> None:
    """Put each label at the first of its candidate places that is free (see the module), or where it
    overlaps least; ``origins``: the frames' origins (data coordinates), which a label must be nearer
    to its own arrow than to."""
    figure.draw_without_rendering()
    renderer = figure.canvas.get_renderer()
    taken = [_box(t.get_window_extent(renderer)) for t in figure.texts] + _axis_texts(figure, renderer)
    blocked = obstacle_boxes(figure, renderer)
    points = [screen(ax, np.asarray(o, dtype=float)) for o in origins]
    bounds = np.array([0.0, 0.0, *figure.bbox.size]) if hasattr(ax, "get_proj") else _box(ax.bbox)
    to_figure = figure.transFigure.inverted()
    for item in labels:
        text = figure.text(0, 0, item.text, color=item.color, fontsize=10, ha="center", va="center",
                           gid=LABEL_GID, transform=figure.transFigure)
        extent = text.get_window_extent(renderer)
        size = np.array([extent.width, extent.height]) + 2.0
        tail, head = screen(ax, item.tail), screen(ax, item.head)
        others = [p for p in points if np.linalg.norm(p - tail) > 1.0]
        best, best_cost = None, None
        for centre in candidates(tail, head, size):
            bbox = np.r_[centre - size / 2, centre + size / 2]
            inside = bool(np.all(bbox[:2] >= bounds[:2]) and np.all(bbox[2:] <= bounds[2:]))
            covered = sum(_overlap(bbox, other) for other in taken + blocked) + (0 if inside else size.prod())
            cost = (covered, int(not owned(centre, tail, head, others)))
            if best_cost is None or cost < best_cost:
                best, best_cost = (centre, bbox), cost
            if cost == (0, 0):
                break
        centre, bbox = best
        text.set_position(to_figure.transform(centre))
        taken.append(bbox)


def label_boxes(figure, renderer) -> list:
    """The display boxes of the placed labels, as ``renderer`` draws them (PNG: Agg, SVG: the SVG renderer)."""
    return [t.get_window_extent(renderer) for t in figure.texts if t.get_gid() == LABEL_GID]
