"""Reports on disk: solve problem files, render them as Markdown with pictures, write them safely.

One problem file gives one report ``<stem>.md``; its pictures go to
``<stem>_files/`` beside it, and ``index.md`` lists every kinsolve report in the
folder.  Everything is rendered in memory first, so bad input anywhere writes
nothing.  Then every file is written to a temporary file in the same folder and
moved into place with ``os.replace``: a reader sees the old file or the complete
new one, never a part.  The pictures of a report are written before its
Markdown, and a file whose content is unchanged is not touched.

>>> report_name("problems/p01.yaml")
'p01'
"""
from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from ..errors import InputError
from ..io.files import write_atomic
from ..present.markdown import Figure, Part, read_meta, render_index, render_report
from .pipeline import Solution, solve_file

INDEX = "index.md"


@dataclass(frozen=True)
class Report:
    """A rendered report: its name (the file stem), the Markdown and the picture files."""

    name: str
    markdown: str
    pictures: tuple[tuple[str, bytes], ...]     # (path relative to the folder, PNG bytes)
    solutions: tuple[Solution, ...]


def report_name(path: str | Path) -> str:
    return Path(path).stem


def relative_link(target: str | Path, folder: str | Path) -> str:
    """A link from a file in ``folder`` to ``target``, with forward slashes."""
    try:
        return Path(os.path.relpath(Path(target).resolve(), Path(folder).resolve())).as_posix()
    except ValueError:          # another drive: no relative path exists
        return Path(target).resolve().as_uri()


def build_report(path: str | Path, folder: str | Path, *, pictures: bool = True,
                 robots: str | Path | None = None) -> Report:
    """Solve a problem file and render its report for ``folder`` (links are relative to it).

    Without ``pictures`` nothing is drawn and the report says where each picture would be;
    ``robots``: the file of ``--robots``.
    """
    from ..present.figures import pictures as pictures_of, png_bytes
    solutions = solve_file(path, robots)
    name, multi = report_name(path), len(solutions) > 1
    files: dict[str, bytes] = {}
    parts = []
    for k, solution in enumerate(solutions, start=1):
        figures = []
        for picture in pictures_of(solution.derivation):
            link = None
            if pictures:
                data = png_bytes(picture)
                link = next((p for p, d in files.items() if d == data), None) or \
                    f"{name}_files/{f'part{k}-' if multi else ''}{picture.name}.png"
                files[link] = data
            figures.append(Figure(link, picture.alt, picture.caption))
        parts.append(Part(solution.problem, solution.derivation, solution.checks, tuple(figures)))
    markdown = render_report(parts, name=name, problem_link=relative_link(path, folder))
    return Report(name, markdown, tuple(files.items()), solutions)


def check_names(paths: Iterable[str | Path]) -> None:
    """Two problem files may not write the same report, and none may write the index."""
    seen: dict[str, str] = {}
    for path in paths:
        name = report_name(path)
        if f"{name}.md" == INDEX:
            raise InputError(f"a problem file named {name!r} would overwrite the folder's {INDEX}; rename it",
                             file=str(path))
        if name in seen and Path(seen[name]).resolve() != Path(path).resolve():
            raise InputError(f"{seen[name]} and {path} would both write {name}.md; rename one", file=str(path))
        seen[name] = str(path)


def write_reports(reports: Sequence[Report], folder: str | Path) -> tuple[Path, ...]:
    """Write the reports and a fresh ``index.md`` into ``folder`` (created if missing); the paths written."""
    folder = Path(folder)
    check_names(r.solutions[0].problem.path for r in reports if r.solutions)
    if folder.exists() and not folder.is_dir():
        raise InputError("the output is not a folder", file=str(folder), field="-o")
    written = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for report in reports:
            for link, data in report.pictures:
                written.append(write_atomic(folder / link, data))
            written.append(write_atomic(folder / f"{report.name}.md", report.markdown.encode()))
            remove_stale_pictures(folder, report)
        written.append(write_atomic(folder / INDEX, index_markdown(folder).encode()))
    except OSError as exc:
        raise InputError(f"cannot write the report: {exc.strerror or exc}",
                         file=str(exc.filename or folder)) from None
    return tuple(written)


def remove_stale_pictures(folder: Path, report: Report) -> None:
    """Pictures left in ``<stem>_files/`` by an earlier run that this report no longer links."""
    pictures = folder / f"{report.name}_files"
    if not pictures.is_dir():
        return
    keep = {folder / link for link, _ in report.pictures}
    for png in pictures.glob("*.png"):
        if png not in keep:
            png.unlink()
    with contextlib.suppress(OSError):
        pictures.rmdir()        # only succeeds when nothing is left


def index_markdown(folder: Path) -> str:
    """The index of every kinsolve report in the folder (found by its first line)."""
    entries = []
    for path in sorted(folder.glob("*.md")):
        if path.name == INDEX:
            continue
        with path.open(encoding="utf-8", errors="replace") as f:
            meta = read_meta(f.readline())
        if meta is not None:
            entries.append((path.name, meta))
    return render_index(entries)
