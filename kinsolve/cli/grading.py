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

from ..solvers.timelimit import DEFAULT_SECONDS


def register(app: typer.Typer) -> None:
    """Add the ``grade`` command to the kinsolve application."""

    @app.command()
    def grade(sheet: Path = typer.Argument(..., help="A sheet file (sheets/sheet03.yaml).", show_default=False),
              submissions: Path = typer.Argument(..., help="A folder of submissions, or one submission file.",
                                                 show_default=False),
              out: Optional[Path] = typer.Option(None, "--out", "-o", help="Write grades.csv, summary.md and "
                                                 "feedback/ into this folder."),
              lms: str = typer.Option("moodle", "--lms", metavar="moodle|canvas",
                                      help="Column conventions of grades.csv."),
              workers: Optional[int] = typer.Option(None, "--workers", "-w", min=0,
                                                    help="Grading processes (default: the machine's cores; "
                                                         "0: grade in this process)."),
              timeout: float = typer.Option(20.0, "--timeout", min=0.1,
                                            help="Seconds one submission may take to read and check, then it "
                                                 "is stopped and reported."),
              key_timeout: float = typer.Option(DEFAULT_SECONDS, "--key-timeout", min=0,
                                                help="Seconds each problem of the sheet may take to derive "
                                                     "(0: no limit)."),
              no_color: bool = typer.Option(False, "--no-color", help="Plain output without colour.")) -> None:
        """Grade students' submissions of a sheet: scores, feedback, a gradebook file, a summary."""
        from ..grading.run import run
        raise typer.Exit(run(sheet, submissions, out, lms=lms, workers=workers, timeout=timeout,
                             key_timeout=key_timeout, no_color=no_color))
