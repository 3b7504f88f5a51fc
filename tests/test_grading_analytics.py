"""What a grading run tells the instructor: item figures, the hardest items, the common wrong answers,
notes apart from what needs a person, the histogram, summary.csv.

Expected figures are worked out by hand from the example course (docs/grading.md, *The example
course*) and from submissions written here; that two spellings are the same formula (or not) is
checked with sympy, independently of the grader.
"""
from __future__ import annotations

import csv
import io
import json
import warnings
from fractions import Fraction as F
from functools import lru_cache

import sympy
from hypothesis import given, settings, strategies as st

from kinsolve.grading.analytics import analyse
from kinsolve.grading.export import gradebook
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.histogram import PNG_NAME, SVG_NAME, _figure, score_pictures
from kinsolve.grading.results import CourseResult
from kinsolve.grading.run import outputs
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import parse_submission
from kinsolve.grading.summary import CSV_COLUMNS, summary_csv, summary_markdown
from kinsolve.io.expressions import parse_expression
from kinsolve.present.escape import plot_text
from tests.test_grading import EXAMPLES, SHEET, _sheet_file, course, key


@lru_cache(maxsize=1)
def example():
    return analyse(key(), course())


def stats(analysis, item):
    return next(s for s in analysis.items if s.item == item)


# --- item figures on the example course ---------------------------------------------------------

def test_mean_full_marks_and_the_ranking_on_the_example_course():
    # 8 graded files (frank's two count, as in the verdict counts). J: alice 6, carol 6, bob 17/18 of 6,
    # dave unreadable, erin, mallory and both franks no answer
    J = stats(example(), "J")
    assert (J.graded, J.mean, J.full_share) == (8, (6 + 6 + F(17, 3)) / 8, F(2, 8))
    assert J.counts["correct"] == 2 and J.counts["partial"] == 1 and J.counts["invalid"] == 1
    # 2n2: alice, carol right, bob by follow-through (full credit by default), mallory unreadable
    n2 = stats(example(), "n_2")
    assert (n2.mean, n2.full_share, n2.counts["follow_through"]) == (F(6, 8), F(3, 8), 1)
    # J is the hardest (36.8 % of its points on average); then 2n2, 1f1, 1n1 at 37.5 % with 3/8 full
    # marks each, in the sheet's order
    ranked = [s.item for s in example().hardest_first()]
    assert ranked[:4] == ["J", "n_2", "f_1", "n_1"]
    assert stats(example(), "J").rank == 1


def test_first_wrong_steps_are_counted_per_item():
    # bob goes wrong first at 3n3 (p1) and J (p2); dave at 3f3 and J (transposed, unreadable)
    assert stats(example(), "J").first_wrong == 2
    assert stats(example(), "n_3").first_wrong == 1
    assert stats(example(), "n_2").first_wrong == 0


def test_notes_are_apart_from_what_needs_a_person():
    erin = next(r for r in course().results if r.file == "erin.yaml")
    assert erin.notes and course().attention(erin) == []
    assert erin not in course().problems() and erin in course().noted()
    summary = outputs(key(), course(), "moodle")["summary.md"]
    need, notes = summary.split("## Submissions that need a person")[1].split("## Notes")
    assert "erin" not in need and "`broken.yaml`" in need and "frank" in need
    assert "- unknown problem ignored: 1 submission (`erin.yaml`)" in notes
    assert "- unknown item ignored: 1 submission (`erin.yaml`)" in notes


# --- wrong answers, grouped by equivalence ---------------------------------------------------------

F3 = {  # 3f3 is (-6 s4, 6 c4, 0): each of these is wrong in x
    "a": ('["6*s4", "6*c4", 0]', 2),
    "b": ('["6*sin(theta4)", "6*C4", 0.0]', 1),            # a, written otherwise
    "c": ('["6*s4", "6*cos(theta4)", "0"]', 1),             # a, written otherwise
    "g": ('["6.0001*s4", "6*c4", 0]', 1),                   # a with a rounded coefficient: within tolerance
    "d": ('["6*s4 + 0.001*s4*c4", "6*c4", 0]', 3),          # agrees with a at the points, but is another formula
    "e": ('["-6*s4", "6*c4", 1]', 1),                       # wrong in z only
}


def _f3_course() -> CourseResult:
    results = []
    for name, (answer, copies) in F3.items():
        for k in range(copies):
            text = f'{{"student": "{name}{k}", "answers": {{"p1": {{"f_3": {answer}}}}}}}'
            results.append(grade_submission(key(), parse_submission(text, f"{name}{k}.json")))
    return CourseResult(tuple(results))


def _x(answer: str):
    first = json.loads(answer)[0]
    t = {f"theta{k}": sympy.Symbol(f"theta{k}") for k in range(1, 5)}
    return parse_expression(str(first), t, joint_angles={k: t[f"theta{k}"] for k in range(1, 5)})


def test_the_example_data_is_what_it_says():
    a = _x(F3["a"][0])
    assert all(sympy.simplify(_x(F3[k][0]) - a) == 0 for k in ("b", "c"))
    assert sympy.simplify(_x(F3["d"][0]) - a) != 0 and sympy.simplify(_x(F3["g"][0]) - a) != 0


def test_wrong_answers_are_grouped_by_equivalence_and_shown_by_their_most_common_spelling():
    f3 = stats(analyse(key(), _f3_course()), "f_3")
    assert f3.wrong_given == 9
    assert [(w.given, w.students) for w in f3.wrong] == [
        ("[6*s4, 6*c4, 0]", 5),                       # a, b, c and g: one answer
        ("[6*s4 + 0.001*s4*c4, 6*c4, 0]", 3),        # the exact test tells it apart
        ("[-6*s4, 6*c4, 1]", 1)]


def test_out_of_time_the_rest_is_grouped_by_text_and_the_summary_says_so():
    quick = analyse(key(), _f3_course(), seconds=0)
    f3 = stats(quick, "f_3")
    assert quick.out_of_time
    # each wrong entry is its own unless written alike: c's x is a's "6*s4" (its y and z are right)
    assert [(w.given, w.students) for w in f3.wrong][:2] == [("[6*s4 + 0.001*s4*c4, 6*c4, 0]", 3),
                                                             ("[6*s4, 6*c4, 0]", 3)]
    text = summary_markdown(key().sheet, _f3_course(), quick, gradebook(key().sheet, _f3_course(), "moodle"))
    assert "grouped by their text only" in text


def test_the_summary_names_the_hardest_item_and_its_most_common_wrong_answer():
    summary = outputs(key(), course(), "moodle")["summary.md"]
    assert summary.splitlines()[4].startswith("**Hardest item:** p2 `J` (⁴J): 2.21 of 6 points on average "
                                              "(36.8 %), full marks 25 %; its most common wrong answer, given by "
                                              "1 student: `[[0, l2*s3, 0], [0, l2*c3 + l3, l3], [-(l1 + l2*c2 + "
                                              "l3*c3), 0, 0]")
    assert "| 1 | p2 `J` ⁴J | 6 | 2.21 (36.8 %) | 25 % | 2 | 0 | 1 | 0 | 1 | 4 | 0 | 2 |" in summary


def test_summary_csv_has_one_row_per_item_in_the_sheets_order():
    rows = list(csv.DictReader(io.StringIO(summary_csv(example()))))
    assert list(rows[0]) == list(CSV_COLUMNS)
    assert [r["item"] for r in rows] == [i.name for p in key().sheet.problems for i in p.items]
    J = rows[-1]
    assert (J["rank"], J["mean_points"], J["mean_percent"], J["full_marks"], J["full_marks_percent"]) == \
        ("1", "2.21", "36.8", "2", "25")
    assert J["wrong_answer_1"].startswith("[[0, l2*s3, 0]") and J["students_1"] == "1" and J["wrong_answer_2"] == ""
    tau = next(r for r in rows if r["item"] == "tau")
    assert (tau["wrong_answer_1"], tau["students_1"]) == ("[18.707, 12.707, 16.485, 8]", "2")   # dave and erin


# --- the histogram -----------------------------------------------------------------------------------

def test_the_histogram_counts_the_exported_students_per_tenth_of_the_points():
    totals = [r.total for r in course().exported()]
    expected = [0] * 10
    for t in totals:                                  # tenths of 22 points, the top one closed
        expected[min(int(t * 10 / 22), 9)] += 1
    figure = _figure(key().sheet, course())
    bars = [round(p.get_height()) for p in figure.axes[0].patches]
    assert bars == expected == [1, 0, 1, 1, 0, 0, 0, 0, 0, 3]


def test_the_histogram_files_are_the_same_bytes_on_every_run_and_carry_no_date():
    first, second = score_pictures(key().sheet, course()), score_pictures(key().sheet, course())
    assert first == second
    svg, png = first[SVG_NAME], first[PNG_NAME]
    assert svg.startswith("<?xml") and "<dc:date>" not in svg and "dc:creator" not in svg.lower()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and b"Software" not in png and b"tIME" not in png


def test_a_sheet_title_with_dollars_and_control_characters_is_drawn_as_written(tmp_path):
    text = SHEET.read_text().replace("title: Sheet 03", 'title: "Costs $\\\\frac{$ and \\x07"', 1)
    sheet = load_sheet(_sheet_file(tmp_path, text))
    pictures = score_pictures(sheet, course())            # mathtext would refuse $\frac{$
    assert pictures[PNG_NAME].startswith(b"\x89PNG")
    assert _figure(sheet, course()).axes[0].get_title().startswith(r"Costs \$\frac{\$ and \x07")


@settings(max_examples=40, deadline=None, database=None)
@given(st.text(max_size=60))
def test_any_title_is_drawn_and_never_read_as_mathematics(title):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(figsize=(2, 1))
    FigureCanvasAgg(figure)
    from matplotlib.cbook import is_math_text
    label = plot_text(title)
    assert label.isprintable() and not is_math_text(label)
    figure.text(0, 0, label)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")           # glyphs the default font lacks are drawn as boxes
        figure.canvas.draw()                      # mathtext would raise on an unbalanced $\frac{$
