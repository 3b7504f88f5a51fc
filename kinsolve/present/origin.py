"""Where a problem's robot came from, in words: the line the solve commands print and its JSON."""
from __future__ import annotations

import os
import posixpath
from pathlib import Path
from typing import Callable

from ..model.problem import RobotOrigin

ORIGIN_WORDS = {"option": "--robots", "environment": "KINSOLVE_ROBOTS"}


def _shown(file: str) -> str:
    """A file relative to the working folder (``../robots.yaml``) when that is shorter, else as given."""
    try:
        relative = os.path.relpath(file)
    except ValueError:              # another drive
        return file
    return relative if len(relative) < len(file) else file


def origin_text(origin: RobotOrigin, problem_path: str = "", shown: Callable[[str], str] = _shown) -> str:
    """``from robots.yaml next to the problem``, ``from the bundled library`` ...; ``shown`` writes a
    file's path (default: relative to the working folder when that is shorter)."""
    if origin.kind == "bundled":
        return "from the bundled library"
    if origin.kind == "inline":
        return "inline in the problem file"
    if origin.kind == "python":
        return "built in Python"
    if origin.kind == "nearby":
        folder = Path(problem_path).resolve().parent if problem_path else None
        if folder is not None and Path(origin.file).resolve().parent == folder:
            return "from robots.yaml next to the problem"
        return f"from {shown(origin.file)} above the problem"
    return f"from {shown(origin.file)} ({ORIGIN_WORDS.get(origin.kind, origin.kind)})"


def robot_line(name: str, origin: RobotOrigin, problem_path: str = "") -> str:
    """``robot tum_4r from the bundled library``; an inline robot, which has no name of its own:
    ``robot inline in the problem file``."""
    if origin.kind == "inline":
        return "robot " + origin_text(origin, problem_path)
    return f"robot {name} {origin_text(origin, problem_path)}"


def origin_json(origin: RobotOrigin, problem_path: str = "") -> dict:
    """The JSON field ``robot_from``: the kind of library, its file and the words of :func:`origin_text`."""
    return {"kind": origin.kind, "file": origin.file, "text": origin_text(origin, problem_path)}


def report_origin_text(origin: RobotOrigin, problem_path: str, problem_link: str) -> str:
    """:func:`origin_text` for a report: a file's path relative to the report, as its link to the problem
    file (``problem_link``) is, so the report holds nothing of the machine it was made on."""
    def shown(file: str) -> str:
        try:
            from_problem = os.path.relpath(Path(file).resolve(), Path(problem_path).resolve().parent)
        except ValueError:          # another drive
            return Path(file).name
        if ":" in problem_link.split("/", 1)[0]:        # the problem is linked by a URI: no relative path
            return Path(file).name
        return posixpath.normpath(posixpath.join(posixpath.dirname(problem_link), Path(from_problem).as_posix()))
    return origin_text(origin, problem_path, shown)
