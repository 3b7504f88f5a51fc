"""Where the command line writes: stdout and stderr through the consoles of
:mod:`kinsolve.present.ascii` (``NO_COLOR``/``FORCE_COLOR``, ``--no-color``, the ASCII fallback)."""
from __future__ import annotations

import typer

from ..errors import KinsolveError
from ..present.ascii import console, encodes_symbols, stream
from ..present.escape import terminal_text

__all__ = ["console", "echo", "encodes_symbols", "fail", "message"]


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
