"""``summary.md`` and ``score_distribution.svg``: how the course did, item by item.

The distribution counts the students exported to the gradebook, in ten bins of equal width from 0 to the sheet's points (the top bin
includes the full score).  Per item it counts each verdict; it lists where
students first went wrong, and every submission that needs a person's attention.
The picture is plain SVG written here (no plotting library, no dates inside), so
a re-run produces the same bytes. Text goes out through :mod:`kinsolve.present.escape`: what came
from a submission (file names, ids, the reasons that quote them) only in code spans.
"""
from __future__ import annotations

import statistics
from fractions import Fraction

from ..present.escape import markdown_text, xml_text
from .feedback import code
from .results import STATUSES, CourseResult, rounded
from .sheet import Sheet

BINS = 10
SVG_NAME = "score_distribution.svg"
HEADS = {"correct": "right", "follow_through": "follow-through", "partial": "partly", "wrong": "wrong",
         "invalid": "unreadable", "missing": "no answer", "review": "to review"}


def distribution(sheet: Sheet, course: CourseResult) -> list[tuple[Fraction, Fraction, int]]:
    """(low, high, students) per bin, over the exported submissions."""
    top = sheet.points
    width = top / BINS
    counts = [0] * BINS
    for r in course.exported():
        counts[min(int(r.total / width), BINS - 1)] += 1
    return [(width * k, width * (k + 1), counts[k]) for k in range(BINS)]


def score_svg(sheet: Sheet, course: CourseResult) -> str:
    """A bar chart of the distribution, as SVG text."""
    bins = distribution(sheet, course)
    most = max([c for _, _, c in bins] + [1])
    w, h, left, bottom, bar = 520, 240, 40, 40, 44
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
             'font-family="sans-serif" font-size="11">',
             f'<text x="{w // 2}" y="16" text-anchor="middle" font-size="13">'
             f'{xml_text(sheet.title)}: points of {rounded(sheet.points)} (students per bin)</text>',
             f'<line x1="{left}" y1="{h - bottom}" x2="{left + BINS * bar}" y2="{h - bottom}" stroke="black"/>']
    for k, (low, high, count) in enumerate(bins):
        height = round((h - bottom - 40) * count / most)
        x = left + k * bar
        parts.append(f'<rect x="{x + 4}" y="{h - bottom - height}" width="{bar - 8}" height="{height}" '
                     'fill="#4a7ab5"/>')
        parts.append(f'<text x="{x + bar // 2}" y="{h - bottom - height - 4}" text-anchor="middle">{count}</text>')
        parts.append(f'<text x="{x + bar // 2}" y="{h - bottom + 14}" text-anchor="middle">{rounded(low)}</text>')
    parts.append(f'<text x="{left + BINS * bar}" y="{h - bottom + 14}" text-anchor="middle">'
                 f'{rounded(sheet.points)}</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def _overview(sheet: Sheet, course: CourseResult) -> list[str]:
    results = course.results
    unreadable = sum(1 for r in results if r.error is not None)
    exported = course.exported()
    line = (f"{len(results)} submission file{'s' if len(results) != 1 else ''}: "
            f"{len(results) - unreadable} graded, {unreadable} could not be graded; "
            f"{len(exported)} student{'s' if len(exported) != 1 else ''} exported to grades.csv")
    duplicates = course.duplicates()
    if duplicates:
        line += f"; {len(duplicates)} student id{'s' if len(duplicates) != 1 else ''} claimed by several files " \
                "(not exported)"
    return [f"# {markdown_text(sheet.title)} — summary", "", line + ".", ""]


def _scores(sheet: Sheet, course: CourseResult) -> list[str]:
    totals = [r.total for r in course.exported()]
    lines = ["## Scores", ""]
    if totals:
        lines.append(f"Mean {rounded(Fraction(statistics.mean(totals)))}, median "
                     f"{rounded(Fraction(statistics.median(totals)))}, lowest {rounded(min(totals))}, highest "
                     f"{rounded(max(totals))}, of {rounded(sheet.points)} points ({len(totals)} students).")
    lines += ["", f"![Score distribution]({SVG_NAME})", "", "| points | students | |", "|---|---:|---|"]
    for k, (low, high, count) in enumerate(distribution(sheet, course)):
        closing = "]" if k == BINS - 1 else ")"
        lines.append(f"| [{rounded(low)}, {rounded(high)}{closing} | {count} | {'█' * count if count <= 60 else '█' * 60 + '…'} |")
    return lines + [""]


def _items(sheet: Sheet, course: CourseResult) -> list[str]:
    counts = course.item_counts()
    lines = ["## Items", "", "How many graded submissions got each verdict.", "",
             "| problem | item | points | " + " | ".join(HEADS[s] for s in STATUSES) + " |",
             "|---|---|---:|" + "---:|" * len(STATUSES)]
    for p in sheet.problems:
        for item in p.items:
            c = counts.get((p.id, item.name), {})
            lines.append(f"| {markdown_text(p.id)} | {code(item.name)} | {rounded(item.points)} | "
                         + " | ".join(str(c.get(s, 0)) for s in STATUSES) + " |")
    first = course.first_wrong_counts()
    lines += ["", "## Where students first went wrong", ""]
    if not first:
        return lines + ["Nobody went wrong.", ""]
    lines += ["| problem | step | students |", "|---|---|---:|"]
    for (pid, name), n in sorted(first.items(), key=lambda kv: (-kv[1], kv[0])):
        lines.append(f"| {markdown_text(pid)} | {code(name)} | {n} |")
    return lines + [""]


def _attention(course: CourseResult) -> list[str]:
    rows = [f"| {code(r.file)} | {code(r.student or '')} | {code('; '.join(course.attention(r)))} |"
            for r in course.problems()]
    lines = ["## Submissions that need attention", ""]
    if not rows:
        return lines + ["None.", ""]
    return lines + ["| file | student | what |", "|---|---|---|", *rows, ""]


def summary_markdown(sheet: Sheet, course: CourseResult) -> str:
    """The whole summary page."""
    lines = _overview(sheet, course) + _scores(sheet, course) + _items(sheet, course) + _attention(course)
    if course.skipped:
        lines += ["## Other files", "", "Not read (not .yaml, .yml or .json): "
                  + ", ".join(code(f) for f in course.skipped), ""]
    return "\n".join(lines).rstrip() + "\n"
