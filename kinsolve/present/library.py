"""``kinsolve robots``: every robot of the lookup, where it comes from, its parameter values and DH table."""
from __future__ import annotations

from typing import Iterable, Iterator

from rich.padding import Padding
from rich.text import Text

from ..model.problem import RobotOrigin
from ..model.robot import Robot
from .escape import terminal_text
from .notation import length_text
from .terminal import dh_table, legend

LIBRARY_WORDS = {"nearby": "{file}", "option": "{file} (--robots)", "environment": "{file} (KINSOLVE_ROBOTS)",
                 "bundled": "the bundled library ({file})"}


def library_title(origin: RobotOrigin) -> str:
    """``robots from ./robots.yaml``, ``robots from the bundled library (kinsolve/library/robots.yaml)``."""
    return "robots from " + LIBRARY_WORDS[origin.kind].format(file=origin.file)


def robot_lines(robot: Robot, origin: RobotOrigin) -> Iterator:
    """One robot: its name and title, source, convention and parameter values (each a line that
    wraps between words), then its DH table."""
    yield Text.assemble((terminal_text(robot.name), "bold"), " — ", terminal_text(robot.title))
    lines = [f"source: {robot.source}"] if robot.source else []
    lines.append(f"convention: {robot.convention.title}")
    if robot.parameters:
        lines.append("parameters: " + ", ".join(f"{s} = {length_text(v)}" for s, v in robot.parameters))
    for line in lines:
        yield Padding(Text(terminal_text(line)), (0, 0, 0, 2), expand=False)
    table = dh_table(robot)
    table.title = None                  # the lines above name it; a table title would wrap with the table
    yield table
    if robot.constants:                 # measured twists and offsets: sα₂ = …, cα₂ = …
        yield legend(robot)


def robot_listing(found: Iterable[tuple[RobotOrigin, dict]], only: str | None = None) -> Iterator:
    """Every library in lookup order, each robot once: a name met in an earlier library hides it here."""
    seen: dict[str, RobotOrigin] = {}
    for origin, robots in found:
        names = [n for n in robots if only is None or n == only]
        if not names:
            continue
        yield Text(terminal_text(library_title(origin)), style="bold underline")
        for name in names:
            if name in seen:
                yield Text(terminal_text(f"{name} — hidden by the robot of that name in "
                                         f"{seen[name].file}"), style="dim")
                continue
            seen[name] = origin
            yield from robot_lines(robots[name], origin)
            yield Text("")
