"""``feedback/<student>.md``: per item what was given, what was expected, the verdict and the points.

Every piece of text goes out through :mod:`kinsolve.present.escape`: what a submission holds --
answers, ids, names, file names, and messages that quote them (parser errors, unknown
items) -- only inside code spans (:func:`~kinsolve.present.escape.code_span`); the sheet's and the
derivation's own text as escaped Markdown (:func:`~kinsolve.present.escape.markdown_text`). No
submission can inject Markdown or HTML, break out of a table cell or a code span, or put a
control character into the file. File names are derived from the student id (letters,
digits and ``. _ - + @``, at most 64) or, for a file without a usable id, from its name,
made safe and bounded (``unidentified/``; a long name is cut and given a hash). A name that
Windows reserves for a device (``CON``, ``nul.txt``: :func:`output_stem`) gets a ``_`` in front;
no student id starts with ``_``, so that name is no other student's.
"""
from __future__ import annotations

import hashlib
import re

from functools import lru_cache

from ..present.escape import code_span
from ..present.escape import markdown_text as _markdown_text
from ..present.verdicts import how
from .results import CourseResult, ItemResult, SubmissionResult, rounded
from .sheet import Sheet
from .words import share_words

VERDICTS = {
    "correct": "right", "follow_through": "right from your own earlier steps (follow-through)",
    "partial": "partly right", "wrong": "wrong", "invalid": "could not be read",
    "missing": "no answer", "review": "left for a person to check",
}
MAX_NAME = 100      # characters of a feedback file name made from a submission's file name
# names Windows keeps for devices, alone or before any extension (``CON``, ``nul.txt``), in any case
RESERVED_STEMS = frozenset({"CON", "PRN", "AUX", "NUL"}
                           | {f"{port}{n}" for port in ("COM", "LPT") for n in range(1, 10)})

# The sheet's and the derivation's texts (titles, labels, expected values, verdicts) recur in every
# student's feedback: escaped once each (a pure function, so the memo cannot go stale).
markdown_text = lru_cache(maxsize=4096)(_markdown_text)


def code(text: str) -> str:
    """``text`` as a Markdown code span that survives a table cell (:func:`kinsolve.present.escape.code_span`).

    >>> code("a|b"), code("x`y")
    ('`a\\\\|b`', '`` x`y ``')
    """
    return code_span(text)


def verdict_words(item: ItemResult) -> str:
    """What happened, in our words: the status and, when right, how it was found right."""
    words = VERDICTS[item.status]
    if item.status == "correct" and how(item.code):
        words += f" ({how(item.code)})"
    return words


# what is wrong with an entry, in words that do not give the expected value away (feedback without the key)
REASON_WORDS = {
    "differs": "not the expected value", "not_real": "not a real number",
    "formula_expected": "a formula is asked for, not a number", "no_value": "has no value at the configuration",
    "shape": "not the quantity's shape", "timeout": "could not be checked in time",
    "unsettled": "left for a person to check", "undecided": "left for a person to check",
}


def keyless_detail(item: ItemResult) -> str:
    """Which entries are wrong and how, without the expected values (and without the student's answer
    quoted beside them); the parser's message of an answer that could not be read, which names only what
    the student wrote."""
    if item.status == "invalid":
        return item.detail
    words = "; ".join(f"{name}: {REASON_WORDS.get(reason, reason)}" if name else REASON_WORDS.get(reason, reason)
                      for name, reason in item.reasons)
    follows = ("follows from your " + ", ".join(item.follows) + share_words(item.share)) if item.follows else ""
    return "; ".join(filter(None, [follows, words]))


def verdict(item: ItemResult, with_key: bool = True) -> str:
    """The verdict as plain text: what happened and why (the why may quote the submission; without the
    key it names what is wrong, never the expected value)."""
    words = verdict_words(item)
    detail = item.detail if with_key else keyless_detail(item)
    if detail and item.status not in ("correct",):
        words += ": " + detail
    return words


def _verdict_cell(item: ItemResult, with_key: bool = True) -> str:
    detail = item.detail if with_key else keyless_detail(item)
    detail = f": {code(detail)}" if detail and item.status != "correct" else ""
    return markdown_text(verdict_words(item)) + detail


def _points(points, maximum) -> str:
    return f"{rounded(points)} / {rounded(maximum)}"


def _head(sheet: Sheet, r: SubmissionResult) -> list[str]:
    who = code(r.student) if r.student else "unknown student"
    if r.name:
        who += f" ({code(r.name)})"
    return [f"# {markdown_text(sheet.title)} — feedback", "", f"Student: {who}  ", f"File: {code(r.file)}", ""]


def _body(sheet: Sheet, r: SubmissionResult, with_key: bool = True) -> list[str]:
    if r.error is not None:
        lines = [f"**This submission could not be graded:** {code(r.error)}", "",
                 "No points were recorded for it. Fix the file and submit it again, or ask the teaching team."]
        return lines + _notes(r)
    lines = [f"**Total: {_points(r.total, sheet.points)} points**", "", "| problem | points |", "|---|---:|"]
    lines += [f"| {markdown_text(p.id)} — {markdown_text(p.title)} | {_points(r.problem_points(p.id), p.points)} |"
              for p in sheet.problems]
    lines.append("")
    for fw in r.first_wrong:
        why = f" ({code(fw.detail)})" if fw.detail and with_key else ""
        correct = f"; correct: {markdown_text(fw.expected)}" if with_key else ""
        lines.append(f"**First wrong step** in {markdown_text(fw.problem)}: {markdown_text(fw.label)} "
                     f"({code(fw.item)}){why} — you gave {code(fw.given)}{correct}.  ")
    head = "| item | given | expected | verdict | points |" if with_key else "| item | given | verdict | points |"
    for p in sheet.problems:
        lines += ["", f"## {markdown_text(p.id)} — {markdown_text(p.title)}", "", head,
                  "|---|---|---|---|---:|" if with_key else "|---|---|---|---:|"]
        for item in (i for i in r.items if i.problem == p.id):
            expected = f"{markdown_text(item.expected)} | " if with_key else ""
            lines.append(f"| {markdown_text(item.label)} ({code(item.item)}) | {code(item.given)} | {expected}"
                         f"{_verdict_cell(item, with_key)} | {_points(item.points, item.max_points)} |")
    return lines + _notes(r)


def _notes(r: SubmissionResult) -> list[str]:
    if not r.notes:
        return []
    return ["", "## Notes", ""] + [f"- {code(n)}" for n in r.notes]


def render_feedback(sheet: Sheet, results: list[SubmissionResult], with_key: bool = True) -> str:
    """One student's feedback; several results mean several files claim the same id.  Without the key
    (``with_key`` off, while late submissions are still open) it names what is wrong and never shows
    an expected value."""
    lines = _head(sheet, results[0])
    if len(results) > 1:
        files = ", ".join(code(r.file) for r in results)
        lines += [f"**Warning:** {len(results)} files claim this student id ({files}). None of them was "
                  "exported to the gradebook; the teaching team decides which one counts.", ""]
    for k, r in enumerate(results):
        if len(results) > 1:
            lines += [f"# File {code(r.file)}", ""]
        lines += _body(sheet, r, with_key)
        if k < len(results) - 1:
            lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def output_stem(name: str) -> str:
    """A file name's stem that no system takes for a device: a Windows device name (``CON``,
    ``PRN``, ``AUX``, ``NUL``, ``COM1``-``COM9``, ``LPT1``-``LPT9``, in any case, alone or before a
    dot) gets a ``_`` in front.

    >>> output_stem("CON"), output_stem("con.x"), output_stem("Lpt9"), output_stem("console"), output_stem("COM0")
    ('_CON', '_con.x', '_Lpt9', 'console', 'COM0')
    """
    return "_" + name if name.split(".", 1)[0].upper() in RESERVED_STEMS else name


def safe_name(file: str) -> str:
    """A file name made from a submission's name: safe characters only, at most ``MAX_NAME``
    characters (a longer one is cut and ends in a hash of the whole name, so names stay apart).

    >>> safe_name("a b/c.yaml"), len(safe_name("x" * 300))
    ('a_b_c.yaml', 100)
    """
    name = re.sub(r"[^A-Za-z0-9._-]", "_", file).strip(".") or "file"
    if len(name) > MAX_NAME:
        digest = hashlib.sha256(file.encode("utf-8", "surrogateescape")).hexdigest()[:16]
        name = name[:MAX_NAME - 17] + "-" + digest
    return name


def _rendered(sheet: Sheet, results: list[SubmissionResult], with_key: bool = True) -> str:
    """The feedback, or -- should rendering one file ever fail -- a page that says so: one
    student's file never stops the others, the summary or the gradebook."""
    try:
        return render_feedback(sheet, results, with_key)
    except Exception as exc:  # a defect, reported in that file only
        return (f"# {markdown_text(sheet.title)} — feedback\n\nFile: {code(results[0].file)}\n\n"
                f"**This feedback could not be written** (internal error: {code(type(exc).__name__)}). "
                "Your points are in the gradebook; ask the teaching team for the details.\n")


def feedback_files(sheet: Sheet, course: CourseResult, with_key: bool = True) -> dict[str, str]:
    """Relative path -> Markdown, for every submission: ``<student>.md`` or ``unidentified/<file>.md``
    (``with_key`` off: without the expected values)."""
    files: dict[str, str] = {}
    for r in course.results:
        if r.student is None:
            name = output_stem(safe_name(r.file))
            path, k = f"unidentified/{name}.md", 1
            while path in files:
                k += 1
                path = f"unidentified/{name}-{k}.md"
            files[path] = _rendered(sheet, [r], with_key)
    for student, results in course.claimants().items():
        files[f"{output_stem(student)}.md"] = _rendered(sheet, list(results), with_key)
    return dict(sorted(files.items()))
