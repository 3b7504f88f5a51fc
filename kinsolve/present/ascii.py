"""Output in ASCII notation where stdout (or stderr) cannot encode the lecture's symbols.

The words come from :func:`kinsolve.present.notation.ascii_notation` (the one mapping); this module
walks what the presenters build -- texts, tables, panels, groups, padding -- and returns the same
layout with ASCII text, so that rich measures the text it will print and columns stay aligned, and
gives the consoles that the command line and grading print with.
"""
from __future__ import annotations

import copy
import errno
import sys
from typing import TextIO

from rich.console import Console, Group
from rich.padding import Padding
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from .notation import ascii_notation


def ascii_text(text: Text) -> Text:
    """A rich text in ASCII notation, each styled piece kept with its style."""
    cuts = sorted({i for span in text.spans for i in (span.start, span.end)})
    out = Text(style=text.style, justify=text.justify, overflow=text.overflow, no_wrap=text.no_wrap,
               end=text.end)
    for piece in text.divide(cuts):
        styles = [span.style for span in piece.spans if span.start == 0 and span.end >= len(piece)]
        out.append(ascii_notation(piece.plain), style=" ".join(str(s) for s in styles) or None)
    return out


def asciified(renderable):
    """``renderable`` with every text in ASCII notation (a copy; what it cannot see into is left)."""
    if isinstance(renderable, str):
        return ascii_notation(renderable)
    if isinstance(renderable, Text):
        return ascii_text(renderable)
    if isinstance(renderable, Table):
        table = copy.copy(renderable)
        table.title = asciified(table.title) if table.title is not None else None
        table.columns = []
        for column in renderable.columns:
            column = copy.copy(column)
            column.header = asciified(column.header)
            column._cells = [asciified(c) for c in column._cells]
            table.columns.append(column)
        return table
    if isinstance(renderable, Panel):
        panel = copy.copy(renderable)
        panel.renderable = asciified(panel.renderable)
        panel.title = asciified(panel.title) if panel.title is not None else None
        return panel
    if isinstance(renderable, Group):
        return Group(*(asciified(r) for r in renderable.renderables), fit=renderable.fit)
    if isinstance(renderable, Padding):
        padding = copy.copy(renderable)
        padding.renderable = asciified(padding.renderable)
        return padding
    return renderable


SYMBOLS = "θ̇₁θ̈₁³ⁱτω·×√≠≤—…°ẑ"        # what the lecture's notation needs of an output


def encodes_symbols(stream: TextIO) -> bool:
    """Whether ``stream`` can encode the lecture's symbols (a UTF-8 terminal, file or pipe can)."""
    try:
        SYMBOLS.encode(getattr(stream, "encoding", None) or "ascii")
    except (UnicodeEncodeError, LookupError):
        return False
    return True


class AsciiWriter:
    """A text stream that writes the lecture's notation in ASCII (:func:`ascii_notation`)."""

    encoding = "ascii"        # rich then draws tables and rules with ASCII characters

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream

    def write(self, text: str) -> int:
        shown = ascii_notation(text)
        self.stream.write(shown.encode(getattr(self.stream, "encoding", None) or "ascii", "replace")
                          .decode(getattr(self.stream, "encoding", None) or "ascii"))
        return len(text)

    def flush(self) -> None:
        self.stream.flush()

    def isatty(self) -> bool:
        return self.stream.isatty()

    def fileno(self) -> int:
        return self.stream.fileno()


def stream(stderr: bool = False) -> TextIO:
    """stdout (or stderr), wrapped in an :class:`AsciiWriter` when it cannot encode the symbols."""
    target = sys.stderr if stderr else sys.stdout
    return target if encodes_symbols(target) else AsciiWriter(target)


class OutputConsole(Console):
    """A console that leaves a closed output (a pipe whose reader has gone) to its caller: the
    ``BrokenPipeError`` goes on, where rich itself would end the program with exit status 1."""

    def on_broken_pipe(self) -> None:
        self.quiet = True                  # nothing more is tried on this console
        raise BrokenPipeError(errno.EPIPE, "the reader of the output has closed it")


class AsciiConsole(OutputConsole):
    """A console that prints everything in ASCII notation, laid out after the text is changed."""

    def print(self, *objects, **kwargs) -> None:
        super().print(*(asciified(o) for o in objects), **kwargs)

    def rule(self, title="", **kwargs) -> None:
        super().rule(asciified(title), **kwargs)


def console(no_color: bool = False, stderr: bool = False, soft_wrap: bool = False) -> Console:
    """A console: colour on a terminal unless ``--no-color`` or ``NO_COLOR`` is set (``FORCE_COLOR``
    forces it where the output is not a terminal: rich reads both variables); in ASCII notation where
    the output cannot encode the lecture's symbols; a write to a closed output raises ``BrokenPipeError``."""
    out = stream(stderr)
    kind = AsciiConsole if isinstance(out, AsciiWriter) else OutputConsole
    return kind(file=out, no_color=True if no_color else None, color_system=None if no_color else "auto",
                highlight=False, soft_wrap=soft_wrap)
