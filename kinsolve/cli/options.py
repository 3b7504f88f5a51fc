"""The options the commands share, defined once: one spelling for each across commands."""
from __future__ import annotations

import re
from typing import Optional

import typer
from typer.core import TyperCommand, TyperGroup

from ..solvers.timelimit import DEFAULT_SECONDS
from .console import reader_gone

JsonOption = typer.Option(False, "--json", help="Print one JSON object instead of tables.")
StepsOption = typer.Option(True, "--steps/--no-steps", help="Show every propagation step.")
ColorOption = typer.Option(False, "--no-color", help="Plain output without colour (as NO_COLOR=1 does).")
FileArgument = typer.Argument(..., metavar="FILE", help="A problem YAML file.", show_default=False)
FilesArgument = typer.Argument(..., metavar="FILE...", help="Problem YAML files.", show_default=False)
FrameOption = typer.Option(None, "--frame", "-f", metavar="N",
                           help="Express the result in this frame (default: the file's).")
TimeoutOption = typer.Option(DEFAULT_SECONDS, "--timeout", min=0, metavar="SECONDS",
                             help="Seconds one problem may take to derive, then it is stopped (0: no limit).")
RobotsOption = typer.Option(None, "--robots", metavar="FILE", exists=True, dir_okay=False,
                            help="A robots.yaml to look robots up in after the one next to the problem "
                                 "(default: the file KINSOLVE_ROBOTS names); the bundled library comes last.")
SetOption = typer.Option(None, "--set", metavar="NAME=VALUE",
                         help="Set a joint variable, a robot parameter or a joint rate, e.g. "
                              "--set 'theta2=30 deg' (repeatable); the answer key is then not checked.")


def output_option(what: str):
    """``-o/--output DIR``, the same on every command that writes a folder; ``what``: what goes in it."""
    return typer.Option(None, "--output", "-o", metavar="DIR", help=f"Write {what} into this folder (created).")


RowsOption = typer.Option(None, "--rows", "-r", metavar="vx,vy,...",
                          help="Task-space rows to analyse (default: the file's, else automatic).")
ThresholdOption = typer.Option(None, "--threshold", metavar="RATIO",
                               help="Near-singular when σ_min ≤ threshold·σ_max (default 0.01).")
MethodOption = typer.Option(None, "--method", "-m", metavar="all|velocity|force|geometric",
                            help="How to derive J (default: the file's, else all three).")


SamplesOption = typer.Option(0, "--samples", min=0, max=10_000_000, metavar="N",
                             help="Also evaluate the derived result, compiled, at N random states: "
                                  "J's manipulability (jacobian), τ's peak and RMS per joint (dynamics).")

# the options a task's command may take besides those every task command has (the names a task's
# kinsolve.tasks.Cli lists): each its type and its option
TASK_OPTIONS = {"frame": (Optional[int], FrameOption), "method": (Optional[str], MethodOption),
                "samples": (int, SamplesOption), "rows": (Optional[str], RowsOption),
                "threshold": (Optional[float], ThresholdOption)}


def examples(*lines: str) -> str:
    """A command's epilog: its examples, one per line, kept as written by the help formatter."""
    return "\b\nExamples:\n" + "\n".join(f"  {line}" for line in lines)


class Command(TyperCommand):
    """A command whose usage line names its arguments plainly (``FILE...``; typer writes ``{FILE...}``)."""

    def collect_usage_pieces(self, ctx) -> list[str]:
        return [re.sub(r"^\{(.*)\}$", r"\1", piece) for piece in super().collect_usage_pieces(ctx)]


class Group(TyperGroup):
    """The ``kinsolve`` group: a write to a closed stdout -- while the arguments are read (``--help``) or
    while a command runs -- raises :class:`~kinsolve.cli.console.OutputClosed` up to ``main``."""

    def make_context(self, *args, **kwargs):
        with reader_gone():
            return super().make_context(*args, **kwargs)

    def invoke(self, ctx):
        with reader_gone():
            return super().invoke(ctx)
