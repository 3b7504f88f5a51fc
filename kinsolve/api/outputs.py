"""What a solved problem is shown as -- the JSON, the terminal text, the Markdown and HTML report --
written once, for the command line and for Python alike.

``kinsolve statics FILE --json`` prints :func:`task_json`; ``kinsolve solve --json`` a list of
:func:`part_json`; the terminal commands print :func:`print_solution`; a
:class:`kinsolve.api.Derivation` returns the same (``to_json``, ``to_text``, ``to_markdown``,
``to_html``), so the command line and the API cannot disagree.
"""
from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Sequence

from ..app.pipeline import Solution

KEY_SKIPPED = "answer key not checked: --set changed the problem"


def task_json(solution: Solution, *, steps: bool = True) -> dict:
    """The JSON object of a task command (``kinsolve statics FILE --json``)."""
    from ..present.json import derivation_json
    from ..present.origin import origin_json
    out = derivation_json(solution.derivation, solution.checks, steps=steps)
    out["robot_from"] = origin_json(solution.problem.robot_origin, solution.problem.path)
    if solution.key_skipped:
        out.setdefault("notes", []).append(KEY_SKIPPED)
    return out


def part_json(solution: Solution, *, steps: bool = True) -> dict:
    """One part in ``kinsolve solve --json``: its file and part, the derivation, where its robot came from."""
    from ..present.json import derivation_json
    from ..present.origin import origin_json
    problem = solution.problem
    out = {"file": problem.path, "part": problem.part,
           **derivation_json(solution.derivation, solution.checks, steps=steps),
           "robot_from": origin_json(problem.robot_origin, problem.path)}
    if solution.key_skipped:
        out.setdefault("notes", []).append(KEY_SKIPPED)
    return out


def json_text(data, ascii_only: bool = False) -> str:
    """JSON as the command line prints it (indented by two; ``ascii_only``: the symbols escaped)."""
    return json.dumps(data, indent=2, ensure_ascii=ascii_only)


def print_origin(console, problem) -> None:
    """The line that says where the problem's robot came from (``robot tum_4r from the bundled library``)."""
    from rich.text import Text
    from ..present.escape import terminal_text
    from ..present.origin import robot_line
    console.print(Text(terminal_text(robot_line(problem.robot.name, problem.robot_origin, problem.path)),
                       style="dim"), soft_wrap=True)


def print_solution(console, solution: Solution, *, steps: bool = True, extra: Sequence = ()) -> None:
    """A solved problem on a console as a task command prints it: where its robot came from, the
    derivation, its answer-key checks, ``extra`` renderables (the survey), the note of a key not checked."""
    from rich.text import Text
    from ..present.terminal import render_terminal
    print_origin(console, solution.problem)
    render_terminal(solution.derivation, console, solution.checks, steps=steps)
    for renderable in extra:
        console.print(renderable)
    if solution.key_skipped:
        console.print(Text(f"note: {KEY_SKIPPED}", style="yellow"))


def terminal_text(solutions: Sequence[Solution], width: int = 80, *, steps: bool = True) -> str:
    """The terminal rendering as text, laid out for ``width`` columns, without colour."""
    from rich.console import Console
    console = Console(file=io.StringIO(), record=True, width=width, color_system=None, highlight=False)
    for solution in solutions:
        print_solution(console, solution, steps=steps)
    return console.export_text()


def report(solutions: Sequence[Solution], *, fmt: str = "md", audience: str = "solution", steps: bool = True,
           pictures: bool = True, paper: str = "a4") -> str:
    """The report of one problem file's solved parts, as ``kinsolve report FILE --stdout`` writes it
    (``fmt`` md or html; an HTML page with ``pictures`` holds them as inline SVG, as ``-o DIR`` writes it)."""
    from ..app.report import build_report
    path = solutions[0].problem.path
    return build_report(path, Path.cwd(), pictures=pictures and fmt == "html", audience=audience, fmt=fmt,
                        solutions=solutions, steps=steps, paper=paper).markdown
