"""The score histogram of a course, drawn with matplotlib: ``score_distribution.svg`` and ``.png``.

Ten bins of equal width from 0 to the sheet's points (the top bin includes the full score),
over the students exported to the gradebook; each bar is labelled with its count and a
dashed line marks the mean.  The same bytes on every run with the same data: the default
style, a fixed size, no dates or software names in the files, and a fixed salt for the
SVG's ids (matplotlib draws a random one otherwise).  The only text on the picture is the
sheet's title and kinsolve's own labels -- nothing from a submission -- and the title goes
through :func:`kinsolve.present.escape.plot_text` (no control characters, no ``$`` read
as mathematics).  matplotlib is imported here, when a picture is drawn.
"""
from __future__ import annotations

import io
from fractions import Fraction

from ..present.escape import plot_text
from .results import CourseResult, rounded
from .sheet import Sheet

BINS = 10
SVG_NAME, PNG_NAME = "score_distribution.svg", "score_distribution.png"
SIZE = (6.4, 3.2)     # inches
DPI = 100
SALT = "kinsolve-scores"
MARGINS = dict(left=0.1, right=0.98, bottom=0.15, top=0.9)   # fixed, so no layout pass is needed


def distribution(sheet: Sheet, course: CourseResult) -> list[tuple[Fraction, Fraction, int]]:
    """(low, high, students) per bin, over the exported submissions."""
    width = sheet.points / BINS
    counts = [0] * BINS
    for r in course.exported():
        counts[min(int(r.total / width), BINS - 1)] += 1
    return [(width * k, width * (k + 1), counts[k]) for k in range(BINS)]


def _figure(sheet: Sheet, course: CourseResult):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator
    bins = distribution(sheet, course)
    totals = [r.total for r in course.exported()]
    figure = Figure(figsize=SIZE, dpi=DPI)
    FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    width = float(sheet.points) / BINS
    bars = ax.bar([float(low) + width / 2 for low, _, _ in bins], [c for _, _, c in bins], width=0.9 * width,
                  color="#4a7ab5")
    ax.bar_label(bars, padding=2, fontsize=8)
    ax.set_xticks([float(low) for low, _, _ in bins] + [float(sheet.points)],
                  [rounded(low) for low, _, _ in bins] + [rounded(sheet.points)], fontsize=8)
    if totals:
        mean = sum(totals, Fraction(0)) / len(totals)
        ax.axvline(float(mean), color="#b5533c", linestyle="--", linewidth=1, label=f"mean {rounded(mean)}")
        ax.legend(fontsize=8, frameon=False, loc="upper left")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlim(0, float(sheet.points))
    ax.set_ylim(0, max([c for _, _, c in bins] + [1]) * 1.15)
    ax.set_xlabel(f"points (of {rounded(sheet.points)})", fontsize=9)
    ax.set_ylabel("students", fontsize=9)
    ax.set_title(plot_text(f"{sheet.title}: scores of {len(totals)} students"), fontsize=10)
    ax.spines[["top", "right"]].set_visible(False)
    figure.subplots_adjust(**MARGINS)
    return figure


def _saved(figure, fmt: str) -> bytes:
    buffer = io.BytesIO()
    figure.savefig(buffer, format=fmt, dpi=DPI, metadata={"Date": None, "Creator": None} if fmt == "svg"
                   else {"Software": None})
    return buffer.getvalue()


def score_pictures(sheet: Sheet, course: CourseResult) -> dict[str, bytes | str]:
    """The histogram as files: name -> SVG text and PNG bytes (one figure, saved twice)."""
    import matplotlib
    import matplotlib.style
    with matplotlib.style.context("default"), matplotlib.rc_context({"svg.hashsalt": SALT}):
        figure = _figure(sheet, course)
        return {SVG_NAME: _saved(figure, "svg").decode("utf-8"), PNG_NAME: _saved(figure, "png")}
