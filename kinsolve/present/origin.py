"""Where a problem's robot came from, in words: the line the solve commands print and its JSON."""
from __future__ import annotations

import os
from pathlib import Path

from ..model.problem import RobotOrigin

ORIGIN_WORDS = {"option": "--robots", "environment": "KINSOLVE_ROBOTS"}


def _shown(file: str) -> str:
    """A file relative to the working folder (``../robots.yaml``) when that is shorter, else as given."""
    try:
        relative = os.path.relpath(file)
    except ValueError:              # another drive
        return file
    return relative if len(relative) < len(file) else file


def origin_text(origin: RobotOrigin, problem_path: str = "") -> str:
    """``from robots.yaml next to the problem``, ``from the bundled library`` ..."""
    if origin.kind == "bundled":
        return "from the bundled library"
    if origin.kind == "inline":
        return "inline in the problem file"
    if origin.kind == "nearby":
        folder = Path(problem_path).resolve().parent if problem_path else None
        if folder is not None and Path(origin.file).resolve().parent == folder:
            return "from robots.yaml next to the problem"
        return f"from {_shown(origin.file)} above the problem"
    return f"from {_shown(origin.file)} ({ORIGIN_WORDS.get(origin.kind, origin.kind)})"


def robot_line(name: str, origin: RobotOrigin, problem_path: str = "") -> str:
    """``robot tum_4r from the bundled library``; an inline robot, which has no name of its own:
    ``robot inline in the problem file``."""
    if origin.kind == "inline":
        return "robot " + origin_text(origin, problem_path)
    return f"robot {name} {origin_text(origin, problem_path)}"


def origin_json(origin: RobotOrigin, problem_path: str = "") -> dict:
    """The JSON field ``robot_from``: the kind of library, its file and the words of :func:`origin_text`."""
    return {"kind": origin.kind, "file": origin.file, "text": origin_text(origin, problem_path)}
