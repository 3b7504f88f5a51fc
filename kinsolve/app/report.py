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
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from ..errors import InputError
from ..io.files import write_atomic
from ..present.markdown import Audience, Figure, Part, read_meta, render_index, render_report
from .pipeline import Solution, solve_file

INDEX = "index.md"


FORMATS = ("md", "html")


@dataclass(frozen=True)
class Report:
    """A rendered report: its name (the file stem), its page (Markdown or HTML) and the picture files."""

    name: str
    markdown: str                               # the page: Markdown, or HTML when ``fmt`` is html
    pictures: tuple[tuple[str, bytes], ...]     # (path relative to the folder, PNG bytes); none in HTML
    solutions: tuple[Solution, ...]
    fmt: str = "md"
    paper: str = "a4"                           # the paper an HTML page is printed on (--paper)

    @property
    def file(self) -> str:
        return f"{self.name}.{self.fmt}"


def report_name(path: str | Path) -> str:
    return Path(path).stem


def relative_link(target: str | Path, folder: str | Path) -> str:
    """A link from a file in ``folder`` to ``target``, with forward slashes."""
    try:
        return Path(os.path.relpath(Path(target).resolve(), Path(folder).resolve())).as_posix()
    except ValueError:          # another drive: no relative path exists
        return Path(target).resolve().as_uri()


def build_report(path: str | Path, folder: str | Path, *, pictures: bool = True,
                 audience: Audience | str = Audience.SOLUTION, fmt: str = "md",
                 solutions: Sequence[Solution] | None = None, robots: str | Path | None = None,
                 settings: tuple[str, ...] = (), steps: bool = True, paper: str = "a4") -> Report:
    """Solve a problem file (unless ``solutions`` are given) and render its report for ``folder``
    (links are relative to it), for ``audience``, as Markdown with PNG files or as one HTML page
    with the pictures inside it as SVG.

    Without ``pictures`` nothing is drawn and the report says where each picture would be;
    ``robots``: the file of ``--robots``; ``settings``: ``--set NAME=VALUE`` (the report says so);
    ``paper``: the paper an HTML page is printed on (``a4`` or ``letter``).
    """
    from ..present.figures import pictures as pictures_of, png_bytes, svg_bytes
    solutions = tuple(solutions) if solutions is not None else solve_file(path, robots, settings)
    name, multi = report_name(path), len(solutions) > 1
    files: dict[str, bytes] = {}
    parts = []
    drawn: dict[tuple[str, str], int] = {}      # (alt, caption) -> its figure's number
    for k, solution in enumerate(solutions, start=1):
        figures = []
        answers = Audience(audience) is not Audience.STUDENT      # a student's sheet draws no result
        drawn_here = () if Audience(audience) is Audience.ANSWERS else \
            pictures_of(solution.derivation, solution.problem.picture, answers)     # a tutor's page: results only
        for picture in drawn_here:
            key = (picture.alt, picture.caption)
            if key in drawn:                    # the same picture as an earlier part's: refer to it
                figures.append(Figure(None, picture.alt, picture.caption, same_as=drawn[key]))
                continue
            drawn[key] = len(drawn) + 1
            link = None
            if pictures:
                data = (svg_bytes if fmt == "html" else png_bytes)(picture)
                link = f"{name}_files/{part_stem(solution.problem, k) if multi else ''}{picture.name}." \
                       + ("svg" if fmt == "html" else "png")
                files[link] = data
            figures.append(Figure(link, picture.alt, picture.caption))
        parts.append(Part(solution.problem, solution.derivation, solution.checks, tuple(figures),
                          solution.key_skipped))
    markdown = render_report(parts, name=name, problem_link=relative_link(path, folder), audience=audience,
                             steps=steps)
    if fmt == "html":
        from ..present.html import inline_svg, render_page
        svgs = {link: inline_svg(data.decode()) for link, data in files.items()}
        meta_line, title = markdown.split("\n", 1)[0], read_meta(markdown.split("\n", 1)[0]) or {}
        page = render_page(markdown, svgs, title=str(title.get("title", name)), meta_line=meta_line, paper=paper)
        return Report(name, page, (), tuple(solutions), "html", paper)
    return Report(name, markdown, tuple(files.items()), tuple(solutions))


def part_stem(problem, k: int) -> str:
    """How a part's picture files begin: ``part-2a-`` after the part's name (letters, digits, ``-``, ``_``).

    >>> from kinsolve.model.problem import Problem
    >>> part_stem(Problem("t", "p", None, "fk", part="2a"), 3), part_stem(Problem("t", "p", None, "fk", part="a/b"), 3)
    ('part-2a-', 'part-a_b-')
    """
    return "part-" + re.sub(r"[^A-Za-z0-9_-]", "_", problem.part or str(k))[:40] + "-"


def check_names(paths: Iterable[str | Path]) -> None:
    """Two problem files may not write the same report, and none may write the index."""
    seen: dict[str, str] = {}
    for path in paths:
        name = report_name(path)
        if name == "index":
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
            written.append(write_atomic(folder / report.file, report.markdown.encode()))
            if report.fmt == "md":
                remove_stale_pictures(folder, report)
        for fmt in dict.fromkeys(r.fmt for r in reports):
            paper = next(r.paper for r in reports if r.fmt == fmt)
            written.append(write_atomic(folder / f"index.{fmt}", index_page(folder, fmt, paper).encode()))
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


def index_markdown(folder: Path, fmt: str = "md") -> str:
    """The index (Markdown) of every kinsolve report of format ``fmt`` in the folder, found by
    its metadata line (the first line of a Markdown report, the second of an HTML page)."""
    entries = []
    for path in sorted(folder.glob(f"*.{fmt}")):
        if path.stem == "index":
            continue
        with path.open(encoding="utf-8", errors="replace") as f:
            head = [f.readline() for _ in range(2 if fmt == "html" else 1)]
        meta = read_meta(head[-1])
        if meta is not None:
            entries.append((path.name, meta))
    return render_index(entries)


def index_page(folder: Path, fmt: str, paper: str = "a4") -> str:
    """``index.md`` or ``index.html`` of the folder (a page printed on ``paper``)."""
    markdown = index_markdown(folder, fmt)
    if fmt != "html":
        return markdown
    from ..present.html import render_page
    return render_page(markdown, {}, title="Reports", paper=paper)
