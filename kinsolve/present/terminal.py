"""The derivation in the terminal with rich: steps, symbolic and numeric side by side."""
from __future__ import annotations

from typing import Iterable, Iterator

from rich.cells import cell_len
from rich.console import Console, Group
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from ..checking.answer_key import Check
from ..derivation import Derivation, Factored, Step
from ..symbolic.constants import ConstantAngle
from ..symbolic.intermediates import has_intermediates, intermediates_in
from ..model.robot import Robot
from ..model.tasks import TASK_ROWS
from . import layout
from .escape import terminal_text
from .formulas import formula
from .labels import (ROW_TEXT, check_detail, conditioning_rows, dh_columns, group_title, label, note_text,
                     step_note)
from .notation import angle_text, length_text, number, text


def plain(*cells: str) -> list[Text]:
    """Table cells as plain text: nothing from a file is read as rich markup (``[red]``), and
    control characters are shown as escapes (:func:`kinsolve.present.escape.terminal_text`)."""
    return [Text(terminal_text(c)) for c in cells]


def component_names(step: Step) -> list[str]:
    """Names of a vector's entries: x, y, z for 3-vectors, the joint numbers for τ, else 1..n."""
    n = step.expression.rows
    if len(step.components) == n:
        return list(step.components)
    if n == 3:
        return ["x", "y", "z"]
    if n == 6:
        return [ROW_TEXT[r] for r in TASK_ROWS]
    return [str(i) for i in range(1, n + 1)]


def dh_table(robot: Robot) -> Table:
    """The robot's DH table as printed on a sheet, in its convention's column order."""
    table = Table(title=Text(terminal_text(f"{robot.title} — {robot.convention.title}")), title_justify="left")
    columns = dh_columns(robot.convention)
    table.add_column("i", justify="right")
    table.add_column("joint")
    for _, head, _ in columns:
        table.add_column(head)
    for i, row in enumerate(robot.rows, start=1):
        table.add_row(*plain(str(i), row.joint, *(
            angle_text(getattr(row, name)) if name in ("theta", "alpha") else length_text(getattr(row, name))
            for name, _, _ in columns)))
    return table


def legend(robot: Robot) -> Table | None:
    """The constant angles' abbreviations: ``α₁  -29.195° (twist of row 1)  sα₁ = -0.487783  cα₁ = 0.872965``."""
    if not robot.constants:
        return None
    table = Table(title=Text("constant angles"), title_justify="left", show_header=False, show_edge=False)
    for c in robot.constants:
        s, co = c.numbers()
        name = text(c.symbol)
        table.add_row(*plain(name, f"{angle_text(c.value)} ({c.role})", f"s{name} = {number(s)}",
                             f"c{name} = {number(co)}"))
    return table


def intermediates_table(derivation: Derivation, width: int, shown: list[Step] | None = None) -> Table:
    """The intermediate quantities, in order: ``u₁`` │ its definition │ its value at the
    configuration (``—`` where symbols remain; no such column without a configuration), the
    definitions wrapped in their column as a step's long entries are (:mod:`.layout`); with
    ``shown``, only those these quantities use (directly or through definitions)."""
    robot, named = derivation.robot, derivation.intermediates
    if shown is not None:
        used = set(intermediates_in([e for step in shown for e in step.expression]))
        named = tuple(u for u in named if u.symbol in used)
    numeric = any(u.value is not None for u in named)
    texts = [layout.Cells(((text(u.definition, robot),),), ((number(u.value),),) if numeric else None)
             for u in named]
    names = [text(u.symbol) for u in named]
    widths = layout.decide(texts, width, numeric, names)
    table = Table(title=Text("intermediate quantities"), title_justify="left", expand=False, show_edge=False)
    table.add_column("", no_wrap=True, min_width=widths.name)
    table.add_column("definition", overflow="fold")
    if numeric:
        table.add_column("numeric", justify="right", no_wrap=True, min_width=widths.numeric)
    for name, c in zip(names, texts):
        cells = [c.symbolic[0][0], *(c.numeric[0] if numeric else ())]
        table.add_row(Text(terminal_text(name), style="bold"), *plain(*cells), end_section=True)
    return table


def _lines(step: Step, derivation: Derivation, c: layout.Cells, widths: layout.Widths,
           result: bool) -> list[layout.Line]:
    """The head line (label, formula, note) and the entry lines of one step."""
    name, applied, note = label(step).text, formula(step, derivation, result=result), step_note(step, derivation)
    head = applied.text if applied and applied.text != name else ""
    if note:
        head = f"{head}  ({note})" if head else f"({note})"
    if cell_len(name) > layout.LABEL_WIDTH:         # a long label heads the symbolic column
        name, head = "", f"{name}  {head}" if head else name
    if c.is_matrix:
        lines = layout.matrix_lines(c, layout.form_of(c, widths))
    else:
        lines = layout.entry_lines(c, component_names(step) if not step.is_scalar else ())
    if head or len(lines) > 1 or not name:
        return [layout.Line(name, head, head=True, formula=True), *lines]
    return [layout.Line(name, lines[0].symbolic, lines[0].numeric, head=True)]


def step_table(steps, derivation: Derivation, title: str, numeric: bool = True, *, result: bool = False,
               width: int = 80) -> Table:
    """Each step as a head line (its label and formula) and one line per entry, laid out for a
    console ``width`` characters wide (:mod:`kinsolve.present.layout`)."""
    numeric = numeric and any(step.value is not None for step in steps)
    texts = [layout.cells(step, derivation.robot) for step in steps]
    names = [label(s).text for s in steps] + [f"  {n}" for s in steps if not s.is_scalar for n in component_names(s)]
    widths = layout.decide(texts, width, numeric, names)
    lines = [_lines(step, derivation, c, widths, result) for step, c in zip(steps, texts)]
    if numeric and not any(line.numeric for group in lines for line in group):   # every number went below
        numeric, widths = False, layout.decide(texts, width, False, names)
        lines = [_lines(step, derivation, c, widths, result) for step, c in zip(steps, texts)]
    table = Table(title=Text(title), title_justify="left", expand=False, show_edge=False)
    table.add_column("", no_wrap=True, min_width=widths.name)
    table.add_column("symbolic", overflow="fold")
    if numeric:
        table.add_column("numeric", justify="right", no_wrap=True, min_width=widths.numeric)
    for group in lines:
        for line in group:
            cells = [line.name, line.symbolic] + ([line.numeric] if numeric else [])
            if line.head:
                table.add_row(Text(terminal_text(cells[0]), style="bold"),
                              Text(terminal_text(cells[1]), style="italic" if line.formula else ""),
                              *plain(*cells[2:]))
            else:
                table.add_row(*plain(*cells))
        table.rows[-1].end_section = True
    return table


def checks_table(checks: tuple[Check, ...], robot: Robot | None = None) -> Table | Text:
    """The answer key item by item; one line when every item was skipped for the same reason."""
    details = [check_detail(c, robot) for c in checks]
    if all(c.skipped for c in checks) and len(set(details)) == 1 and len(checks) > 1:
        return Text(terminal_text(f"answer key ({len(checks)} items): {details[0]}"), style="dim")
    table = Table(title="answer key", title_justify="left")
    table.add_column("item")
    table.add_column("verdict")
    table.add_column("detail")
    for c, detail in zip(checks, details):
        verdict = Text("skipped", style="dim") if c.skipped else \
            Text("pass", style="green") if c.passed else Text("MISMATCH", style="bold red")
        table.add_row(Text(terminal_text(c.name)), verdict, Text(terminal_text(detail)))
    return table


def grouped(steps) -> list[tuple[str, list[Step]]]:
    """Consecutive steps of the same group (a Jacobian method), in order, with the group's title."""
    groups: list[tuple[object, list[Step]]] = []
    for step in steps:
        if not groups or groups[-1][0] != step.method:
            groups.append((step.method, []))
        groups[-1][1].append(step)
    return [(group_title(method), members) for method, members in groups]


def shown_results(derivation: Derivation, steps: bool) -> list[Step]:
    """The results to show, each quantity once: a method's own J (secondary) only without the steps
    (which show it) and only where it differs from the J shown first -- in form: written with
    intermediates, each method's J has its own u's, equal in value (the methods' check says so)."""
    shown = [r for r in derivation.results if not (r.secondary or r.same_as)]
    return shown + [r for r in derivation.results if r.secondary and not steps and not r.same_as
                    and not has_intermediates(r.expression)
                    and not any(s.quantity == r.quantity and s.expression == r.expression for s in shown)]


def conditioning_table(c, derivation: Derivation) -> Table:
    """The numbers at the configuration: rank, singular values, … (:func:`.labels.conditioning_rows`)."""
    rows = derivation.result.rows
    table = Table(title=Text(f"at the configuration (rows {', '.join(ROW_TEXT[r] for r in rows)})"),
                  title_justify="left", show_header=False, show_edge=False)
    for what, value in conditioning_rows(c, rows, len(derivation.robot.joints)):
        table.add_row(*plain(what, value))
    return table


def render_terminal(derivation: Derivation, console: Console, checks: tuple[Check, ...] = (), *,
                    steps: bool = True, width: int | None = None) -> None:
    """The derivation on ``console``, laid out for ``width`` columns (default: the console's)."""
    robot = derivation.robot
    width = width or console.width
    named = f"robot {robot.name}" + (f" ({robot.title})" if robot.title != robot.name else "")
    head = Text.assemble((terminal_text(derivation.title), "bold"), "\n",
                         terminal_text(f"{derivation.task} · {'an inline robot' if robot.name == 'inline' else named}"
                                       f" · {robot.convention.title}"))
    given = [(s, v) for s, v in derivation.values if not isinstance(s, ConstantAngle)]
    if given:
        head.append("\nat " + ", ".join(f"{text(s, robot)} = "
                                         f"{angle_text(v) if robot.is_angle(s) else length_text(v)}" for s, v in given))
    console.print(Panel(head, expand=False))
    if robot.constants:
        console.print(legend(robot))
    results = shown_results(derivation, steps)
    if derivation.intermediates:
        console.print(intermediates_table(derivation, width, None if steps else results))
    joints = set(robot.joint_variables)
    numeric = any(s in joints for s, _ in derivation.values)    # numbers only at a configuration
    parts = []
    if steps:
        for group, group_steps in grouped(derivation.steps):
            parts.append(step_table(group_steps, derivation, group or "steps", numeric, width=width))
    parts.append(step_table(results, derivation, "result", numeric, result=True, width=width))
    conditioning = getattr(derivation.result, "conditioning", None)
    if conditioning is not None:
        parts.append(conditioning_table(conditioning, derivation))
    for failure in derivation.failures:
        parts.append(Text(terminal_text(f"FAILED: {note_text(failure, robot)}"), style="bold red"))
    for note in derivation.notes:
        parts.append(Text(terminal_text(f"note: {note_text(note, robot)}"), style="yellow"))
    if checks:
        parts.append(checks_table(checks, robot))
    console.print(Group(*parts))


def progress(items: Iterable, description: str, console: Console) -> Iterator:
    """Iterate over ``items`` with a transient progress bar, shown only while ``console`` is a terminal.

    A pipe, a file or a test sees nothing of it, so their output stays plain.

    >>> from io import StringIO
    >>> out = StringIO()
    >>> list(progress([1, 2, 3], "solving", Console(file=out))), out.getvalue()
    ([1, 2, 3], '')
    """
    items = list(items)
    if not console.is_terminal or len(items) < 2:
        yield from items
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn
    with Progress(TextColumn("{task.description}", markup=False), BarColumn(), MofNCompleteColumn(),
                  console=console, transient=True) as bar:
        task = bar.add_task(description, total=len(items))
        for item in items:
            bar.update(task, description=f"{description} {item}")
            yield item
            bar.advance(task)


def survey_table(survey) -> Table:
    """A survey at random states (``--samples``), as its record's type shows it."""
    from ..kinematics.batch import Survey, TorqueSurvey
    shown = {Survey: manipulability_table, TorqueSurvey: torque_table}.get(type(survey))
    if shown is None:
        raise TypeError(f"no table for a survey of type {type(survey).__name__}")
    return shown(survey)


def _evaluation(seconds: float, samples: int) -> tuple[str, str]:
    """The time a batch took: in all, and per sample."""
    return f"{seconds * 1e3:.1f} ms", f"{seconds / max(samples, 1) * 1e6:.2f} µs each"


def manipulability_table(survey) -> Table:
    """The manipulability survey of a batch of configurations."""
    table = Table(title=f"survey of {survey.samples} random configurations (rows {', '.join(survey.rows)})",
                  title_justify="left")
    for head in ("", "min", "median", "max"):
        table.add_column(head, justify="right" if head else "left")
    table.add_row(*plain("manipulability √det(JJᵀ)", *(number(x, 4) for x in survey.manipulability)))
    table.add_row(*plain("σ_min", *(number(x, 4) for x in survey.sigma_min)))
    table.add_row(f"near a singularity (σ_min ≤ {survey.threshold:g}·σ_max)",
                  f"{100 * survey.near_singular_share:.2f} %", "", "")
    table.add_row("evaluation", *_evaluation(survey.seconds, survey.samples), "")
    return table


def torque_table(survey) -> Table:
    """The joint torques at a batch of random states: per joint the peak and the root mean square,
    the time, and the check against the numeric Newton–Euler recursion."""
    table = Table(title=f"τ at {survey.samples} random states (q̇, q̈ in [-1, 1])", title_justify="left")
    for head in ("", "peak |τ|", "rms τ"):
        table.add_column(head, justify="right" if head else "left")
    for j, (peak, rms) in enumerate(zip(survey.peak, survey.rms), start=1):
        table.add_row(*plain(f"joint {j}", number(peak, 4), number(rms, 4)))
    table.add_row("evaluation", *_evaluation(survey.seconds, survey.samples))
    table.add_row("compiling", f"{survey.compile_seconds:.2f} s", "")
    table.add_row(f"Newton–Euler, {survey.checked} states", f"{survey.max_relative_difference:.1e}", "relative")
    return table
