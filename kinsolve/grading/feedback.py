"""``feedback/<student>.md``: per item what was given, what was expected, the verdict and the points.

Text a student wrote appears only inside code spans, with table pipes escaped, so
that no submission can inject Markdown or HTML into what its reader renders.
A file that could not be read is reported under ``feedback/unidentified/``.
"""
from __future__ import annotations

import re

from .results import CourseResult, ItemResult, SubmissionResult, rounded
from .sheet import Sheet

VERDICTS = {
    "correct": "right", "follow_through": "right from your own earlier steps (follow-through)",
    "partial": "partly right", "wrong": "wrong", "invalid": "could not be read",
    "missing": "no answer", "review": "left for a person to check",
}
HOW = {"exact": "exactly equal", "numeric": "equal within tolerance", "at_configuration": "at the configuration"}


def code(text: str) -> str:
    """``text`` as a Markdown code span that survives a table cell.

    >>> code("a|b"), code("x`y")
    ('`a\\\\|b`', '`` x`y ``')
    """
    if not text:
        return ""
    text = text.replace("|", "\\|")
    fence = "`" * (max((len(run) for run in re.findall(r"`+", text)), default=0) + 1)
    pad = " " if fence != "`" else ""
    return f"{fence}{pad}{text}{pad}{fence}"


def plain(text: str) -> str:
    """Our own text in a table cell (pipes escaped, one line)."""
    return " ".join(text.replace("|", "\\|").split())


def verdict(item: ItemResult) -> str:
    """The verdict column: what happened and why."""
    words = VERDICTS[item.status]
    if item.status == "correct" and item.code in HOW:
        words += f" ({HOW[item.code]})"
    if item.detail and item.status not in ("correct",):
        words += ": " + item.detail
    return words


def _points(points, maximum) -> str:
    return f"{rounded(points)} / {rounded(maximum)}"


def _head(sheet: Sheet, r: SubmissionResult) -> list[str]:
    who = r.student or "unknown student"
    if r.name:
        who += f" ({r.name})"
    return [f"# {plain(sheet.title)} — feedback", "", f"Student: {code(who)}  ", f"File: {code(r.file)}", ""]


def _body(sheet: Sheet, r: SubmissionResult) -> list[str]:
    if r.error is not None:
        lines = [f"**This submission could not be graded:** {code(r.error)}", "",
                 "No points were recorded for it. Fix the file and submit it again, or ask the teaching team."]
        return lines + _notes(r)
    lines = [f"**Total: {_points(r.total, sheet.points)} points**", "", "| problem | points |", "|---|---:|"]
    lines += [f"| {plain(p.id)} — {plain(p.title)} | {_points(r.problem_points(p.id), p.points)} |"
              for p in sheet.problems]
    lines.append("")
    for fw in r.first_wrong:
        why = f" ({plain(fw.detail)})" if fw.detail else ""
        lines.append(f"**First wrong step** in {plain(fw.problem)}: {plain(fw.label)} (`{fw.item}`){why} — you gave "
                     f"{code(fw.given)}; correct: {plain(fw.expected)}.  ")
    for p in sheet.problems:
        lines += ["", f"## {plain(p.id)} — {plain(p.title)}", "",
                  "| item | given | expected | verdict | points |", "|---|---|---|---|---:|"]
        for item in (i for i in r.items if i.problem == p.id):
            lines.append(f"| {plain(item.label)} (`{item.item}`) | {code(item.given)} | {plain(item.expected)} "
                         f"| {plain(verdict(item))} | {_points(item.points, item.max_points)} |")
    return lines + _notes(r)


def _notes(r: SubmissionResult) -> list[str]:
    if not r.notes:
        return []
    return ["", "## Notes", ""] + [f"- {code(n)}" for n in r.notes]


def render_feedback(sheet: Sheet, results: list[SubmissionResult]) -> str:
    """One student's feedback; several results mean several files claim the same id."""
    lines = _head(sheet, results[0])
    if len(results) > 1:
        files = ", ".join(code(r.file) for r in results)
        lines += [f"**Warning:** {len(results)} files claim this student id ({files}). None of them was "
                  "exported to the gradebook; the teaching team decides which one counts.", ""]
    for k, r in enumerate(results):
        if len(results) > 1:
            lines += [f"# File {code(r.file)}", ""]
        lines += _body(sheet, r)
        if k < len(results) - 1:
            lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _safe_name(file: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]", "_", file).strip(".") or "file"


def feedback_files(sheet: Sheet, course: CourseResult) -> dict[str, str]:
    """Relative path -> Markdown, for every submission: ``<student>.md`` or ``unidentified/<file>.md``."""
    by_student: dict[str, list[SubmissionResult]] = {}
    files: dict[str, str] = {}
    for r in course.results:
        if r.student is None:
            name = _safe_name(r.file)
            path, k = f"unidentified/{name}.md", 1
            while path in files:
                k += 1
                path = f"unidentified/{name}-{k}.md"
            files[path] = render_feedback(sheet, [r])
        else:
            by_student.setdefault(r.student, []).append(r)
    for student, results in by_student.items():
        files[f"{student}.md"] = render_feedback(sheet, results)
    return dict(sorted(files.items()))
