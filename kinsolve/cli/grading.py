"""The ``kinsolve grade`` command: arguments, the run, what is printed and written, exit status.

Exit status: 0 the run completed (unreadable submissions are reported, not fatal);
2 bad input -- the sheet, a problem that takes longer than ``--key-timeout`` to derive,
a path that does not exist, an output folder that cannot be written, or, for a single
submission file, a file that cannot be graded.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .options import ColorOption, Command, RobotsOption, examples, output_option
from ..solvers.timelimit import DEFAULT_SECONDS


def register(app: typer.Typer) -> None:
    """Add the ``grade`` command to the kinsolve application."""

    @app.command(cls=Command, epilog=examples("kinsolve grade sheets/sheet03.yaml examples/submissions/ -o grades/",
                                              "kinsolve grade sheets/sheet03.yaml examples/submissions/bob.yaml"))
    def grade(sheet: Path = typer.Argument(..., metavar="SHEET", help="A sheet file (sheets/sheet03.yaml).",
                                           show_default=False),
              submissions: Path = typer.Argument(..., metavar="SUBMISSIONS",
                                                 help="A folder of submissions, or one submission file.",
                                                 show_default=False),
              output: Optional[Path] = output_option("grades.csv, summary.md and feedback/"),
              out: Optional[Path] = typer.Option(None, "--out", hidden=True, help="Old spelling of --output."),
              lms: str = typer.Option("moodle", "--lms", metavar="moodle|canvas",
                                      help="Column conventions of grades.csv."),
              workers: Optional[int] = typer.Option(None, "--workers", "-w", min=0, metavar="N",
                                                    help="Grading processes (default: the machine's cores; "
                                                         "0: grade in this process)."),
              timeout: float = typer.Option(20.0, "--timeout", min=0.1, metavar="SECONDS",
                                            help="Seconds one submission may take to read and check, then it "
                                                 "is stopped and reported."),
              key_timeout: float = typer.Option(DEFAULT_SECONDS, "--key-timeout", min=0, metavar="SECONDS",
                                                help="Seconds each problem of the sheet may take to derive "
                                                     "(0: no limit)."),
              feedback: str = typer.Option("with-key", "--feedback", metavar="with-key|without-key",
                                           help="without-key: the feedback names what is wrong, never the "
                                                "expected values (while late submissions are open)."),
              class_list: Optional[Path] = typer.Option(
                  None, "--class-list", metavar="FILE",
                  help="The course's participants (a Moodle or Canvas CSV export): names, emails and LMS ids "
                       "come from it, never from a submission; ids not on it need a person."),
              robots: Optional[Path] = RobotsOption, no_color: bool = ColorOption) -> None:
        """Grade students' submissions of a sheet: scores, feedback, a gradebook file, a summary."""
        from ..grading.run import run
        if output is not None and out is not None:
            raise typer.BadParameter("give -o/--output once (--out is its old spelling)", param_hint="--out")
        raise typer.Exit(run(sheet, submissions, output or out, lms=lms, workers=workers, timeout=timeout,
                             key_timeout=key_timeout, no_color=no_color, robots=robots,
                             class_list=class_list, feedback=feedback))
