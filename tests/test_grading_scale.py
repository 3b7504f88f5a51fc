"""The generated course of 1,000 submissions (benchmarks/grading.py): the summary still fits on two
screens and leads with the hardest item and its most common wrong answer.

"Two screens" is measured as lines of summary.md: at most 100 (two screens of 50 lines).  The
hardest item is worked out here from the graded results (mean points over the item's worth),
not taken from the analysis.
"""
from __future__ import annotations

import importlib.util
from collections import Counter
from fractions import Fraction

from kinsolve.grading.results import CourseResult
from kinsolve.grading.run import outputs
from kinsolve.grading.runner import grade_files
from kinsolve.grading.submission import find_submissions
from tests.conftest import ROOT
from tests.test_grading import key

MAX_LINES = 100


def _make_course():
    spec = importlib.util.spec_from_file_location("grading_benchmark", ROOT / "benchmarks" / "grading.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.make_course


def test_a_course_of_1000_gives_a_summary_of_two_screens_that_names_the_hardest_item(tmp_path):
    _make_course()(tmp_path, 1000)
    files, skipped = find_submissions(tmp_path)
    course = CourseResult(tuple(grade_files(key(), files, workers=2)), tuple(skipped))
    summary = outputs(key(), course, "moodle")["summary.md"]
    assert len(summary.splitlines()) <= MAX_LINES
    # the hardest item, from the results themselves
    earned, worth, given = Counter(), {}, {}
    for r in course.results:
        if r.error is None:
            for i in r.items:
                earned[i.problem, i.item] += i.points
                worth[i.problem, i.item] = i.max_points
                if i.status in ("partial", "wrong", "follow_through"):
                    given.setdefault((i.problem, i.item), Counter())[i.given] += 1
    hardest = min(worth, key=lambda k: Fraction(earned[k]) / worth[k])
    line = next(line for line in summary.splitlines() if line.startswith("**Hardest item:**"))
    assert line.startswith(f"**Hardest item:** {hardest[0]} `{hardest[1]}`")
    # its most common wrong answer: given at least as often as any one spelling of a wrong answer
    top, count = given[hardest].most_common(1)[0]
    named = line.split("its most common wrong answer, given by ")[1]
    students = int(named.split(" student")[0])
    assert students >= count and named.endswith(".")
    assert any(f"`{g}`" in named for g in given[hardest])
