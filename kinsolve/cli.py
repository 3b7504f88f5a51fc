"""The command line: parse arguments, load, solve, render, exit status.

Exit status: 0 success; 1 an answer-key mismatch; 2 bad input (message on stderr).
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Callable, Optional

import typer
from rich.console import Console

from .errors import KinsolveError

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Step-by-step solutions of serial-manipulator kinematics exercises.")

JsonOption = typer.Option(False, "--json", help="Print one JSON object instead of tables.")
StepsOption = typer.Option(True, "--steps/--no-steps", help="Show every propagation step.")
ColorOption = typer.Option(False, "--no-color", help="Plain output without colour.")
FileArgument = typer.Argument(..., help="A problem YAML file.", show_default=False)


def _console(no_color: bool) -> Console:
    return Console(no_color=no_color, highlight=False, soft_wrap=False)


def _fail(exc: KinsolveError) -> None:
    Console(stderr=True, highlight=False, soft_wrap=True).print(f"error: {exc.message()}", markup=False)
    raise typer.Exit(exc.exit_code)


def _run_task(path: Path, task: str, solver: Callable, as_json: bool, steps: bool, no_color: bool) -> None:
    from .answers import check_answers
    from .loading import load_problem
    try:
        problem = load_problem(path)
        if problem.task != task:
            raise KinsolveError(f"{path}: task is {problem.task!r}; run 'kinsolve {problem.task} {path}'")
        derivation = solver(problem)
        checks = check_answers(problem, derivation)
    except KinsolveError as exc:
        _fail(exc)
    if as_json:
        from .render.json import render_json
        typer.echo(render_json(derivation, checks, steps=steps))
    else:
        from .render.terminal import render_terminal
        render_terminal(derivation, _console(no_color), checks, steps=steps)
    if any(not c.passed for c in checks):
        raise typer.Exit(1)


@app.command()
def statics(file: Path = FileArgument, as_json: bool = JsonOption, steps: bool = StepsOption,
            no_color: bool = ColorOption) -> None:
    """Static force/moment propagation from a wrench to the base, and the joint torques."""
    from .solvers.statics import solve_statics
    _run_task(file, "statics", solve_statics, as_json, steps, no_color)


@app.command()
def fk(file: Path = FileArgument, as_json: bool = JsonOption, steps: bool = StepsOption,
       no_color: bool = ColorOption) -> None:
    """Forward kinematics: every link transform and the end frame in the base."""
    from .solvers.fk import solve_fk
    _run_task(file, "fk", solve_fk, as_json, steps, no_color)


@app.command()
def robots(file: Optional[Path] = typer.Argument(None, help="A robots.yaml (default: the one here or above)."),
           robot: Optional[str] = typer.Option(None, "--robot", "-r", help="Show only this robot."),
           no_color: bool = ColorOption) -> None:
    """List the robots of a robots.yaml and show their DH tables."""
    from .errors import InputError
    from .loading import load_robots
    from .render.terminal import dh_table
    try:
        path = file or _find_robots_file()
        found = load_robots(path)
        if robot is not None and robot not in found:
            raise InputError(f"unknown robot {robot!r}; known robots: {', '.join(sorted(found))}", file=str(path))
    except KinsolveError as exc:
        _fail(exc)
    console = _console(no_color)
    for name, r in found.items():
        if robot is None or name == robot:
            console.print(f"[bold]{name}[/bold]" + (f" — {r.source}" if r.source else ""))
            console.print(dh_table(r))


def _find_robots_file() -> Path:
    from .errors import InputError
    for folder in [Path.cwd(), *Path.cwd().parents]:
        if (folder / "robots.yaml").is_file():
            return folder / "robots.yaml"
    raise InputError("no robots.yaml here or in a parent folder; name one", file="robots.yaml")


def main() -> None:  # console-script entry point
    try:
        app()
    except KeyboardInterrupt:
        sys.exit(130)
