"""The command line: parse arguments, load, solve, render, exit status.

Exit status: 0 success; 1 an answer-key mismatch; 2 bad input (message on stderr); killed by SIGPIPE
(141 in a shell) when the reader of stdout closed it early.
"""
from __future__ import annotations

import dataclasses
import gc
import json
import sys
from enum import Enum
from pathlib import Path
from typing import List, Optional

import typer

from .. import __version__
from ..errors import InputError, KinsolveError
from ..present.escape import terminal_text
from .console import (OutputClosed, console as _console, echo, encodes_symbols, end_closed, fail as _fail,
                      message, whole_writes)
from .course import register as register_course
from .grading import register as register_grading
from .options import (TASK_OPTIONS, ColorOption, FileArgument, FilesArgument, JsonOption, RobotsOption,
                      SetOption, StepsOption, TimeoutOption, Command, Group, examples, output_option)
from ..solvers.timelimit import DEFAULT_SECONDS, within

def _version(value: bool) -> None:
    if value:
        echo(f"kinsolve {__version__}")
        raise typer.Exit()


def _options(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                          help="Show the version and exit.")) -> None:
    """Step-by-step solutions of serial-manipulator kinematics exercises."""


def _json(data) -> None:
    """JSON on stdout: escaped to ASCII (still the same JSON) where stdout cannot encode the symbols."""
    echo(json.dumps(data, indent=2, ensure_ascii=not encodes_symbols(sys.stdout)))


def _derive(path: Path, task: str, samples: int, robots, settings, overrides: dict) -> tuple:
    """Load one problem, apply command-line overrides, solve, check the answer key (and, with
    ``samples``, the task's survey at that many random states: :attr:`kinsolve.tasks.Task.survey`)."""
    from ..api.loading import derive
    solution = derive(path, task, robots, tuple(settings or ()), **overrides).solution
    survey = None
    if samples:
        from ..tasks import TASKS
        sampler = TASKS[task].load_survey()
        if sampler is None:
            raise InputError(f"the {task} task has no survey at random states", file=str(path), field="--samples")
        survey = sampler(solution.problem, solution.derivation, samples)
    return solution, survey


def _run_task(path: Path, task: str, as_json: bool, steps: bool, no_color: bool, samples: int = 0,
              timeout: float = DEFAULT_SECONDS, robots: Optional[Path] = None,
              settings: Optional[List[str]] = None, **overrides) -> None:
    """Derive one problem within ``timeout`` seconds, then render it."""
    from ..api.outputs import print_solution, task_json
    try:
        solution, survey = within(timeout, str(path), _derive, path, task, samples, robots, settings, overrides)
    except KinsolveError as exc:
        _fail(exc)
    if as_json:
        out = task_json(solution, steps=steps)
        if survey is not None:
            out["survey"] = dataclasses.asdict(survey)
        _json(out)
    else:
        from ..present.terminal import survey_table
        print_solution(_console(no_color), solution, steps=steps,
                       extra=[survey_table(survey)] if survey is not None else ())
    if solution.derivation.failures or any(not c.passed for c in solution.checks):
        raise typer.Exit(1)


# every task command takes these, after FILE and the task's own options (kinsolve.tasks.Cli.options)
COMMON_OPTIONS = (("as_json", bool, JsonOption), ("steps", bool, StepsOption),
                  ("settings", Optional[List[str]], SetOption), ("robots", Optional[Path], RobotsOption),
                  ("no_color", bool, ColorOption), ("timeout", float, TimeoutOption))


def task_command(task):
    """The command of a registered task (:class:`kinsolve.tasks.Task`): FILE, the options its
    :class:`~kinsolve.tasks.Cli` names (:data:`~kinsolve.cli.options.TASK_OPTIONS`), then the
    options every task command has; its help and examples are the task's."""
    from inspect import Parameter, Signature

    def command(**given) -> None:
        common = {name: given.pop(name) for name, _, _ in COMMON_OPTIONS}
        _run_task(given.pop("file"), task.name, common["as_json"], common["steps"], common["no_color"],
                  samples=given.pop("samples", 0), timeout=common["timeout"], robots=common["robots"],
                  settings=common["settings"], **given)

    rows = [("file", Path, FileArgument), *((name, *TASK_OPTIONS[name]) for name in task.cli.options),
            *COMMON_OPTIONS]
    command.__signature__ = Signature([Parameter(name, Parameter.KEYWORD_ONLY, default=default, annotation=kind)
                                       for name, kind, default in rows])
    command.__annotations__ = {name: kind for name, kind, _ in rows}
    command.__name__ = command.__qualname__ = task.name
    command.__doc__ = task.cli.help
    return command


def _solved(files: list[Path], no_color: bool, timeout: float, robots: Optional[Path],
            settings: Optional[List[str]]) -> list:
    """Every part of every file, solved in order (progress shown on a terminal), with the ``--set``
    settings applied; bad input stops here.  Each file is derived within ``timeout`` seconds."""
    from ..api.loading import derive_files
    from ..present.terminal import progress
    try:
        return [d.solution for f in progress(files, "solving", _console(no_color, stderr=True))
                for d in within(timeout, str(f), derive_files, f, robots, tuple(settings or ()))]
    except KinsolveError as exc:
        _fail(exc)


def _exit_on_findings(solutions) -> None:
    """Exit 1 after naming every answer-key mismatch and failure (file, part, item) on stderr."""
    findings = [f for s in solutions for f in s.findings()]
    for finding in findings:
        message(finding)
    if findings:
        raise typer.Exit(1)


def solve(files: list[Path] = FilesArgument, as_json: bool = JsonOption, steps: bool = StepsOption,
          settings: Optional[List[str]] = SetOption, robots: Optional[Path] = RobotsOption,
          no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """Solve problem files of any task; every part of a sheet (tasks: [...]) in order."""
    solutions = _solved(files, no_color, timeout, robots, settings)
    if as_json:
        from ..api.outputs import part_json
        _json([part_json(s, steps=steps) for s in solutions])
    else:
        from rich.text import Text
        from ..api.outputs import print_solution
        console = _console(no_color)
        for s in solutions:
            if s.problem.part:
                title = terminal_text(f"{s.problem.path} · part {s.problem.part} · {s.problem.task}")
                console.rule(Text(title), align="left")
            print_solution(console, s, steps=steps)
    _exit_on_findings(solutions)


class ReportFormat(str, Enum):
    md = "md"
    html = "html"
    pdf = "pdf"


class Paper(str, Enum):
    a4 = "a4"
    letter = "letter"


class ReportAudience(str, Enum):
    student = "student"
    solution = "solution"
    key = "key"
    answers = "answers"


def report(files: list[Path] = FilesArgument,
           output: Optional[Path] = output_option("the reports, their pictures and the index"),
           fmt: ReportFormat = typer.Option(ReportFormat.md, "--format",
                                            help="md (with PNG pictures), html (one page each, MathML, SVG) "
                                                 "or pdf (the HTML printed by headless Chromium)."),
           audience: ReportAudience = typer.Option(ReportAudience.solution, "--audience",
                                                   help="student: the problem, givens and pictures, no answers; "
                                                        "solution: every step and the results; "
                                                        "key: that and the answer-key check; "
                                                        "answers: each part's results, for tutors."),
           steps: bool = typer.Option(True, "--steps/--no-steps",
                                      help="The steps between the givens and the results (solution, key)."),
           paper: Optional[Paper] = typer.Option(None, "--paper", show_default=False,
                                                 help="The paper an HTML or PDF page is printed on: a4 "
                                                      "(the default) or letter."),
           stdout: bool = typer.Option(False, "--stdout", help="Print the Markdown or HTML instead; no pictures."),
           settings: Optional[List[str]] = SetOption, robots: Optional[Path] = RobotsOption,
           no_color: bool = ColorOption, timeout: float = TimeoutOption) -> None:
    """One report per problem file (Markdown, HTML or PDF), with pictures of the arm, and an index."""
    from ..present.terminal import progress
    from ..app.printing import find_browser, print_pdfs
    from ..app.report import build_report, write_reports
    try:
        if stdout == (output is not None):
            raise InputError("name an output folder with -o DIR or print with --stdout (one of them)", field="-o")
        if stdout and fmt is ReportFormat.pdf:
            raise InputError("a PDF is written to a folder: use -o DIR", field="--stdout")
        if paper is not None and fmt is ReportFormat.md:
            raise InputError("Markdown has no pages: --paper is for --format html or pdf", field="--paper")
        browser = find_browser() if fmt is ReportFormat.pdf else None
        folder = Path.cwd() if stdout else output
        page = "md" if fmt is ReportFormat.md else "html"
        reports = [within(timeout, str(f), lambda f=f: build_report(f, folder, pictures=not stdout,
                                                                    audience=audience.value, fmt=page, steps=steps,
                                                                    robots=robots, paper=(paper or Paper.a4).value,
                                                                    settings=tuple(settings or ())))
                   for f in progress(files, "reporting", _console(no_color, stderr=True))]
        if browser is not None:
            from ..app.report import check_names
            check_names(r.solutions[0].problem.path for r in reports if r.solutions)
            print_pdfs([(r.name, r.markdown) for r in reports], output, browser)
        elif not stdout:
            write_reports(reports, output)
    except KinsolveError as exc:
        _fail(exc)
    if stdout:
        echo("\n".join(r.markdown for r in reports), nl=False)
    elif browser is not None:
        _console(no_color).print(f"wrote {len(reports)} PDF report(s) to {output}", markup=False)
    else:
        _console(no_color).print(f"wrote {len(reports)} report(s) and index.{page} to {output}", markup=False)
    solutions = [s for r in reports for s in r.solutions]
    from ..api.outputs import KEY_SKIPPED
    for s in solutions:
        if s.key_skipped:
            message(terminal_text(f"note: {s.problem.path}" + (f", part {s.problem.part}" if s.problem.part else "")
                                  + f": {KEY_SKIPPED}"))
    _exit_on_findings(solutions)


def robots(name: Optional[str] = typer.Argument(None, metavar="[NAME]", help="Show only this robot.",
                                                show_default=False),
           robots_file: Optional[Path] = RobotsOption, no_color: bool = ColorOption) -> None:
    """List every robot kinsolve finds, where from, with its parameter values and DH table.

    Looked up in order: each robots.yaml in this folder and above it, then --robots FILE (or
    KINSOLVE_ROBOTS), then the bundled library; a name found earlier hides a later one."""
    from ..io.robots import libraries, load_library
    from ..present.library import robot_listing
    try:
        found = [(origin, load_library(origin)) for origin in libraries(Path.cwd(), robots_file)]
        known = {n for _, library in found for n in library}
        if name is not None and name not in known:
            from ..io.yamlsource import unknown
            raise InputError(unknown("robot", name, sorted(known)))
    except KinsolveError as exc:
        _fail(exc)
    console = _console(no_color)
    for renderable in robot_listing(found, only=name):
        console.print(renderable)


def build_app() -> typer.Typer:
    """The ``kinsolve`` application: a command per registered task (:mod:`kinsolve.tasks`), then
    ``solve``, ``report``, ``robots``, ``grade``, ``variants`` and ``export``."""
    from ..tasks import TASKS
    app = typer.Typer(cls=Group, no_args_is_help=True, rich_markup_mode=None,
                      context_settings={"help_option_names": ["-h", "--help"]},
                      help="Step-by-step solutions of serial-manipulator kinematics exercises.",
                      epilog=examples("kinsolve statics problems/p01.yaml", "kinsolve robots",
                                      "kinsolve COMMAND --help"))
    app.callback()(_options)
    for task in TASKS.values():
        app.command(task.name, cls=Command, epilog=examples(*task.cli.examples))(task_command(task))
    app.command(cls=Command, epilog=examples("kinsolve solve problems/p01.yaml",
                                          "kinsolve solve problems/*.yaml --no-steps",
                                          "kinsolve solve problems/p01.yaml --set 'theta2=30 deg'"))(solve)
    app.command(cls=Command, epilog=examples("kinsolve report problems/*.yaml -o reports/",
                                          "kinsolve report problems/p02.yaml --stdout",
                                          "kinsolve report problems/p01.yaml --stdout --set 'theta2=30 deg'"))(report)
    app.command(cls=Command, epilog=examples("kinsolve robots", "kinsolve robots puma560",
                                          "kinsolve robots --robots my_robots.yaml"))(robots)
    register_grading(app)   # kinsolve grade SHEET SUBMISSIONS -o OUT
    register_course(app)    # kinsolve variants SHEET --roster CSV -o DIR; kinsolve export moodle SHEET -o FILE
    return app


app = build_app()


def main() -> None:  # console-script entry point
    whole_writes()
    try:
        try:
            app()
        finally:
            sys.stdout.flush()          # what is still buffered, while a closed output can be told
    except KeyboardInterrupt:
        sys.exit(130)
    except (OutputClosed, BrokenPipeError):
        end_closed()                    # the reader of stdout has gone: status 141, nothing on stderr
    finally:
        # The process ends here. Python's last garbage collections would walk every
        # expression sympy built (a fifth of a second on a small exercise) to free memory
        # the exit frees anyway; frozen objects are skipped. Files are closed by then.
        gc.freeze()
