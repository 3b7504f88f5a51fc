"""The derivation in the terminal with rich: steps, symbolic and numeric side by side."""
from __future__ import annotations

from typing import Iterable, Iterator

from rich.console import Console, Group
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from ..checking.answer_key import Check
from ..derivation import Derivation, Factored, Step
from ..model.robot import Robot
from ..model.tasks import TASK_ROWS
from .escape import terminal_text
from .formulas import formula
from .labels import ROW_TEXT, check_detail, dh_columns, group_title, label, note_text, step_note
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


def _rows(step: Step, robot: Robot) -> list[tuple[str, str, str]]:
    """(component, symbolic, numeric) lines of a step: one per vector entry or matrix row."""
    e = step.expression
    if step.is_scalar:
        return [("", text(e[0, 0], robot), number(step.value[0][0]) if step.value else "")]
    if e.cols == 1:
        values = [v[0] for v in step.value] if step.value else [None] * e.rows
        return [(name, text(x, robot), number(v) if step.value else "")
                for name, x, v in zip(component_names(step), e, values)]
    rows, value = [], step.value
    if isinstance(step.factored, Factored):      # c · N: the factor on a line of its own, then N's rows
        e, value = step.factored.matrix, step.factored.matrix_value
        rows.append(("", text(step.factored.factor, robot) + " ·",
                     number(step.factored.factor_value) if step.value else ""))
    for i in range(e.rows):
        symbolic = "[ " + ",  ".join(text(e[i, j], robot) for j in range(e.cols)) + " ]"
        numeric = "[ " + ",  ".join(number(v) for v in value[i]) + " ]" if value else ""
        rows.append((f"row {i + 1}", symbolic, numeric))
    return rows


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


def step_table(steps, derivation: Derivation, title: str, numeric: bool = True, *, result: bool = False) -> Table:
    """Each step as a head line (its label and formula) and one line per entry."""
    numeric = numeric and any(step.value is not None for step in steps)
    table = Table(title=Text(title), title_justify="left", expand=False, show_edge=False)
    table.add_column("", no_wrap=True)
    table.add_column("symbolic")
    if numeric:
        table.add_column("numeric", justify="right", no_wrap=True)
    for step in steps:
        name, applied, note = label(step).text, formula(step, derivation, result=result), step_note(step, derivation)
        head = applied.text if applied and applied.text != name else ""
        if note:
            head = f"{head}  ({note})" if head else f"({note})"
        rows = _rows(step, derivation.robot)
        if head or len(rows) > 1:
            table.add_row(Text(name, style="bold"), Text(head, style="italic"), *([""] if numeric else []))
            for entry, symbolic, value in rows:
                table.add_row(*plain(f"  {entry}", symbolic, *([value] if numeric else [])))
        else:
            _, symbolic, value = rows[0]
            table.add_row(Text(name, style="bold"), *plain(symbolic, *([value] if numeric else [])))
        table.rows[-1].end_section = True
    return table


def checks_table(checks: tuple[Check, ...], robot: Robot | None = None) -> Table:
    table = Table(title="answer key", title_justify="left")
    table.add_column("item")
    table.add_column("verdict")
    table.add_column("detail")
    for c in checks:
        verdict = Text("skipped", style="dim") if c.skipped else \
            Text("pass", style="green") if c.passed else Text("MISMATCH", style="bold red")
        table.add_row(Text(terminal_text(c.name)), verdict, Text(terminal_text(check_detail(c, robot))))
    return table


def grouped(steps) -> list[tuple[str, list[Step]]]:
    """Consecutive steps of the same group (a Jacobian method), in order, with the group's title."""
    groups: list[tuple[object, list[Step]]] = []
    for step in steps:
        if not groups or groups[-1][0] != step.method:
            groups.append((step.method, []))
        groups[-1][1].append(step)
    return [(group_title(method), members) for method, members in groups]


def render_terminal(derivation: Derivation, console: Console, checks: tuple[Check, ...] = (), *,
                    steps: bool = True) -> None:
    robot = derivation.robot
    head = Text.assemble((terminal_text(derivation.title), "bold"), "\n",
                         terminal_text(f"{derivation.task} · robot {robot.name} ({robot.title}) · "
                                       f"{robot.convention.title}"))
    if derivation.values:
        head.append("\nat " + ", ".join(f"{text(s)} = {angle_text(v) if robot.is_angle(s) else text(v)}"
                                         for s, v in derivation.values))
    console.print(Panel(head, expand=False))
    numeric = bool(derivation.values)
    parts = []
    if steps:
        for group, group_steps in grouped(derivation.steps):
            parts.append(step_table(group_steps, derivation, group or "steps", numeric))
    parts.append(step_table([r for r in derivation.results if not (steps and r.secondary or r.same_as)],
                            derivation, "result", numeric, result=True))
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


def survey_table(survey, rows) -> Table:
    """The manipulability survey of a batch of configurations."""
    table = Table(title=f"survey of {survey.samples} random configurations (rows {', '.join(rows)})",
                  title_justify="left")
    for head in ("", "min", "median", "max"):
        table.add_column(head, justify="right" if head else "left")
    table.add_row(*plain("manipulability √det(JJᵀ)", *(number(x, 4) for x in survey.manipulability)))
    table.add_row(*plain("σ_min", *(number(x, 4) for x in survey.sigma_min)))
    table.add_row(f"near a singularity (σ_min ≤ {survey.threshold:g}·σ_max)",
                  f"{100 * survey.near_singular_share:.2f} %", "", "")
    per = survey.seconds / max(survey.samples, 1) * 1e6
    table.add_row("evaluation", f"{survey.seconds * 1e3:.1f} ms", f"{per:.2f} µs each", "")
    return table
