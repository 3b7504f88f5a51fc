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
from typing import Sequence

import sympy

from ..checking.answer_key import Check
from ..derivation import Derivation, Factored, Step
from ..model.problem import Problem
from .formulas import formula as formula_of
from .labels import check_detail, dh_columns, group_title, label, link_transform, note_text, step_note
from .notation import decimal, latex, number, value_latex

MARKER = "kinsolve report"


@dataclass(frozen=True)
class Figure:
    """A picture as the report links it: a path relative to the report, or ``None`` if omitted."""

    path: str | None
    alt: str
    caption: str


@dataclass(frozen=True)
class Part:
    """One solved task of a problem file, with its answer-key checks and pictures."""

    problem: Problem
    derivation: Derivation
    checks: tuple[Check, ...] = ()
    figures: tuple[Figure, ...] = ()


# --- small pieces -------------------------------------------------------------------------------

def escape(text: str) -> str:
    r"""Text safe in Markdown: characters with a meaning there (and ``$``) are escaped.

    >>> escape("frame {4} *and* a|b, $5")
    'frame {4} \\*and\\* a\\|b, \\$5'
    """
    return re.sub(r"([\\`*_\[\]<>|#$])", r"\\\1", text)


def inline(tex: str) -> str:
    r"""Inline math, safe inside a table cell (``|`` written ``\vert``)."""
    return "$" + tex.replace("|", r"\vert ") + "$"


def display(tex: str) -> list[str]:
    """A display-math block on lines of its own, with blank lines around it."""
    return ["", "$$", tex, "$$", ""]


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
    if x is None:
        return r"\text{--}"
    s = number(x)
    if "e" in s:
        mantissa, exponent = s.split("e")
        return f"{mantissa} \\times 10^{{{int(exponent)}}}"
    return s


def _pmatrix(rows: Sequence[Sequence[str]]) -> str:
    return r"\begin{pmatrix} " + r" \\ ".join(" & ".join(r) for r in rows) + r" \end{pmatrix}"


def symbolic_latex(step: Step, robot) -> str:
    """The step's symbolic value: a scalar, or a matrix or column vector as ``pmatrix``
    (with its common factor in front, where the step has one)."""
    e = step.expression
    if isinstance(step.factored, Factored):
        return f"{latex(step.factored.factor, robot)} {latex(step.factored.matrix, robot)}"
    return latex(e[0, 0], robot) if step.is_scalar else latex(e, robot)


def numeric_latex(step: Step) -> str | None:
    """The step's value at the configuration, or ``None`` when it would say nothing new.

    It says something new when an entry that is not already an integer has a value.
    """
    if step.value is None:
        return None
    values = [v for row in step.value for v in row]
    if not any(v is not None and not x.is_Integer for x, v in zip(step.expression, values)):
        return None
    rows = [[number_latex(v) for v in row] for row in step.value]
    return rows[0][0] if step.is_scalar else _pmatrix(rows)


def _is_prose(tex: str) -> bool:
    """Words rather than math: 'given', 'a wrench at the end point, in frame 4'."""
    return bool(re.fullmatch(r"[A-Za-z0-9 ,.;:()'{}-]*", tex)) and bool(re.search(r"[A-Za-z]{3,}", tex))


def _squeeze(tex: str) -> str:
    return re.sub(r"\s+", "", tex)


# --- steps ----------------------------------------------------------------------------------------

def step_lines(step: Step, derivation: Derivation, head: str | None, lead_in: str) -> list[str]:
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
    numeric = numeric_latex(step)
    if numeric is not None:
        lines += [lead_in, *display(f"{label_} = {numeric}")]
    return lines


def _lead_in(derivation: Derivation) -> str:
    joints = set(derivation.robot.joint_variables)
    return "At the configuration:" if any(s in joints for s, _ in derivation.values) else "With the given values:"


def steps_section(derivation: Derivation, level: int) -> list[str]:
    """Every step, numbered, under one heading per group of steps (velocity propagation, ...)."""
    lead_in = _lead_in(derivation)
    lines = [heading(level, "Solution step by step")]
    n = 0
    for method, steps in itertools.groupby(derivation.steps, key=lambda s: s.method):
        group = group_title(method)
        if group:
            lines += [heading(level + 1, group[0].upper() + group[1:])]
        for step in steps:
            n += 1
            lines += step_lines(step, derivation, f"**{n}.**", lead_in)
    return lines


def result_section(derivation: Derivation, level: int) -> list[str]:
    lead_in = _lead_in(derivation)
    lines = [heading(level, "Result")]
    for step in derivation.results:
        if not (step.secondary or step.same_as):
            lines += step_lines(step, derivation, None, lead_in)
    for failure in derivation.failures:
        lines += ["", f"> **FAILED:** {escape(note_text(failure, derivation.robot))}"]
    for note in derivation.notes:
        lines += ["", f"> Note: {escape(note_text(note, derivation.robot))}"]
    return lines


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
    lines = ["| $i$ | joint | " + " | ".join(inline(tex) for _, _, tex in columns) + " |",
             "|---:|---|" + "---|" * len(columns)]
    for i, row in enumerate(robot.rows, start=1):
        cells = [angle_latex(getattr(row, name)) if name in ("theta", "alpha") else (
            decimal(getattr(row, name)) or latex(getattr(row, name), robot))
                 for name, _, _ in columns]
        lines.append(f"| {i} | {row.joint} | " + " | ".join(inline(c) for c in cells) + " |")
    return lines


def robot_section(robot, derivation: Derivation, level: int) -> list[str]:
    """Name, convention, the DH table and the link transforms the derivation does not list itself."""
    about = f"**{escape(robot.name)}** — {escape(robot.title)}; {escape(robot.convention.title)}"
    lines = [heading(level, "Robot"), about + (f" (source: {escape(robot.source)})" if robot.source else "") + ".",
             "", *dh_table(robot), "",
             f"Each row gives {inline('{}^{i-1}_{i}T = ' + link_transform(robot.convention))}."]
    listed = {s.name for s in derivation.steps}
    links = [link for link in robot.links if f"T_{link.index - 1}_{link.index}" not in listed]
    if links:
        lines += [heading(level + 1, "Link transforms")]
        for link in links:
            lines += display(f"{{}}^{{{link.index - 1}}}_{{{link.index}}}T = {latex(link.T, robot)}")
    return lines


def values_lines(derivation: Derivation) -> list[str]:
    """The configuration and the other values substituted, or a sentence saying there are none."""
    robot = derivation.robot
    joints = robot.joint_variables
    config = [f"{latex(s)} = {angle_latex(v) if robot.is_angle(s) else value_latex(v)}"
              for s, v in derivation.values if s in joints]
    other = [f"{latex(s)} = {value_latex(v)}" for s, v in derivation.values if s not in joints]
    lines = []
    if config:
        lines.append("Configuration: " + ", ".join(inline(c) for c in config) + ".")
    else:
        lines.append("No configuration is given: the joint variables stay symbolic.")
    if other:
        lines.append("Values: " + ", ".join(inline(c) for c in other) + ".")
    return ["", "  \n".join(lines)]


def figure_lines(figures: Sequence[Figure], first: int) -> list[str]:
    lines = []
    for k, f in enumerate(figures, start=first):
        if f.path is None:
            lines += ["", f"*Figure {k} ({escape(f.alt)}) is not included in this output; "
                          "write the report to a folder (`-o DIR`) to get it.*"]
        else:
            lines += ["", f"![{escape(f.alt)}]({f.path})", "", f"*Figure {k}.* {escape_caption(f.caption)}"]
    return lines


def escape_caption(caption: str) -> str:
    """A caption may hold inline math ``$…$``: escape only the text around it."""
    pieces = re.split(r"(\$[^$]+\$)", caption)
    return "".join(p if p.startswith("$") and p.endswith("$") and len(p) > 1 else escape(p) for p in pieces)


# --- the report ---------------------------------------------------------------------------------

def _shared(values: Sequence[str], fallback: str) -> str:
    return values[0] if len(set(values)) == 1 else fallback


def render_report(parts: Sequence[Part], *, name: str, problem_link: str) -> str:
    """The Markdown of one problem file: every part (task) of it, in order.

    ``name`` is the file's stem (the fallback title); ``problem_link`` the path
    of the problem file relative to the report.
    """
    multi = len(parts) > 1
    title = _shared([p.problem.title for p in parts], name)
    source = _shared([p.problem.source for p in parts], "")
    lines = [meta_comment(report_meta(parts, title, problem_link)), f"# {escape(title)}", ""]
    facts = [f"Problem file: [{escape(problem_link.rsplit('/', 1)[-1])}]({problem_link})",
             "task" + ("s" if multi else "") + ": " + ", ".join(f"`{p.problem.task}`" for p in parts)]
    lines.append((f"Source: {escape(source)}  \n" if source else "") + " · ".join(facts) + ".")
    figure_number, robots = 1, []
    for k, part in enumerate(parts, start=1):
        level = 2
        if multi:
            own = f": {escape(part.problem.title)}" if part.problem.title != title else ""
            lines += [heading(2, f"Part {escape(part.problem.part or str(k))} — {part.problem.task}{own}")]
            level = 3
        lines += _part_lines(part, level, robots, figure_number)
        figure_number += len(part.figures)
    return "\n".join(_tidy(lines)) + "\n"


def _part_lines(part: Part, level: int, robots: list, figure_number: int) -> list[str]:
    d, robot = part.derivation, part.derivation.robot
    lines = []
    if robot in robots:
        lines += ["", f"Robot: **{escape(robot.name)}**, as above."]
    else:
        robots.append(robot)
        lines += robot_section(robot, d, level)
    lines += [heading(level, "Configuration"), *values_lines(d), *figure_lines(part.figures, figure_number)]
    if d.steps:
        lines += steps_section(d, level)
    lines += result_section(d, level)
    if part.checks:
        lines += checks_section(part, level)
    return lines


def _tidy(lines: list[str]) -> list[str]:
    """Join the pieces into lines without runs of blank lines or leading/trailing blanks."""
    text = "\n".join(lines)
    return re.sub(r"\n{3,}", "\n\n", text).strip("\n").split("\n")


# --- metadata and the index -----------------------------------------------------------------------

def report_meta(parts: Sequence[Part], title: str, problem_link: str) -> dict:
    """What the index shows of a report."""
    checks = [c for p in parts for c in p.checks if not c.skipped]
    return {"title": title, "problem": problem_link,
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
    return f"<!-- {MARKER} " + json.dumps(meta, ensure_ascii=False).replace(">", "\\u003e") + " -->"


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


def render_index(entries: Sequence[tuple[str, dict]]) -> str:
    """``index.md``: one row per report (file name, metadata), sorted by file name."""
    lines = ["# Reports", "",
             "Worked solutions of the problem files, step by step, with the answer-key checks "
             "(generated by `kinsolve report`).", "",
             "| report | problem file | tasks | robots | answer key |", "|---|---|---|---|---|"]
    for file, meta in sorted(entries):
        problem = str(meta.get("problem", ""))
        lines.append(f"| [{escape(str(meta.get('title', file)))}]({file}) "
                     f"| [{escape(problem.rsplit('/', 1)[-1])}]({problem}) "
                     f"| {', '.join(map(str, meta.get('tasks', [])))} "
                     f"| {escape(', '.join(map(str, meta.get('robots', []))))} | {_tally(meta)} |")
    return "\n".join(lines) + "\n"
