"""The command line: parse arguments, load, solve, render, exit status.

Exit status: 0 success; 1 an answer-key mismatch; 2 bad input (message on stderr).
"""
from __future__ import annotations

import dataclasses
import gc
import json
import sys
from enum import Enum
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

from ..errors import InputError, KinsolveError
from ..present.escape import terminal_text
from .grading import register as register_grading
from ..solvers.timelimit import DEFAULT_SECONDS, within

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Step-by-step solutions of serial-manipulator kinematics exercises.")

JsonOption = typer.Option(False, "--json", help="Print one JSON object instead of tables.")
StepsOption = typer.Option(True, "--steps/--no-steps", help="Show every propagation step.")
ColorOption = typer.Option(False, "--no-color", help="Plain output without colour.")
FileArgument = typer.Argument(..., help="A problem YAML file.", show_default=False)
FilesArgument = typer.Argument(..., help="Problem YAML files.", show_default=False)
FrameOption = typer.Option(None, "--frame", "-f", help="Express the result in this frame (default: the file's).")
TimeoutOption = typer.Option(DEFAULT_SECONDS, "--timeout", min=0,
                             help="Seconds one problem may take to derive, then it is stopped (0: no limit).")


def _console(no_color: bool, stderr: bool = False) -> Console:
    """Colour on a terminal; ``--no-color`` (or not a terminal) gives plain text without escape codes."""
    return Console(stderr=stderr, no_color=no_color, color_system=None if no_color else "auto",
                   highlight=False, soft_wrap=False)


def _fail(exc: KinsolveError) -> None:
    Console(stderr=True, highlight=False, soft_wrap=True).print(f"error: {terminal_text(exc.message())}",
                                                                markup=False)
    raise typer.Exit(exc.exit_code)


def _derive(path: Path, task: str, samples: int, overrides: dict) -> tuple:
    """Load one problem, apply command-line overrides, solve, check the answer key (and survey)."""
    from ..app.pipeline import solve_task
    solution = solve_task(path, task, **overrides)
    survey = None
    if samples:
        from ..kinematics.batch import jacobian_survey
        survey = jacobian_survey(solution.problem, solution.derivation.quantity("J").expression, samples)
    return solution.derivation, solution.checks, survey


def _run_task(path: Path, task: str, as_json: bool, steps: bool, no_color: bool, samples: int = 0,
              timeout: float = DEFAULT_SECONDS, **overrides) -> None:
    """Derive one problem within ``timeout`` seconds, then render it."""
    try:
        derivation, checks, survey = within(timeout, str(path), _derive, path, task, samples, overrides)
    except KinsolveError as exc:
        _fail(exc)
    if as_json:
        from ..present.json import derivation_json
        out = derivation_json(derivation, checks, steps=steps)
        if survey:
            out["survey"] = {"rows": list(survey[1]), **dataclasses.asdict(survey[0])}
        typer.echo(json.dumps(out, indent=2, ensure_ascii=False))
    else:
        from ..present.terminal import render_terminal, survey_table
        console = _console(no_color)
        render_terminal(derivation, console, checks, steps=steps)
        if survey:
            console.print(survey_table(*survey))
    if derivation.failures or any(not c.passed for c in checks):
        raise typer.Exit(1)


@app.command()
def statics(file: Path = FileArgument, as_json: bool = JsonOption, steps: bool = StepsOption,
            no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Static force/moment propagation from a wrench to the base, and the joint torques."""
    _run_task(file, "statics", as_json, steps, no_color, timeout=timeout)


@app.command()
def fk(file: Path = FileArgument, as_json: bool = JsonOption, steps: bool = StepsOption,
       no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Forward kinematics: every link transform and the end frame in the base."""
    _run_task(file, "fk", as_json, steps, no_color, timeout=timeout)


@app.command()
def velocity(file: Path = FileArgument, frame: Optional[int] = FrameOption, as_json: bool = JsonOption,
             steps: bool = StepsOption, no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Outward velocity propagation, link by link; the end twist in a frame and in the base."""
    _run_task(file, "velocity", as_json, steps, no_color, timeout=timeout, frame=frame)


@app.command()
def jacobian(file: Path = FileArgument, frame: Optional[int] = FrameOption,
             method: Optional[str] = typer.Option(None, "--method", "-m", metavar="all|velocity|force|geometric",
                                                  help="How to derive J (default: the file's, else all three)."),
             samples: int = typer.Option(0, "--samples", min=0, max=10_000_000,
                                         help="Also evaluate J at N random configurations: a manipulability survey."),
             as_json: bool = JsonOption, steps: bool = StepsOption, no_color: bool = ColorOption,
             timeout: float = TimeoutOption) -> None:
    """The Jacobian in any frame, by velocity propagation, force propagation and geometry."""
    _run_task(file, "jacobian", as_json, steps, no_color, samples=samples, timeout=timeout, frame=frame,
              method=method)


RowsOption = typer.Option(None, "--rows", "-r", metavar="vx,vy,...",
                          help="Task-space rows to analyse (default: the file's, else automatic).")
ThresholdOption = typer.Option(None, "--threshold", help="Near-singular when σ_min ≤ threshold·σ_max (default 0.01).")


@app.command()
def singularity(file: Path = FileArgument, frame: Optional[int] = FrameOption, rows: Optional[str] = RowsOption,
                threshold: Optional[float] = ThresholdOption, as_json: bool = JsonOption,
                steps: bool = StepsOption, no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Where the arm loses a degree of freedom: det J factored, each singular configuration classified."""
    _run_task(file, "singularity", as_json, steps, no_color, timeout=timeout, frame=frame, rows=rows,
              threshold=threshold)


@app.command()
def inverse(file: Path = FileArgument, frame: Optional[int] = FrameOption, rows: Optional[str] = RowsOption,
            threshold: Optional[float] = ThresholdOption, as_json: bool = JsonOption,
            steps: bool = StepsOption, no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Joint rates from a wanted Cartesian velocity: J⁻¹, least squares, minimum norm or damped."""
    _run_task(file, "inverse", as_json, steps, no_color, timeout=timeout, frame=frame, rows=rows,
              threshold=threshold)


def _solved(files: list[Path], no_color: bool, timeout: float) -> list:
    """Every part of every file, solved in order (progress shown on a terminal); bad input stops here.
    Each file is derived within ``timeout`` seconds."""
    from ..app.pipeline import solve_file
    from ..present.terminal import progress
    try:
        return [s for f in progress(files, "solving", _console(no_color, stderr=True))
                for s in within(timeout, str(f), solve_file, f)]
    except KinsolveError as exc:
        _fail(exc)


def _exit_on_findings(solutions) -> None:
    """Exit 1 after naming every answer-key mismatch and failure (file, part, item) on stderr."""
    findings = [f for s in solutions for f in s.findings()]
    for finding in findings:
        Console(stderr=True, highlight=False, soft_wrap=True).print(finding, markup=False)
    if findings:
        raise typer.Exit(1)


@app.command()
def solve(files: list[Path] = FilesArgument, as_json: bool = JsonOption, steps: bool = StepsOption,
          no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Solve problem files of any task; every part of a sheet (tasks: [...]) in order."""
    solutions = _solved(files, no_color, timeout)
    if as_json:
        from ..present.json import derivation_json
        typer.echo(json.dumps([{"file": s.problem.path, "part": s.problem.part,
                                **derivation_json(s.derivation, s.checks, steps=steps)} for s in solutions],
                              indent=2, ensure_ascii=False))
    else:
        from rich.text import Text
        from ..present.terminal import render_terminal
        console = _console(no_color)
        for s in solutions:
            if s.problem.part:
                title = terminal_text(f"{s.problem.path} · part {s.problem.part} · {s.problem.task}")
                console.rule(Text(title), align="left")
            render_terminal(s.derivation, console, s.checks, steps=steps)
    _exit_on_findings(solutions)


class ReportFormat(str, Enum):
    md = "md"
    html = "html"
    pdf = "pdf"


class ReportAudience(str, Enum):
    student = "student"
    solution = "solution"
    key = "key"


@app.command()
def report(files: list[Path] = FilesArgument,
           output: Optional[Path] = typer.Option(None, "--output", "-o", help="Folder for the reports (created)."),
           fmt: ReportFormat = typer.Option(ReportFormat.md, "--format",
                                            help="md (with PNG pictures), html (one page each, MathML, SVG) "
                                                 "or pdf (the HTML printed by headless Chromium)."),
           audience: ReportAudience = typer.Option(ReportAudience.solution, "--audience",
                                                   help="student: the problem, givens and pictures, no answers; "
                                                        "solution: every step and the results; "
                                                        "key: that and the answer-key check."),
           stdout: bool = typer.Option(False, "--stdout", help="Print the Markdown or HTML instead; no pictures."),
           no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """One report per problem file (Markdown, HTML or PDF), with pictures of the arm, and an index."""
    from ..present.terminal import progress
    from ..app.report import build_report, find_browser, print_pdf, write_reports
    try:
        if stdout == (output is not None):
            raise InputError("name an output folder with -o DIR or print with --stdout (one of them)", field="-o")
        if stdout and fmt is ReportFormat.pdf:
            raise InputError("a PDF is written to a folder: use -o DIR", field="--stdout")
        browser = find_browser() if fmt is ReportFormat.pdf else None
        folder = Path.cwd() if stdout else output
        page = "md" if fmt is ReportFormat.md else "html"
        reports = [within(timeout, str(f), lambda f=f: build_report(f, folder, pictures=not stdout,
                                                                    audience=audience.value, fmt=page))
                   for f in progress(files, "reporting", _console(no_color, stderr=True))]
        if browser is not None:
            from ..app.report import check_names
            check_names(r.solutions[0].problem.path for r in reports if r.solutions)
            for r in reports:
                print_pdf(r, output, browser)
        elif not stdout:
            write_reports(reports, output)
    except KinsolveError as exc:
        _fail(exc)
    if stdout:
        typer.echo("\n".join(r.markdown for r in reports), nl=False)
    elif browser is not None:
        _console(no_color).print(f"wrote {len(reports)} PDF report(s) to {output}", markup=False)
    else:
        _console(no_color).print(f"wrote {len(reports)} report(s) and index.{page} to {output}", markup=False)
    _exit_on_findings([s for r in reports for s in r.solutions])


@app.command()
def robots(file: Optional[Path] = typer.Argument(None, help="A robots.yaml (default: the one here or above)."),
           robot: Optional[str] = typer.Option(None, "--robot", "-r", help="Show only this robot."),
           no_color: bool = ColorOption) -> None:
    """List the robots of a robots.yaml and show their DH tables."""
    from ..io.robots import find_robots_file, load_robots
    from ..present.terminal import dh_table
    try:
        path = file or find_robots_file(Path.cwd())
        found = load_robots(path, only=robot)
        if robot is not None and robot not in found:
            raise InputError(f"unknown robot {robot!r}; known robots: {', '.join(sorted(found))}", file=str(path))
    except KinsolveError as exc:
        _fail(exc)
    console = _console(no_color)
    for name, r in found.items():
        if robot is None or name == robot:
            from rich.text import Text
            console.print(Text.assemble((terminal_text(name), "bold"),
                                        terminal_text(f" — {r.source}") if r.source else ""))
            console.print(dh_table(r))


register_grading(app)   # kinsolve grade SHEET SUBMISSIONS -o OUT


def main() -> None:  # console-script entry point
    try:
        app()
    except KeyboardInterrupt:
        sys.exit(130)
    finally:
        # The process ends here. Python's last garbage collections would walk every
        # expression sympy built (a fifth of a second on a small exercise) to free memory
        # the exit frees anyway; frozen objects are skipped. Files are closed by then.
        gc.freeze()
