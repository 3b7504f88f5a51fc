"""Where the command line writes: consoles that honour ``NO_COLOR``/``FORCE_COLOR`` and ``--no-color``,
and an ASCII fallback for an output that cannot encode the lecture's symbols."""
from __future__ import annotations

import sys
from typing import TextIO

import typer
from rich.console import Console

from ..errors import KinsolveError
from ..present.escape import terminal_text
from ..present.ascii import asciified
from ..present.notation import ascii_notation

SYMBOLS = "θ̇₁³ⁱτω·×√≠≤—…°ẑ"          # what the lecture's notation needs of an output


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


class AsciiConsole(Console):
    """A console that prints everything in ASCII notation, laid out after the text is changed."""

    def print(self, *objects, **kwargs) -> None:
        super().print(*(asciified(o) for o in objects), **kwargs)

    def rule(self, title="", **kwargs) -> None:
        super().rule(asciified(title), **kwargs)


def console(no_color: bool = False, stderr: bool = False) -> Console:
    """A console: colour on a terminal unless ``--no-color`` or ``NO_COLOR`` is set (``FORCE_COLOR``
    forces it where the output is not a terminal: rich reads both variables); in ASCII notation where
    the output cannot encode the lecture's symbols."""
    out = stream(stderr)
    kind = AsciiConsole if isinstance(out, AsciiWriter) else Console
    return kind(file=out, no_color=True if no_color else None, color_system=None if no_color else "auto",
                highlight=False, soft_wrap=False)


def echo(text: str, nl: bool = True) -> None:
    """Text on stdout, in ASCII where stdout cannot encode the symbols."""
    out = stream()
    out.write(text + ("\n" if nl else ""))
    out.flush()


def message(text: str) -> None:
    """One message on stderr (soft-wrapped, nothing read as markup)."""
    out = stream(stderr=True)
    Console(file=out, highlight=False, soft_wrap=True).print(ascii_notation(text) if isinstance(out, AsciiWriter)
                                                               else text, markup=False)


def fail(exc: KinsolveError) -> None:
    """Print the error's message on stderr and exit with its status."""
    message(f"error: {terminal_text(exc.message())}")
    raise typer.Exit(exc.exit_code)
