r"""Markdown reports: the worked solution of a problem file, step by step, in the lecture's notation.

The report reads the same :class:`~kinsolve.derivation.Derivation` objects the
terminal shows and never computes kinematics itself.  Math is LaTeX from
:func:`kinsolve.present.notation.latex` (${}^{3}f_{3}$, $s_{23}$, $\dot{\theta}_{1}$), inline
as ``$…$`` and displayed as ``$$…$$`` on lines of their own, which GitHub and
the usual Markdown viewers with KaTeX or MathJax render.  A step reads

$$ {}^{3}f_{3} = {}^{3}_{4}R\,{}^{4}f_{4} = \begin{pmatrix} -6 s_{4} \\ 6 c_{4} \\ 0 \end{pmatrix} $$

followed by its value at the configuration.  The first line of every report is
an HTML comment with a few facts about it (title, tasks, answer-key tally) from
which the folder's ``index.md`` is built.

>>> angle_latex(sympy.Symbol("theta2") - sympy.pi / 2), angle_latex(-sympy.pi / 4)
('\\theta_{2} - 90^\\circ', '-45^\\circ')
"""
from __future__ import annotations

import itertools
import json
import re
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Sequence

import sympy

from ..checking.answer_key import Check
from ..derivation import Derivation, Factored, Recursion, Step
from ..symbolic.constants import ConstantAngle
from ..model.problem import Problem
from .escape import link_target, markdown_text
from .fitting import display
from .formulas import formula as formula_of
from .givens import (INTERMEDIATES_HEADING, description_paragraphs, given_lines, given_steps, intermediate_lines,
                     notation_lines, origin_line, statement)
from .labels import (ROW_TEXT, check_detail, conditioning_rows, dh_columns, group_title, label, link_transform,
                     note_text, pair, step_note)
from .notation import decimal, latex, number, number_latex as float_latex
from .units import entry_units, unit_latex

MARKER = "kinsolve report"


class Audience(str, Enum):
    """Who a report is for: *student* (the problem, the givens, the pictures; no answers),
    *solution* (every step and the results), *key* (that and the answer-key check) or *answers*
    (each part's task in words and its results: a page or two for a tutor)."""

    STUDENT = "student"
    SOLUTION = "solution"
    KEY = "key"
    ANSWERS = "answers"


@dataclass(frozen=True)
class Figure:
    """A picture as the report links it: a path relative to the report, or ``None`` if omitted."""

    path: str | None
    alt: str
    caption: str
    same_as: int = 0            # the number of an earlier figure that shows the same (not drawn again)


@dataclass(frozen=True)
class Part:
    """One solved task of a problem file, with its answer-key checks and pictures."""

    problem: Problem
    derivation: Derivation
    checks: tuple[Check, ...] = ()
    figures: tuple[Figure, ...] = ()
    key_skipped: bool = False       # values set in place of the file's (--set): its answer key was not checked


# --- small pieces -------------------------------------------------------------------------------

def escape(text: str) -> str:
    r"""Text safe in Markdown, and in the HTML made from it: :func:`kinsolve.present.escape.markdown_text`
    (control characters visible, HTML's ``& < >`` as entities, every character with a meaning in
    Markdown -- and ``$`` -- escaped).

    >>> escape("frame {4} *and* a|b, $5")
    'frame \\{4\\} \\*and\\* a\\|b, \\$5'
    """
    return markdown_text(text)


def inline(tex: str) -> str:
    r"""Inline math, safe inside a table cell (``|`` written ``\vert``)."""
    return "$" + tex.replace("|", r"\vert ") + "$"


def angle_latex(angle) -> str:
    r"""An angle in LaTeX: a constant multiple of $\pi$ in degrees (``90^\circ``), beside any variable."""
    angle = sympy.sympify(angle)
    const, var = angle.as_independent(*angle.free_symbols, as_Add=True)
    degrees = sympy.nsimplify(const * 180 / sympy.pi)
    if const == 0 or not degrees.is_Rational:
        written = decimal(angle) or (str(angle) if angle.is_Integer and angle != 0 else None)
        return rf"{written}\,\mathrm{{rad}}" if written else latex(angle)
    if var == 0:
        return f"{number(float(degrees))}^\\circ"
    return f"{latex(var)} {'-' if degrees < 0 else '+'} {number(abs(float(degrees)))}^\\circ"


def number_latex(x: float | None) -> str:
    r"""A float as LaTeX, as the terminal rounds it; ``\text{--}`` where symbols remain.

    >>> number_latex(18.70710678), number_latex(-2.5e-07), number_latex(None)
    ('18.7071', '-2.5 \\times 10^{-7}', '\\text{--}')
    """
    return r"\text{--}" if x is None else float_latex(x)


def _pmatrix(rows: Sequence[Sequence[str]]) -> str:
    return r"\begin{pmatrix} " + r" \\ ".join(" & ".join(r) for r in rows) + r" \end{pmatrix}"


def symbolic_latex(step: Step, robot) -> str:
    """The step's symbolic value: a scalar, or a matrix or column vector as ``pmatrix``
    (with its common factor in front, where the step has one)."""
    e = step.expression
    if isinstance(step.factored, Factored):
        return f"{latex(step.factored.factor, robot)} {latex(step.factored.matrix, robot)}"
    return latex(e[0, 0], robot) if step.is_scalar else latex(e, robot)


def numeric_latex(step: Step, robot=None) -> str | None:
    """The step's value at the configuration, or ``None`` when it would say nothing new; in the units the
    robot's problem names (one after the vector, or each entry's where they differ, as in τ).

    It says something new when an entry that is not already a number written out (an integer, or
    a computed float such as a numeric lost direction) has a value, or when it has a unit.
    """
    if step.value is None:
        return None
    values = [v for row in step.value for v in row]
    units = entry_units(step, robot)
    if not units and not any(v is not None and not (x.is_Integer or x.is_Float) for x, v in zip(step.expression,
                                                                                               values)):
        return None
    cols = step.expression.cols
    each = units is not None and len(set(units)) > 1
    rows = [[number_latex(v) + (rf"\,{unit_latex(units[i * cols + j])}" if each and v is not None else "")
             for j, v in enumerate(row)] for i, row in enumerate(step.value)]
    shown = rows[0][0] if step.is_scalar else _pmatrix(rows)
    return shown + (rf"\;{unit_latex(units[0])}" if units and not each else "")


def _is_prose(tex: str) -> bool:
    """Words rather than math: 'given', 'a wrench at the end point, in frame 4'."""
    return bool(re.fullmatch(r"[A-Za-z0-9 ,.;:()'{}-]*", tex)) and bool(re.search(r"[A-Za-z]{3,}", tex))


def _squeeze(tex: str) -> str:
    return re.sub(r"\s+", "", tex)


# --- steps ----------------------------------------------------------------------------------------

def step_lines(step: Step, derivation: Derivation, head: str | None, lead_in: str | None) -> list[str]:
    r"""A step: a head line, the formula applied with the symbolic value, then the numeric value.

    Without ``head`` (results) the head line appears only to carry a note or a word.

    How the formula joins the value: ``label = formula = value`` for an expression
    of other quantities, ``formula = value`` when the formula already starts with
    ``label =``, the formula on its own line when it is another equation, and a
    word after the head (*given*) when it is prose.
    """
    applied = formula_of(step, derivation, result=head is None)
    label_, formula, note = label(step).latex, applied.latex if applied else "", step_note(step, derivation)
    symbolic = symbolic_latex(step, derivation.robot)
    words = [f"{head} {inline(label_)}" if head else ""]
    blocks: list[str] = []
    if not formula or _squeeze(formula) == _squeeze(label_):
        equation = f"{label_} = {symbolic}"
    elif _is_prose(formula):
        words.append(f"*{escape(formula)}*")
        equation = f"{label_} = {symbolic}"
    elif _squeeze(formula) == _squeeze(f"{label_} = {symbolic}"):       # the formula is the value itself
        equation = formula
    elif _squeeze(formula).startswith(_squeeze(label_) + "="):
        equation = f"{formula} = {symbolic}"
    elif "=" in formula or r"\Rightarrow" in formula:
        blocks = display(formula)
        equation = f"{label_} = {symbolic}"
    else:
        equation = f"{label_} = {formula} = {symbolic}"
    if note:
        words[0] = words[0] + f" ({escape(note)})" if head else f"{inline(label_)}: {escape(note)}"
    line = " — ".join(w for w in words if w)
    lines = ["", line.strip(), *blocks, *display(equation)]
    numeric = numeric_latex(step, derivation.robot) if lead_in else None
    if numeric is not None:
        lines += [lead_in, *display(f"{label_} = {numeric}")]
    return lines


def _lead_in(derivation: Derivation) -> str | None:
    """What introduces a step's numbers: the configuration; None without one (then there are none)."""
    joints = set(derivation.robot.joint_variables)
    return "At the configuration:" if any(s in joints for s, _ in derivation.values) else None


def steps_section(derivation: Derivation, level: int) -> tuple[list[str], dict[str, int]]:
    """Every step but the givens, numbered, under one heading per group of steps (velocity
    propagation, ...); and the number of each step by name."""
    lead_in = _lead_in(derivation)
    lines = [heading(level, "Solution step by step")]
    given = {s.name for s in given_steps(derivation)}
    numbers: dict[str, int] = {}
    for method, steps in itertools.groupby((s for s in derivation.steps if s.name not in given),
                                           key=lambda s: s.method):
        group = group_title(method)
        if group:
            lines += [heading(level + 1, group[0].upper() + group[1:])]
        for step in steps:
            numbers[step.name] = len(numbers) + 1
            lines += step_lines(step, derivation, f"**{numbers[step.name]}.**", lead_in)
    return lines, numbers


def _stacked(step: Step, derivation: Derivation, numbers: dict[str, int]) -> list[str] | None:
    """A result that stacks steps already shown: its entries by label, and its numeric value."""
    if step.recursion is not Recursion.STACK or not all(name in numbers for name in step.inputs):
        return None
    entries = [label(derivation.quantity(name) or step).latex for name in step.inputs]
    lines = display(f"{label(step).latex} = " + _pmatrix([[e] for e in entries]))
    lead_in = _lead_in(derivation)
    numeric = numeric_latex(step, derivation.robot) if lead_in else None
    if numeric is not None:
        lines += [lead_in, *display(f"{label(step).latex} = {numeric}")]
    return lines


def result_section(derivation: Derivation, level: int, numbers: dict[str, int] | None = None) -> list[str]:
    """The results; one already shown as a step is named with its step's number, not repeated."""
    lead_in, numbers = _lead_in(derivation), numbers or {}
    lines = [heading(level, "Result")]
    shown = []
    steps = {(label(s).latex, s.expression): numbers[s.name] for s in derivation.steps if s.name in numbers}
    for step in derivation.results:
        if step.secondary or step.same_as:
            continue
        number = numbers.get(step.name) or steps.get((label(step).latex, step.expression))
        if number:
            shown.append(f"{inline(label(step).latex)} (step {number})")
            continue
        lines += _stacked(step, derivation, numbers) or step_lines(step, derivation, None, lead_in)
    if shown:
        lines[1:1] = ["", "Shown above: " + ", ".join(shown) + "."]
    conditioning = getattr(derivation.result, "conditioning", None)
    if conditioning is not None:
        lines += _conditioning_lines(conditioning, derivation)
    for failure in derivation.failures:
        lines += ["", f"> **FAILED:** {escape(note_text(failure, derivation.robot))}"]
    for note in derivation.notes:
        lines += ["", f"> Note: {escape(note_text(note, derivation.robot))}"]
    return lines


def _conditioning_lines(c, derivation: Derivation) -> list[str]:
    """The numbers at the configuration as a table (:func:`.labels.conditioning_rows`)."""
    rows = derivation.result.rows
    table = conditioning_rows(c, rows, len(derivation.robot.joints))
    return ["", "At the configuration (rows " + ", ".join(ROW_TEXT[r] for r in rows) + "):", "",
            "| quantity | value |", "|---|---|", *(f"| {escape(what)} | {escape(value)} |" for what, value in table)]


def checks_section(part: Part, level: int) -> list[str]:
    """The answer key, item by item: pass, MISMATCH (with the entries that differ) or skipped."""
    lines = [heading(level, "Answer key"), "", "| item | line | verdict | detail |", "|---|---|---|---|"]
    for c in part.checks:
        quantity = part.derivation.quantity(c.name)
        item = f"`{c.name}`" + (f" {inline(label(quantity).latex)}" if quantity else "")
        verdict = "skipped" if c.skipped else "pass" if c.passed else "**MISMATCH**"
        line = str(c.line) if c.line is not None else ""
        lines.append(f"| {item} | {line} | {verdict} | {escape(check_detail(c, part.derivation.robot))} |")
    return lines


# --- robot, values, figures -----------------------------------------------------------------------

def heading(level: int, text: str) -> str:
    return "\n" + "#" * level + " " + text + "\n"


def dh_table(robot) -> list[str]:
    """The DH table as on the sheet, in the convention's column order; angles in degrees."""
    columns = dh_columns(robot.convention)
    length = f" ({robot.units.length})" if getattr(robot, "units", None) else ""
    lines = ["| $i$ | joint | " + " | ".join(inline(tex) + (length if name in ("d", "a") else "")
                                             for name, _, tex in columns) + " |",
             "|---:|---|" + "---|" * len(columns)]
    for i, row in enumerate(robot.rows, start=1):
        cells = [angle_latex(getattr(row, name)) if name in ("theta", "alpha") else (
            decimal(getattr(row, name)) or latex(getattr(row, name), robot))
                 for name, _, _ in columns]
        lines.append(f"| {i} | {row.joint} | " + " | ".join(inline(c) for c in cells) + " |")
    return lines


def legend_lines(robot) -> list[str]:
    r"""The constant angles' abbreviations: $s_{\alpha_2} = \sin(-29.195^\circ) = -0.48774$, …"""
    items = []
    for c in robot.constants:
        name, angle = latex(c.symbol), angle_latex(c.value)
        values = c.numbers()
        sin_cos = [f"{letter}_{{{name}}} = \\{f}({angle}) = {number_latex(v)}"
                   for letter, f, v in (("s", "sin", values[0]), ("c", "cos", values[1]))]
        items.append(f"- {inline(sin_cos[0])}, {inline(sin_cos[1])} ({escape(c.role)})")
    return ["", "Constant angles, abbreviated like the joint angles:", "", *items] if items else []


def robot_lines(robot, origin: str = "") -> list[str]:
    """Name, convention, where its definition came from (``origin``, Markdown) and the DH table."""
    about = f"**{escape(robot.name)}** — {escape(robot.title)}; {escape(robot.convention.title)}"
    return [about + (f" (source: {escape(robot.source)})" if robot.source else "") + ".",
            *(["", origin] if origin else []), "", *dh_table(robot), *legend_lines(robot), "",
            f"Each row gives {inline('{}^{i-1}_{i}T = ' + link_transform(robot.convention))}."]


def link_transform_lines(robot, derivation: Derivation, level: int) -> list[str]:
    """The link transforms from the DH table that the derivation does not list as steps itself."""
    listed = {s.name for s in derivation.steps}
    links = [link for link in robot.links if f"T_{link.index - 1}_{link.index}" not in listed]
    if not links:
        return []
    lines = [heading(level, "Link transforms"), "", "From the DH table:"]
    for link in links:
        lines += display(f"{pair('T', link.index - 1, link.index).latex} = {latex(link.T, robot)}")
    return lines


def figure_lines(figures: Sequence[Figure], first: int) -> list[str]:
    lines = []
    for k, f in enumerate((f for f in figures if not f.same_as), start=first):
        if f.path is None:
            lines += ["", f"*Figure {k} ({escape(f.alt)}) is not included in this output; "
                          "write the report to a folder (`-o DIR`) to get it.*"]
        else:
            lines += ["", f"![{escape(f.alt)}]({link_target(f.path)})", "", f"*Figure {k}.* {escape_caption(f.caption)}"]
    return lines


def escape_caption(caption: str) -> str:
    """A caption may hold inline math ``$…$``: escape only the text around it."""
    pieces = re.split(r"(\$[^$]+\$)", caption)
    return "".join(p if p.startswith("$") and p.endswith("$") and len(p) > 1 else escape(p) for p in pieces)


# --- the report ---------------------------------------------------------------------------------

def _shared(values: Sequence[str], fallback: str) -> str:
    return values[0] if len(set(values)) == 1 else fallback


def render_report(parts: Sequence[Part], *, name: str, problem_link: str,
                  audience: Audience = Audience.SOLUTION, steps: bool = True) -> str:
    """The Markdown of one problem file: every part (task) of it, in order, for ``audience``.

    ``name`` is the file's stem (the fallback title); ``problem_link`` the path
    of the problem file relative to the report; without ``steps`` a solution or key shows the
    givens and the results, not the steps between them.
    """
    audience = Audience(audience)
    multi = len(parts) > 1
    document = parts[0].problem.document
    title = document.title if multi and document.title else _shared([p.problem.title for p in parts], name)
    source = (document.source if multi else "") or _shared([p.problem.source for p in parts], "")
    lines = [meta_comment(report_meta(parts, title, problem_link, audience)), f"# {escape(title)}", ""]
    facts = ["task" + ("s" if multi else "") + ": " + ", ".join(f"`{p.problem.task}`" for p in parts)]
    if audience is not Audience.STUDENT:        # the problem file holds the answer key
        facts.insert(0, f"Problem file: [{escape(problem_link.rsplit('/', 1)[-1])}]({link_target(problem_link)})")
    facts[0] = facts[0][0].upper() + facts[0][1:]
    lines.append((f"Source: {escape(source)}  \n" if source else "") + " · ".join(facts) + ".")
    preface = multi and document.description
    if preface:
        lines += [line for p in description_paragraphs(document, escape) for line in ("", p)]
    figure_number, robots = 1, []
    for k, part in enumerate(parts, start=1):
        described = (k > 1 and part.problem.description == parts[k - 2].problem.description) or \
            (preface and part.problem.description == document.description)
        level = 2
        if multi:
            own = escape(part.problem.title) if part.problem.own_title else \
                f"Part {escape(part.problem.part or str(k))} — {part.problem.task}"
            lines += [heading(2, own)]
            level = 3
        if audience is Audience.ANSWERS:
            lines += _answer_lines(part, level)
            continue
        lines += _part_lines(part, level, robots, figure_number, audience, described, problem_link, steps)
        figure_number += sum(not f.same_as for f in part.figures)
    return "\n".join(_tidy(lines)) + "\n"


def _answer_lines(part: Part, level: int) -> list[str]:
    """One part for a tutor: what it asks, then its results (the intermediates they use defined first)."""
    d = part.derivation
    named = intermediate_lines(d, number_latex)
    answers = [*([heading(level, INTERMEDIATES_HEADING), *named] if named else []), *result_section(d, level)]
    notation = notation_lines("\n".join(answers), d)          # stated before the results that use it
    return ["", escape(statement(part.problem)), *([heading(level, "Notation"), "", *notation] if notation else []),
            *answers]


def _part_lines(part: Part, level: int, robots: list, figure_number: int, audience: Audience,
                described: bool = False, problem_link: str = "", steps: bool = True) -> list[str]:
    """One part; ``described``: its description is the previous part's, not repeated; ``problem_link``:
    the problem file relative to the report; ``steps``: the link transforms and the steps."""
    d, robot = part.derivation, part.derivation.robot
    about = [] if described else [line for p in description_paragraphs(part.problem, escape) for line in ("", p)]
    lines = [heading(level, "Problem"), *about, "", escape(statement(part.problem)), heading(level, "Given")]
    if robot in robots:
        lines += ["", f"The robot **{escape(robot.name)}**, as above."]
    else:
        robots.append(robot)
        lines += ["", *robot_lines(robot, origin_line(part.problem, problem_link, escape))]
    lines += ["", *given_lines(part.problem, d, angle_latex, escape), *figure_lines(part.figures, figure_number)]
    lines += ["", *(f"*{escape(f.alt)}: see Figure {f.same_as}.*" for f in part.figures if f.same_as)]
    if audience is Audience.STUDENT:
        notation = notation_lines("\n".join(lines), d)
        return lines + ([heading(level, "Notation"), "", *notation] if notation else [])
    named = intermediate_lines(d, number_latex)        # defined before any step uses them
    solution = [heading(level, INTERMEDIATES_HEADING), *named] if named else []
    numbers: dict[str, int] = {}
    if steps:
        solution += link_transform_lines(robot, d, level)
    if d.steps and steps:
        shown, numbers = steps_section(d, level)
        solution += shown
    solution += result_section(d, level, numbers)
    notation = notation_lines("\n".join(lines + solution), d)
    lines += ([heading(level, "Notation"), "", *notation] if notation else []) + solution
    if part.checks and audience is Audience.KEY:
        lines += checks_section(part, level)
    elif part.key_skipped and audience is Audience.KEY:
        lines += [heading(level, "Answer key"), "", "Not checked: values set on the command line (`--set`) "
                  "make this another problem than the file's, which its answer key answers."]
    return lines


def _tidy(lines: list[str]) -> list[str]:
    """Join the pieces into lines without runs of blank lines or leading/trailing blanks."""
    text = "\n".join(lines)
    return re.sub(r"\n{3,}", "\n\n", text).strip("\n").split("\n")


# --- metadata and the index -----------------------------------------------------------------------

def report_meta(parts: Sequence[Part], title: str, problem_link: str,
                audience: Audience = Audience.SOLUTION) -> dict:
    """What the index shows of a report (the answer-key tally only in a key; no path to the problem file,
    which holds the answer key, in a student's sheet)."""
    checks = [c for p in parts for c in p.checks if not c.skipped] if audience is Audience.KEY else []
    problem = Path(problem_link).name if audience is Audience.STUDENT else problem_link
    return {"title": title, "problem": problem, "audience": str(audience.value),
            "tasks": [p.problem.task for p in parts],
            "robots": list(dict.fromkeys(p.derivation.robot.name for p in parts)),
            "checks": [sum(c.passed for c in checks), len(checks)],
            "failures": sum(len(p.derivation.failures) for p in parts)}


def meta_comment(meta: dict) -> str:
    """The report's first line: an HTML comment holding its metadata as JSON (``>`` escaped).

    >>> line = meta_comment({"title": "a --> b"})
    >>> line
    '<!-- kinsolve report {"title": "a --\\\\u003e b"} -->'
    >>> read_meta(line)
    {'title': 'a --> b'}
    """
    data = json.dumps(meta, ensure_ascii=False).replace(">", "\\u003e")
    data = "".join(c if c.isprintable() else json.dumps(c)[1:-1] for c in data)   # no control character raw
    return f"<!-- {MARKER} {data} -->"


def read_meta(first_line: str) -> dict | None:
    """The metadata of a report from its first line, ``None`` for any other file."""
    m = re.fullmatch(rf"<!-- {MARKER} (\{{.*\}}) -->\s*", first_line)
    if not m:
        return None
    try:
        meta = json.loads(m.group(1))
    except ValueError:
        return None
    return meta if isinstance(meta, dict) else None


def _tally(meta: dict) -> str:
    passed, total = (meta.get("checks") or [0, 0])[:2]
    failures = meta.get("failures", 0)
    text = "—" if not total else f"{passed}/{total} pass" + ("" if passed == total else f", {total - passed} MISMATCH")
    return text + (f"; {failures} FAILED" if failures else "")


INDEX_INTRO = {"student": "Problem sheets: the problem, the givens and the pictures, without answers",
               "solution": "Worked solutions of the problem files, step by step",
               "key": "Worked solutions of the problem files, step by step, with the answer-key checks",
               "answers": "The results of the problem files, for tutors"}


def render_index(entries: Sequence[tuple[str, dict]]) -> str:
    """``index.md``: one row per report (file name, metadata), sorted by file name; the answer-key
    column only where a report holds its answer-key check."""
    audiences = {str(meta.get("audience", "key")) for _, meta in entries}
    intro = INDEX_INTRO[audiences.pop()] if len(audiences) == 1 and audiences <= set(INDEX_INTRO) \
        else "Reports of the problem files"
    keyed = any(meta.get("audience", "key") == "key" for _, meta in entries)
    lines = ["# Reports", "", f"{intro} (generated by `kinsolve report`).", "",
             "| report | problem file | tasks | robots |" + (" answer key |" if keyed else ""),
             "|---|---|---|---|" + ("---|" if keyed else "")]
    for file, meta in sorted(entries):
        problem = str(meta.get("problem", ""))
        tally = ""
        if keyed:
            tally = f" {_tally(meta) if meta.get('audience', 'key') == 'key' else '—'} |"
        shown = escape(problem.rsplit('/', 1)[-1])
        linked = shown if meta.get("audience") == "student" else f"[{shown}]({link_target(problem)})"
        lines.append(f"| [{escape(str(meta.get('title', file)))}]({link_target(file)}) | {linked} "
                     f"| {', '.join(map(str, meta.get('tasks', [])))} "
                     f"| {escape(', '.join(map(str, meta.get('robots', []))))} |{tally}")
    return "\n".join(lines) + "\n"
