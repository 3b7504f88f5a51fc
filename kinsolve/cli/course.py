"""The ``kinsolve variants`` and ``kinsolve export moodle`` commands (a randomised sheet handed out).

Exit status: 0 done; 2 bad input (the sheet, its randomize: blocks, the roster, an output that
cannot be written), with one message naming the file and the field.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import KinsolveError
from ..present.escape import terminal_text
from .console import echo, fail, message
from .options import Command, RobotsOption, examples


def register(app: typer.Typer) -> None:
    """Add ``variants`` and ``export moodle`` to the kinsolve application."""

    @app.command(cls=Command, epilog=examples(
        "kinsolve variants sheets/sheet03-variants.yaml --roster examples/roster.csv -o variants/"))
    def variants(sheet: Path = typer.Argument(..., metavar="SHEET", help="A sheet with randomize: blocks.",
                                              show_default=False),
                 roster: Path = typer.Option(..., "--roster", metavar="CSV",
                                             help="The class list (Moodle, Canvas or kinsolve CSV)."),
                 output: Path = typer.Option(..., "--output", "-o", metavar="DIR",
                                             help="Where each student's folder and manifest.csv go."),
                 reports: bool = typer.Option(True, "--reports/--no-reports",
                                              help="Write each student's sheet and worked solution."),
                 pdf: bool = typer.Option(False, "--pdf", help="Print the sheets and solutions to PDF too "
                                                               "(headless Chromium)."),
                 robots: Optional[Path] = RobotsOption) -> None:
        """Draw every student's variant of a sheet: problem files, sheets, solutions, manifest.csv."""
        from ..course.variants import write_variants
        try:
            done = write_variants(sheet, roster, output, reports=reports, pdf=pdf, robots=robots)
        except KinsolveError as exc:
            fail(exc)
        echo(terminal_text(f"wrote {len(done.variants)} variant(s), {done.files} file(s) in {output} "
                           f"(manifest: {output / 'manifest.csv'})"))
        for vid, who in done.same:
            message(terminal_text(f"note: students {', '.join(who)} drew the same values (variant {vid})"))

    export = typer.Typer(no_args_is_help=True, help="Export a sheet to a learning platform.")
    app.add_typer(export, name="export")

    @export.command(cls=Command, epilog=examples(
        "kinsolve export moodle sheets/sheet03-variants.yaml -o quiz.xml --count 20"))
    def moodle(sheet: Path = typer.Argument(..., metavar="SHEET", help="A sheet (with randomize: blocks).",
                                            show_default=False),
               output: Path = typer.Option(..., "--output", "-o", metavar="FILE", help="The Moodle XML file."),
               count: int = typer.Option(20, "--count", min=1, max=1000, metavar="N",
                                         help="Variants per problem (question-bank entries drawn at random)."),
               robots: Optional[Path] = RobotsOption) -> None:
        """Moodle XML: per problem a category of Cloze questions, one per variant, the key as NUMERICAL."""
        from ..course.moodle import write_quiz
        try:
            n = write_quiz(sheet, output, count=count, robots=robots)
        except KinsolveError as exc:
            fail(exc)
        echo(terminal_text(f"wrote {n} question(s) to {output}"))
