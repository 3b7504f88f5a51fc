"""Grading in the terminal with rich: the course summary table and one student's result.

Text is printed as rich ``Text`` (never read as markup) and goes through
:func:`kinsolve.present.escape.terminal_text` first, so no escape sequence from a file reaches the
terminal."""
from __future__ import annotations

from typing import Mapping

from rich import box
from rich.console import Group
from rich.table import Table
from rich.text import Text

from ..present.escape import terminal_text as shown
from .feedback import verdict
from .results import STATUSES, CourseResult, ItemResult, SubmissionResult, rounded
from .sheet import Sheet

SHORT = {"correct": "right", "follow_through": "follow", "partial": "part", "wrong": "wrong",
         "invalid": "unread", "missing": "none", "review": "check"}
STYLES = {"correct": "green", "follow_through": "green", "partial": "yellow", "wrong": "red",
          "invalid": "red", "missing": "dim", "review": "magenta"}


def course_table(sheet: Sheet, course: CourseResult) -> Table:
    """Per item: how many submissions got each verdict."""
    counts = course.item_counts()
    table = Table(title=Text(shown(f"{sheet.title}: verdicts per item")), title_justify="left", box=box.SIMPLE_HEAD,
                  padding=(0, 1), pad_edge=False)
    table.add_column("item", no_wrap=True)
    table.add_column("pts", justify="right")
    for status in STATUSES:
        table.add_column(SHORT[status], justify="right", style=STYLES[status], min_width=len(SHORT[status]))
    for p in sheet.problems:
        for item in p.items:
            c = counts.get((p.id, item.name), {})
            table.add_row(Text(shown(f"{p.id}.{item.name}")), rounded(item.points),
                          *(str(c.get(s, 0)) for s in STATUSES))
    return table


def course_overview(sheet: Sheet, course: CourseResult, left_out: Mapping[str, str] | None = None) -> Group:
    """The verdicts per item, the scores, and what needs a person -- ``left_out``: the files the
    gradebook file leaves out, and why (:func:`.export.gradebook`)."""
    left_out = left_out or {}
    totals = sorted(r.total for r in course.exported())
    parts: list = [course_table(sheet, course)]
    if totals:
        mean = sum(totals) / len(totals)
        parts.append(Text(f"{len(totals)} students graded: mean {rounded(mean)}, lowest {rounded(totals[0])}, "
                          f"highest {rounded(totals[-1])} of {rounded(sheet.points)} points"))
    why = {r.file: course.attention(r) + ([left_out[r.file]] if r.file in left_out else [])
           for r in course.results}
    attention = [r for r in course.results if why[r.file]]
    if attention:
        parts.append(Text(f"{len(attention)} submission(s) need a person (see summary.md):", style="yellow"))
        for r in attention[:10]:
            parts.append(Text(shown(f"  {r.file}: {why[r.file][0]}"), style="yellow"))
        if len(attention) > 10:
            parts.append(Text(f"  … and {len(attention) - 10} more", style="yellow"))
    noted = course.noted()
    if noted:
        parts.append(Text(f"{len(noted)} submission(s) with notes: names that were ignored (see summary.md)"))
    return Group(*parts)


def _item_rows(item: ItemResult, with_key: bool = True) -> list[tuple]:
    """The verdict on one item, then -- unless it is right -- what was given and (``with_key``) what was
    expected."""
    points = f"{rounded(item.points)} / {rounded(item.max_points)}"
    rows = [(Text(shown(f"{item.problem}.{item.item}")),
             Text.assemble((shown(f"{item.label}: "), "bold"), (shown(verdict(item, with_key)), STYLES[item.status])),
             points)]
    if item.status != "correct":
        rows += [("", Text.assemble(("given: ", "dim"), shown(item.given or "—")), "")]
        rows += [("", Text.assemble(("expected: ", "dim"), shown(item.expected)), "")] if with_key else []
    return rows


def student_view(sheet: Sheet, r: SubmissionResult, with_key: bool = True) -> Group:
    """One submission, readable in 80 columns: per item the verdict and the points, and what was given
    and expected where it is not right (words wrap between words; only a word longer than the
    line is folded)."""
    who = r.student or "unknown student"
    head = Text.assemble((shown(f"{sheet.title} — {who}"), "bold"), shown(f" ({r.name})") if r.name else "",
                         shown(f"  {r.file}"))
    if r.error is not None:
        return Group(head, Text(shown(f"not graded: {r.error}"), style="bold red"))
    table = Table(box=box.SIMPLE_HEAD, padding=(0, 1), pad_edge=False, show_edge=False)
    table.add_column("item", no_wrap=True)
    table.add_column("verdict", overflow="fold", ratio=1)
    table.add_column("points", justify="right", no_wrap=True)
    for item in r.items:
        for row in _item_rows(item, with_key):
            table.add_row(*row)
    parts: list = [head, table, Text(f"total {rounded(r.total)} / {rounded(sheet.points)} points", style="bold")]
    for fw in r.first_wrong:
        correct = f"; correct: {fw.expected}" if with_key else ""
        parts.append(Text(shown(f"first wrong step in {fw.problem}: {fw.label} ({fw.item}){correct}"), style="yellow"))
    for note in r.notes:
        parts.append(Text(shown(f"note: {note}"), style="yellow"))
    return Group(*parts)
