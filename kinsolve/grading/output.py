"""Writing a grading run's files: each atomically (a temporary file, then ``os.replace``).

A reader never sees half a file, and an interrupted run leaves every file either
as it was or complete.  ``feedback/`` belongs to the run: Markdown files there
that this run did not write (students no longer in the folder) are removed, so
re-running over the same submissions gives the same files.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Mapping

from ..errors import GradingError


def _file_mode() -> int:
    """The mode an ordinary new file gets here (0666 less the umask), not mkstemp's 0600."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` through a temporary file in the same folder."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        if hasattr(os, "fchmod"):
            os.fchmod(handle, _file_mode())
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as out:
            out.write(text)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise


def write_outputs(folder: Path, files: Mapping[str, str], owned: str = "feedback") -> None:
    """Write ``files`` (relative path -> text) under ``folder``; prune stale ``owned/**/*.md``."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for relative, text in sorted(files.items()):
            write_atomic(folder / relative, text)
        mine = folder / owned
        if mine.is_dir():
            keep = {folder / r for r in files}
            for stale in sorted(mine.rglob("*.md")):
                if stale not in keep and stale.is_file() and not stale.is_symlink():
                    stale.unlink()
    except OSError as exc:
        raise GradingError(f"cannot write the results to {folder}: {exc.strerror or exc}") from None
