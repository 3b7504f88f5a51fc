"""Grading in the terminal: one student's result readable in 80 columns, the progress bar's ETA."""
from __future__ import annotations

import re
from io import StringIO

import pytest
from rich.console import Console

from kinsolve.grading.feedback import verdict
from kinsolve.grading.run import _grade
from kinsolve.grading.submission import find_submissions
from kinsolve.grading.terminal import course_overview, student_view
from kinsolve.present.escape import terminal_text
from tests.test_grading import EXAMPLES, course, key, result


def _render(renderable, width: int = 80) -> str:
    console = Console(file=StringIO(), width=width, color_system=None)
    console.print(renderable)
    return console.file.getvalue()


@pytest.mark.parametrize("file", ["alice.yaml", "bob.yaml", "carol.json", "dave.yaml", "erin.yaml", "mallory.yaml"])
def test_one_student_fits_80_columns_and_no_word_is_broken(file):
    r = result(file)
    text = _render(student_view(key().sheet, r))
    assert max(len(line) for line in text.splitlines()) <= 80
    shown = set(text.split())
    # every word of every verdict (and, where it is not right, of the given and the expected value)
    # that fits on a line appears whole
    parts = [(f"{i.label}:", verdict(i)) + ((i.given, i.expected) if i.status != "correct" else ())
             for i in r.items]
    words = {w for texts in parts for part in texts for w in terminal_text(part).split() if len(w) <= 40}
    assert words <= shown, sorted(words - shown)[:10]
    assert "total" in text and "points" in text


def test_the_follow_through_verdict_reads_whole_at_80_columns():
    text = _render(student_view(key().sheet, result("bob.yaml")))
    assert "(follow-through):" in text.split() and not re.search(r"follow-\s|follow-throu\s", text)
    assert "given: [7*c4, 7*s4, 8 + 6*c4]" in text        # what was given, where it is not right


def test_the_course_overview_fits_80_columns_and_counts_notes_apart():
    text = _render(course_overview(key().sheet, course()))
    assert max(len(line) for line in text.splitlines()) <= 80
    assert "6 submission(s) need a person" in text and "1 submission(s) with notes" in text


def test_the_progress_bar_shows_the_time_remaining():
    files, _ = find_submissions(EXAMPLES)
    console = Console(file=StringIO(), width=100, force_terminal=True, color_system=None)
    results = _grade(key(), files[:4], 0, 20.0, console, show_progress=True)
    assert len(results) == 4
    frames = console.file.getvalue()
    assert "grading" in frames and "eta" in frames
    assert re.search(r"eta \d+:\d\d:\d\d|eta -:--:--", frames)

