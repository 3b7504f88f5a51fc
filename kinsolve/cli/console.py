"""Where the command line writes: stdout and stderr through the consoles of
:mod:`kinsolve.present.ascii` (``NO_COLOR``/``FORCE_COLOR``, ``--no-color``, the ASCII fallback),
and how it ends when the reader of stdout has closed it."""
from __future__ import annotations

import io
import os
import signal
import sys
from contextlib import contextmanager
from typing import Iterator, NoReturn

import typer

from ..errors import KinsolveError
from ..present.ascii import console, encodes_symbols, stream
from ..present.escape import terminal_text

__all__ = ["OutputClosed", "console", "echo", "encodes_symbols", "end_closed", "fail", "message",
           "reader_gone", "whole_writes"]


def echo(text: str, nl: bool = True) -> None:
    """Text on stdout, in ASCII where stdout cannot encode the symbols."""
    out = stream()
    out.write(text + ("\n" if nl else ""))
    out.flush()


def message(text: str) -> None:
    """One message on stderr (soft-wrapped, nothing read as markup)."""
    console(stderr=True, soft_wrap=True).print(text, markup=False)


def fail(exc: KinsolveError) -> None:
    """Print the error's message on stderr and exit with its status."""
    message(f"error: {terminal_text(exc.message())}")
    raise typer.Exit(exc.exit_code)


def whole_writes() -> None:
    """Make every write to stdout whole or an error.  Unbuffered (``PYTHONUNBUFFERED``, ``python -u``),
    stdout's text layer writes straight to the file and drops what a short write leaves -- as when
    the reader of a pipe closes it in the middle of a write -- so that the end of the output is lost
    without an error.  A buffered writer between them writes the rest, or raises; what kinsolve
    prints is flushed as it goes, so the output comes as promptly as before."""
    raw = getattr(sys.stdout, "buffer", None)
    if isinstance(raw, io.RawIOBase) and isinstance(sys.stdout, io.TextIOWrapper):
        sys.stdout = io.TextIOWrapper(io.BufferedWriter(raw), encoding=sys.stdout.encoding,
                                      errors=sys.stdout.errors, line_buffering=sys.stdout.line_buffering,
                                      write_through=True)


class OutputClosed(Exception):
    """The reader of stdout closed it (a pipe into ``head``): nothing more can be shown.  Not an
    ``OSError``, so that click and typer, which end a broken pipe with exit status 1, pass it on."""


@contextmanager
def reader_gone() -> Iterator[None]:
    """Turn a write to a closed stdout, whoever wrote (rich, click's help, :func:`echo`), into
    :class:`OutputClosed`."""
    try:
        yield
    except BrokenPipeError as exc:
        raise OutputClosed from exc


def end_closed() -> NoReturn:
    """End as a writer whose reader has gone ends: silently, killed by SIGPIPE (exit status 141 in
    a shell), as ``cat``, ``grep`` or ``git`` do.  Python ignores SIGPIPE, so the signal is raised
    here with its default action restored; stdout is first pointed at the null device (Python's
    recipe in the ``signal`` documentation), so that no later flush complains on stderr."""
    try:
        sys.stderr.flush()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, AttributeError, ValueError):   # no stdout to point elsewhere
        pass
    if hasattr(signal, "SIGPIPE"):
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
        signal.raise_signal(signal.SIGPIPE)
    sys.exit(128 + 13)               # where there is no SIGPIPE (or it is blocked): the status a shell shows
