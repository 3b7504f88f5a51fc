"""``summary.md`` and ``summary.csv``: how the course did, item by item, and what needs a person.

``summary.md`` is meant to be read at a glance, whatever the size of the course: the hardest
item and its most common wrong answer first, the scores and their histogram
(:mod:`.histogram`), one line per item -- hardest first -- with its mean, its share of full
marks, its verdicts and how many students first went wrong there, one line per item with
its three most common wrong answers (:mod:`.analytics`), the submissions that need a person
(unreadable, a student id claimed twice, an answer left for review, a row the gradebook
cannot match) and, apart from them, one line per kind of note (names that were ignored).
``summary.csv`` holds the item figures for a spreadsheet, one row per item in the sheet's
order.  Text goes out through :mod:`kinsolve.present.escape`: what came from a submission
(file names, ids, wrong answers, the reasons that quote them) only in code spans, and
through :func:`~kinsolve.present.escape.csv_cell` in the CSV.
"""
from __future__ import annotations

import csv
import io
import statistics
from fractions import Fraction

from ..present.escape import csv_cell, markdown_text
from .analytics import SHOWN, Analysis, ItemStats
from .export import Gradebook
from .feedback import code
from .histogram import BINS, SVG_NAME, distribution
from .results import STATUSES, CourseResult, percent, rounded
from .sheet import Sheet

HEADS = {"correct": "right", "follow_through": "follow-through", "partial": "partly", "wrong": "wrong",
         "invalid": "unreadable", "missing": "no answer", "review": "to review"}
FILES_LISTED = 3        # file names a line of notes names
ABSENT_LISTED = 10      # students without a submission the summary names


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def _item_name(s: ItemStats) -> str:
    return f"{markdown_text(s.problem)} {code(s.item)}"


def _overview(sheet: Sheet, course: CourseResult, book: Gradebook) -> list[str]:
    results = course.results
    unreadable = sum(1 for r in results if r.error is not None)
    line = (f"{_plural(len(results), 'submission file')}: {len(results) - unreadable} graded, "
            f"{unreadable} could not be graded; {_plural(len(book.rows), 'student')} in grades.csv")
    duplicates = course.duplicates()
    if duplicates:
        line += f"; {_plural(len(duplicates), 'student id')} claimed by several files (not exported)"
    if book.left_out:
        line += f"; {len(book.left_out)} left out of the gradebook file (below)"
    return [f"# {markdown_text(sheet.title)} — summary", "", line + ".", "", *_class_list(course)]


def _class_list(course: CourseResult) -> list[str]:
    """Where the identities came from, and who of the class list handed nothing in."""
    if not course.class_list:
        return []
    line = f"Names, email addresses and LMS ids are the class list's ({code(course.class_list)})"
    if course.unlisted:
        line += f"; {_plural(len(course.unlisted), 'submission')} with a student id not on it (below)"
    if course.absent:
        shown = ", ".join(code(a) for a in course.absent[:ABSENT_LISTED])
        more = f", … ({len(course.absent)} in all)" if len(course.absent) > ABSENT_LISTED else ""
        line += f"; {_plural(len(course.absent), 'student')} of it without a submission that could be read: {shown}{more}"
    return [line + ".", ""]


def _hardest(analysis: Analysis) -> list[str]:
    ranked = [s for s in analysis.hardest_first() if s.graded]
    if not ranked:
        return []
    s = ranked[0]
    line = (f"**Hardest item:** {_item_name(s)} ({markdown_text(s.label)}): {rounded(s.mean)} of "
            f"{rounded(s.points)} points on average ({percent(s.mean_share)}), full marks "
            f"{percent(s.full_share)}")
    if s.wrong:
        w = s.wrong[0]
        line += f"; its most common wrong answer, given by {_plural(w.students, 'student')}: {code(w.given)}"
    return [line + ".", ""]


def _scores(sheet: Sheet, course: CourseResult) -> list[str]:
    totals = [r.total for r in course.exported()]
    lines = ["## Scores", ""]
    if totals:
        lines += [f"Mean {rounded(Fraction(statistics.mean(totals)))}, median "
                  f"{rounded(Fraction(statistics.median(totals)))}, lowest {rounded(min(totals))}, highest "
                  f"{rounded(max(totals))}, of {rounded(sheet.points)} points ({_plural(len(totals), 'student')}).",
                  ""]
    bins = distribution(sheet, course)
    heads = [f"[{rounded(low)}, {rounded(high)}{']' if k == BINS - 1 else ')'}" for k, (low, high, _) in
             enumerate(bins)]
    return lines + [f"![Score distribution]({SVG_NAME})", "", "| points | " + " | ".join(heads) + " |",
                    "|---|" + "---:|" * BINS, "| students | " + " | ".join(str(c) for _, _, c in bins) + " |", ""]


def _items(analysis: Analysis) -> list[str]:
    lines = ["## Items, hardest first", "",
             "Per item over the graded submissions (an answer left out counts as 0): the mean points, the share "
             "with full marks, how many got each verdict, and how many students first went wrong at that step.", "",
             "| rank | item | points | mean | full marks | " + " | ".join(HEADS[s] for s in STATUSES)
             + " | first wrong here |", "|---:|---|---:|---:|---:|" + "---:|" * (len(STATUSES) + 1)]
    for s in analysis.hardest_first():
        lines.append(f"| {s.rank} | {_item_name(s)} {markdown_text(s.label)} | {rounded(s.points)} | "
                     f"{rounded(s.mean)} ({percent(s.mean_share)}) | {percent(s.full_share)} | "
                     + " | ".join(str(s.counts.get(st, 0)) for st in STATUSES) + f" | {s.first_wrong} |")
    return lines + [""]


def _wrong(analysis: Analysis) -> list[str]:
    rows = [s for s in analysis.hardest_first() if s.wrong]
    lines = ["## Most common wrong answers", ""]
    if not rows:
        return lines + ["Every answer that was read was right.", ""]
    lines += ["Answers that were read but are not right as given, grouped by equivalence (the checking rules: "
              "`0` and `0.0`, `c4` and `cos(theta4)` are one answer), each shown by its most common spelling "
              "with the number of students who gave it.", ""]
    if analysis.out_of_time:
        lines += ["Comparing them took too long: the later ones were grouped by their text only.", ""]
    ordinals = ("most common", "second", "third", "fourth", "fifth")[:SHOWN]
    lines += ["| item | not right as given | " + " | ".join(ordinals) + " |", "|---|---:|" + "---|" * SHOWN]
    for s in rows:
        cells = [f"{code(w.given)} ({w.students})" for w in s.wrong] + [""] * (SHOWN - len(s.wrong))
        lines.append(f"| {_item_name(s)} | {s.wrong_given} | " + " | ".join(cells) + " |")
    return lines + [""]


def _attention(course: CourseResult, book: Gradebook) -> list[str]:
    rows = []
    for r in course.results:
        why = course.attention(r) + ([book.left_out[r.file]] if r.file in book.left_out else [])
        if why:
            rows.append(f"| {code(r.file)} | {code(r.student or '')} | {code('; '.join(why))} |")
    lines = ["## Submissions that need a person", ""]
    if not rows:
        return lines + ["None.", ""]
    return lines + ["| file | student | why |", "|---|---|---|", *rows, ""]


def _copies(course: CourseResult) -> list[str]:
    """Submissions answered with another student's numbers (a randomised sheet): a hint, not a verdict."""
    if not course.copies:
        return []
    lines = ["## Answers with another student's numbers", "",
             "Every wrong number of these submissions is the number of another student's variant. A hint to "
             "look at, not an accusation: the points above are unchanged by it.", "",
             "| file | student | matches the variant of student |", "|---|---|---|"]
    lines += [f"| {code(f)} | {code(s)} | {code(o)} |" for f, s, o in course.copies]
    return lines + [""]


def _notes(course: CourseResult) -> list[str]:
    kinds: dict[str, list[str]] = {}
    for r in course.noted():
        for kind in dict.fromkeys(getattr(n, "kind", "note") for n in r.notes):
            kinds.setdefault(kind, []).append(r.file)
    if not kinds:
        return []
    lines = ["## Notes", "", "Harmless: what a submission holds beyond its answers was ignored, and its feedback "
             "says so. They need no one's attention.", ""]
    for kind, files in sorted(kinds.items()):
        shown = ", ".join(code(f) for f in files[:FILES_LISTED]) + (", …" if len(files) > FILES_LISTED else "")
        lines.append(f"- {markdown_text(kind)} ignored: {_plural(len(files), 'submission')} ({shown})")
    return lines + [""]


def summary_markdown(sheet: Sheet, course: CourseResult, analysis: Analysis, book: Gradebook) -> str:
    """The whole summary page."""
    lines = (_overview(sheet, course, book) + _hardest(analysis) + _scores(sheet, course) + _items(analysis)
             + _wrong(analysis) + _attention(course, book) + _copies(course) + _notes(course))
    if course.skipped:
        lines += ["## Other files", "", "Not read (not .yaml, .yml or .json): "
                  + ", ".join(code(f) for f in course.skipped), ""]
    return "\n".join(lines).rstrip() + "\n"


CSV_COLUMNS = ("rank", "problem", "item", "quantity", "points", "graded", "mean_points", "mean_percent",
               "full_marks", "full_marks_percent", *STATUSES, "first_wrong_here", "not_right_as_given",
               *(f"{what}_{k + 1}" for k in range(SHOWN) for what in ("wrong_answer", "students")))


def summary_csv(analysis: Analysis) -> str:
    """One row per item, in the sheet's order (columns: ``CSV_COLUMNS``)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    writer.writerow(CSV_COLUMNS)
    for s in analysis.items:
        wrong = [cell for w in s.wrong for cell in (csv_cell(w.given), str(w.students))]
        writer.writerow([s.rank, csv_cell(s.problem), csv_cell(s.item), csv_cell(s.label), rounded(s.points),
                         s.graded, rounded(s.mean), percent(s.mean_share, sign=False), s.full,
                         percent(s.full_share, sign=False), *(s.counts.get(st, 0) for st in STATUSES), s.first_wrong,
                         s.wrong_given, *wrong, *[""] * (2 * SHOWN - len(wrong))])
    return out.getvalue()
